// The quasi-static rover model against the dynamic steady state of
// simulateRover over 20 random RCP designs (issue 16 item 1: within 2 % on
// normal forces, NFD, slip and drawbar pull), 40 dynamic runs of 4 s: about a
// minute, so it is its own suite, rovers_long_tests (CTest label rovers_long_tests: `ctest --preset release -L long` runs it, `-LE long` skips it);
// the default suite runs the first 4 designs (QuasiStaticRoverTest.cpp).
#include <gtest/gtest.h>

#include "QuasiStaticTestSupport.hpp"

using namespace rover::quasistatic::support;

TEST(QuasiStaticRoverLong, AgreesWithTheDynamicSteadyStateOnTwentyRandomDesigns) {
  const Agreement a = compareRandomDesigns(20, 20161217u);
  EXPECT_EQ(a.designs, 20);
  EXPECT_LE(a.normal, 0.02);
  EXPECT_LE(a.nfd, 0.02);
  EXPECT_LE(a.slip, 0.02);
  EXPECT_LE(a.drawbar, 0.02);
  EXPECT_LE(a.motor_torque, 0.02);
}
