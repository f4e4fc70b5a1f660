// Analytic scenes for known-answer tests: a sphere and a wall scanned exactly, and hand-built maps.
#pragma once

#include <cmath>
#include <optional>

#include "vantage/partial_model.h"
#include "vantage/sensor.h"

namespace vantage::test {

// Distance along a unit ray to the first hit on a sphere, if any in front.
inline std::optional<double> RaySphere(const Vec3& origin, const Vec3& direction,
                                       const Vec3& centre, double radius) {
  const Vec3 oc = origin - centre;
  const double b = oc.dot(direction);
  const double c = oc.squaredNorm() - radius * radius;
  const double discriminant = b * b - c;
  if (discriminant < 0) return std::nullopt;
  const double t = -b - std::sqrt(discriminant);
  if (t > 0) return t;
  return std::nullopt;
}

// A scan as PartialModel::Integrate takes it: end points in the world frame, and the origin.
struct WorldScan {
  std::vector<Vec3> points;
  Vec3 origin = Vec3::Zero();
};

// The exact scan of a sphere from `pose`: one point per ray that hits within the depth range.
// With `clear_misses`, a ray without a return gives a point beyond max depth, which only clears
// free space.
inline WorldScan ScanSphere(const Sensor& sensor, const Pose& pose, const Vec3& centre,
                            double radius, bool clear_misses = false) {
  WorldScan scan;
  scan.origin = pose.translation();
  for (const Vec3& ray : sensor.rays()) {
    const Vec3 direction = pose.linear() * ray;
    const std::optional<double> t = RaySphere(scan.origin, direction, centre, radius);
    if (t && *t >= sensor.config().min_depth && *t <= sensor.config().max_depth) {
      scan.points.push_back(scan.origin + *t * direction);
    } else if (clear_misses) {
      scan.points.push_back(scan.origin + 2 * sensor.config().max_depth * direction);
    }
  }
  return scan;
}

// Sets every voxel whose centre lies in `box` to `probability`.
inline void FillBox(PartialModel& model, const Box& box, double probability) {
  const double res = model.resolution();
  for (double z = box.min.z() + 0.5 * res; z < box.max.z(); z += res) {
    for (double y = box.min.y() + 0.5 * res; y < box.max.y(); y += res) {
      for (double x = box.min.x() + 0.5 * res; x < box.max.x(); x += res) {
        const auto key = model.KeyOf(Vec3(x, y, z));
        if (key) (void)model.SetProbability(*key, probability);
      }
    }
  }
}

inline PartialModel MakeModel(double resolution, const Box& workspace,
                              SurfaceUpdate surface_update = SurfaceUpdate::kKeep) {
  PartialModelConfig config;
  config.resolution = resolution;
  config.workspace = workspace;
  config.surface_update = surface_update;
  return PartialModel::Create(config).value();
}

inline VoxelKey KeyAt(const PartialModel& model, const Vec3& point) {
  return model.KeyOf(point).value();
}

}  // namespace vantage::test

#include "vantage/registry.h"
#include "vantage/visibility.h"
#include "vantage/workspace_grid.h"

namespace vantage::test {

// One metric's score of one view with the reference engine.
inline double ScoreView(const PartialModel& model, const Sensor& sensor, const Pose& pose,
                        const std::string& metric_name, const ParamMap& params = {}) {
  const WorkspaceGrid grid(model);
  const ReferenceEngine engine(grid, sensor);
  ViewTrace trace;
  engine.Trace(pose, &trace);
  std::unique_ptr<Metric> metric = MakeMetric(metric_name, params).value();
  const EvaluationContext context{grid, sensor, model.config().band};
  if (!metric->Prepare(context, {}).ok()) return -1;
  VoxelMarks marks(grid.size());
  marks.Reset();
  return metric->Score(trace, context, marks);
}

}  // namespace vantage::test
