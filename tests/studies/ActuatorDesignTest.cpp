// The bogie-actuator sub-mechanism of Section 4.6.5 (Fig. 4.21a, Table 4.2)
// solved by the engine's kinematic problems, against independent
// computations: the closed-form loop closure, virtual work by finite
// differences of the closed-form length, the singular configuration where A,
// B and C are collinear, and the step-climb geometry of one pose computed by
// hand.
#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/chapter4/ActuatorDesign.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

const description::RoverDescription& rcp() {
  static const description::RoverDescription d =
      description::readRoverDescription(std::string(ROVER_SOURCE_DIR) + "/data/rovers/rcp.toml");
  return d;
}

ch4::ActuatorGeometry rcpActuator() { return ch4::actuatorFromDescription(rcp(), "actuator_starboard"); }

}  // namespace

// rcp.toml carries Table 4.2: a = 0.189, b = 0.070 (C - A), c = 0.450, d = 0.106 (B - A), C and B behind the pivot;
// Table 4.3 stroke 0.274-0.425 m. The design-pose length is sqrt(0.083^2 + 0.38^2) = 0.38896 m (THESIS_CH4 A7).
TEST(ActuatorDesign, TheRcpActuatorHasTheTable42Geometry) {
  const ch4::ActuatorGeometry g = rcpActuator();
  EXPECT_NEAR(std::abs(g.C.x()), 0.189, 1e-12);
  EXPECT_NEAR(g.C.y(), 0.070, 1e-12);
  EXPECT_NEAR(std::abs(g.B.x()), 0.106, 1e-12);
  EXPECT_NEAR(g.B.y(), 0.450, 1e-12);
  EXPECT_NEAR(g.min_length, 0.274, 1e-12);
  EXPECT_NEAR(g.max_length, 0.425, 1e-12);
  EXPECT_NEAR(ch4::closedFormLength(g, 0.0), std::hypot(0.189 - 0.106, 0.450 - 0.070), 1e-12);
}

// The engine's loop (3 bodies, revolute A, B, C, prismatic stroke, lock on A:
// 5 + 5 + 5 + 5 + 1 = 21 equations, 18 unknowns, rank 18) reproduces the
// closed-form length L = |Rot(theta) C - B| and transmission dL/dtheta over
// +-60 deg for the three column offsets of Fig. 4.22.
TEST(ActuatorDesign, EngineLoopClosureMatchesTheClosedForm) {
  for (double d : {0.05, 0.106, 0.189}) {
    const ch4::ActuatorGeometry g = ch4::withColumnOffset(rcpActuator(), d);
    for (int deg = -60; deg <= 60; deg += 10) {
      const double th = deg * kDeg;
      const ch4::MechanismPose m = ch4::solveMechanism(g, th, 400.0);
      EXPECT_LT(m.residual, 1e-12) << d << " " << deg;
      EXPECT_LT(m.velocity_residual, 1e-12) << d << " " << deg;
      EXPECT_EQ(m.equations, 21);
      if (deg != 0) {  // at the design pose no Newton step (hence no QR) is needed
        EXPECT_EQ(m.rank, 18);
      }
      EXPECT_NEAR(m.length, ch4::closedFormLength(g, th), 1e-11) << d << " " << deg;
      EXPECT_NEAR(m.transmission, ch4::closedFormTransmission(g, th), 1e-10) << d << " " << deg;
      // The actuator line B -> C in the engine points where the closed form says.
      const double c = std::cos(th), s = std::sin(th);
      const ch4::Vec2 Ct(c * g.C.x() - s * g.C.y(), s * g.C.x() + c * g.C.y());
      const ch4::Vec2 e = (Ct - g.B).normalized();
      EXPECT_NEAR(std::remainder(m.cylinder_angle - std::atan2(e.y(), e.x()), 2 * kPi), 0.0, 1e-10);
    }
  }
}

