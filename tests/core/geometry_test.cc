#include "vantage/geometry.h"

#include <gtest/gtest.h>

#include <random>

namespace vantage {
namespace {

bool ClipsOnSegment(const Box& box, const Vec3& from, const Vec3& to) {
  double t_min = 0, t_max = 1;
  return box.ClipRay(from, to - from, &t_min, &t_max);
}

const Box kUnitBox{Vec3(0, 0, 0), Vec3(1, 1, 1)};

TEST(BoxMeetsSegment, KnownSegments) {
  // Through, short of, past, touching a face, along a face, in a face's plane outside the box.
  EXPECT_TRUE(kUnitBox.MeetsSegment(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));
  EXPECT_FALSE(kUnitBox.MeetsSegment(Vec3(-1, 0.5, 0.5), Vec3(-0.1, 0.5, 0.5)));
  EXPECT_FALSE(kUnitBox.MeetsSegment(Vec3(1.1, 0.5, 0.5), Vec3(3, 0.5, 0.5)));
  EXPECT_TRUE(kUnitBox.MeetsSegment(Vec3(-1, 0.5, 0.5), Vec3(0, 0.5, 0.5)));
  EXPECT_TRUE(kUnitBox.MeetsSegment(Vec3(-1, 0, 0), Vec3(2, 0, 0)));
  EXPECT_FALSE(kUnitBox.MeetsSegment(Vec3(-1, 1.5, 0), Vec3(2, 1.5, 0)));
  // A point segment inside and outside; a diagonal that passes a corner's outside.
  EXPECT_TRUE(kUnitBox.MeetsSegment(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(kUnitBox.MeetsSegment(Vec3(2, 2, 2), Vec3(2, 2, 2)));
  EXPECT_FALSE(kUnitBox.MeetsSegment(Vec3(1.6, -1, 0.5), Vec3(3, 0.4, 0.5)));
}

TEST(BoxMeetsSegment, AgreesWithClipRayOnRandomAndDegenerateSegments) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-2.0, 3.0);
  // Coordinates often on the box's faces, so that axes without motion and ties come up.
  const double snapped[] = {0.0, 1.0, 0.5, -1.0, 2.0};
  std::uniform_int_distribution<int> pick(0, 9);
  const auto value = [&] {
    return pick(random) < 5 ? snapped[pick(random) % 5] : coordinate(random);
  };
  int met = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 from(value(), value(), value());
    Vec3 to(value(), value(), value());
    for (int axis = 0; axis < 3; ++axis) {
      if (pick(random) < 3) to[axis] = from[axis];  // no motion along this axis
    }
    const bool expected = ClipsOnSegment(kUnitBox, from, to);
    ASSERT_EQ(kUnitBox.MeetsSegment(from, to), expected)
        << "from " << from.transpose() << " to " << to.transpose();
    met += expected ? 1 : 0;
  }
  EXPECT_GT(met, 20000);
  EXPECT_LT(met, 180000);
}

}  // namespace
}  // namespace vantage
