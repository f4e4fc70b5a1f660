// The call wrapper's guard: a handler that throws (a broken invariant, a bad_alloc from a large
// request) fails its own call with INTERNAL, and the server goes on serving the next one. Tried on
// the real service (a metric whose scoring throws) and on the wrapper alone (a test service whose
// handlers throw, unary and streaming).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <new>
#include <stdexcept>

#include "call.h"
#include "service_helpers.h"
#include "vantage/registry.h"
#include "work_queue.h"

namespace vantage::server {
namespace {

using ::testing::HasSubstr;

// Scores by throwing: what a broken invariant deep in a plan looks like.
class ThrowingMetric final : public Metric {
 public:
  explicit ThrowingMetric(bool out_of_memory) : out_of_memory_(out_of_memory) {}
  void Add(const ViewTrace&, const EvaluationContext&, VoxelMarks&, ScoreSums&) const override {
    if (out_of_memory_) throw std::bad_alloc();
    throw std::logic_error("the metric's invariant is broken");
  }

 private:
  bool out_of_memory_;
};

TEST(CallGuard, AThrowingPlanFailsItsCallAndTheServerServesTheNext) {
  ASSERT_TRUE(RegisterMetric({"test_throws",
                              "throws while scoring",
                              {ParamSpec::Bool("out_of_memory", false, "throw bad_alloc")},
                              [](const ParamValues& values) {
                                return std::make_unique<ThrowingMetric>(
                                    values.Bool("out_of_memory"));
                              }})
                  .ok());
  ServerOptions options;
  options.listen = "127.0.0.1:0";
  options.threads = 2;
  auto server = VantageServer::Start(options).value();
  auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel());
  v1::Session session;
  {
    grpc::ClientContext context;
    v1::CreateSessionRequest request;
    *request.mutable_config() = test::SmallConfig();
    ASSERT_TRUE(stub->CreateSession(&context, request, &session).ok());
  }
  {
    grpc::ClientContext context;
    v1::IntegrateScanResponse response;
    ASSERT_TRUE(stub->IntegrateScan(&context, test::SphereScan(session.session_id(), Vec3(1, 0, 0)),
                                    &response)
                    .ok());
  }
  for (const std::string out_of_memory : {"false", "true"}) {
    v1::PlanViewsRequest request;
    request.set_session_id(session.session_id());
    request.mutable_metric()->set_name("test_throws");
    (*request.mutable_metric()->mutable_params())["out_of_memory"] = out_of_memory;
    grpc::ClientContext context;
    v1::PlanViewsResponse response;
    const grpc::Status status = stub->PlanViews(&context, request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
    EXPECT_THAT(status.error_message(), HasSubstr("internal error"));
    if (out_of_memory == "false") {
      EXPECT_THAT(status.error_message(), HasSubstr("the metric's invariant is broken"));
    }
    // The next call is served, on the same session.
    request.mutable_metric()->set_name("fig");
    request.mutable_metric()->clear_params();
    grpc::ClientContext next;
    ASSERT_TRUE(stub->PlanViews(&next, request, &response).ok());
    EXPECT_GT(response.views_size(), 0);
  }
}

// A service whose every handler throws, through the same wrapper as the real one.
class ThrowingService final
    : public v1::ViewPlanner::WithRawCallbackMethod_GetSession<
          v1::ViewPlanner::WithRawCallbackMethod_GetVoxels<v1::ViewPlanner::Service>> {
 public:
  ThrowingService(SessionStore& sessions, WorkQueue& work, ThreadPool& pool)
      : work_(work), planner_(pool), services_{sessions, planner_, pool, {}} {}

  grpc::ServerUnaryReactor* GetSession(grpc::CallbackServerContext* context,
                                       const grpc::ByteBuffer* request,
                                       grpc::ByteBuffer* response) override {
    return RunUnary(services_, work_, context, "GetSession", request, response, &Throws);
  }
  grpc::ServerWriteReactor<grpc::ByteBuffer>* GetVoxels(grpc::CallbackServerContext* context,
                                                        const grpc::ByteBuffer* request) override {
    return StreamCall<v1::GetVoxelsRequest, v1::VoxelBatch>::Start(
        services_, work_, context, "GetVoxels", request, &ThrowsOrNot);
  }

 private:
  static Status Throws(Call&, const v1::GetSessionRequest& request, v1::Session* response) {
    if (request.session_id() == "fine") {
      response->set_session_id("fine");
      return Status::Ok();
    }
    throw std::bad_alloc();
  }
  static StatusOr<std::unique_ptr<MessageSource<v1::VoxelBatch>>> ThrowsAtOnce(
      Call&, const v1::GetVoxelsRequest&) {
    throw std::runtime_error("no source");
  }
  // One batch, then an exception while the next is made.
  class Flaky final : public MessageSource<v1::VoxelBatch> {
   public:
    StatusOr<bool> Next(v1::VoxelBatch* batch) override {
      if (made_++ == 0) {
        batch->set_resolution(0.5);
        return true;
      }
      throw std::runtime_error("the second batch broke");
    }

   private:
    int made_ = 0;
  };
  static StatusOr<std::unique_ptr<MessageSource<v1::VoxelBatch>>> ThrowsOnTheSecondBatch(
      Call&, const v1::GetVoxelsRequest&) {
    return std::unique_ptr<MessageSource<v1::VoxelBatch>>(std::make_unique<Flaky>());
  }
  static StatusOr<std::unique_ptr<MessageSource<v1::VoxelBatch>>> ThrowsOrNot(
      Call& call, const v1::GetVoxelsRequest& request) {
    return request.batch_size() == 1 ? ThrowsOnTheSecondBatch(call, request)
                                     : ThrowsAtOnce(call, request);
  }

  WorkQueue& work_;
  Planner planner_;
  Services services_;
};

TEST(CallGuard, ExceptionsInUnaryAndStreamingHandlersBecomeInternal) {
  SessionStore sessions(4, 0);
  WorkQueue work(2);
  ThreadPool pool(1);
  ThrowingService service(sessions, work, pool);
  grpc::ServerBuilder builder;
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  auto stub = v1::ViewPlanner::NewStub(server->InProcessChannel({}));
  for (int round = 0; round < 2; ++round) {
    {
      grpc::ClientContext context;
      v1::GetSessionRequest request;
      request.set_session_id("boom");
      v1::Session response;
      const grpc::Status status = stub->GetSession(&context, request, &response);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
      EXPECT_THAT(status.error_message(), HasSubstr("std::bad_alloc"));
    }
    {
      grpc::ClientContext context;
      v1::GetVoxelsRequest request;
      auto reader = stub->GetVoxels(&context, request);
      v1::VoxelBatch batch;
      EXPECT_FALSE(reader->Read(&batch));
      const grpc::Status status = reader->Finish();
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
      EXPECT_THAT(status.error_message(), HasSubstr("no source"));
    }
    {
      grpc::ClientContext context;
      v1::GetVoxelsRequest request;
      request.set_batch_size(1);
      auto reader = stub->GetVoxels(&context, request);
      v1::VoxelBatch batch;
      EXPECT_TRUE(reader->Read(&batch));
      EXPECT_EQ(batch.resolution(), 0.5);
      EXPECT_FALSE(reader->Read(&batch));
      const grpc::Status status = reader->Finish();
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL);
      EXPECT_THAT(status.error_message(), HasSubstr("the second batch broke"));
    }
    // And the next call is served.
    grpc::ClientContext context;
    v1::GetSessionRequest request;
    request.set_session_id("fine");
    v1::Session response;
    ASSERT_TRUE(stub->GetSession(&context, request, &response).ok());
    EXPECT_EQ(response.session_id(), "fine");
  }
  server->Shutdown();
}

TEST(WorkQueue, ATaskThatThrowsLeavesTheWorkerServing) {
  WorkQueue work(1);
  std::promise<void> ran;
  work.Submit([] { throw std::runtime_error("a task broke"); });
  work.Submit([&ran] { ran.set_value(); });
  EXPECT_EQ(ran.get_future().wait_for(std::chrono::seconds(10)), std::future_status::ready);
}

}  // namespace
}  // namespace vantage::server
