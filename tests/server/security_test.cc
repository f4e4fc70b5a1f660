// Security: TLS and mTLS with certificates made here (openssl, a throw-away CA), bearer tokens and
// tenants (another tenant's session does not exist for a caller, on every RPC), quotas, bad auth
// files, and nothing from a request echoed unbounded.
#include <gmock/gmock.h>
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <regex>

#include "security/auth.h"
#include "service_helpers.h"
#include "vantage/wire/credentials.h"

namespace vantage::server {
namespace {

namespace fs = std::filesystem;
using test::SmallConfig;
using test::SphereScan;
using ::testing::HasSubstr;

std::string Folder() {
  static const std::string folder = [] {
    const std::string dir = ::testing::TempDir() + "/vantage_security_" + std::to_string(getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }();
  return folder;
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A CA, a server certificate for 127.0.0.1 and localhost, a client certificate from that CA, and
// one from another CA. Made once per test program, with openssl.
struct Certificates {
  std::string ca, server_cert, server_key, client_cert, client_key, rogue_cert, rogue_key;
};

const Certificates& Certs() {
  static const Certificates certs = [] {
    const std::string dir = Folder();
    Write(dir + "/san.ext", "subjectAltName=IP:127.0.0.1,DNS:localhost\n");
    const std::string key = "-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes";
    const std::string script =
        "cd " + dir + " && set -e && exec > openssl.log 2>&1 && " + "openssl req -x509 " + key +
        " -keyout ca.key -out ca.pem -days 2 -subj /CN=test-ca && " + "openssl req -x509 " + key +
        " -keyout rogue-ca.key -out rogue-ca.pem -days 2 " + "-subj /CN=rogue-ca && " +
        "for who in server client rogue; do " + "openssl req " + key +
        " -keyout $who.key -out $who.csr -subj /CN=$who; done && " +
        "openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial " +
        "-out server.pem -days 2 -extfile san.ext && " +
        "openssl x509 -req -in client.csr -CA ca.pem -CAkey ca.key -CAcreateserial " +
        "-out client.pem -days 2 && " +
        "openssl x509 -req -in rogue.csr -CA rogue-ca.pem -CAkey rogue-ca.key -CAcreateserial " +
        "-out rogue.pem -days 2";
    EXPECT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0)
        << "openssl failed; see " << dir << "/openssl.log";
    return Certificates{dir + "/ca.pem",     dir + "/server.pem", dir + "/server.key",
                        dir + "/client.pem", dir + "/client.key", dir + "/rogue.pem",
                        dir + "/rogue.key"};
  }();
  return certs;
}

ServerOptions Options() {
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  return options;
}

// Whether CreateSession works over a channel with these credentials.
grpc::Status TryCreate(int port, const wire::TlsFiles& files) {
  const auto credentials = wire::ChannelCredentialsFor(files);
  EXPECT_TRUE(credentials.ok()) << credentials.status().ToString();
  auto stub = v1::ViewPlanner::NewStub(
      grpc::CreateChannel("127.0.0.1:" + std::to_string(port), *credentials));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  v1::CreateSessionRequest request;
  *request.mutable_config() = SmallConfig();
  v1::Session session;
  return stub->CreateSession(&context, request, &session);
}

// One call of a method by name with the given request bytes, no token.
grpc::Status RawCall(VantageServer& server, const std::string& method, const std::string& bytes,
                     std::string* answer = nullptr) {
  grpc::GenericStub stub(server.InProcessChannel());
  grpc::ClientContext context;
  grpc::Slice slice(bytes);
  const grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, method, grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status status) { done.set_value(std::move(status)); });
  const grpc::Status status = done.get_future().get();
  if (answer != nullptr && status.ok()) {
    grpc::Slice body;
    EXPECT_TRUE(response.DumpToSingleSlice(&body).ok());
    *answer = std::string(reinterpret_cast<const char*>(body.begin()), body.size());
  }
  return status;
}

// ServerReflectionRequest{list_services: ""}.
const std::string kListServices("\x3a\x00", 2);
const std::string kReflection = "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";

TEST(Reflection, IsOnWithoutAnAuthFile) {
  auto server = VantageServer::Start(Options()).value();
  std::string answer;
  ASSERT_TRUE(RawCall(*server, kReflection, kListServices, &answer).ok());
  EXPECT_THAT(answer, HasSubstr("vantage.v1.ViewPlanner"));
}

TEST(Tls, ServesTlsToClientsThatTrustItsCaOnly) {
  const Certificates& certs = Certs();
  ServerOptions options = Options();
  options.tls_cert = certs.server_cert;
  options.tls_key = certs.server_key;
  auto server = VantageServer::Start(options).value();
  EXPECT_TRUE(TryCreate(server->port(), {certs.ca, "", ""}).ok());
  EXPECT_FALSE(TryCreate(server->port(), {}).ok());  // plaintext
  const grpc::Status untrusted = TryCreate(server->port(), {certs.rogue_cert, "", ""});
  EXPECT_EQ(untrusted.error_code(), grpc::StatusCode::UNAVAILABLE);
}

TEST(Tls, MutualTlsRequiresAClientCertificateFromItsCa) {
  const Certificates& certs = Certs();
  ServerOptions options = Options();
  options.tls_cert = certs.server_cert;
  options.tls_key = certs.server_key;
  options.tls_client_ca = certs.ca;
  auto server = VantageServer::Start(options).value();
  EXPECT_TRUE(TryCreate(server->port(), {certs.ca, certs.client_cert, certs.client_key}).ok());
  EXPECT_FALSE(TryCreate(server->port(), {certs.ca, "", ""}).ok());
  EXPECT_FALSE(TryCreate(server->port(), {certs.ca, certs.rogue_cert, certs.rogue_key}).ok());
}

TEST(Tls, BadFilesFailAtStartNamingTheOption) {
  const Certificates& certs = Certs();
  const auto start_error = [](const ServerOptions& options) {
    StatusOr<std::unique_ptr<VantageServer>> server = VantageServer::Start(options);
    EXPECT_FALSE(server.ok());
    return server.ok() ? std::string() : server.status().message();
  };
  ServerOptions options = Options();
  options.tls_cert = Folder() + "/missing.pem";
  options.tls_key = certs.server_key;
  EXPECT_THAT(start_error(options), HasSubstr("tls-cert " + Folder() + "/missing.pem"));
  options.tls_cert = certs.server_cert;
  options.tls_key = certs.server_cert;  // a certificate where the key should be
  EXPECT_THAT(start_error(options), HasSubstr("tls-key"));
  options.tls_key = "";
  EXPECT_THAT(start_error(options), HasSubstr("tls-cert and tls-key go together"));
  options = Options();
  options.tls_client_ca = certs.ca;
  EXPECT_THAT(start_error(options), HasSubstr("tls-client-ca needs tls-cert"));
}

// The health probe of the binary speaks TLS too.
TEST(Tls, TheProbeChecksHealthOverTls) {
  const Certificates& certs = Certs();
  test::ServerProcess server({"--listen", "127.0.0.1:0", "--tls-cert", certs.server_cert,
                              "--tls-key", certs.server_key, "--tls-client-ca", certs.ca});
  ASSERT_GT(server.port(), 0);
  const std::string address = "127.0.0.1:" + std::to_string(server.port());
  const std::string probe = std::string(VANTAGE_SERVER_BINARY) + " --probe " + address;
  EXPECT_EQ(std::system((probe + " --tls-ca " + certs.ca + " --tls-cert " + certs.client_cert +
                         " --tls-key " + certs.client_key + " > /dev/null")
                            .c_str()),
            0);
  EXPECT_NE(std::system((probe + " > /dev/null 2>&1").c_str()), 0);
}

// Three tenants: alice, bob (one session at most) and root (admin).
class Tenants : public ::testing::Test {
 protected:
  static std::string AuthFile() {
    const std::string path = Folder() + "/auth.yaml";
    Write(path,
          "tenants:\n"
          "  - name: alice\n    token_sha256: " +
              test::TokenSha256Hex("alice-token") + "\n" + "  - name: bob\n    token_sha256: " +
              test::TokenSha256Hex("bob-token") + "\n" + "    max_sessions: 1\n" +
              "  - name: root\n    token_sha256: " + test::TokenSha256Hex("root-token") + "\n" +
              "    admin: true\n");
    return path;
  }
  void SetUp() override {
    ServerOptions options = Options();
    options.auth_file = AuthFile();
    server_ = VantageServer::Start(options).value();
    stub_ = v1::ViewPlanner::NewStub(server_->InProcessChannel());
  }
  std::unique_ptr<grpc::ClientContext> As(const std::string& token) {
    auto context = std::make_unique<grpc::ClientContext>();
    if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
    return context;
  }
  StatusOr<std::string> Create(const std::string& token) {
    v1::CreateSessionRequest request;
    *request.mutable_config() = SmallConfig();
    v1::Session session;
    const grpc::Status status = stub_->CreateSession(As(token).get(), request, &session);
    if (!status.ok()) return Status(StatusCode::kInternal, status.error_message());
    return session.session_id();
  }
  std::string Export(const std::string& token, const std::string& id, grpc::Status* status) {
    v1::ExportModelRequest request;
    request.set_session_id(id);
    auto context = As(token);
    auto reader = stub_->ExportModel(context.get(), request);
    v1::ModelChunk chunk;
    std::string data;
    while (reader->Read(&chunk)) data += chunk.data();
    *status = reader->Finish();
    return data;
  }
  // Every RPC that names a session, as `token`: the statuses in order.
  std::vector<grpc::Status> Reach(const std::string& token, const std::string& id) {
    std::vector<grpc::Status> statuses;
    {
      v1::GetSessionRequest request;
      request.set_session_id(id);
      v1::Session response;
      statuses.push_back(stub_->GetSession(As(token).get(), request, &response));
    }
    {
      v1::IntegrateScanResponse response;
      statuses.push_back(
          stub_->IntegrateScan(As(token).get(), SphereScan(id, Vec3(0, 1, 0.2)), &response));
    }
    {
      v1::PlanViewsRequest request;
      request.set_session_id(id);
      v1::PlanViewsResponse response;
      statuses.push_back(stub_->PlanViews(As(token).get(), request, &response));
    }
    {
      v1::EvaluateViewsRequest request;
      request.set_session_id(id);
      ToProto(LookAt(Vec3(1, 0, 0), Vec3::Zero()), request.add_sensor_poses());
      v1::EvaluateViewsResponse response;
      statuses.push_back(stub_->EvaluateViews(As(token).get(), request, &response));
    }
    {
      grpc::Status status;
      (void)Export(token, id, &status);
      statuses.push_back(status);
    }
    {
      v1::GetVoxelsRequest request;
      request.set_session_id(id);
      auto context = As(token);
      auto reader = stub_->GetVoxels(context.get(), request);
      v1::VoxelBatch batch;
      while (reader->Read(&batch)) {
      }
      statuses.push_back(reader->Finish());
    }
    {
      v1::DeleteSessionRequest request;
      request.set_session_id(id);
      v1::DeleteSessionResponse response;
      statuses.push_back(stub_->DeleteSession(As(token).get(), request, &response));
    }
    return statuses;
  }
  std::vector<std::string> Listed(const std::string& token) {
    v1::ListSessionsResponse response;
    EXPECT_TRUE(stub_->ListSessions(As(token).get(), {}, &response).ok());
    std::vector<std::string> ids;
    for (const v1::Session& session : response.sessions()) ids.push_back(session.session_id());
    return ids;
  }

