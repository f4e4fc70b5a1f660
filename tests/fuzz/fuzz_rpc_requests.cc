// Every RPC's request through the real server in process (validation, conversion, core call): the
// first byte picks the RPC, the rest is its request as the wire carries it (ImportModel: its
// chunks, each preceded by its length as a varint). A request without a session id is sent to a
// session holding a scan of a sphere, so the fuzzer reaches the core calls behind the validation.
// An INTERNAL or UNKNOWN answer is a finding: it means an exception or a broken invariant. A body
// that does not parse as its request goes to the server as raw bytes (the generic stub), and any
// answer but INVALID_ARGUMENT is a finding too.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "raw_call.h"
#include "server.h"
#include "vantage/v1/planner.grpc.pb.h"
#include "vantage/wire/conversions.h"

namespace {

namespace v1 = ::vantage::v1;
using vantage::server::ServerOptions;
using vantage::server::VantageServer;

class Fixture {
 public:
  Fixture() {
    spdlog::set_level(spdlog::level::off);
    ServerOptions options;
    options.listen = "127.0.0.1:0";
    options.threads = 2;
    // Small budgets keep every input quick and far from the fuzzer's memory limit.
    options.max_sessions = 8;
    options.max_memory_mb = 1024;
    options.max_session_mb = 256;
    options.max_points = 100'000;
    options.max_plan_rays = std::size_t(1) << 22;
    options.max_message_mb = 8;
    auto started = VantageServer::Start(options);
    if (!started.ok()) {
      std::fprintf(stderr, "the server did not start: %s\n", started.status().message().c_str());
      std::abort();
    }
    server_ = std::move(*started);
    channel_ = server_->InProcessChannel();
    stub_ = v1::ViewPlanner::NewStub(channel_);
  }

  // A fresh session with one scan of a sphere at the origin, seen from 0.6 m.
  void ResetSession() {
    if (!session_id_.empty()) Delete(session_id_);
    v1::CreateSessionRequest create;
    v1::SessionConfig* config = create.mutable_config();
    config->mutable_model()->set_resolution(0.02);
    config->mutable_sensor()->set_width(32);
    config->mutable_sensor()->set_height(24);
    v1::Session session;
    Check(stub_->CreateSession(Context().get(), create, &session), "CreateSession");
    session_id_ = session.session_id();
    v1::IntegrateScanRequest scan;
    scan.set_session_id(session_id_);
    std::vector<vantage::Vec3> points;
    for (int i = 0; i < 32 * 24; ++i) {
      const double a = (i % 32) / 31.0 - 0.5, b = (i / 32) / 23.0 - 0.5;
      points.emplace_back(0.12 * a, 0.12 * b, 0.6 - 0.15 * std::sqrt(1 - a * a - b * b));
    }
    scan.set_points(vantage::wire::PointsToBytes(points));
    scan.set_frame(v1::FRAME_SENSOR);
    vantage::wire::ToProto(vantage::LookAt({0, 0, 0.6}, {0, 0, 0}), scan.mutable_sensor_pose());
    v1::IntegrateScanResponse integrated;
    Check(stub_->IntegrateScan(Context().get(), scan, &integrated), "IntegrateScan");
  }

  // Every session but the fixture's is removed after each input.
  void RemoveOthers() {
    v1::ListSessionsResponse sessions;
    Check(stub_->ListSessions(Context().get(), {}, &sessions), "ListSessions");
    bool fixture_alive = false;
    for (const v1::Session& session : sessions.sessions()) {
      if (session.session_id() == session_id_) {
        fixture_alive = true;
      } else {
        Delete(session.session_id());
      }
    }
    if (!fixture_alive) session_id_.clear();
  }

  void Run(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return;
    if (session_id_.empty() || dirty_) ResetSession();
    dirty_ = false;
    const int rpc = data[0] % 11;
    const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
    switch (rpc) {
      case 0:
        Unary<v1::CreateSessionRequest, v1::Session>(body, &Stub::CreateSession);
        break;
      case 1:
        Unary<v1::GetSessionRequest, v1::Session>(body, &Stub::GetSession);
        break;
      case 2:
        Unary<v1::ListSessionsRequest, v1::ListSessionsResponse>(body, &Stub::ListSessions);
        break;
      case 3:
        Unary<v1::DeleteSessionRequest, v1::DeleteSessionResponse>(body, &Stub::DeleteSession);
        break;
      case 4:
        Unary<v1::IntegrateScanRequest, v1::IntegrateScanResponse>(body, &Stub::IntegrateScan);
        break;
      case 5:
        Unary<v1::PlanViewsRequest, v1::PlanViewsResponse>(body, &Stub::PlanViews);
        break;
      case 6:
        Unary<v1::EvaluateViewsRequest, v1::EvaluateViewsResponse>(body, &Stub::EvaluateViews);
        break;
      case 7:
        Unary<v1::ListMethodsRequest, v1::ListMethodsResponse>(body, &Stub::ListMethods);
        break;
      case 8:
        Streamed<v1::ExportModelRequest, v1::ModelChunk>(body, &Stub::ExportModel);
        break;
      case 9:
        Streamed<v1::GetVoxelsRequest, v1::VoxelBatch>(body, &Stub::GetVoxels);
        break;
      case 10:
        Import(body);
        break;
    }
    // Scans, deletes and imports change what the next input would meet: it gets a fresh session.
    dirty_ = rpc == 3 || rpc == 4;
    RemoveOthers();
  }

