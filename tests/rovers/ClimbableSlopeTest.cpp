// maxClimbableSlopeQuasiStatic: the bisection brackets the climbing limit of
// solveQuasiStatic (climbable below, not at the upper end), its state is the
// steady state at the reported slope, and a scan below the limit is climbable
// everywhere (the monotonicity the bisection assumes).
#include <gtest/gtest.h>

#include <cmath>

#include "QuasiStaticTestSupport.hpp"
#include "rover/core/Error.hpp"
#include "rover/rovers/quasistatic/ClimbableSlope.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace climbable_slope_test {

using namespace rover;
using namespace rover::quasistatic;

namespace {

bool climbs(const description::RoverDescription& d, double slope, double slip_limit) {
  try {
    return solveQuasiStatic(d, support::scenarioOf(d, slope)).rover_slip < slip_limit;
  } catch (const ComputationError&) {
    return false;
  }
}

TEST(ClimbableSlope, BracketsTheLimitOfTheQuasiStaticRcp) {
  const auto d = support::rcp();
  ClimbableSlopeOptions o;
  const ClimbableSlope c = maxClimbableSlopeQuasiStatic(d, support::scenarioOf(d, 0.0), o);
  EXPECT_FALSE(c.bracket_limited);
  EXPECT_GT(c.slope_deg, 5.0);  // the RCP on soil A climbs 10 deg (QuasiStaticRoverTest)
  EXPECT_LT(c.slope_deg, o.max_slope_deg);
  EXPECT_LE(c.upper_deg - c.slope_deg, o.tolerance_deg);
  EXPECT_GT(c.upper_deg, c.slope_deg);
  EXPECT_TRUE(climbs(d, c.slope_deg, o.slip_limit));
  EXPECT_FALSE(climbs(d, c.upper_deg, o.slip_limit));
  // The returned state is the steady state at slope_deg.
  const QuasiStaticResult r = solveQuasiStatic(d, support::scenarioOf(d, c.slope_deg));
  EXPECT_NEAR(c.state.rover_slip, r.rover_slip, 1e-12);
  EXPECT_LT(c.state.rover_slip, o.slip_limit);
  // Monotone below the limit: every slope of a 1 deg scan climbs.
  for (double a = 0.0; a < c.slope_deg; a += 1.0) EXPECT_TRUE(climbs(d, a, o.slip_limit)) << a;
  // Bisection on [0, 45] to 0.01 deg: 2 end solves + ceil(log2(4500)) = 13.
  EXPECT_EQ(c.solves, 2 + 13);
}

TEST(ClimbableSlope, AStricterSlipLimitGivesALowerSlope) {
  const auto d = support::rcp();
  ClimbableSlopeOptions loose, strict;
  strict.slip_limit = 0.5;
  const double a_loose = maxClimbableSlopeQuasiStatic(d, support::scenarioOf(d, 0.0), loose).slope_deg;
  const ClimbableSlope s = maxClimbableSlopeQuasiStatic(d, support::scenarioOf(d, 0.0), strict);
  EXPECT_LT(s.slope_deg, a_loose);
  EXPECT_LT(s.state.rover_slip, 0.5);
  EXPECT_FALSE(climbs(d, s.upper_deg, 0.5));
}

TEST(ClimbableSlope, BracketLimitedAndBadOptions) {
  const auto d = support::rcp();
  ClimbableSlopeOptions o;
  o.max_slope_deg = 3.0;
  const ClimbableSlope c = maxClimbableSlopeQuasiStatic(d, support::scenarioOf(d, 0.0), o);
  EXPECT_TRUE(c.bracket_limited);
  EXPECT_EQ(c.slope_deg, 3.0);
  o.max_slope_deg = 70.0;
  EXPECT_THROW(maxClimbableSlopeQuasiStatic(d, support::scenarioOf(d, 0.0), o), InputError);
  o.max_slope_deg = 45.0;
  o.tolerance_deg = 0.0;
  EXPECT_THROW(maxClimbableSlopeQuasiStatic(d, support::scenarioOf(d, 0.0), o), InputError);
}

}  // namespace

}  // namespace climbable_slope_test
