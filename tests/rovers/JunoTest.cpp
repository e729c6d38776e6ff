// The Juno-like rover of data/rovers/juno.toml reproduces the thesis's
// front-rear normal-force differences (Section 3.5) and ranks B above A.
#include <gtest/gtest.h>

#include "rover/rovers/ObservativeModel.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"

using namespace rover;
using namespace rover::rovers;

TEST(Juno, ConfigurationsReproduceTheThesisNormalForceDifferences) {
  const RoverDescription d = loadRover(ROVER_SOURCE_DIR "/data/rovers/juno.toml");
  // Masses of Section 3.5.
  EXPECT_NEAR(d.base.totalMass() + d.payload.mass, 428.9, 1e-9);
  EXPECT_NEAR(d.payload.mass, 111.4, 0.0);
  const PlanarRoverParameters A = d.rover();
  const PlanarRoverParameters B = d.roverWithPayloadAt(d.payload.x - 0.91);
  // Constant speed (x_G'' = 0), Eqs. (3.25)-(3.26): 1571.6 N and 812.3 N as printed (0.1 N).
  const ObservativeReactions rA = observativeReactions(A, 1.0, 0.0), rB = observativeReactions(B, 1.0, 0.0);
  EXPECT_NEAR(rA.normalDifference(), 1571.6, 0.05);
  EXPECT_NEAR(rB.normalDifference(), 812.3, 0.05);
  // The observative indicator ranks B (more even) above A, as the measured
  // drawbar pulls did (~340 N vs ~290 N).
  EXPECT_LT(std::abs(rB.normalDifference()), std::abs(rA.normalDifference()));
  // The move shifts the main body's G by m_p x 0.91 / m_b.
  EXPECT_NEAR(B.b1 - A.b1, 111.4 * 0.91 / A.body_mass, 1e-12);
  EXPECT_NEAR(A.wheelbase(), 2.0 * 9.81 * 111.4 * 0.91 / (1571.6 - 812.3), 1e-4);
}