  std::unique_ptr<VantageServer> server_;
  std::unique_ptr<v1::ViewPlanner::Stub> stub_;
};

TEST_F(Tenants, NoTokenOrAWrongOneIsUnauthenticatedAlike) {
  std::vector<std::string> messages;
  for (const std::string& token : {std::string(), std::string("nope"), std::string("alice-tokeN"),
                                   std::string(" alice-token")}) {
    v1::ListMethodsResponse response;
    const grpc::Status status = stub_->ListMethods(As(token).get(), {}, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << token;
    messages.push_back(status.error_message());
    EXPECT_FALSE(Create(token).ok());
  }
  EXPECT_THAT(messages, ::testing::Each(messages[0]));
  EXPECT_THAT(messages[0], HasSubstr("authorization: Bearer"));
  {  // not "Bearer": the same again
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Basic alice-token");
    v1::ListMethodsResponse response;
    EXPECT_EQ(stub_->ListMethods(&context, {}, &response).error_message(), messages[0]);
  }
  // An import without a token reads nothing and creates nothing.
  {
    grpc::ClientContext context;
    v1::Session session;
    auto writer = stub_->ImportModel(&context, &session);
    v1::ImportModelChunk chunk;
    *chunk.mutable_config() = SmallConfig();
    chunk.set_data("not even a model");
    writer->Write(chunk);
    writer->WritesDone();
    EXPECT_EQ(writer->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  EXPECT_EQ(Listed("root-token").size(), 0u);
  EXPECT_EQ(server_->sessions().size(), 0u);
  // Health stays open: grpc.health.v1.Health/Check with no token answers SERVING (field 1 = 1).
  std::string health;
  ASSERT_TRUE(RawCall(*server_, "/grpc.health.v1.Health/Check", "", &health).ok());
  EXPECT_EQ(health, std::string("\x08\x01"));
  // Reflection is off: it would describe the service to anyone.
  EXPECT_EQ(RawCall(*server_, kReflection, kListServices).error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
}

TEST_F(Tenants, AnotherTenantsSessionDoesNotExistForACaller) {
  const std::string id = Create("alice-token").value();
  {
    v1::IntegrateScanResponse response;
    ASSERT_TRUE(
        stub_->IntegrateScan(As("alice-token").get(), SphereScan(id, Vec3(1, 0, 0.3)), &response)
            .ok());
  }
  grpc::Status exported;
  const std::string model = Export("alice-token", id, &exported);
  ASSERT_TRUE(exported.ok());
  // Bob: every RPC gets exactly what an id that names nothing gets.
  const std::string unknown = wire::NewSessionId();
  const std::vector<grpc::Status> theirs = Reach("bob-token", id);
  const std::vector<grpc::Status> nobodys = Reach("bob-token", unknown);
  ASSERT_EQ(theirs.size(), nobodys.size());
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    EXPECT_EQ(theirs[i].error_code(), grpc::StatusCode::NOT_FOUND) << "rpc " << i;
    EXPECT_EQ(theirs[i].error_code(), nobodys[i].error_code()) << "rpc " << i;
    EXPECT_EQ(std::regex_replace(theirs[i].error_message(), std::regex(id), "ID"),
              std::regex_replace(nobodys[i].error_message(), std::regex(unknown), "ID"))
        << "rpc " << i;
  }
  EXPECT_EQ(Export("alice-token", id, &exported), model);  // untouched by bob's calls
  EXPECT_EQ(Listed("alice-token"), std::vector<std::string>{id});
  EXPECT_TRUE(Listed("bob-token").empty());
  // Bob's own session; root (admin) sees both and reaches alice's.
  const std::string bobs = Create("bob-token").value();
  EXPECT_THAT(Listed("root-token"), ::testing::UnorderedElementsAre(id, bobs));
  v1::GetSessionRequest request;
  request.set_session_id(id);
  v1::Session session;
  ASSERT_TRUE(stub_->GetSession(As("root-token").get(), request, &session).ok());
  EXPECT_EQ(session.tenant(), "alice");
  // Alice reaches all of hers: the last call of Reach deletes it.
  const std::vector<grpc::Status> own = Reach("alice-token", id);
  for (std::size_t i = 0; i < own.size(); ++i) EXPECT_TRUE(own[i].ok()) << "rpc " << i;
}

TEST_F(Tenants, ATenantsSessionQuotaIsItsOwn) {
  ASSERT_TRUE(Create("bob-token").ok());
  const StatusOr<std::string> second = Create("bob-token");
  ASSERT_FALSE(second.ok());
  EXPECT_THAT(second.status().message(), HasSubstr("tenant bob holds its quota of 1 sessions"));
  EXPECT_TRUE(Create("alice-token").ok());
  EXPECT_TRUE(Create("alice-token").ok());
}

TEST(Auth, SessionsKeepTheirTenantAcrossARestart) {
  const std::string dir = Folder() + "/state";
  fs::remove_all(dir);
  ServerOptions options = Options();
  options.state_dir = dir;
  const std::string path = Folder() + "/auth-two.yaml";
  Write(path, "tenants:\n  - name: alice\n    token_sha256: " + test::TokenSha256Hex("a") +
                  "\n  - name: bob\n    token_sha256: " + test::TokenSha256Hex("b") + "\n");
  options.auth_file = path;
  std::string id;
  const auto get = [](VantageServer& server, const std::string& token,
                      const std::string& session_id) {
    auto stub = v1::ViewPlanner::NewStub(server.InProcessChannel());
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer " + token);
    v1::GetSessionRequest request;
    request.set_session_id(session_id);
    v1::Session session;
    return stub->GetSession(&context, request, &session).error_code();
  };
  {
    auto server = VantageServer::Start(options).value();
    auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel());
    grpc::ClientContext context;
    context.AddMetadata("authorization", "Bearer a");
    v1::CreateSessionRequest request;
    v1::Session session;
    ASSERT_TRUE(stub->CreateSession(&context, request, &session).ok());
    id = session.session_id();
  }
  auto server = VantageServer::Start(options).value();
  EXPECT_EQ(get(*server, "a", id), grpc::StatusCode::OK);
  EXPECT_EQ(get(*server, "b", id), grpc::StatusCode::NOT_FOUND);
}

TEST(Auth, BadAuthFilesAreRefusedNamingTheEntry) {
  const std::string good = test::TokenSha256Hex("x");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tenants: [", "not valid YAML"},
      {"users: []\n", "expected a mapping with a `tenants` list"},
      {"tenants: []\n", "no tenants"},
      {"tenants:\n  - name: a\n    token: x\n", "unknown key 'token'"},
      {"tenants:\n  - name: a\n    token_sha256: abc\n", "tenants[0] (a): token_sha256 must be 64"},
      {"tenants:\n  - name: a b\n    token_sha256: " + good + "\n", "name must be"},
      {"tenants:\n  - name: a\n    token_sha256: " + good +
           "\n  - name: a\n    token_sha256: " + test::TokenSha256Hex("y") + "\n",
       "tenants[1]: the name 'a' is taken"},
      {"tenants:\n  - name: a\n    token_sha256: " + good +
           "\n  - name: b\n    token_sha256: " + good + "\n",
       "the same token_sha256"},
      {"tenants:\n  - name: a\n    token_sha256: " + good + "\n    admin: maybe\n", "wrong type"},
  };
  const std::string path = Folder() + "/bad-auth.yaml";
  for (const auto& [text, expected] : cases) {
    Write(path, text);
    const StatusOr<Authenticator> auth = Authenticator::Load(path);
    ASSERT_FALSE(auth.ok()) << text;
    EXPECT_THAT(auth.status().message(), HasSubstr(expected)) << text;
    EXPECT_THAT(auth.status().message(), HasSubstr("auth-file " + path)) << text;
  }
  ServerOptions options = Options();
  options.auth_file = Folder() + "/none.yaml";
  EXPECT_THAT(VantageServer::Start(options).status().message(), HasSubstr("no such file"));
}

// A huge session id comes back cut short, in the status and the log alike.
TEST(Echo, NothingFromARequestComesBackUnbounded) {
  auto server = VantageServer::Start(Options()).value();
  auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel());
  v1::GetSessionRequest request;
  request.set_session_id(std::string(1 << 20, 'x'));
  v1::Session session;
  grpc::ClientContext context;
  const grpc::Status status = stub->GetSession(&context, request, &session);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_LT(status.error_message().size(), 200u);
  EXPECT_THAT(status.error_message(), HasSubstr("(1048576 bytes)"));
  v1::CreateSessionRequest create;
  create.set_session_id(std::string(1 << 20, '-'));
  grpc::ClientContext create_context;
  const grpc::Status bad_id = stub->CreateSession(&create_context, create, &session);
  EXPECT_EQ(bad_id.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_LT(bad_id.error_message().size(), 200u);
  EXPECT_THAT(bad_id.error_message(), HasSubstr("session_id"));
}

// Bytes that do not parse as the request are answered by gRPC before the service runs (the
// README's known gap): the call fails, nothing is created, and the server goes on serving.
TEST(Echo, UnparsableRequestsFailAndTheServerServesOn) {
  auto server = VantageServer::Start(Options()).value();
  const std::vector<std::string> garbage = {
      std::string("\xff\xff\xff\xff", 4),              // a truncated varint
      std::string("\x12\x05\xc3\x28\xa0\xa1\xff", 7),  // session_id of invalid UTF-8
      std::string("\x0a\xff\x01", 3),                  // a length beyond the end
  };
  for (const std::string& bytes : garbage) {
    for (const char* method :
         {"/vantage.v1.ViewPlanner/CreateSession", "/vantage.v1.ViewPlanner/IntegrateScan"}) {
      const grpc::Status status = RawCall(*server, method, bytes);
      EXPECT_FALSE(status.ok()) << method;
      EXPECT_NE(status.error_code(), grpc::StatusCode::UNAVAILABLE) << method;
      // Each is garbage to CreateSessionRequest; the second is a valid IntegrateScanRequest (its
      // field 2 is bytes), which names no session.
      if (std::string(method).ends_with("CreateSession")) {
        EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
        EXPECT_THAT(status.error_message(),
                    HasSubstr("the request does not parse as vantage.v1.CreateSessionRequest"));
      }
    }
  }
  EXPECT_EQ(server->sessions().size(), 0u);
  auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel());
  grpc::ClientContext context;
  v1::CreateSessionRequest request;
  *request.mutable_config() = SmallConfig();
  v1::Session session;
  EXPECT_TRUE(stub->CreateSession(&context, request, &session).ok());
}

}  // namespace
}  // namespace vantage::server