 private:
  using Stub = v1::ViewPlanner::Stub;

  static std::unique_ptr<grpc::ClientContext> Context() {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    return context;
  }
  // An answer that only a bug gives; anything else (a refusal included) is fine.
  // VANTAGE_FUZZ_VERBOSE=1 prints every answer (to see that seeds reach the core calls).
  static void Check(const grpc::Status& status, const char* rpc) {
    static const bool verbose = std::getenv("VANTAGE_FUZZ_VERBOSE") != nullptr;
    if (verbose) {
      std::fprintf(stderr, "  %s: %d %s\n", rpc, int(status.error_code()),
                   status.error_message().substr(0, 120).c_str());
    }
    if (status.error_code() == grpc::StatusCode::INTERNAL ||
        status.error_code() == grpc::StatusCode::UNKNOWN) {
      std::fprintf(stderr, "%s answered %d: %s\n", rpc, int(status.error_code()),
                   status.error_message().c_str());
      std::abort();
    }
  }
  // The RPC that takes `Request` ("PlanViewsRequest" -> "PlanViews").
  template <typename Request>
  static const char* RpcName() {
    static const std::string name = [] {
      std::string type = Request::descriptor()->name();
      return type.substr(0, type.size() - std::string("Request").size());
    }();
    return name.c_str();
  }
  template <typename Request>
  bool Parse(const std::string& body, Request* request) const {
    if (!request->ParseFromString(body)) return false;
    // Without an id of its own the request goes to the fixture's session (CreateSession's id is
    // the new session's).
    if constexpr (requires { request->session_id(); } &&
                  !std::is_same_v<Request, v1::CreateSessionRequest>) {
      if (request->session_id().empty()) request->set_session_id(session_id_);
    }
    return true;
  }
  // Bytes that do not parse as `Request`, sent as they are: INVALID_ARGUMENT and nothing else.
  template <typename Request>
  void SendRaw(const char* method, const std::vector<std::string>& messages) {
    // Past the message cap gRPC refuses the bytes itself, before the service sees them.
    for (const std::string& message : messages) {
      if (message.size() > (std::size_t(1) << 20)) return;
    }
    const vantage::server::test::RawAnswer answer =
        vantage::server::test::RawCall(channel_, method, messages);
    if (answer.status.error_code() != grpc::StatusCode::INVALID_ARGUMENT ||
        answer.status.error_message().find(Request::descriptor()->full_name()) ==
            std::string::npos) {
      std::fprintf(stderr, "%s with unparsable bytes answered %d: %s\n", method,
                   int(answer.status.error_code()), answer.status.error_message().c_str());
      std::abort();
    }
  }
  template <typename Request, typename Response, typename Method>
  void Unary(const std::string& body, Method method) {
    Request request;
    if (!Parse(body, &request)) {
      SendRaw<Request>(RpcName<Request>(), {body});
      return;
    }
    Response response;
    Check(((*stub_).*method)(Context().get(), request, &response),
          Request::descriptor()->name().c_str());
  }
  template <typename Request, typename Message, typename Method>
  void Streamed(const std::string& body, Method method) {
    Request request;
    if (!Parse(body, &request)) {
      SendRaw<Request>(RpcName<Request>(), {body});
      return;
    }
    auto context = Context();
    auto reader = ((*stub_).*method)(context.get(), request);
    Message message;
    while (reader->Read(&message)) {
    }
    Check(reader->Finish(), Request::descriptor()->name().c_str());
  }
  void Import(const std::string& body) {
    google::protobuf::io::ArrayInputStream input(body.data(), int(body.size()));
    auto context = Context();
    v1::Session session;
    auto writer = stub_->ImportModel(context.get(), &session);
    for (int chunks = 0; chunks < 64; ++chunks) {
      v1::ImportModelChunk chunk;
      bool clean_eof = false;
      if (!google::protobuf::util::ParseDelimitedFromZeroCopyStream(&chunk, &input, &clean_eof)) {
        break;
      }
      if (!writer->Write(chunk)) break;
    }
    writer->WritesDone();
    Check(writer->Finish(), "ImportModel");
  }
  void Delete(const std::string& id) {
    v1::DeleteSessionRequest request;
    request.set_session_id(id);
    v1::DeleteSessionResponse response;
    Check(stub_->DeleteSession(Context().get(), request, &response), "DeleteSession");
  }

  std::unique_ptr<VantageServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<Stub> stub_;
  std::string session_id_;
  bool dirty_ = false;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture* fixture = new Fixture();  // lives to the end: the server's threads use it
  fixture->Run(data, size);
  return 0;
}
