// The fast engine against the reference engine over random scenes and views: the same voxels in
// the same order on every ray, so every registered metric gives the same score. The fast engine's
// scalar loop and its AVX-512 walk (where this CPU has it) are compared too.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "scenes.h"
#include "vantage/planner.h"
#include "vantage/registry.h"

namespace vantage {
namespace {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * double(engine_() >> 11) * 0x1.0p-53;
  }
  Vec3 InBox(const Vec3& lo, const Vec3& hi) {
    return Vec3((*this)(lo.x(), hi.x()), (*this)(lo.y(), hi.y()), (*this)(lo.z(), hi.z()));
  }

 private:
  std::mt19937_64 engine_;
};

PartialModel RandomScene(Random& random) {
  PartialModelConfig config;
  config.resolution = random(0.015, 0.05);
  const Vec3 half(random(0.2, 0.4), random(0.2, 0.4), random(0.2, 0.4));
  const Vec3 offset = random.InBox(Vec3::Constant(-0.1), Vec3::Constant(0.1));
  config.workspace = Box{offset - half, offset + half};
  PartialModel model = PartialModel::Create(config).value();
  const Sensor sensor(SensorConfig{40, 30, 60, 45, 0.05, 3.0});
  const Vec3 centre = offset + random.InBox(Vec3::Constant(-0.05), Vec3::Constant(0.05));
  const double radius = random(0.08, 0.18);
  const int scans = int(random(1, 4));
  for (int s = 0; s < scans; ++s) {
    const Vec3 eye = centre + random(0.5, 1.2) *
                                  random.InBox(Vec3::Constant(-1), Vec3::Constant(1)).normalized();
    const test::WorldScan scan =
        test::ScanSphere(sensor, LookAt(eye, centre), centre, radius, s % 2 == 0);
    EXPECT_TRUE(model.Integrate(scan.points, scan.origin, 2.0).ok());
  }
  // Scattered voxels of every class, including some hand-set probabilities.
  for (int i = 0; i < 200; ++i) {
    const auto key = model.KeyOf(random.InBox(config.workspace.min, config.workspace.max));
    if (key) (void)model.SetProbability(*key, random(0.05, 0.95));
  }
  return model;
}

struct Totals {
  std::size_t rays = 0, voxels = 0, hits = 0;
};

// Traces one view with the reference engine and both ways of the fast engine (its default walk,
// which is eight rays at a time where the CPU has AVX-512 unless VANTAGE_RAY_WALK=scalar, and the
// scalar loop): the same rays, the same voxels, the same score from every metric.
void ExpectSameTraces(const PartialModel& model, const WorkspaceGrid& grid, const Sensor& sensor,
                      const Pose& pose, Totals* totals) {
  const ReferenceEngine reference(grid, sensor);
  const FastEngine fast(grid, sensor);
  const FastEngine scalar(grid, sensor, RayWalk::kScalar);
  ASSERT_EQ(fast.walk(), DefaultRayWalk());
  ASSERT_EQ(scalar.walk(), RayWalk::kScalar);
  ViewTrace a, b, c;
  reference.Trace(pose, &a);
  fast.Trace(pose, &b);
  scalar.Trace(pose, &c);
  ASSERT_EQ(b.rays.size(), c.rays.size());
  for (std::size_t r = 0; r < b.rays.size(); ++r) {
    ASSERT_EQ(b.rays[r].begin, c.rays[r].begin);
    ASSERT_EQ(b.rays[r].end, c.rays[r].end);
    ASSERT_EQ(b.rays[r].hit_occupied, c.rays[r].hit_occupied);
  }
  ASSERT_EQ(b.voxels, c.voxels);
  ASSERT_EQ(a.rays.size(), b.rays.size());
  for (std::size_t r = 0; r < a.rays.size(); ++r) {
    ASSERT_EQ(a.rays[r].begin, b.rays[r].begin) << "ray " << r;
    ASSERT_EQ(a.rays[r].end, b.rays[r].end) << "ray " << r;
    ASSERT_EQ(a.rays[r].hit_occupied, b.rays[r].hit_occupied) << "ray " << r;
    totals->hits += a.rays[r].hit_occupied ? 1 : 0;
  }
  ASSERT_EQ(a.voxels, b.voxels);
  // A band of rows traced alone (as a plan traces a view, a chunk at a time) is the whole trace's
  // slice, its ray spans counted from the band's first voxel, on every engine and walk.
  const int width = sensor.config().width;
  const int height = sensor.config().height;
  for (const RowBand band : {RowBand{0, 1}, RowBand{height / 3, std::min(7, height - height / 3)},
                             RowBand{height - 2, 2}}) {
    for (const VisibilityEngine* engine : {static_cast<const VisibilityEngine*>(&reference),
                                           static_cast<const VisibilityEngine*>(&fast),
                                           static_cast<const VisibilityEngine*>(&scalar)}) {
      ViewTrace part;
      engine->TraceRows(pose, band, &part, nullptr);
      ASSERT_EQ(part.rays.size(), std::size_t(band.rows * width));
      const TracedRay& first = a.rays[std::size_t(band.first_row * width)];
      for (std::size_t r = 0; r < part.rays.size(); ++r) {
        const TracedRay& whole = a.rays[std::size_t(band.first_row * width) + r];
        ASSERT_EQ(part.rays[r].begin, whole.begin - first.begin) << "ray " << r;
        ASSERT_EQ(part.rays[r].end, whole.end - first.begin) << "ray " << r;
        ASSERT_EQ(part.rays[r].hit_occupied, whole.hit_occupied) << "ray " << r;
      }
      const std::uint32_t last = a.rays[std::size_t((band.first_row + band.rows) * width) - 1].end;
      ASSERT_EQ(part.voxels,
                std::vector<TracedVoxel>(a.voxels.begin() + first.begin, a.voxels.begin() + last));
    }
  }
  totals->rays += a.rays.size();
  totals->voxels += a.voxels.size();
  const EvaluationContext context{grid, sensor, model.config().band};
  VoxelMarks marks(grid.size());
  for (const MetricInfo& info : RegisteredMetrics()) {
    auto metric = info.create(ParseParams(info.name, info.params, {}).value());
    ASSERT_TRUE(metric->Prepare(context, {}).ok());
    marks.Reset();
    const double score_a = metric->Score(a, context, marks);
    marks.Reset();
    const double score_b = metric->Score(b, context, marks);
    EXPECT_EQ(score_a, score_b) << info.name;
  }
}

