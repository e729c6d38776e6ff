// The dynamic step climb (chapter4/StepClimbDynamic.hpp): the run-time
// contact switching ground -> wall / corner pin -> top on rigid planes with
// the engine's PinJoint, checked on a single rolling wheel against the
// plastic-impact laws (angular momentum about the new contact kept) and
// energy conservation between impacts, and on the RCP against the work
// balance (motor and bogie work = lift + kinetic energy change + what the
// impacts removed), the pin's force and the T_g trend of the front climb.
#include <gtest/gtest.h>

#include <cmath>

#include "rover/multibody/Forces.hpp"
#include "rover/multibody/PostProcessing.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/chapter4/StepClimbDynamic.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace step_climb_dynamic_test {

using namespace rover;
namespace ch4 = rover::study::chapter4;
using mbd::Vec3;

namespace {

struct RollingWheel {
  double m = 3.0, r = 0.2, I = 0.5 * 3.0 * 0.2 * 0.2;  // a uniform disk about its axis
  mbd::MultibodySystem sys;
  mbd::BodyIndex body;
  std::unique_ptr<ch4::RigidStepContacts> contacts;
};

// A disk of axis -z rolling towards +x at v0 on the ground y = 0 (no slip,
// no tilt), a step of height h with its wall at x = edge.
void buildRollingWheel(RollingWheel& w, double v0, double h, double edge) {
  mbd::Body b;
  b.name = "disk";
  b.mass = w.m;
  b.inertia_B = Vec3(0.25 * w.m * w.r * w.r, 0.25 * w.m * w.r * w.r, w.I).asDiagonal();
  // Rolling towards +x about -z: omega_W = (0, 0, -v0 / r).
  w.body = w.sys.addBody(b, Vec3(0, w.r, 0), mbd::Mat3::Identity(), Vec3(v0, 0, 0), Vec3(0, 0, -v0 / w.r));
  const mbd::ConstraintIndex ground =
      w.sys.addWheelContact("disk ground", w.body, -Vec3::UnitZ(), w.r, Vec3::Zero(), Vec3::UnitY(), true);
  w.sys.addForce(std::make_unique<mbd::Gravity>(Vec3(0, -9.81, 0)));
  ch4::RigidStep step;
  step.height = h;
  step.edge = edge;
  w.contacts = std::make_unique<ch4::RigidStepContacts>(w.sys, step, std::vector<ch4::StepWheel>{{w.body, -Vec3::UnitZ(), w.r, ground}});
  w.sys.finalize();
}

mbd::FormulationOptions impactProjection() {
  mbd::FormulationOptions fo;
  fo.projection_iterations = 20;
  return fo;
}

/// A rolling-wheel model under the impact projection at h = 1 ms, its
/// contacts started and the state initialized at t = 0.
struct RollingRun {
  static mbd::IntegratorOptions options() {
    mbd::IntegratorOptions io;
    io.step = 1e-3;
    return io;
  }
  explicit RollingRun(RollingWheel& w) : sim(w.sys, impactProjection(), options()), s(w.sys.initialState()) {
    w.contacts->start(sim.multibodyData());
    sim.initialize(s);
  }
  mbd::Simulator sim;
  mbd::State s;
};

double energyOf(const RollingWheel& w, const mbd::State& s) {
  const Vec3 v = s.v.head<3>(), omega = s.v.segment<3>(3);
  return 0.5 * w.m * v.squaredNorm() + 0.5 * w.I * omega.z() * omega.z() +
         0.25 * 0.5 * w.m * w.r * w.r * (omega.x() * omega.x() + omega.y() * omega.y()) + w.m * 9.81 * s.q[1];
}

}  // namespace

