#include "vantage/wire/credentials.h"

#include <fstream>
#include <sstream>

namespace vantage::wire {

StatusOr<std::string> ReadPem(const std::string& path, const std::string& option,
                              const std::string& kind) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Status::InvalidArgument(option + " " + path + ": cannot be read");
  std::ostringstream text;
  text << file.rdbuf();
  const std::string pem = text.str();
  const std::size_t begin = pem.find("-----BEGIN ");
  const std::size_t end = begin == std::string::npos ? begin : pem.find("-----", begin + 11);
  if (end == std::string::npos ||
      pem.substr(begin + 11, end - begin - 11).find(kind) == std::string::npos) {
    return Status::InvalidArgument(option + " " + path + ": not a PEM file with a " + kind);
  }
  return pem;
}

StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentialsFor(const TlsFiles& files) {
  if (files.ca.empty() && files.cert.empty() && files.key.empty()) {
    return grpc::InsecureChannelCredentials();
  }
  if (files.cert.empty() != files.key.empty()) {
    return Status::InvalidArgument("tls-cert and tls-key go together: give both or neither");
  }
  grpc::SslCredentialsOptions ssl;
  if (!files.ca.empty()) {
    StatusOr<std::string> ca = ReadPem(files.ca, "tls-ca", "CERTIFICATE");
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
  }
  if (!files.cert.empty()) {
    StatusOr<std::string> cert = ReadPem(files.cert, "tls-cert", "CERTIFICATE");
    if (!cert.ok()) return cert.status();
    StatusOr<std::string> key = ReadPem(files.key, "tls-key", "PRIVATE KEY");
    if (!key.ok()) return key.status();
    ssl.pem_cert_chain = *cert;
    ssl.pem_private_key = *key;
  }
  return grpc::SslCredentials(ssl);
}

std::string BearerValue(const std::string& token) { return "Bearer " + token; }

}  // namespace vantage::wire
