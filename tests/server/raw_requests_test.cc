// Requests whose bytes do not parse, sent to the real binary over TCP: every RPC answers
// INVALID_ARGUMENT naming the message type (never gRPC's UNIMPLEMENTED), logs it with the method,
// counts it and keeps serving; and the server's log holds only its own lines (no protobuf or
// OctoMap output), through exports, imports and a restart from a snapshot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include "raw_call.h"
#include "service_helpers.h"

namespace vantage::server {
namespace {

using test::RawAnswer;
using test::RawCall;
using test::ServerProcess;
using ::testing::HasSubstr;

// Bytes that parse as no message: a field tag of wire type 7 (there is none).
const std::string kGarbage("\x0f\xff\xff\xff", 4);

TEST(RawRequests, EveryMethodAnswersInvalidArgumentForBytesThatDoNotParse) {
  ServerProcess server({"--listen", "127.0.0.1:0", "--threads", "2"});
  ASSERT_GT(server.port(), 0) << server.first_line();
  const auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(server.port()),
                                           grpc::InsecureChannelCredentials());
  const std::vector<std::pair<std::string, std::string>> methods = {
      {"CreateSession", "CreateSessionRequest"}, {"GetSession", "GetSessionRequest"},
      {"ListSessions", "ListSessionsRequest"},   {"DeleteSession", "DeleteSessionRequest"},
      {"IntegrateScan", "IntegrateScanRequest"}, {"PlanViews", "PlanViewsRequest"},
      {"EvaluateViews", "EvaluateViewsRequest"}, {"ListMethods", "ListMethodsRequest"},
      {"ExportModel", "ExportModelRequest"},     {"GetVoxels", "GetVoxelsRequest"},
      {"ImportModel", "ImportModelChunk"}};
  for (const auto& [method, type] : methods) {
    const RawAnswer answer = RawCall(channel, method, {kGarbage});
    EXPECT_EQ(answer.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method;
    EXPECT_EQ(answer.status.error_message(), "the request does not parse as vantage.v1." + type)
        << method;
    EXPECT_TRUE(answer.messages.empty()) << method;
  }

  // A string field with invalid UTF-8 is named; a message cut short is refused too.
  v1::GetSessionRequest get;
  get.set_session_id(std::string(32, 'a'));
  std::string bytes = get.SerializeAsString();
  bytes[5] = '\xff';
  RawAnswer answer = RawCall(channel, "GetSession", {bytes});
  EXPECT_EQ(answer.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(answer.status.error_message(),
              HasSubstr("vantage.v1.GetSessionRequest.session_id' contains invalid UTF-8"));
  v1::IntegrateScanRequest scan = test::SphereScan(std::string(32, 'a'), Vec3(1, 0, 0));
  bytes = scan.SerializeAsString();
  answer = RawCall(channel, "IntegrateScan", {bytes.substr(0, bytes.size() / 2)});
  EXPECT_EQ(answer.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(answer.status.error_message(),
            "the request does not parse as vantage.v1.IntegrateScanRequest");

  // An import whose second chunk does not parse creates nothing.
  v1::ImportModelChunk first;
  *first.mutable_config() = test::SmallConfig();
  answer = RawCall(channel, "ImportModel", {first.SerializeAsString(), kGarbage});
  EXPECT_EQ(answer.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(answer.status.error_message(),
            "the request does not parse as vantage.v1.ImportModelChunk");

  // The server serves on: a well-formed call as raw bytes gets its answer.
  answer = RawCall(channel, "ListSessions", {v1::ListSessionsRequest().SerializeAsString()});
  ASSERT_TRUE(answer.status.ok()) << answer.status.error_message();
  ASSERT_EQ(answer.messages.size(), 1u);
  v1::ListSessionsResponse listed;
  EXPECT_TRUE(listed.ParseFromString(answer.messages[0]));
  EXPECT_EQ(listed.sessions_size(), 0);

  EXPECT_EQ(server.StopWith(SIGTERM), 0);
  const std::string log = server.Stderr();
  for (const auto& [method, type] : methods) {
    EXPECT_THAT(log, HasSubstr("rpc=" + method + " session=- tenant=- status=invalid_argument"));
  }
  EXPECT_THAT(log, HasSubstr("14 unparsable requests so far"));
  EXPECT_THAT(log, ::testing::Not(HasSubstr("libprotobuf")));
}

// Every line the server wrote is one of its own: spdlog's "[date time] [logger] [level] ...".
void ExpectOnlyOwnLines(const std::string& log) {
  static const std::regex own(
      R"(^\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[vantage\] \[\w+\] .*)");
  std::istringstream lines(log);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_TRUE(std::regex_match(line, own)) << "a line not of the server's: '" << line << "'";
  }
  EXPECT_GT(count, 3);
}

TEST(RawRequests, TheLogHoldsOnlyTheServersLinesThroughExportsImportsAndRestarts) {
  const std::string dir = ::testing::TempDir() + "/vantage_own_lines";
  std::filesystem::remove_all(dir);
  std::string session_id;
  {
    ServerProcess server({"--listen", "127.0.0.1:0", "--state-dir", dir, "--compact-records", "1"});
    ASSERT_GT(server.port(), 0) << server.first_line();
    auto stub = server.Stub();
    v1::CreateSessionRequest create;
    *create.mutable_config() = test::SmallConfig();
    v1::Session session;
    {
      grpc::ClientContext context;
      ASSERT_TRUE(stub->CreateSession(&context, create, &session).ok());
    }
    session_id = session.session_id();
    for (const Vec3& eye : {Vec3(1, 0, 0), Vec3(0, 1, 0)}) {
      grpc::ClientContext context;
      v1::IntegrateScanResponse scanned;
      ASSERT_TRUE(stub->IntegrateScan(&context, test::SphereScan(session_id, eye), &scanned).ok());
    }
    for (const v1::ModelFormat format : {v1::MODEL_FORMAT_BT, v1::MODEL_FORMAT_OT}) {
      grpc::ClientContext context;
      v1::ExportModelRequest request;
      request.set_session_id(session_id);
      request.set_format(format);
      auto reader = stub->ExportModel(&context, request);
      v1::ModelChunk chunk;
      std::string file;
      while (reader->Read(&chunk)) file += chunk.data();
      ASSERT_TRUE(reader->Finish().ok());
      // And the file back in as a new session.
      grpc::ClientContext import_context;
      v1::Session imported;
      auto writer = stub->ImportModel(&import_context, &imported);
      v1::ImportModelChunk first;
      *first.mutable_config() = test::SmallConfig();
      first.set_format(format);
      first.set_data(file);
      ASSERT_TRUE(writer->Write(first));
      ASSERT_TRUE(writer->WritesDone());
      ASSERT_TRUE(writer->Finish().ok());
    }
    EXPECT_EQ(server.StopWith(SIGTERM), 0);
    ExpectOnlyOwnLines(server.Stderr());
  }
  ServerProcess restarted({"--listen", "127.0.0.1:0", "--state-dir", dir});
  ASSERT_GT(restarted.port(), 0) << restarted.first_line();
  auto stub = restarted.Stub();
  grpc::ClientContext context;
  v1::GetSessionRequest get;
  get.set_session_id(session_id);
  v1::Session session;
  ASSERT_TRUE(stub->GetSession(&context, get, &session).ok());
  EXPECT_EQ(session.stats().scans(), 2u);
  EXPECT_EQ(restarted.StopWith(SIGTERM), 0);
  const std::string log = restarted.Stderr();
  EXPECT_THAT(log, HasSubstr("3 sessions restored"));
  ExpectOnlyOwnLines(log);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage::server
