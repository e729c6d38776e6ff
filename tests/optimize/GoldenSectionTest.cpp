#include "rover/optimize/GoldenSection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using rover::opt::goldenSectionMax;

// The bracket shrinks by 0.618 per iteration: 60 iterations reach ~1e-13 of
// a unit bracket, so the argmax of a smooth unimodal function is found to
// the square root of machine precision (flat top: f - f* ~ (x - x*)^2).
TEST(GoldenSection, FindsTheVertexOfAParabola) {
  int calls = 0;
  const double x = goldenSectionMax(
      [&](double t) {
        ++calls;
        return -(t - 0.3) * (t - 0.3) + 2.0;
      },
      0.0, 1.0, 60);
  EXPECT_NEAR(x, 0.3, 1e-7);
  EXPECT_EQ(calls, 62);  // two to open the bracket, one per iteration
}

TEST(GoldenSection, BracketShrinksByTheGoldenRatio) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  // A strictly increasing f drives the bracket to b: after n iterations the
  // answer is within g^n (b - a) of b.
  const double x = goldenSectionMax([](double t) { return t; }, 0.0, 1.0, 20);
  EXPECT_LT(1.0 - x, std::pow(g, 20));
  EXPECT_GT(1.0 - x, 0.0);
}

TEST(GoldenSection, InfeasibleProbesCountAsWorst) {
  // -inf outside [0.5, 0.9] and a peak at 0.7 inside: the search stays in
  // the feasible part.
  const double x = goldenSectionMax(
      [](double t) {
        if (t < 0.5 || t > 0.9) return -std::numeric_limits<double>::infinity();
        return -std::abs(t - 0.7);
      },
      0.4, 1.0, 60);
  EXPECT_NEAR(x, 0.7, 1e-9);
}

}  // namespace