TEST(EngineEquivalence, SameVoxelsOnEveryRayOfRandomViews) {
  RecordProperty("ray_walk", RayWalkName(DefaultRayWalk()));
  Random random(20261213);
  Totals totals;
  for (int scene = 0; scene < 12; ++scene) {
    const PartialModel model = RandomScene(random);
    const WorkspaceGrid grid(model);
    const Box& box = model.config().workspace;
    for (int view = 0; view < 10; ++view) {
      const Sensor sensor(SensorConfig{int(random(4, 40)), int(random(3, 30)), random(20, 100),
                                       random(15, 80), random(0.0, 0.3), random(0.4, 3.0)});
      // Views from outside, from the box's edge and from inside it, at any angle.
      const Vec3 eye = random.InBox(box.min - Vec3::Constant(0.8), box.max + Vec3::Constant(0.8));
      const Vec3 target = random.InBox(box.min, box.max);
      SCOPED_TRACE("scene " + std::to_string(scene) + " view " + std::to_string(view));
      ASSERT_NO_FATAL_FAILURE(ExpectSameTraces(model, grid, sensor, LookAt(eye, target), &totals));
    }
  }
  // The scenes exercised the traversal: many rays, voxels and surface hits.
  EXPECT_GT(totals.rays, 20000u);
  EXPECT_GT(totals.voxels, 100000u);
  EXPECT_GT(totals.hits, 500u);
}

// Views along the axes, from outside, from a face's plane and from inside: an odd image puts rays
// with direction components of exactly zero (parallel to a face: the clipping's special case) in
// the middle row and column.
TEST(EngineEquivalence, SameVoxelsOnAxisAlignedViews) {
  Random random(5);
  const PartialModel model = RandomScene(random);
  const WorkspaceGrid grid(model);
  const Box& box = model.config().workspace;
  const Vec3 centre = 0.5 * (box.min + box.max);
  const Sensor sensor(SensorConfig{41, 31, 60, 45, 0.0, 3.0});
  Totals totals;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      for (const double distance : {0.5, 0.0, -0.05}) {  // beyond, on and inside the face
        for (const double aside : {0.0, 0.01, 1.0}) {    // on the next axis: inside, or beyond
          Vec3 eye = centre;
          eye[axis] = (side < 0 ? box.min[axis] : box.max[axis]) + side * distance;
          const int next = (axis + 1) % 3;
          if (aside > 0) eye[next] = box.max[next] + aside - 0.02;
          Vec3 target = eye;
          target[axis] = centre[axis] - side;  // looking across the box
          SCOPED_TRACE("axis " + std::to_string(axis) + " side " + std::to_string(side) +
                       " distance " + std::to_string(distance) + " aside " + std::to_string(aside));
          ASSERT_NO_FATAL_FAILURE(
              ExpectSameTraces(model, grid, sensor, LookAt(eye, target), &totals));
        }
      }
    }
  }
  EXPECT_GT(totals.voxels, 10000u);
  EXPECT_GT(totals.hits, 100u);
}

TEST(EngineEquivalence, PlansAreIdenticalWithEitherEngine) {
  Random random(7);
  const PartialModel model = RandomScene(random);
  const Sensor sensor(SensorConfig{32, 24, 58, 45, 0.1, 3.0});
  const FreeFlyer robot;
  ThreadPool pool(2);
  const Planner planner(pool);
  for (const MetricInfo& info : RegisteredMetrics()) {
    PlanRequest request;
    request.metric = info.name;
    request.synthesis_params = {{"count", "20"}};
    request.top_k = 20;
    request.engine = EngineKind::kReference;
    const PlanResult a = planner.Plan(model, sensor, robot, request).value();
    request.engine = EngineKind::kFast;
    const PlanResult b = planner.Plan(model, sensor, robot, request).value();
    ASSERT_EQ(a.views.size(), b.views.size()) << info.name;
    EXPECT_EQ(a.voxel_visits, b.voxel_visits);
    for (std::size_t i = 0; i < a.views.size(); ++i) {
      EXPECT_EQ(a.views[i].candidate_index, b.views[i].candidate_index) << info.name;
      EXPECT_EQ(a.views[i].score, b.views[i].score) << info.name;
    }
  }
}

}  // namespace
}  // namespace vantage
