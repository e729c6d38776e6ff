// Unilateral angle stops on a revolute joint (RevoluteStop.hpp): the static
// penetration under gravity, an elastic bounce (energy conserved), a damped
// one (energy lost, torque continuous at contact), no effect inside the
// range, the exact Jacobian against central differences, bad arguments.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>

#include "Models.hpp"
#include "rover/multibody/PostProcessing.hpp"
#include "rover/multibody/RevoluteStop.hpp"

using namespace rover::mbd;
using namespace rover::mbd::testing;

namespace {

double stopChannel(const MultibodySystem& sys, const MultibodyData& data, ForceIndex f, const std::string& name) {
  const ForceElement& fe = sys.force(f);
  for (int k = 0; k < fe.numChannels(); ++k)
    if (fe.channelName(k) == name) return fe.channelValue(data.forceData(f), k);
  ADD_FAILURE() << "no channel " << name;
  return 0.0;
}

// A rod of mass m and length 2 l pinned at one end to the ground about z,
// horizontal along +x at the design pose (CoM at (l, 0, 0)), gravity -y
// (optional), a stop on the joint (optional).
struct StopRig {
  MultibodySystem sys;
  JointIndex joint{0};
  std::optional<ForceIndex> stop;
  static constexpr double m = 1.5, l = 0.4;
  StopRig(bool gravity, std::optional<std::array<double, 4>> stop_args, double omega0 = 0.0) {
    const Vec3 omega(0, 0, omega0);
    const BodyIndex b =
        sys.addBody(rod("rod", m, 2 * l, 0.02), Vec3(l, 0, 0), Mat3::Identity(), omega.cross(Vec3(l, 0, 0)), omega);
    joint = sys.addRevolute("pin", kGround, b, Vec3::Zero(), Vec3::UnitZ());
    if (stop_args) {
      const auto& a = *stop_args;
      stop = addRevoluteStop(sys, "stop", joint, a[0], a[1], a[2], a[3]);
    }
    if (gravity) sys.addForce(std::make_unique<Gravity>(Vec3(0.0, -kG, 0.0)));
    sys.finalize();
  }
  double inertia() const { return sys.body(BodyIndex(0)).inertia_B(2, 2) + m * l * l; }
};

}  // namespace

// Resting on its lower stop at 0 under gravity: k delta = m g l cos(delta)
// (the gravity moment at the angle -delta), i.e. T = m g l and delta = m g l /
// k to O(delta^2). The damped stop settles there; torque and penetration
// channels read the analytic values.
TEST(RevoluteStop, RestsOnItsStopWithTorqueMglAndPenetrationMglOverK) {
  const double k = 2000.0;
  StopRig rig(true, std::array<double, 4>{0.0, 1.0, k, 5000.0});
  Simulator sim(rig.sys);
  State s = rig.sys.initialState();
  sim.advance(s, 3.0);
  const double mgl = StopRig::m * kG * StopRig::l;
  double delta = mgl / k;  // exact root of k delta = m g l cos(delta) by fixed point
  for (int it = 0; it < 50; ++it) delta = mgl * std::cos(delta) / k;
  const auto& data = sim.multibodyData();
  EXPECT_NEAR(stopChannel(rig.sys, data, *rig.stop, "stop.penetration_rad"), delta, 1e-9);
  EXPECT_NEAR(stopChannel(rig.sys, data, *rig.stop, "stop.angle_rad"), -delta, 1e-9);
  EXPECT_NEAR(stopChannel(rig.sys, data, *rig.stop, "stop.torque_Nm"), mgl * std::cos(delta), 1e-6);
  EXPECT_NEAR(stopChannel(rig.sys, data, *rig.stop, "stop.torque_Nm"), mgl, 1e-4 * mgl);  // O(delta^2)
  EXPECT_NEAR(delta, mgl / k, 1e-4 * delta);
  EXPECT_NEAR(revoluteAngle(rig.sys, data, rig.joint), -delta, 1e-9);
}

