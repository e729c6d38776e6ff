// The quasi-static step climb of Section 4.11 (chapter4/StepClimbing.hpp) on
// the calibrated RCP, against independent truths: the work of the motors and
// the bogie torque equals the lift of the rover (weight x step height), the
// Newton-Euler statics of the two rigid parts balances the motor torques the
// virtual-work balance gives (at the first pinned pose and everywhere away
// from a contact switch), no torque on the flat approach, and the sign of the
// description's bogie torque.
#include <gtest/gtest.h>

#include <cmath>

#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/chapter4/StepClimbing.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;

namespace {

const description::RoverDescription& stepRcp() {
  static const description::RoverDescription d =
      description::readRoverDescription(std::string(ROVER_SOURCE_DIR) + "/data/rovers/rcp.toml");
  return d;
}

struct StepCase {
  ch4::ClimbGeometry g;
  ch4::ClimbMasses m;
  ch4::StepClimbResult r;
};

// A motor law strong enough that every climb completes (k omega_ref = 1200 N m).
ch4::MotorLaw strongMotors() {
  ch4::MotorLaw law;
  law.k = 1000.0;
  law.T_lim = 1e4;
  return law;
}

StepCase stepCase(double h, double T_g, const ch4::MotorLaw& law, double ds = 0.001) {
  StepCase c;
  c.g = ch4::climbFromDescription(stepRcp(), h, 0.05);
  c.m = ch4::climbMassesFromDescription(stepRcp());
  c.r = ch4::quasiStaticStepClimb(c.g, c.m, law, T_g, ch4::climbEndProgress(c.g, 0.05), ds);
  return c;
}

}  // namespace

// The two parts carry the whole rover: 2 (main half + one side bogie) = total mass.
TEST(StepClimbing, TheTwoPartsCarryTheWholeRover) {
  const ch4::ClimbMasses m = ch4::climbMassesFromDescription(stepRcp());
  EXPECT_NEAR(2.0 * (m.main_kg + m.bogie_kg), stepRcp().totalMass(), 1e-9);
  EXPECT_NEAR(2.0 * m.weight(), 1424.7, 0.01);  // the RCP's weight with the 22.5 kg element (L1584)
}

// bogie_torque_Nm > 0 moves load middle -> front (rcp.toml): -T_g is T_g front up.
TEST(StepClimbing, TheNamedBogieTorqueHasTheFrontUpSenseWhenNegative) {
  const description::RoverDescription d = description::applyDesignParameters(stepRcp(), {{"bogie_torque_Nm", -12.5}});
  EXPECT_NEAR(ch4::frontUpBogieTorque(d), 12.5, 1e-12);
  EXPECT_EQ(ch4::frontUpBogieTorque(stepRcp()), 0.0);
}

// Energy: from the design pose to every wheel on top, the motors and the bogie
// torque lift the rover by h: work = weight x h per side, and the bogie comes
// back to its design angle, so a constant T_g does no net work.
TEST(StepClimbing, TheWorkOfTheMotorsLiftsTheRoverByTheStepHeight) {
  for (double h : {0.1, 0.3})
    for (double T_g : {0.0, 20.0}) {
      const StepCase c = stepCase(h, T_g, strongMotors());
      ASSERT_TRUE(c.r.completed) << h << " " << T_g;
      EXPECT_NEAR(c.r.lift_energy, c.m.weight() * h, 1e-9 * c.m.weight()) << h;
      EXPECT_NEAR(c.r.motor_work + c.r.bogie_work, c.r.lift_energy, 1e-9 * c.r.lift_energy) << h << " " << T_g;
      EXPECT_NEAR(c.r.bogie_work, 0.0, 1e-9 * c.r.lift_energy) << h << " " << T_g;
    }
}

// On the flat approach nothing is lifted: no torque, the wheels at omega_ref.
TEST(StepClimbing, TheFlatApproachNeedsNoTorque) {
  const ch4::MotorLaw law;
  const StepCase c = stepCase(0.1, 10.0, law);
  ASSERT_FALSE(c.r.samples.empty());
  const ch4::ClimbSample& q = c.r.samples.front();
  ASSERT_EQ(q.front, ch4::WheelPhase::Ground);
  EXPECT_NEAR(q.torque_front, 0.0, 1e-6);
  EXPECT_NEAR(q.torque_middle, 0.0, 1e-6);
  EXPECT_NEAR(q.omega_front, law.omega_ref, 1e-8);
  EXPECT_NEAR(q.speed, law.omega_ref * c.g.radius, 1e-8);
}

