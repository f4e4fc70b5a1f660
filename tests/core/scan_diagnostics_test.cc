// A scan's warnings, each made by the mistake it is about: a sphere 1 m in front of the sensor,
// scanned exactly (its points in the optical frame, the rays that miss it sent as misses), then
// given in centimetres, in a body frame, as world points, with a transposed quaternion, and
// without its misses. The right scan raises none.
#include <gtest/gtest.h>

#include <algorithm>

#include "scenes.h"
#include "vantage/session.h"

namespace vantage {
namespace {

constexpr double kSphere = 0.15;
const Vec3 kEye(1, 0.2, 0.3);

SessionConfig Config() {
  SessionConfig config;
  config.model.resolution = 0.02;
  config.model.workspace = Box{Vec3::Constant(-0.32), Vec3::Constant(0.32)};
  config.sensor.width = 64;
  config.sensor.height = 48;
  return config;
}

// The exact scan from `eye`, in the sensor's optical frame.
Scan SphereScan(const SessionConfig& config, const Vec3& eye = kEye) {
  const Sensor sensor(config.sensor);
  Scan scan;
  scan.sensor_pose = LookAt(eye, Vec3::Zero());
  for (const Vec3& ray : sensor.rays()) {
    const std::optional<double> t =
        test::RaySphere(eye, scan.sensor_pose.linear() * ray, Vec3::Zero(), kSphere);
    if (t) {
      scan.points.push_back(*t * ray);
    } else {
      scan.misses.push_back(ray);
    }
  }
  return scan;
}

std::vector<ScanWarningCode> Codes(const IntegrationStats& stats) {
  std::vector<ScanWarningCode> codes;
  for (const ScanWarning& warning : stats.warnings) codes.push_back(warning.code);
  return codes;
}

// The warnings of `scan` as a session's first scan.
IntegrationStats FirstScan(const Scan& scan) {
  PlanningSession session = PlanningSession::Create(Config()).value();
  return session.Integrate(scan).value();
}

bool Has(const IntegrationStats& stats, ScanWarningCode code, const std::string& words) {
  return std::any_of(stats.warnings.begin(), stats.warnings.end(), [&](const ScanWarning& w) {
    return w.code == code && w.message.find(words) != std::string::npos;
  });
}

TEST(ScanWarnings, TheRightScanRaisesNone) {
  const Scan scan = SphereScan(Config());
  ASSERT_GT(scan.points.size(), 100u);
  ASSERT_GT(scan.misses.size(), 100u);
  const IntegrationStats stats = FirstScan(scan);
  EXPECT_TRUE(stats.warnings.empty()) << stats.warnings[0].message;
  // The same scan given in the world frame: none either.
  Scan world = scan;
  world.frame = ScanFrame::kWorld;
  for (Vec3& p : world.points) p = scan.sensor_pose * p;
  for (Vec3& d : world.misses) d = scan.sensor_pose.linear() * d;
  EXPECT_TRUE(FirstScan(world).warnings.empty());
}

TEST(ScanWarnings, CentimetresPutEveryPointBeyondRange) {
  Scan scan = SphereScan(Config());
  for (Vec3& p : scan.points) p *= 100;
  const IntegrationStats stats = FirstScan(scan);
  EXPECT_EQ(stats.points_beyond_range, stats.points);
  EXPECT_TRUE(Has(stats, ScanWarningCode::kEveryPointBeyondRange, "(centimetres?)"))
      << (stats.warnings.empty() ? "none" : stats.warnings[0].message);
}

TEST(ScanWarnings, PointsInABodyFrameWithXForwardAreSaidSo) {
  Scan scan = SphereScan(Config());
  // Optical (z forward, x right, y down) to body (x forward, y left, z up).
  for (Vec3& p : scan.points) p = Vec3(p.z(), -p.x(), -p.y());
  const IntegrationStats stats = FirstScan(scan);
  EXPECT_EQ(Codes(stats), std::vector<ScanWarningCode>{ScanWarningCode::kBodyFrame});
  EXPECT_TRUE(Has(stats, ScanWarningCode::kBodyFrame, "x forward, y left, z up"));
}

TEST(ScanWarnings, SensorPointsSentAsWorldPointsAreSaidSo) {
  Scan scan = SphereScan(Config());
  scan.frame = ScanFrame::kWorld;
  for (Vec3& d : scan.misses) d = scan.sensor_pose.linear() * d;  // only the points are wrong
  const IntegrationStats stats = FirstScan(scan);
  EXPECT_TRUE(Has(stats, ScanWarningCode::kWorldFrameLooksLikeSensorFrame, "FRAME_SENSOR?"))
      << (stats.warnings.empty() ? "none" : stats.warnings[0].message);
}

// x, y, z, w written where w, x, y, z go.
Eigen::Quaterniond InRosOrder(const Eigen::Quaterniond& truth) {
  return Eigen::Quaterniond(truth.x(), truth.y(), truth.z(), truth.w());
}

TEST(ScanWarnings, AQuaternionInRosOrderIsSaidSo) {
  // A view whose numbers read the wrong way turn the camera well away from the sphere.
  std::optional<Vec3> eye;
  for (const Vec3& candidate :
       {Vec3(1, 0.2, 0.3), Vec3(0, 1, 0.2), Vec3(-0.4, -0.8, 0.5), Vec3(0.3, -0.2, -1)}) {
    const Eigen::Quaterniond truth(LookAt(candidate, Vec3::Zero()).linear());
    const Vec3 axis = truth * Vec3::UnitZ(), wrong = InRosOrder(truth).normalized() * Vec3::UnitZ();
    if (axis.dot(wrong) < 0.5) {
      eye = candidate;
      break;
    }
  }
  ASSERT_TRUE(eye);
  Scan scan = SphereScan(Config(), *eye);
  const Eigen::Quaterniond truth(scan.sensor_pose.linear());
  const Eigen::Quaterniond sent = InRosOrder(truth);
  scan.sensor_pose.linear() = sent.normalized().toRotationMatrix();
  for (Vec3& d : scan.misses) d = sent.normalized().inverse() * (truth * d);
  const IntegrationStats stats = FirstScan(scan);
  EXPECT_LT(stats.points_in_workspace, stats.points / 2);
  EXPECT_TRUE(Has(stats, ScanWarningCode::kQuaternionOrder, "x, y, z, w"))
      << (stats.warnings.empty() ? "none" : stats.warnings[0].message);
}

TEST(ScanWarnings, AFirstScanWithoutItsMissesIsSaidSoOnce) {
  Scan scan = SphereScan(Config());
  scan.misses.clear();
  PlanningSession session = PlanningSession::Create(Config()).value();
  const IntegrationStats first = session.Integrate(scan).value();
  EXPECT_EQ(Codes(first), std::vector<ScanWarningCode>{ScanWarningCode::kNoMisses});
  EXPECT_TRUE(Has(first, ScanWarningCode::kNoMisses, "3072-pixel sensor and no misses"));
  // Said once: the later scans of the session are not warned of it again.
  EXPECT_TRUE(session.Integrate(scan).value().warnings.empty());
}

}  // namespace
}  // namespace vantage