// h < r: the rim meets the corner, the wheel is pinned there (a plastic
// impact: angular momentum about the corner is kept, the classic
// omega+ = omega- (I + m r (r - h)) / (I + m r^2) for the ideal contact), turns
// about the pin with its energy conserved, and is released onto the top with
// no further loss: it rolls on with v^2 = v+^2 - 2 g h (I + m r^2)^-1 m r^2.
TEST(StepClimbDynamic, RollingWheelClimbsAStepAboutThePin) {
  RollingWheel w;
  const double v0 = 2.0, h = 0.05, edge = 0.5;
  buildRollingWheel(w, v0, h, edge);
  RollingRun run(w);
  mbd::Simulator& sim = run.sim;
  mbd::MultibodyData& data = sim.multibodyData();
  mbd::State& s = run.s;
  const double E0 = energyOf(w, s);
  const double I_pin = w.I + w.m * w.r * w.r;  // about the rim point
  EXPECT_NEAR(E0, 0.5 * I_pin * (v0 / w.r) * (v0 / w.r) + w.m * 9.81 * w.r, 1e-9);
  double omega_plus = 0, E_pinned = 0, max_pinned_drift = 0, max_violation = 0, loss = 0, t_pin = 0,
         max_pin_residual = 0;
  Vec3 K = Vec3::Zero();
  int switches = 0;
  while (s.t < 1.0) {
    const ch4::WheelPhase before = w.contacts->phase(0);
    const ch4::RigidStepContacts::Advance a = w.contacts->advance(sim, s);
    if (a.switches > 0) {
      ++switches;
      if (before == ch4::WheelPhase::Ground) {
        ASSERT_EQ(w.contacts->phase(0), ch4::WheelPhase::Corner);
        K = w.contacts->corner(s.q.head<3>());
        EXPECT_NEAR((s.q.head<3>() - K).norm(), w.r, 1e-6);  // the event located: the rim at the corner
        omega_plus = -s.v[5];
        E_pinned = energyOf(w, s);
        loss = a.kinetic_loss;
        t_pin = s.t;
      } else {
        ASSERT_EQ(before, ch4::WheelPhase::Corner);
        ASSERT_EQ(w.contacts->phase(0), ch4::WheelPhase::Top);
        EXPECT_NEAR(a.kinetic_loss, 0.0, 1e-5 * E_pinned);  // velocity-consistent switch: no loss
      }
      continue;
    }
    const mbd::Violation viol = mbd::constraintViolation(w.sys, data, s);
    max_violation = std::max({max_violation, viol.position, viol.velocity});
    if (w.contacts->phase(0) == ch4::WheelPhase::Corner) {
      max_pinned_drift = std::max(max_pinned_drift, std::abs(energyOf(w, s) - E_pinned));
      EXPECT_NEAR((s.q.head<3>() - K).norm(), w.r, 1e-6);  // turning about the pin
      // The pin's reaction is the only force besides the weight: F = m (a - g).
      const Vec3 F = sim.lambda().segment<3>(w.sys.constraintRow(w.contacts->active(0)));
      const Vec3 a_G = sim.acceleration().head<3>();
      max_pin_residual = std::max(max_pin_residual, (F - w.m * (a_G - Vec3(0, -9.81, 0))).norm());
    }
  }
  ASSERT_EQ(switches, 2);
  EXPECT_EQ(w.contacts->phase(0), ch4::WheelPhase::Top);
  EXPECT_NEAR(t_pin, (edge - std::sqrt(w.r * w.r - (w.r - h) * (w.r - h))) / v0, 1e-6);
  // Plastic impact about the corner: I_pin omega+ = (I + m r (r - h)) omega-.
  const double omega_minus = v0 / w.r;
  const double omega_expected = omega_minus * (w.I + w.m * w.r * (w.r - h)) / I_pin;
  EXPECT_NEAR(omega_plus, omega_expected, 1e-5 * omega_expected);
  EXPECT_NEAR(loss, 0.5 * I_pin * (omega_minus * omega_minus - omega_expected * omega_expected), 1e-4 * loss);
  EXPECT_LT(max_pinned_drift, 1e-4 * E_pinned);
  EXPECT_LT(max_violation, 1e-8);
  EXPECT_LT(max_pin_residual, 1e-6 * w.m * 9.81);
  // On top: rolling at the speed the pinned phase's energy leaves, at height h + r.
  EXPECT_NEAR(s.q[1], h + w.r, 1e-8);
  const double v_top = s.v[0];
  EXPECT_NEAR(0.5 * I_pin * (v_top / w.r) * (v_top / w.r), 0.5 * I_pin * omega_expected * omega_expected - w.m * 9.81 * h,
              1e-4 * E_pinned);
  EXPECT_NEAR(-s.v[5] * w.r, v_top, 1e-8);  // rolling without slip on the top
}

