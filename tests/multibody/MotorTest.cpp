// Torque-limited velocity motor (Motors.hpp, Eq. 4.4 with the stabilizing
// sign): steady rate under a load, saturation, profiles, the internal torque
// pair and the lock it generalizes.
#include <gtest/gtest.h>

#include <cmath>

#include "Models.hpp"
#include "rover/multibody/Motors.hpp"
#include "rover/multibody/PostProcessing.hpp"

using namespace rover::mbd;
using namespace rover::mbd::testing;

namespace {

constexpr double kJ = 0.01;  // wheel inertia about its axis [kg m^2]

Body wheel() {
  Body b;
  b.name = "wheel";
  b.mass = 2.0;
  b.inertia_B = Vec3(0.006, 0.006, kJ).asDiagonal();
  return b;
}

// A wheel on a revolute joint about z to the ground, a motor on it and a
// constant load torque about -z (no gravity).
struct Rig {
  MultibodySystem sys;
  JointIndex joint{0};
  ForceIndex motor{0};
  Rig(double gain, double limit, RateProfile ref, double load) {
    const BodyIndex w = sys.addBody(wheel(), Vec3::Zero());
    joint = sys.addRevolute("axle", kGround, w, Vec3::Zero(), Vec3::UnitZ());
    motor = addVelocityMotor(sys, "motor", joint, gain, limit, std::move(ref));
    sys.addForce(std::make_unique<PointTorque>("load", w, Vec3(0, 0, -load), Frame::World));
    sys.finalize();
  }
};

double channel(const MultibodySystem& sys, const MultibodyData& data, ForceIndex f, const std::string& name) {
  const ForceElement& fe = sys.force(f);
  for (int k = 0; k < fe.numChannels(); ++k)
    if (fe.channelName(k) == name) return fe.channelValue(data.forceData(f), k);
  ADD_FAILURE() << "no channel " << name;
  return 0.0;
}

}  // namespace

TEST(VelocityMotor, ProfilesGiveTheirValues) {
  const RateProfile c = RateProfile::constant(3.0);
  EXPECT_EQ(c(-1.0), 3.0);
  EXPECT_EQ(c(7.0), 3.0);
  const RateProfile r = RateProfile::ramp(1.0, 5.0, 2.0, 4.0);
  EXPECT_EQ(r(0.0), 1.0);
  EXPECT_DOUBLE_EQ(r(3.0), 3.0);
  EXPECT_DOUBLE_EQ(r(3.5), 4.0);
  EXPECT_EQ(r(10.0), 5.0);
  const RateProfile s = RateProfile::steps(0.5, {{1.0, 2.0}, {3.0, -1.0}});
  EXPECT_EQ(s(0.99), 0.5);
  EXPECT_EQ(s(1.0), 2.0);
  EXPECT_EQ(s(2.9), 2.0);
  EXPECT_EQ(s(3.0), -1.0);
  EXPECT_EQ(s(100.0), -1.0);
  EXPECT_THROW(RateProfile::ramp(0, 1, 2.0, 2.0), std::invalid_argument);
  EXPECT_THROW(RateProfile::steps(0, {{2.0, 1.0}, {1.0, 0.0}}), std::invalid_argument);
}

// Unsaturated: the rate settles at omega_ref - load / k (time constant
// J / k = 5 ms) and the torque channel reads the load.
TEST(VelocityMotor, SteadyRateUnderLoadIsReferenceMinusLoadOverGain) {
  const double k = 2.0, load = 0.5, ref = 5.0;
  Rig rig(k, 10.0, RateProfile::constant(ref), load);
  Simulator sim(rig.sys);
  State s = rig.sys.initialState();
  sim.advance(s, 0.5);
  EXPECT_NEAR(s.v[5], ref - load / k, 1e-9);
  EXPECT_NEAR(channel(rig.sys, sim.multibodyData(), rig.motor, "motor.torque_Nm"), load, 1e-8);
  EXPECT_EQ(channel(rig.sys, sim.multibodyData(), rig.motor, "motor.saturated"), 0.0);
  EXPECT_NEAR(channel(rig.sys, sim.multibodyData(), rig.motor, "motor.rate_rad_per_s"), ref - load / k, 1e-9);
}

// A ramp omega_ref = a t is followed with the lag J a / k of a first-order
// loop (J omega' = k (a t - omega)).
TEST(VelocityMotor, FollowsARampWithTheFirstOrderLag) {
  const double k = 2.0, a = 40.0;
  Rig rig(k, 100.0, RateProfile::ramp(0.0, a * 10.0, 0.0, 10.0), 0.0);
  Simulator sim(rig.sys);
  State s = rig.sys.initialState();
  sim.advance(s, 0.5);
  EXPECT_NEAR(s.v[5], a * 0.5 - kJ * a / k, 1e-6);
}

// Saturated: the torque is T_lim, the channel says so, and the wheel
// accelerates at (T_lim - load) / J (here backwards: the load wins).
TEST(VelocityMotor, SaturatesAtTheTorqueLimit) {
  const double limit = 0.3, load = 0.5;
  Rig rig(2.0, limit, RateProfile::constant(5.0), load);
  Simulator sim(rig.sys);
  State s = rig.sys.initialState();
  sim.advance(s, 1.0);
  EXPECT_NEAR(s.v[5], (limit - load) / kJ * 1.0, 1e-8);
  EXPECT_NEAR(channel(rig.sys, sim.multibodyData(), rig.motor, "motor.torque_Nm"), limit, 1e-15);
  EXPECT_EQ(channel(rig.sys, sim.multibodyData(), rig.motor, "motor.saturated"), 1.0);
}

