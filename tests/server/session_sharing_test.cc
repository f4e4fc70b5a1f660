// A plan or an evaluation holds its session only while it reads the model (its views made and
// checked): a scan of the session sent while it scores its views goes in and answers, and the
// call, scoring the model as it was, goes on until it is cancelled.
#include <functional>
#include <string>
#include <thread>

#include "service_fixture.h"

namespace vantage::server {
namespace {

using test::SmallConfig;
using test::SphereScan;

// How the server handled the one call of `method` made: the code it was counted under, once it
// is counted (the handler may still be stopping after its client saw the cancel).
std::string HandledAs(VantageServer& server, const std::string& method) {
  for (;;) {
    const std::string text = server.metrics().Render(server.sessions());
    for (const char* code : {"OK", "Canceled", "DeadlineExceeded", "ResourceExhausted"}) {
      if (ValueOf(text, HandledLine(method, code)) > 0) return code;
    }
    std::this_thread::yield();
  }
}

// Calls on one session while a long call of it scores its views.
class SessionSharing : public ServiceTest {
 protected:
  // `call` (PlanViews or EvaluateViews of `method`) of a session of 49 152 rays a view, many
  // seconds of scoring: a scan of the session goes in meanwhile, and the call is then cancelled.
  void ExpectAScanGoesInDuring(
      const std::string& method,
      const std::function<void(grpc::ClientContext*, const std::string& id)>& call) {
    v1::SessionConfig config = SmallConfig();
    config.mutable_sensor()->set_width(256);
    config.mutable_sensor()->set_height(192);
    const std::string id = Create(config);
    ASSERT_TRUE(Integrate(SphereScan(id, Vec3(1, 0, 0.2), 256, 192)).ok());
    const auto handlers_started = [&] {
      return server_->metrics().queue_wait_seconds.Read().cumulative.back();
    };
    const std::uint64_t started_before = handlers_started();
    grpc::ClientContext context;
    std::thread calling([&] { call(&context, id); });
    // The call's handler has begun (it takes the session's lock first thing).
    while (handlers_started() == started_before) std::this_thread::yield();

    v1::IntegrateScanResponse integrated;
    const grpc::Status scanned = Integrate(SphereScan(id, Vec3(-1, 0, 0.2), 256, 192), &integrated);
    EXPECT_TRUE(scanned.ok()) << scanned.error_message();
    EXPECT_LT(integrated.changed().unknown(), 0);
    context.TryCancel();
    calling.join();
    // Still scoring when the scan had gone in, so the cancel cut it short; a scan that waited
    // for the lock would have found it done (about 9 s here), and handled OK.
    EXPECT_EQ(HandledAs(*server_, method), "Canceled") << "the scan waited for the whole call";
    EXPECT_EQ(Get(id).stats().scans(), 2u);
  }
};

TEST_F(SessionSharing, AScanGoesInWhileAPlanScoresItsViews) {
  // 4096 candidates.
  ExpectAScanGoesInDuring("PlanViews", [&](grpc::ClientContext* context, const std::string& id) {
    v1::PlanViewsResponse response;
    stub_->PlanViews(context, PlanRequest(id, 4096), &response);
  });
}

TEST_F(SessionSharing, AScanGoesInWhileAnEvaluationScoresItsViews) {
  ExpectAScanGoesInDuring("EvaluateViews",
                          [&](grpc::ClientContext* context, const std::string& id) {
                            v1::EvaluateViewsRequest request;
                            request.set_session_id(id);
                            request.mutable_metric()->set_name("fig");
                            for (const Vec3& direction : FibonacciDirections(4096)) {
                              ToProto(LookAt(direction, Vec3::Zero()), request.add_sensor_poses());
                            }
                            v1::EvaluateViewsResponse response;
                            stub_->EvaluateViews(context, request, &response);
                          });
}

}  // namespace
}  // namespace vantage::server
