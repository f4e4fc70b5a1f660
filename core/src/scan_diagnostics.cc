#include "scan_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace vantage {

const char* ScanWarningName(ScanWarningCode code) {
  switch (code) {
    case ScanWarningCode::kNoWorkspaceVoxel:
      return "no point or ray in the workspace";
    case ScanWarningCode::kEveryPointBeyondRange:
      return "every point beyond range";
    case ScanWarningCode::kBodyFrame:
      return "points in a body frame";
    case ScanWarningCode::kWorldFrameLooksLikeSensorFrame:
      return "FRAME_WORLD for the sensor's points";
    case ScanWarningCode::kQuaternionOrder:
      return "a quaternion in x, y, z, w order";
    case ScanWarningCode::kNoMisses:
      return "no misses";
  }
  return "unknown";
}

}  // namespace vantage

namespace vantage::internal {
namespace {

constexpr std::size_t kMostSampled = 4096;  // points looked at, evenly spread over the scan
constexpr double kFovMargin = 1.1;          // a little outside the field of view still counts

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

// Every stride-th point, at most kMostSampled of them.
std::vector<Vec3> Sample(const std::vector<Vec3>& points) {
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kMostSampled);
  std::vector<Vec3> sample;
  for (std::size_t i = 0; i < points.size(); i += stride) sample.push_back(points[i]);
  return sample;
}

struct Frustum {
  double tan_x, tan_y;  // the half angles' tangents, with the margin
  // Inside the optical frame's field of view (z forward, x right, y down).
  bool Holds(const Vec3& p) const {
    return p.z() > 0 && std::abs(p.x()) <= tan_x * p.z() && std::abs(p.y()) <= tan_y * p.z();
  }
  // Inside the same field of view about a body frame's x axis (x forward, y left, z up).
  bool HoldsAlongX(const Vec3& p) const {
    return p.x() > 0 && std::abs(p.y()) <= tan_x * p.x() && std::abs(p.z()) <= tan_y * p.x();
  }
};

double ShareOf(const std::vector<Vec3>& points, const auto& holds) {
  if (points.empty()) return 0;
  std::size_t count = 0;
  for (const Vec3& p : points) count += holds(p) ? 1 : 0;
  return double(count) / double(points.size());
}

// The rotation the quaternion gives when its four numbers are read in ROS's x, y, z, w order
// instead of w, x, y, z.
Eigen::Matrix3d ReadTheOtherWay(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond given(rotation);  // w x y z, as Vantage read them
  return Eigen::Quaterniond(given.z(), given.w(), given.x(), given.y())
      .normalized()
      .toRotationMatrix();
}

void Warn(ScanWarningCode code, std::string message, IntegrationStats* stats) {
  stats->warnings.push_back({code, std::move(message)});
}

void CheckRange(const PreparedScan& scan, const SensorConfig& sensor, IntegrationStats* stats) {
  if (stats->points == 0 || stats->points_beyond_range < stats->points || scan.max_range <= 0) {
    return;
  }
  std::vector<double> ranges;
  for (const Vec3& p : Sample(scan.points)) ranges.push_back((p - scan.origin).norm());
  std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
  const double median = ranges[ranges.size() / 2];
  std::string unit;
  if (median / 100 >= sensor.min_depth && median / 100 <= scan.max_range) unit = " (centimetres?)";
  if (median / 1000 >= sensor.min_depth && median / 1000 <= scan.max_range) {
    unit = " (millimetres?)";
  }
  Warn(ScanWarningCode::kEveryPointBeyondRange,
       Format("every point lies beyond the range of %.3g m (their median distance from the sensor "
              "is %.3g m): Vantage takes metres",
              scan.max_range, median) +
           unit,
       stats);
}

// How many of `sensor_points` land in the workspace when the sensor's rotation is `rotation`.
double ShareInWorkspace(const std::vector<Vec3>& sensor_points, const Eigen::Matrix3d& rotation,
                        const Vec3& origin, const Box& workspace) {
  return ShareOf(sensor_points,
                 [&](const Vec3& p) { return workspace.Contains(rotation * p + origin); });
}

void CheckFrames(const PreparedScan& scan, const SensorConfig& sensor, const Box& workspace,
                 IntegrationStats* stats) {
  if (scan.points.size() < 16) return;
  const std::vector<Vec3> world = Sample(scan.points);
  const Pose to_sensor = scan.sensor_pose.inverse();
  std::vector<Vec3> in_sensor;
  for (const Vec3& p : world) in_sensor.push_back(to_sensor * p);
  const Frustum frustum{kFovMargin * std::tan(0.5 * sensor.horizontal_fov_deg * M_PI / 180),
                        kFovMargin * std::tan(0.5 * sensor.vertical_fov_deg * M_PI / 180)};
  const double in_view = ShareOf(in_sensor, [&](const Vec3& p) { return frustum.Holds(p); });
  const double in_box = ShareOf(world, [&](const Vec3& p) { return workspace.Contains(p); });
  const Eigen::Matrix3d& rotation = scan.sensor_pose.linear();
  if (scan.frame == ScanFrame::kWorld && in_view < 0.5) {
    // The numbers given, taken as the sensor's own.
    const double as_sensor = ShareOf(world, [&](const Vec3& p) { return frustum.Holds(p); });
    if (as_sensor > 0.8) {
      Warn(ScanWarningCode::kWorldFrameLooksLikeSensorFrame,
           Format("FRAME_WORLD was given, but %.0f %% of the points lie in the sensor's field of "
                  "view when read in its optical frame, and %.0f %% when read in the world: "
                  "are they in FRAME_SENSOR?",
                  100 * as_sensor, 100 * in_view),
           stats);
      return;
    }
  }
  if (in_view < 0.2) {
    const double along_x =
        ShareOf(in_sensor, [&](const Vec3& p) { return frustum.HoldsAlongX(p); });
    if (along_x > 0.8) {
      Warn(ScanWarningCode::kBodyFrame,
           Format("%.0f %% of the points lie in the sensor's field of view about its x axis and "
                  "%.0f %% about its z axis: they look like a body frame (x forward, y left, z "
                  "up); Vantage takes the optical frame (z forward, x right, y down)",
                  100 * along_x, 100 * in_view),
           stats);
      return;
    }
  }
  if (in_box < 0.5) {
    const double swapped =
        ShareInWorkspace(in_sensor, ReadTheOtherWay(rotation), scan.origin, workspace);
    if (swapped >= 0.5 && swapped > 2 * in_box) {
      Warn(ScanWarningCode::kQuaternionOrder,
           Format("%.0f %% of the points land in the workspace as the orientation was read (w, x, "
                  "y, z) and %.0f %% with its numbers read as x, y, z, w: Vantage takes w first",
                  100 * in_box, 100 * swapped),
           stats);
    }
  }
}

void CheckMisses(const PreparedScan& scan, const SensorConfig& sensor, bool first_scan,
                 IntegrationStats* stats) {
  const double pixels = double(sensor.width) * double(sensor.height);
  if (!first_scan || !scan.misses.empty() || scan.max_range <= 0 || scan.points.empty() ||
      double(scan.points.size()) >= 0.95 * pixels) {
    return;
  }
  Warn(ScanWarningCode::kNoMisses,
       Format("the first scan has %.0f points from a %.0f-pixel sensor and no misses: the pixels "
              "without a return clear no free space unless they are sent as misses "
              "(miss_directions)",
              double(scan.points.size()), pixels),
       stats);
}

}  // namespace

void AddScanWarnings(const PreparedScan& scan, const SensorConfig& sensor, const Box& workspace,
                     bool first_scan, IntegrationStats* stats) {
  CheckRange(scan, sensor, stats);
  CheckFrames(scan, sensor, workspace, stats);
  CheckMisses(scan, sensor, first_scan, stats);
}

}  // namespace vantage::internal
