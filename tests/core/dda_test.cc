// The scalar DDA's exact fast-forward (internal): jumping the sums of a binade in one
// multiplication must give the very state the one-by-one additions give.
#include "simd/dda.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vantage::internal {
namespace {

double NaiveSumUpTo(double t, double d, double tau, std::int64_t* additions) {
  std::int64_t n = 0;
  while (t < tau) {
    t += d;
    ++n;
  }
  *additions = n;
  return t;
}

void ExpectSame(double t, double d, double tau) {
  std::int64_t fast_n = 0, naive_n = 0;
  const double fast = SumUpTo(t, d, tau, &fast_n);
  const double naive = NaiveSumUpTo(t, d, tau, &naive_n);
  ASSERT_EQ(fast_n, naive_n) << std::hexfloat << "t " << t << " d " << d << " tau " << tau;
  ASSERT_EQ(fast, naive) << std::hexfloat << "t " << t << " d " << d << " tau " << tau;
}

TEST(SumUpTo, MatchesTheAdditionsOneByOne) {
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double d = std::pow(10.0, -3.0 + 2.5 * unit(random));  // 1 mm to 0.3 m
    const double t = unit(random) < 0.1 ? 0.0 : d * 40 * unit(random);
    const double tau = t + std::pow(10.0, -2.0 + 3.5 * unit(random));  // up to ~30 m on
    ExpectSame(t, d, tau);
  }
}

// Increments whose part below the ulp is exactly half of it: ties, rounded to even, which the
// jump must not assume away; and binade boundaries hit exactly.
TEST(SumUpTo, HandlesTiesAndBinadeBoundaries) {
  for (int e = -8; e <= 4; ++e) {
    const double ulp = std::ldexp(1.0, e - 53);
    // Increments of about 1/1000 to 1/30 of the binade's start, a few thousand sums at most.
    for (const double q :
         {std::floor(std::ldexp(1.0, 52) / 1000), std::floor(std::ldexp(1.0, 52) / 333),
          std::floor(std::ldexp(1.0, 52) / 30)}) {
      const double d = q * ulp + 0.5 * ulp;  // a tie in binade [2^(e-1), 2^e)
      ExpectSame(std::ldexp(1.0, e - 1), d, std::ldexp(1.0, e + 2));
      ExpectSame(std::ldexp(1.0, e - 1) + ulp, d, std::ldexp(1.0, e + 1));
    }
    ExpectSame(std::ldexp(0.75, e), std::ldexp(1.0, e - 6), std::ldexp(1.0, e + 3));  // exact sums
  }
  ExpectSame(0.0, 0.01, 0.0);  // nothing to add
  ExpectSame(5.0, 0.01, 4.0);  // already past
}

TEST(AdvanceTo, GivesTheStateOfTheLoopPastTau) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const octomap::point3d from(float(unit(random)), float(unit(random)), float(unit(random)));
    const octomap::point3d to(float(3 * unit(random)), float(3 * unit(random)),
                              float(3 * unit(random)));
    DdaRay advanced, walked;
    if (!StartDda(from, to, 0.01, 100.0, &advanced)) continue;
    walked = advanced;
    const double tau = 0.5 * walked.length * (1 + unit(random)) - 0.03;
    AdvanceTo(tau, &advanced);
    // The loop, step by step, until the next border it would cross lies at or past tau.
    while (walked.NextBorder() < tau) walked.Step();
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_EQ(advanced.key[axis], walked.key[axis]) << i;
      ASSERT_EQ(advanced.t_max[axis], walked.t_max[axis]) << i;
    }
  }
}

}  // namespace
}  // namespace vantage::internal