// h > r: the rim meets the wall first. The no-slip wall contact is an impact
// whose impulse acts at the wall contact point, level with the centre: the
// spin momentum I omega is kept, so omega+ = omega- I / (I + m r^2), and the
// wheel rolls up the wall; with too little energy it stops below the corner
// (energy conserved on the wall: rise = v+^2 (I + m r^2) / (2 g m r^2)) and
// rolls back down onto the ground.
TEST(StepClimbDynamic, RollingWheelMeetsAHighWallAndRollsUpIt) {
  RollingWheel w;
  const double v0 = 1.0, h = 0.5, edge = 0.5;
  buildRollingWheel(w, v0, h, edge);
  RollingRun run(w);
  mbd::Simulator& sim = run.sim;
  mbd::State& s = run.s;
  double omega_plus = 0, E_wall = 0, y_max = 0, y_wall = 0;
  int switches = 0;
  while (s.t < 1.2) {
    const ch4::RigidStepContacts::Advance a = w.contacts->advance(sim, s);
    if (a.switches > 0 && ++switches == 2) {
      // It rolled back down: the reverse switch puts it on the ground again.
      ASSERT_EQ(w.contacts->phase(0), ch4::WheelPhase::Ground);
      EXPECT_LT(s.q[1], w.r);
      break;
    }
    if (a.switches > 0) {
      ASSERT_EQ(w.contacts->phase(0), ch4::WheelPhase::Wall);
      EXPECT_NEAR(s.t, (edge - w.r) / v0, 1e-9);  // located
      omega_plus = -s.v[5];
      E_wall = energyOf(w, s);
      y_wall = s.q[1];
      EXPECT_NEAR(s.v[0], 0.0, 1e-9);  // the centre no longer moves towards the wall
      continue;
    }
    if (w.contacts->phase(0) == ch4::WheelPhase::Wall) {
      EXPECT_NEAR(energyOf(w, s), E_wall, 1e-5 * E_wall);
      EXPECT_NEAR(s.q[0], edge - w.r, 1e-8);  // on the wall plane
      y_max = std::max(y_max, s.q[1]);
    }
  }
  ASSERT_EQ(switches, 2);  // 0.5 m is out of reach: up the wall and back
  const double omega_minus = v0 / w.r;
  EXPECT_NEAR(omega_plus, omega_minus * w.I / (w.I + w.m * w.r * w.r), 1e-6 * omega_minus);
  const double v_plus = omega_plus * w.r;
  EXPECT_NEAR(y_max - y_wall, v_plus * v_plus * (w.I + w.m * w.r * w.r) / (2 * 9.81 * w.m * w.r * w.r), 1e-4);
}

namespace {

const description::RoverDescription& dynamicRcp() {
  static const description::RoverDescription d =
      description::readRoverDescription(std::string(ROVER_SOURCE_DIR) + "/data/rovers/rcp.toml");
  return d;
}

}  // namespace

// The RCP over the 0.1 m step with Eq. (4.4) motors (the thesis's k and
// omega_ref, T_lim not binding): the climb completes; the motors' and the
// bogie torques' work equals the lift plus the kinetic energy change plus
// what the impacts removed (the integrator's own dissipation small); hence the
// motors did at least the lift; the pin pushes the front wheel up when it
// is placed; a larger front-to-middle bogie torque
// lowers the smallest T_lim that carries the front wheels onto the top.
TEST(StepClimbDynamic, RcpClimbsTheLowStepWithTheWorkBalanced) {
  ch4::MotorLaw law;  // omega_ref 1.2 rad/s, k 100 N m s, T_lim 120 N m
  ch4::DynamicClimbOptions o;
  auto run = [&](double T_g) {
    const description::RoverDescription d =
        description::applyDesignParameters(dynamicRcp(), {{"bogie_torque_Nm", -T_g}});
    return ch4::dynamicStepClimb(d, 0.1, law, o);
  };
  const ch4::DynamicClimbResult r0 = run(0.0);
  ASSERT_TRUE(r0.completed);
  EXPECT_GE(r0.impacts, 12);  // six wheels, ground -> corner -> top
  EXPECT_NEAR(r0.lift_energy, r0.weight * 0.1, 1e-3 * r0.weight * 0.1);
  EXPECT_GT(r0.motor_work, r0.lift_energy);
  EXPECT_GT(r0.impact_loss, 0.0);
  EXPECT_LT(std::abs(r0.energy_residual), 0.02 * r0.lift_energy);
  EXPECT_LT(r0.max_position_violation, 1e-6);
  EXPECT_GT(r0.pin_up_N, 0.0);
  const ch4::DynamicClimbResult r30 = run(30.0);
  ASSERT_TRUE(r30.completed);
  EXPECT_NEAR(r30.lift_energy, r30.weight * 0.1, 1e-3 * r30.weight * 0.1);
  EXPECT_LT(std::abs(r30.energy_residual), 0.02 * r30.lift_energy);
  ch4::DynamicClimbOptions front = o;
  front.goal = ch4::DynamicClimbOptions::Goal::FrontClimb;
  const double need0 = ch4::dynamicRequiredTorque(description::applyDesignParameters(dynamicRcp(), {{"bogie_torque_Nm", 0.0}}),
                                                  0.1, law, front, 0.0, 120.0, 1.0);
  const double need30 = ch4::dynamicRequiredTorque(
      description::applyDesignParameters(dynamicRcp(), {{"bogie_torque_Nm", -30.0}}), 0.1, law, front, 0.0, 120.0, 1.0);
  EXPECT_LT(need30, need0 - 2.0);
}

}  // namespace step_climb_dynamic_test