// Between two free bodies (no ground, no gravity) the motor's torques are an
// internal pair: equal and opposite in f_a, and the total angular momentum
// stays zero while the bodies counter-rotate.
TEST(VelocityMotor, TorquePairIsEqualAndOppositeWithZeroNetTorque) {
  MultibodySystem sys;
  Body a = wheel();
  Body b = wheel();
  b.inertia_B(2, 2) = 0.03;
  const BodyIndex ia = sys.addBody(a, Vec3::Zero());
  const BodyIndex ib = sys.addBody(b, Vec3(0, 0, 0.1));
  const JointIndex j = sys.addRevolute("axle", ia, ib, Vec3(0, 0, 0.05), Vec3::UnitZ());
  const ForceIndex f = addVelocityMotor(sys, "motor", j, 0.5, 1.0, RateProfile::constant(20.0));
  sys.finalize();
  Simulator sim(sys);
  State s = sys.initialState();
  sim.initialize(s);
  const Terms& t = sim.terms();
  EXPECT_DOUBLE_EQ(t.f[5], -t.f[11]);
  EXPECT_DOUBLE_EQ(t.f[11], 1.0);  // k * 20 = 10 > 1: saturated at +1 on body j
  EXPECT_EQ(t.f.segment<3>(0).norm() + t.f.segment<3>(6).norm(), 0.0);
  sim.advance(s, 0.5);
  const Vec3 H = a.inertia_B * s.v.segment<3>(3) + sys.body(ib).inertia_B * s.v.segment<3>(9);
  EXPECT_LT(H.norm(), 1e-12);
  EXPECT_GT(std::abs(s.v[11] - s.v[5]), 5.0);
  EXPECT_NEAR(channel(sys, sim.multibodyData(), f, "motor.rate_rad_per_s"), s.v[11] - s.v[5], 1e-9);
}

// The rheonomic lock is the motor's infinite-gain limit: under the same load
// the lock's multiplier (the motor torque) and a stiff motor's steady torque
// agree, and the motor's droop load / k vanishes with the gain. (k / J =
// 1e4 1/s: the fixed-point corrector needs h k / J < 2, so h = 20 us.)
TEST(VelocityMotor, StiffMotorTorqueEqualsTheLockReaction) {
  const double load = 0.5, ref = 5.0;
  Rig rig(100.0, 10.0, RateProfile::constant(ref), load);
  IntegratorOptions io;
  io.step = 2e-5;
  Simulator sim(rig.sys, FormulationOptions{}, io);
  State s = rig.sys.initialState();
  s.v[5] = ref;
  sim.advance(s, 0.2);
  const double motor = channel(rig.sys, sim.multibodyData(), rig.motor, "motor.torque_Nm");

  MultibodySystem lock_sys;
  const BodyIndex w = lock_sys.addBody(wheel(), Vec3::Zero(), Mat3::Identity(), Vec3::Zero(), Vec3(0, 0, ref));
  const JointIndex axle = lock_sys.addRevolute("axle", kGround, w, Vec3::Zero(), Vec3::UnitZ());
  const ConstraintIndex lock = lock_sys.addRevoluteLock("lock", axle, MotionProfile::velocityOnly(ref));
  lock_sys.addForce(std::make_unique<PointTorque>("load", w, Vec3(0, 0, -load), Frame::World));
  lock_sys.finalize();
  Simulator lsim(lock_sys);
  State ls = lock_sys.initialState();
  lsim.advance(ls, 0.2);
  const double reaction = lsim.lambda()[lock_sys.constraintRow(lock)];
  EXPECT_NEAR(reaction, load, 1e-8);
  EXPECT_NEAR(motor, reaction, 1e-8);
  EXPECT_NEAR(s.v[5], ref - load / 100.0, 1e-9);
}

// The analytic Jacobian (for the Newton corrector) against central
// differences of apply() in x (DynamicSystem::integrate increments) and v,
// unsaturated and saturated, for a joint between two tilted, spinning bodies.
TEST(VelocityMotor, JacobianMatchesCentralDifferences) {
  for (double limit : {100.0, 0.05}) {
    SCOPED_TRACE("limit " + std::to_string(limit));
    MultibodySystem sys;
    const Mat3 Ra = Eigen::AngleAxisd(0.4, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
    const Mat3 Rb = Eigen::AngleAxisd(-0.9, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
    const BodyIndex a = sys.addBody(wheel(), Vec3(0.1, 0.2, 0.3), Ra, Vec3(0.3, 0, 0), Vec3(1.0, -2.0, 0.5));
    const BodyIndex b = sys.addBody(wheel(), Vec3(0.4, 0.1, 0.2), Rb, Vec3(0, 0.2, 0), Vec3(-0.7, 3.0, 1.5));
    const JointIndex j = sys.addRevolute("axle", a, b, Vec3(0.2, 0.2, 0.2), Vec3(0.2, 0.5, 0.8).normalized());
    const ForceIndex f = addVelocityMotor(sys, "motor", j, 0.8, limit, RateProfile::constant(2.0));
    sys.finalize();
    auto data = sys.makeMultibodyData();
    const State s0 = sys.initialState();
    const PairJacobianCheck c = checkPairJacobian(sys, *data, f, s0);
    ASSERT_TRUE(c.ok);
    const double worst = c.worst, scale = c.scale;
    EXPECT_GT(scale, 1e-2);
    EXPECT_LT(worst, 1e-8 * std::max(1.0, scale));
  }
}
