#include "security/auth.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "vantage/wire/status_mapping.h"

namespace vantage::server {
namespace {

StatusOr<TokenHash> ParseHash(const std::string& hex) {
  TokenHash hash{};
  if (hex.size() != 64) return Status::InvalidArgument("it has " + std::to_string(hex.size()));
  for (std::size_t i = 0; i < 32; ++i) {
    std::uint8_t byte = 0;
    for (std::size_t j = 0; j < 2; ++j) {
      const char c = hex[2 * i + j];
      std::uint8_t nibble = 0;
      if (c >= '0' && c <= '9') {
        nibble = std::uint8_t(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        nibble = std::uint8_t(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        nibble = std::uint8_t(c - 'A' + 10);
      } else {
        return Status::InvalidArgument("it has a character that is not a hex digit");
      }
      byte = std::uint8_t(byte << 4 | nibble);
    }
    hash[i] = byte;
  }
  return hash;
}

}  // namespace

TokenHash Sha256(std::string_view data) {
  TokenHash hash{};
  unsigned int size = 0;
  if (EVP_Digest(data.data(), data.size(), hash.data(), &size, EVP_sha256(), nullptr) != 1 ||
      size != hash.size()) {
    throw std::runtime_error("SHA-256 failed");
  }
  return hash;
}

StatusOr<Authenticator> Authenticator::Load(const std::string& path) {
  const std::string where = "auth-file " + path;
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return Status::InvalidArgument(where + ": no such file");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) return Status::InvalidArgument(where + ": could not be read");
  return Parse(text.str(), where);
}

StatusOr<Authenticator> Authenticator::Parse(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::InvalidArgument(where + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap() || !root["tenants"] || !root["tenants"].IsSequence()) {
    return Status::InvalidArgument(where + ": expected a mapping with a `tenants` list");
  }
  for (const auto& entry : root) {
    // A key may be any YAML node (a list, a mapping): only a plain text key can be known.
    if (!entry.first.IsScalar() || entry.first.Scalar() != "tenants") {
      return Status::InvalidArgument(where + ": unknown key '" +
                                     (entry.first.IsScalar() ? wire::Bounded(entry.first.Scalar())
                                                             : std::string("(not text)")) +
                                     "'; the only key is: tenants");
    }
  }
  std::vector<std::pair<Tenant, TokenHash>> tenants;
  std::set<std::string> names;
  std::set<TokenHash> hashes;
  int index = 0;
  for (const YAML::Node& node : root["tenants"]) {
    const std::string at = where + ": tenants[" + std::to_string(index++) + "]";
    if (!node.IsMap()) return Status::InvalidArgument(at + " is not a mapping");
    Tenant tenant;
    std::string hex;
    try {
      for (const auto& field : node) {
        const std::string key = field.first.as<std::string>();
        if (key == "name") {
          tenant.name = field.second.as<std::string>();
        } else if (key == "token_sha256") {
          hex = field.second.as<std::string>();
        } else if (key == "admin") {
          tenant.admin = field.second.as<bool>();
        } else if (key == "max_sessions") {
          tenant.max_sessions = field.second.as<std::size_t>();
        } else if (key == "max_memory_mb") {
          tenant.max_memory_mb = field.second.as<std::size_t>();
        } else {
          return Status::InvalidArgument(
              at + ": unknown key '" + key +
              "'; known: name, token_sha256, admin, max_sessions, max_memory_mb");
        }
      }
    } catch (const YAML::Exception& e) {
      return Status::InvalidArgument(at + ": a value of the wrong type: " + e.what());
    }
    if (tenant.name.empty() || tenant.name.size() > 64 ||
        tenant.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                      "0123456789-_.") != std::string::npos) {
      return Status::InvalidArgument(at + ": name must be 1 to 64 of [A-Za-z0-9-_.]");
    }
    StatusOr<TokenHash> hash = ParseHash(hex);
    if (!hash.ok()) {
      return Status::InvalidArgument(at + " (" + tenant.name +
                                     "): token_sha256 must be 64 hex digits (the SHA-256 of the "
                                     "token); " +
                                     hash.status().message());
    }
    if (!names.insert(tenant.name).second) {
      return Status::InvalidArgument(at + ": the name '" + tenant.name + "' is taken");
    }
    if (!hashes.insert(*hash).second) {
      return Status::InvalidArgument(at + " (" + tenant.name +
                                     "): the same token_sha256 as another tenant");
    }
    tenants.emplace_back(std::move(tenant), *hash);
  }
  if (tenants.empty()) return Status::InvalidArgument(where + ": no tenants");
  return Authenticator(std::move(tenants));
}

Authenticator::Authenticator(std::vector<std::pair<Tenant, TokenHash>> tenants)
    : tenants_(std::move(tenants)) {}

StatusOr<Tenant> Authenticator::Authenticate(std::string_view authorization) const {
  constexpr std::string_view kScheme = "Bearer ";
  // Hashing first makes the comparison's length fixed whatever the token's.
  const bool has_scheme =
      authorization.size() > kScheme.size() && authorization.substr(0, kScheme.size()) == kScheme;
  const TokenHash hash =
      Sha256(has_scheme ? authorization.substr(kScheme.size()) : std::string_view());
  const Tenant* found = nullptr;
  for (const auto& [tenant, expected] : tenants_) {
    const bool same = CRYPTO_memcmp(hash.data(), expected.data(), hash.size()) == 0;
    if (same) found = &tenant;
  }
  if (!has_scheme || found == nullptr) {
    return Status::Unauthenticated(
        "a valid token is required: send `authorization: Bearer <token>` metadata");
  }
  return *found;
}

}  // namespace vantage::server
