// A stall is not a climb (ClimbCurves.hpp, isStall; docs/dig_in.md). On the
// k_phi 820 soil of Table 4.8's slope 3 at 8.7 deg, payload at x = 0.1 m, no
// bogie torque, the dynamic run started at rest settles into the model's
// second steady state: wheels spinning at full rate while the rover creeps at
// ~0.8 v_eps (slip 0.9886), held by the wheel model's jump at v_t = 0 under
// the low-speed blend. The quasi-static model (an independent path) climbs
// the same slope at slip 0.32. The dynamic run must be reported as a stall
// and a failed climb, not as a climb at 99 % slip.
#include <gtest/gtest.h>

#include <cmath>

#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RimSpeed.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/chapter4/ClimbCurves.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"

using namespace rover;
using namespace rover::description;
using namespace rover::study::chapter4;

TEST(ClimbStall, TheDugInStateOfSlope3IsAStallNotAClimb) {
  const RoverDescription d = applyDesignParameters(readRoverDescription(ROVER_SOURCE_DIR "/data/rovers/rcp.toml"),
                                                   {{"payload_x_m", 0.1}, {"bogie_torque_Nm", 0.0}});
  const terra::Soil soil = loadRoverSoil(ROVER_SOURCE_DIR "/data/soils/table4_8_slope3.toml", d);
  RoverRunOptions o;
  o.duration_s = 3.0;
  const Climb dyn = climbDynamic(d, soil, 8.7, o, 0.1);
  const Climb qs = climbQuasiStatic(d, soil, 8.7);
  const double rim = meanRimSpeed(d);  // 0.4 rad/s x 0.175 m
  EXPECT_NEAR(rim, 0.07, 1e-12);
  // The stall: steady, moving up-slope at under 2 v_eps (measured 0.8 mm/s).
  EXPECT_GT(dyn.slip, 0.97);
  EXPECT_LT(dyn.slip, 1.0);
  EXPECT_LT((1.0 - dyn.slip) * rim, kStallSpeedFactor * kDrivingSpeedRegularization);
  EXPECT_TRUE(dyn.stalled);
  EXPECT_FALSE(dyn.climbed);
  EXPECT_FALSE(dyn.slid_back);
  // The quasi-static steady state on the climbing branch: a climb, no stall.
  EXPECT_NEAR(qs.slip, 0.3233, 0.01);
  EXPECT_FALSE(qs.stalled);
  EXPECT_TRUE(qs.climbed);
  // The slope run the max-slope search and calibrate_rcp read: the same
  // stall, flagged, so no valid run.
  const SlopeRun run = runSlope(d, soil, 8.7, o);
  EXPECT_GT(run.slip, 0.97);
  EXPECT_TRUE(run.check.stalled);
  EXPECT_FALSE(run.check.valid(RunValidity{}));
}

// The threshold itself: 2 v_eps of speed along the travel, from either side;
// sliding back (slip >= 1) is not a stall.
TEST(ClimbStall, ThresholdIsTwiceTheSpeedRegularization) {
  const double rim = 0.07, v_eps = 1e-3;
  EXPECT_TRUE(isStall(1.0 - 1.9e-3 / rim, rim, v_eps));
  EXPECT_FALSE(isStall(1.0 - 2.1e-3 / rim, rim, v_eps));
  EXPECT_FALSE(isStall(0.9, rim, v_eps));  // the thesis's 90 % limit: 7 mm/s, a slow climb
  EXPECT_FALSE(isStall(1.0, rim, v_eps));
  EXPECT_FALSE(isStall(1.2, rim, v_eps));
}