// No gravity, the rod turning at omega0 inside [-0.3, 0.3]: it hits the upper
// stop, then the lower one. Undamped, T + V (the stop's k delta^2 / 2
// included) is conserved to the integrator's accuracy (the drift falls by
// about 4 when the step is halved: second order through the contacts), the
// rod leaves each stop at -its arrival rate, and the peak penetration is
// omega0 sqrt(J / k).
TEST(RevoluteStop, UndampedStopBouncesElastically) {
  const double k = 400.0, omega0 = 2.0;
  double drift[2] = {0.0, 0.0};
  for (int run = 0; run < 2; ++run) {
    StopRig rig(false, std::array<double, 4>{-0.3, 0.3, k, 0.0}, omega0);
    IntegratorOptions io;
    io.step = run == 0 ? 2e-4 : 1e-4;
    Simulator sim(rig.sys, FormulationOptions{}, io);
    State s = rig.sys.initialState();
    const double E0 = mechanicalEnergy(rig.sys, s);
    EXPECT_NEAR(E0, 0.5 * rig.inertia() * omega0 * omega0, 1e-12);
    double worst = 0.0, peak = 0.0;
    int contacts = 0;
    bool in_contact = false;
    sim.advance(s, 1.2, [&](const State& st) {
      worst = std::max(worst, std::abs(mechanicalEnergy(rig.sys, st) - E0));
      const double pen = stopChannel(rig.sys, sim.multibodyData(), *rig.stop, "stop.penetration_rad");
      peak = std::max(peak, pen);
      if (pen > 0.0 && !in_contact) ++contacts;
      in_contact = pen > 0.0;
    });
    drift[run] = worst / E0;
    EXPECT_GE(contacts, 2);  // upper, then lower stop (0.3 s to cross the range)
    EXPECT_LT(drift[run], 3e-5);
    EXPECT_NEAR(peak, omega0 * std::sqrt(rig.inertia() / k), 2e-3 * peak);
    // After the bounces the rate magnitude is back to omega0 (in the range).
    const double pen = stopChannel(rig.sys, sim.multibodyData(), *rig.stop, "stop.penetration_rad");
    ASSERT_EQ(pen, 0.0);
    EXPECT_NEAR(std::abs(s.v[5]), omega0, 1e-4 * omega0);
  }
  std::printf("undamped bounce: energy drift %.3g (h = 0.2 ms), %.3g (0.1 ms) relative\n", drift[0], drift[1]);
  EXPECT_LT(drift[1], 0.4 * drift[0]);
}

// Damped (Hunt-Crossley), the bounce loses energy (the rod leaves slower than
// it came) and the torque starts from zero at contact: its first non-zero
// sample is a small fraction of the peak (a linear damper c delta_dot would
// jump to c omega0 at once).
TEST(RevoluteStop, DampedStopLosesEnergyWithAContinuousTorque) {
  const double k = 400.0, omega0 = 2.0, c = 2000.0;
  StopRig rig(false, std::array<double, 4>{-0.3, 0.3, k, c}, omega0);
  IntegratorOptions io;
  io.step = 2e-4;
  Simulator sim(rig.sys, FormulationOptions{}, io);
  State s = rig.sys.initialState();
  const double E0 = mechanicalEnergy(rig.sys, s);
  double first = 0.0, peak = 0.0, previous_E = E0;
  bool increased = false;
  sim.advance(s, 0.3, [&](const State& st) {
    const double T = std::abs(stopChannel(rig.sys, sim.multibodyData(), *rig.stop, "stop.torque_Nm"));
    if (first == 0.0 && T > 0.0) first = T;
    peak = std::max(peak, T);
    const double E = mechanicalEnergy(rig.sys, st);
    if (E > previous_E + 1e-9 * E0) increased = true;
    previous_E = E;
  });
  ASSERT_GT(peak, 0.0);
  EXPECT_LT(first, 0.05 * peak);
  EXPECT_GT(first, 0.0);
  EXPECT_FALSE(increased);  // damping only removes energy
  ASSERT_EQ(stopChannel(rig.sys, sim.multibodyData(), *rig.stop, "stop.penetration_rad"), 0.0);
  EXPECT_LT(s.v[5], 0.0);                     // bounced
  EXPECT_LT(std::abs(s.v[5]), 0.9 * omega0);  // and slower
  EXPECT_LT(mechanicalEnergy(rig.sys, s), 0.81 * E0);
}