// Virtual work: the bogie torque the engine's LinearActuator gives (its
// generalized force on the velocity solution with theta_dot = 1) equals
// F dL/dtheta, the derivative taken by central differences of the
// closed-form length (truncation ~1e-10 m/rad with a step of 1e-5 rad).
TEST(ActuatorDesign, BogieTorqueIsForceTimesTheLengthDerivative) {
  const ch4::ActuatorGeometry g = rcpActuator();
  const double F = 400.0, h = 1e-5;
  for (int deg = -50; deg <= 50; deg += 5) {
    const double th = deg * kDeg;
    const double dLdth = (ch4::closedFormLength(g, th + h) - ch4::closedFormLength(g, th - h)) / (2 * h);
    const ch4::MechanismPose m = ch4::solveMechanism(g, th, F);
    EXPECT_NEAR(m.torque, F * dLdth, 1e-6) << deg;
  }
  // At the design pose the moment arm is the distance from A to the line BC: 0.07763 / 0.38896 = 0.19959 m,
  // so 400 N gives 79.8 N m there (above the 60 N m of L1102).
  EXPECT_NEAR(ch4::solveMechanism(g, 0.0, F).torque, F * (0.189 * 0.380 + 0.070 * 0.083) / 0.388963, 1e-3);
}

// The singular configuration (Fig. 4.22a): A, B, C collinear. There the
// transmission ratio dL/dtheta is zero and changes sign, the length is
// |AB| - |AC| (shortest) or |AB| + |AC| (longest); the engine finds it where
// the closed form puts it. A larger d moves it to a smaller rotation (the
// thesis's reason for d << a, L1132).
TEST(ActuatorDesign, TransmissionVanishesWhereABCAreCollinear) {
  double previous = 0.0;
  for (double d : {0.189, 0.106, 0.05}) {
    const ch4::ActuatorGeometry g = ch4::withColumnOffset(rcpActuator(), d);
    const auto [near, far] = ch4::closedFormSingularAngles(g);
    const double AB = g.B.norm(), AC = g.C.norm();
    for (const auto& [th, L] : {std::pair{near, AB - AC}, std::pair{far, AB + AC}}) {
      const ch4::MechanismPose m = ch4::solveMechanism(g, th, 400.0);
      EXPECT_NEAR(m.transmission, 0.0, 1e-10) << d;
      EXPECT_NEAR(m.torque, 0.0, 1e-7) << d;
      EXPECT_NEAR(m.length, L, 1e-10) << d;
      const double before = ch4::solveMechanism(g, th - 0.01, 400.0).transmission;
      const double after = ch4::solveMechanism(g, th + 0.01, 400.0).transmission;
      EXPECT_LT(before * after, 0.0) << d;
    }
    if (previous != 0.0) {
      EXPECT_GT(std::abs(near), std::abs(previous)) << d;
    }
    previous = near;
  }
}

// The moment about D (the column top over A) of the actuator force on the
// body: zero with B at D (d = 0), and -F (B - D)_x e_y in general.
TEST(ActuatorDesign, MomentAboutTheColumnTop) {
  const double F = 400.0;
  EXPECT_NEAR(ch4::solveMechanism(ch4::withColumnOffset(rcpActuator(), 0.0), 0.3, F).moment_about_D, 0.0, 1e-12);
  const ch4::ActuatorGeometry g = ch4::withColumnOffset(rcpActuator(), 0.189);
  const ch4::MechanismPose m = ch4::solveMechanism(g, -0.4, F);
  EXPECT_NEAR(m.moment_about_D, -F * g.B.x() * std::sin(m.cylinder_angle), 1e-9);
}

// A rotation that would put C on B (L = 0) is a failed computation, not garbage.
TEST(ActuatorDesign, CoincidentEndsAreAComputationError) {
  ch4::ActuatorGeometry g;
  g.C = ch4::Vec2(0.2, 0.0);
  g.B = ch4::Vec2(0.0, 0.2);
  EXPECT_THROW(ch4::solveMechanism(g, 0.5 * kPi, 400.0), ComputationError);
}