namespace {

// Largest Newton-Euler residual over the poses away from a contact switch,
// relative to the forces involved (weight of one side plus the tractions).
double worstStaticsResidual(const StepCase& c, double T_g, int* checked = nullptr) {
  double worst = 0.0;
  int n = 0;
  for (const ch4::ClimbSample& q : c.r.samples) {
    if (q.phase_change || q.speed <= 0.0) continue;
    const ch4::ClimbStatics s = ch4::climbStatics(c.g, c.m, q.pose, q.torque_front, q.torque_middle, T_g);
    const double scale = c.m.weight() + std::abs(s.traction_front) + std::abs(s.traction_middle);
    worst = std::max(worst, std::max(s.residual_force, s.residual_moment / c.g.radius) / scale);
    ++n;
  }
  if (checked) *checked = n;
  return worst;
}

}  // namespace

// Independent check of the virtual-work balance: the two rigid parts in
// Newton-Euler form (5 unknown contact and pivot forces, 6 equations) are
// consistent with the motor torques of the quasi-static solution. The rates
// are differences over the progress step, so the residual is second order in
// it: it drops about 4x when the step is halved.
TEST(StepClimbing, NewtonEulerStaticsBalancesTheMotorTorques) {
  for (double h : {0.1, 0.3}) {
    int n = 0;
    const double coarse = worstStaticsResidual(stepCase(h, 10.0, strongMotors(), 0.002), 10.0);
    const double fine = worstStaticsResidual(stepCase(h, 10.0, strongMotors(), 0.001), 10.0, &n);
    EXPECT_GT(n, 500) << h;
    EXPECT_LT(fine, 1e-3) << h;
    EXPECT_LT(fine, 0.35 * coarse) << h;
  }
}

// At the first pose with the front wheel pinned at the corner of the 0.1 m
// step (the start of the pivoting, Fig. 4.39) the statics holds with the
// default motors (k = 100 N m s) and with a bogie torque: the motor torques
// balance the weight's moment about the pin; the front wheel's centre is r
// from the corner and ahead of the contact, not above it.
TEST(StepClimbing, AtTheFirstPinnedPoseTheTorquesBalanceTheWeight) {
  for (double T_g : {0.0, 30.0}) {
    const StepCase c = stepCase(0.1, T_g, ch4::MotorLaw{});
    const ch4::ClimbSample* first = nullptr;
    for (const ch4::ClimbSample& q : c.r.samples)
      if (q.front == ch4::WheelPhase::Corner && !q.phase_change) {
        first = &q;
        break;
      }
    ASSERT_NE(first, nullptr);
    const ch4::Vec2 K(c.g.step_x, c.g.step_height);
    EXPECT_NEAR((first->pose.front - K).norm(), c.g.radius, 1e-9);
    EXPECT_LT(first->pose.front.x(), K.x());
    const ch4::ClimbStatics s =
        ch4::climbStatics(c.g, c.m, first->pose, first->torque_front, first->torque_middle, T_g);
    EXPECT_LT(s.residual_force, 1e-3 * c.m.weight()) << T_g;
    EXPECT_LT(s.residual_moment, 1e-3 * c.m.weight() * c.g.radius) << T_g;
    EXPECT_GT(first->torque_front + first->torque_middle, 0.0);  // the pivoting needs drive
  }
}

// A higher step needs more wheel torque, over the whole climb and over the
// front wheels' climb; T_g front up does positive work while the front wheel
// climbs (the bogie turns front up), so it lowers the torque of that phase.
TEST(StepClimbing, HigherStepMoreTorqueAndBogieTorqueHelpsTheFrontClimb) {
  const ch4::MotorLaw law = strongMotors();
  for (double T_g : {0.0, 15.0}) {
    const StepCase lo = stepCase(0.1, T_g, law), hi = stepCase(0.3, T_g, law);
    EXPECT_GT(hi.r.required_torque, lo.r.required_torque) << T_g;
    EXPECT_GT(hi.r.required_front_climb, lo.r.required_front_climb) << T_g;
  }
  for (double h : {0.1, 0.3}) {
    const StepCase a = stepCase(h, 0.0, law), b = stepCase(h, 15.0, law), c = stepCase(h, 30.0, law);
    EXPECT_LT(b.r.required_front_climb, a.r.required_front_climb) << h;
    EXPECT_LT(c.r.required_front_climb, b.r.required_front_climb) << h;
  }
}

// Eq. (4.4) stalls the climb when even omega = 0 (T = min(T_lim, k omega_ref))
// cannot lift a pose: with T_lim just below the required torque the climb
// stops where that torque is needed, just above it completes.
TEST(StepClimbing, TheClimbCompletesExactlyWhenTheTorqueLimitExceedsTheRequiredTorque) {
  const StepCase ref = stepCase(0.1, 10.0, strongMotors());
  ch4::MotorLaw law = strongMotors();
  law.T_lim = ref.r.required_torque * 1.001;
  EXPECT_TRUE(stepCase(0.1, 10.0, law).r.completed);
  law.T_lim = ref.r.required_torque * 0.999;
  const StepCase stalled = stepCase(0.1, 10.0, law);
  EXPECT_FALSE(stalled.r.completed);
  EXPECT_LE(stalled.r.stall_progress, ref.r.required_progress + 1e-12);
}