// Inside its range the element adds nothing: a rod hanging down at the
// design pose, started at 3.6 rad/s, swings by +-0.87 rad within stops at
// +-1.2 rad, and the run is identical to the one without the element.
TEST(RevoluteStop, NoEffectInsideItsRange) {
  auto build = [](MultibodySystem& sys, bool with_stop) -> std::optional<ForceIndex> {
    const double l = 0.4, w0 = 3.6;
    const Vec3 omega(0, 0, w0);
    const BodyIndex b = sys.addBody(rod("rod", 1.5, 2 * l, 0.02), Vec3(0, -l, 0), rotZ(-kPi / 2),
                                    omega.cross(Vec3(0, -l, 0)), omega);
    const JointIndex j = sys.addRevolute("pin", kGround, b, Vec3::Zero(), Vec3::UnitZ());
    std::optional<ForceIndex> f;
    if (with_stop) f = addRevoluteStop(sys, "stop", j, -1.2, 1.2, 1e4, 100.0);
    sys.addForce(std::make_unique<Gravity>(Vec3(0.0, -kG, 0.0)));
    sys.finalize();
    return f;
  };
  MultibodySystem with, without;
  const auto stop = build(with, true);
  build(without, false);
  Simulator a(with), b(without);
  State sa = with.initialState(), sb = without.initialState();
  double max_pen = 0.0, max_angle = 0.0, min_angle = 0.0;
  a.advance(sa, 2.0, [&](const State&) {
    max_pen = std::max(max_pen, stopChannel(with, a.multibodyData(), *stop, "stop.penetration_rad"));
    const double th = stopChannel(with, a.multibodyData(), *stop, "stop.angle_rad");
    max_angle = std::max(max_angle, th);
    min_angle = std::min(min_angle, th);
  });
  b.advance(sb, 2.0);
  EXPECT_EQ(max_pen, 0.0);
  EXPECT_GT(max_angle, 0.8);  // the swing used most of the range
  EXPECT_LT(min_angle, -0.8);
  EXPECT_LT((sa.q - sb.q).lpNorm<Eigen::Infinity>(), 1e-14);
  EXPECT_LT((sa.v - sb.v).lpNorm<Eigen::Infinity>(), 1e-14);
}

// The analytic Jacobian against central differences of apply() in x
// (DynamicSystem::integrate increments) and v, on the lower and on the upper
// stop, for a joint between two tilted, spinning bodies (off the joint's
// manifold: the exact gradient of the angle is used there too).
TEST(RevoluteStop, JacobianMatchesCentralDifferences) {
  for (const auto& limits : {std::array<double, 2>{0.1, 0.5}, std::array<double, 2>{-0.5, -0.2}}) {
    SCOPED_TRACE("limits " + std::to_string(limits[0]));
    MultibodySystem sys;
    const Mat3 Ra = Eigen::AngleAxisd(0.4, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
    const Mat3 Rb = Eigen::AngleAxisd(-0.9, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
    const BodyIndex a = sys.addBody(rod("a", 1.0, 0.3, 0.05), Vec3(0.1, 0.2, 0.3), Ra, Vec3(0.3, 0, 0),
                                    Vec3(1.0, -2.0, 0.5));
    const BodyIndex b = sys.addBody(rod("b", 2.0, 0.4, 0.05), Vec3(0.4, 0.1, 0.2), Rb, Vec3(0, 0.2, 0),
                                    Vec3(-0.7, 3.0, 1.5));
    const JointIndex j = sys.addRevolute("axle", a, b, Vec3(0.2, 0.2, 0.2), Vec3(0.2, 0.5, 0.8).normalized());
    // The bodies were placed with a joint angle of 0, which the stop range
    // excludes: the stop is engaged.
    const ForceIndex f = addRevoluteStop(sys, "stop", j, limits[0], limits[1], 300.0, 40.0);
    sys.finalize();
    auto data = sys.makeMultibodyData();
    // Tilt b a little about a skew axis so that the state is off the joint's
    // manifold (the pair does not satisfy the revolute rows).
    State s0 = sys.initialState();
    {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
      d.segment<3>(9) = Vec3(0.05, -0.03, 0.08);
      Eigen::VectorXd q = s0.q;
      sys.integrate(s0.q, d, q);
      s0.q = q;
    }
    const PairJacobianCheck c = checkPairJacobian(sys, *data, f, s0);
    ASSERT_TRUE(c.ok);
    const double worst = c.worst, scale = c.scale;
    EXPECT_GT(scale, 10.0);
    EXPECT_LT(worst, 1e-7 * scale);
  }
}

TEST(RevoluteStop, RefusesBadArguments) {
  MultibodySystem sys;
  const BodyIndex b = sys.addBody(rod("rod", 1.0, 0.5, 0.02), Vec3(0.25, 0, 0));
  const JointIndex j = sys.addRevolute("pin", kGround, b, Vec3::Zero(), Vec3::UnitZ());
  EXPECT_THROW(addRevoluteStop(sys, "s", j, 0.2, 0.2, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(addRevoluteStop(sys, "s", j, 0.3, 0.2, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(addRevoluteStop(sys, "s", j, -0.2, 0.2, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(addRevoluteStop(sys, "s", j, -0.2, 0.2, 1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(addRevoluteStop(sys, "s", j, -4.0, 0.2, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(addRevoluteStop(sys, "s", j, NAN, 0.2, 1.0, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(addRevoluteStop(sys, "s", j, -INFINITY, 0.2, 1.0, 0.0));
}