// The climb geometry: rigid bodies keep their shape, every wheel centre is r
// from the step profile, and one pose is checked by hand: when the front
// wheel's centre reaches the top of the wall (y = h, x = x_s - r) the middle
// and rear wheels are still on the ground, so the bogie is tilted by
// asin((h - r) / |FM|), the pivot follows, the rear wheel sits on the ground
// at its body distance from the pivot, and the relative bogie angle is the
// bogie's tilt minus the body's.
TEST(ActuatorDesign, StepClimbPoseAgreesWithAHandConstruction) {
  const ch4::ClimbGeometry g = ch4::climbFromDescription(rcp(), 0.3, 0.05);
  const double r = g.radius, h = g.step_height;
  ASSERT_NEAR(r, 0.175, 1e-12);
  const double end = ch4::climbEndProgress(g, 0.05);
  for (int k = 0; k <= 40; ++k) {
    const ch4::ClimbPose p = ch4::climbAt(g, end * k / 40);
    EXPECT_NEAR((p.front - p.middle).norm(), (g.front - g.middle).norm(), 1e-9);
    EXPECT_NEAR((p.front - p.pivot).norm(), (g.front - g.pivot).norm(), 1e-9);
    EXPECT_NEAR((p.rear - p.pivot).norm(), (g.rear - g.pivot).norm(), 1e-9);
    for (const ch4::Vec2& c : {p.front, p.middle, p.rear}) EXPECT_NEAR(ch4::profileContact(g, c).gap, 0.0, 1e-10);
  }
  const ch4::ClimbPose last = ch4::climbAt(g, end);
  EXPECT_NEAR(last.rear.y(), h + r, 1e-9);
  EXPECT_NEAR(last.bogie_angle, 0.0, 1e-9);
  EXPECT_NEAR(last.body_pitch, 0.0, 1e-9);

  // Bisection on the progress for front y = h.
  double lo = 0.0, hi = end;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ch4::climbAt(g, mid).front.y() < h ? lo : hi) = mid;
  }
  const ch4::ClimbPose p = ch4::climbAt(g, 0.5 * (lo + hi));
  ASSERT_NEAR(p.front.y(), h, 1e-9);
  EXPECT_NEAR(p.front.x(), g.step_x - r, 1e-9);
  const double FM = (g.front - g.middle).norm();
  const double beta = std::asin((h - r) / FM);
  const ch4::Vec2 M(p.front.x() - FM * std::cos(beta), r);
  const ch4::Vec2 P0 = g.pivot - g.middle;
  const ch4::Vec2 P = M + ch4::Vec2(std::cos(beta) * P0.x() - std::sin(beta) * P0.y(),
                                    std::sin(beta) * P0.x() + std::cos(beta) * P0.y());
  const double RP = (g.pivot - g.rear).norm();
  const ch4::Vec2 R(P.x() - std::sqrt(RP * RP - (P.y() - r) * (P.y() - r)), r);
  const double psi = std::atan2(P.y() - R.y(), P.x() - R.x()) -
                     std::atan2(g.pivot.y() - g.rear.y(), g.pivot.x() - g.rear.x());
  EXPECT_NEAR((p.middle - M).norm(), 0.0, 1e-8);
  EXPECT_NEAR((p.rear - R).norm(), 0.0, 1e-8);
  EXPECT_NEAR(p.body_pitch, psi, 1e-8);
  EXPECT_NEAR(p.bogie_angle, beta - psi, 1e-8);
  EXPECT_GT(p.bogie_angle, 0.0);  // front up relative to the body while the front wheel climbs
}

// The stroke ends of Table 4.3 bound the bogie rotation: the engine's
// bisection finds the angles where the closed-form length is 0.274 m and
// 0.425 m, on either side of the design pose (0.389 m lies between). With
// d = a = 0.189 m the shortest length |AB| - |AC| = 0.2865 m is above
// 0.274 m: that end is never reached (NaN).
TEST(ActuatorDesign, StrokeEndsBoundTheBogieRotation) {
  const ch4::ActuatorGeometry g = rcpActuator();
  const auto [lo, hi] = ch4::strokeLimitedAngles(g);
  ASSERT_TRUE(std::isfinite(lo) && std::isfinite(hi));
  EXPECT_NEAR(ch4::closedFormLength(g, lo), g.min_length, 1e-9);
  EXPECT_NEAR(ch4::closedFormLength(g, hi), g.max_length, 1e-9);
  EXPECT_LT(lo * hi, 0.0);  // one on each side of the design pose
  const ch4::ActuatorGeometry ga = ch4::withColumnOffset(g, 0.189);
  ASSERT_GT(ga.B.norm() - ga.C.norm(), ga.min_length);
  const auto [lo_a, hi_a] = ch4::strokeLimitedAngles(ga);
  EXPECT_TRUE(std::isnan(lo_a));
  EXPECT_NEAR(ch4::closedFormLength(ga, hi_a), ga.max_length, 1e-9);
}
