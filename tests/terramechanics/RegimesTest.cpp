// Every motion regime of Section 4.3, the transitions between them, the
// regularization near rest, the no-contact case and the Azimi damping.
#include <gtest/gtest.h>

#include <cmath>

#include "rover/terramechanics/SoilFile.hpp"
#include "rover/terramechanics/WongReeceWheel.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace regimes_test {

using namespace rover::terra;

namespace {

// A straight line through the wheel state (v_t, omega): v0 + t dv, w0 + t dw, t in [0, 1].
struct Line {
  double v0, w0, dv, dw;
};

const Wheel kWheel{0.175, 0.15, 0.0};

Soil soilB() { return loadSoil(ROVER_SOURCE_DIR "/data/soils/B.toml"); }

bool finite(const WheelForces& f) {
  for (double x : {f.traction, f.resistance, f.normal, f.resisting_torque, f.drawbar_pull, f.contact_tangential,
                   f.contact_normal, f.contact_torque, f.slip, f.theta1, f.theta_m, f.shear_displacement_exit})
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

// No NaN or infinity anywhere on a grid spanning v_t, omega in [-1, 1] with exact
// zeros and z from 0 (no contact: all forces zero) to r.
TEST(Regimes, FiniteEverywhereAndZeroWithoutContact) {
  const WongReeceWheel w(kWheel, soilB());
  const double r = kWheel.radius;
  for (int iv = -10; iv <= 10; ++iv)
    for (int iw = -10; iw <= 10; ++iw)
      for (double zr : {0.0, 1e-9, 1e-6, 1e-3, 0.05, 0.3, 0.7, 1.0}) {
        const WheelState s{zr * r, 0.0, iv / 10.0, iw / 10.0};
        const auto f = w.evaluate(s);
        ASSERT_TRUE(finite(f)) << "v=" << s.v_t << " omega=" << s.omega << " z=" << s.z;
        EXPECT_GE(f.normal, 0.0);
        if (zr == 0.0) {
          EXPECT_EQ(f.regime, MotionRegime::NoContact);
          EXPECT_EQ(f.traction, 0.0);
          EXPECT_EQ(f.resistance, 0.0);
          EXPECT_EQ(f.normal, 0.0);
          EXPECT_EQ(f.resisting_torque, 0.0);
        }
      }
}

TEST(Regimes, ClassificationFollowsSection43) {
  const double r = 0.2, eps = 1e-3;
  EXPECT_EQ(classifyRegime(0.1, 1.0, r, eps), MotionRegime::DrivingForward);    // r w = 0.2 > v
  EXPECT_EQ(classifyRegime(0.3, 1.0, r, eps), MotionRegime::BrakingForward);    // v > r w
  EXPECT_EQ(classifyRegime(0.3, 0.0, r, eps), MotionRegime::BrakingForward);    // locked wheel
  EXPECT_EQ(classifyRegime(-0.1, -1.0, r, eps), MotionRegime::DrivingBackward);
  EXPECT_EQ(classifyRegime(-0.3, -1.0, r, eps), MotionRegime::BrakingBackward);
  EXPECT_EQ(classifyRegime(0.1, -1.0, r, eps), MotionRegime::SkiddingForward);
  EXPECT_EQ(classifyRegime(-0.1, 1.0, r, eps), MotionRegime::SkiddingBackward);
  EXPECT_EQ(classifyRegime(0.0, 0.0, r, eps), MotionRegime::Rest);
  EXPECT_EQ(classifyRegime(0.0, 1.0, r, eps), MotionRegime::DrivingForward);  // spinning in place
}

TEST(Regimes, SlipAndSkidDefinitions) {
  const double r = 0.2;
  EXPECT_DOUBLE_EQ(generalizedSlip(0.1, 1.0, r), 0.5);                  // Eq. (3.12): (0.2 - 0.1)/0.2
  EXPECT_DOUBLE_EQ(generalizedSlip(0.4, 1.0, r), (0.2 - 0.4) / 0.4);    // skid: (r w - v)/v
  EXPECT_DOUBLE_EQ(generalizedSlip(0.4, 0.0, r), -1.0);                 // locked wheel
  EXPECT_DOUBLE_EQ(generalizedSlip(0.0, 1.0, r), 1.0);                  // spinning in place
  EXPECT_DOUBLE_EQ(generalizedSlip(0.1, -1.0, r), (-0.2 - 0.1) / 0.2);  // skidding: < -1
  EXPECT_DOUBLE_EQ(generalizedSlip(0.0, 0.0, r), 0.0);
}

// Signs, regime by regime, well outside the regularization band.
TEST(Regimes, SignsOfTheReactions) {
  const WongReeceWheel w(kWheel, soilB());
  const double z = 0.03, r = kWheel.radius;
  auto eval = [&](double v, double omega) { return w.evaluate({z, 0.0, v, omega}); };
  {  // Driving forward, 50 % slip: traction forward, resistance opposes v, T_r opposes omega.
    const auto f = eval(0.05, 0.1 / r);
    EXPECT_GT(f.traction, 0.0);
    EXPECT_GT(f.resistance, 0.0);
    EXPECT_GT(f.resisting_torque, 0.0);
    EXPECT_NEAR(f.slip, 0.5, 1e-12);
  }
  {  // Braking forward at skid -0.5: shear backwards, still resisting v.
    const auto f = eval(0.1, 0.05 / r);
    EXPECT_LT(f.traction, 0.0);
    EXPECT_GT(f.resistance, 0.0);
    EXPECT_LT(f.drawbar_pull, 0.0);
    EXPECT_NEAR(f.slip, -0.5, 1e-12);
  }
  {  // Skidding forward: the wheel turns backwards, the soil torque opposes that rotation.
    const auto f = eval(0.1, -0.05 / r);
    EXPECT_LT(f.traction, 0.0);
    EXPECT_GT(f.resistance, 0.0);
    EXPECT_LT(f.resisting_torque, 0.0);  // torque on the wheel -T_r > 0 opposes omega < 0
  }
  {  // Driving backward: everything mirrored.
    const auto f = eval(-0.05, -0.1 / r);
    EXPECT_LT(f.traction, 0.0);
    EXPECT_LT(f.resistance, 0.0);  // the x-force -R_c > 0 opposes v < 0
    EXPECT_LT(f.resisting_torque, 0.0);
  }
  {  // Skidding backward.
    const auto f = eval(-0.1, 0.05 / r);
    EXPECT_GT(f.traction, 0.0);
    EXPECT_LT(f.resistance, 0.0);
    EXPECT_GT(f.resisting_torque, 0.0);
  }
}

// Travelling backwards is the mirror image of travelling forwards, exactly.
TEST(Regimes, MirrorSymmetry) {
  const WongReeceWheel w(kWheel, soilB());
  for (double v : {0.0, 2e-4, 0.003, 0.05, 0.3})
    for (double omega : {-1.0, -0.2, 0.0, 0.01, 0.3, 1.0}) {
      const auto a = w.evaluate({0.02, 0.0, v, omega});
      const auto b = w.evaluate({0.02, 0.0, -v, -omega});
      EXPECT_NEAR(a.traction, -b.traction, 1e-12 * (1 + std::abs(a.traction)));
      EXPECT_NEAR(a.resistance, -b.resistance, 1e-12 * (1 + std::abs(a.resistance)));
      EXPECT_NEAR(a.resisting_torque, -b.resisting_torque, 1e-12 * (1 + std::abs(a.resisting_torque)));
      EXPECT_NEAR(a.normal, b.normal, 1e-12 * a.normal);
    }
}

// Outside the regularization band the dynamic model is exactly the classical one.
TEST(Regimes, RegularizationLeavesTheClassicalModelUntouched) {
  const WongReeceWheel w(kWheel, soilB());
  const double r = kWheel.radius;
  for (double slip : {-0.8, -0.3, 0.0, 0.2, 0.6, 1.0}) {
    const double omega = 0.4;
    const double v = slip >= 0 ? r * omega * (1.0 - slip) : r * omega / (1.0 + slip);
    const auto dyn = w.evaluate({0.025, 0.0, v, omega});
    const auto qs = w.evaluateAtSlip(0.025, slip);
    if (v < w.options().speed_regularization) continue;  // slip 1: v = 0 lies in the blend
    EXPECT_DOUBLE_EQ(dyn.traction, qs.traction) << slip;
    EXPECT_DOUBLE_EQ(dyn.resistance, qs.resistance) << slip;
    EXPECT_DOUBLE_EQ(dyn.normal, qs.normal) << slip;
    EXPECT_DOUBLE_EQ(dyn.resisting_torque, qs.resisting_torque) << slip;
  }
}

// At rest the reaction is purely normal.
TEST(Regimes, RestIsPurelyNormal) {
  const WongReeceWheel w(kWheel, soilB());
  const auto f = w.evaluate({0.02, 0.0, 0.0, 0.0});
  EXPECT_EQ(f.regime, MotionRegime::Rest);
  EXPECT_EQ(f.traction, 0.0);
  EXPECT_EQ(f.resistance, 0.0);
  EXPECT_EQ(f.resisting_torque, 0.0);
  EXPECT_GT(f.normal, 0.0);
}

// Continuity across every transition: on fine lines through v = 0 and omega = 0
// (and through the braking / driving boundary r omega = v) no step between
// neighbouring samples is larger than the local slope allows; a jump would show
// up as one step far larger than the others.
TEST(Regimes, ContinuousAcrossEveryTransition) {
  const WongReeceWheel w(kWheel, soilB());
  const double r = kWheel.radius, eps = w.options().speed_regularization;
  const Line lines[] = {
      {-3 * eps, 0.5, 6 * eps, 0.0},             // v through 0, driving -> skidding backward
      {-3 * eps, -0.5, 6 * eps, 0.0},            // v through 0 with the wheel turning backwards
      {0.05, -3 * eps / r, 0.0, 6 * eps / r},    // omega through 0: skidding -> braking
      {-3 * eps, -3 * eps / r, 6 * eps, 6 * eps / r},  // through rest, diagonally
      {2 * eps, -3 * eps / r, -4 * eps, 6 * eps / r},  // through rest: skidding forward -> backward
      {0.05, 0.2, 0.0, 0.4},                     // r omega through v: braking -> driving
  };
  for (const auto& L : lines) {
    const int n = 4000;
    double prev[4] = {0, 0, 0, 0}, max_step[4] = {0, 0, 0, 0}, range[4] = {0, 0, 0, 0};
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const auto f = w.evaluate({0.02, 0.0, L.v0 + t * L.dv, L.w0 + t * L.dw});
      const double cur[4] = {f.traction, f.resistance, f.normal, f.resisting_torque};
      for (int q = 0; q < 4; ++q) {
        if (k > 0) max_step[q] = std::max(max_step[q], std::abs(cur[q] - prev[q]));
        range[q] = std::max(range[q], std::abs(cur[q]));
        prev[q] = cur[q];
      }
    }
    // A C1 blend over the line spreads any change over >= n/6 samples; 1 % of the
    // range per sample is far above that bound and far below a jump.
    for (int q = 0; q < 4; ++q) EXPECT_LT(max_step[q], 0.01 * range[q] + 1e-9) << "quantity " << q;
  }
}

// A hard change of the regime sequence: driven forward, braked, driven
// backward, skidded; nothing blows up and F_n stays the static value.
TEST(Regimes, SweepThroughAllRegimesStaysBounded) {
  const WongReeceWheel w(kWheel, soilB());
  const double static_fn = w.evaluate({0.02, 0.0, 0.0, 0.0}).normal;
  double max_abs = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 1e-3;  // 20 s
    const double v = 0.1 * std::sin(0.3 * t);
    const double omega = 0.8 * std::sin(0.5 * t + 1.0);
    const auto f = w.evaluate({0.02, 0.0, v, omega});
    ASSERT_TRUE(finite(f));
    max_abs = std::max({max_abs, std::abs(f.traction), std::abs(f.resistance)});
    EXPECT_LE(f.normal, 1.5 * static_fn);
  }
  EXPECT_LT(max_abs, 2.0 * static_fn);  // tangential reactions bounded by the soil strength
}

// Azimi damping: vanishes at steady state, resists sinking and rebound,
// engages continuously at touchdown, never makes the soil pull.
TEST(Damping, AzimiTerm) {
  Soil s = soilB();
  s.c_z = 2000.0;
  const WongReeceWheel damped(kWheel, s);
  const WongReeceWheel plain(kWheel, soilB());
  const WheelState steady{0.03, 0.0, 0.05, 0.5};
  EXPECT_DOUBLE_EQ(damped.evaluate(steady).normal, plain.evaluate(steady).normal);
  WheelState sinking = steady;
  sinking.z_dot = 0.01;
  EXPECT_NEAR(damped.evaluate(sinking).normal - plain.evaluate(sinking).normal, 2000.0 * 0.01, 1e-9);
  WheelState rising = steady;
  rising.z_dot = -0.01;
  EXPECT_NEAR(damped.evaluate(rising).normal - plain.evaluate(rising).normal, -2000.0 * 0.01, 1e-9);
  WheelState touchdown{1e-12, 0.5, 0.05, 0.5};
  EXPECT_LT(damped.evaluate(touchdown).normal, 1e-3);  // continuous at z = 0+
  WheelState leaving{0.001, -10.0, 0.05, 0.5};
  EXPECT_EQ(damped.evaluate(leaving).normal, 0.0);  // clipped: soil does not pull
}

// Grousers enter as a larger effective radius (Section 2.3).
TEST(Wheel, GrouserHeightAddsToTheRadius) {
  const Soil s = soilB();
  const WongReeceWheel grousers(Wheel{0.16, 0.15, 0.015}, s);
  const WongReeceWheel plain(Wheel{0.175, 0.15, 0.0}, s);
  const auto a = grousers.evaluateAtSlip(0.03, 0.4), b = plain.evaluateAtSlip(0.03, 0.4);
  EXPECT_DOUBLE_EQ(a.traction, b.traction);
  EXPECT_DOUBLE_EQ(a.normal, b.normal);
}

// The slip the contact patches see (WheelForces::contact_slip, what the
// multipass compaction of a follower reads): the generalized slip in motion,
// 0 at rest, and continuous where the generalized slip jumps (v_t through 0
// with the wheel spinning: +1 ahead, -1 behind), with the exact derivative.
TEST(Regimes, ContactSlipIsTheSlipInMotionZeroAtRestAndContinuous) {
  const WongReeceWheel w(kWheel, soilB());
  const double r = kWheel.radius, eps = w.options().speed_regularization;
  for (double v : {eps, 0.05, -0.05})
    for (double omega : {-0.4, 0.0, 0.1, 0.4}) {
      const auto f = w.evaluate({0.02, 0.0, v, omega});
      EXPECT_EQ(f.contact_slip, f.slip) << v << " " << omega;
    }
  EXPECT_EQ(w.evaluate({0.02, 0.0, 0.0, 0.0}).contact_slip, 0.0);
  for (double v : {1e-9, -1e-9}) {
    const auto f = w.evaluate({0.02, 0.0, v, 0.0});  // a creeping wheel at rest
    EXPECT_EQ(std::abs(f.slip), 1.0);
    EXPECT_LT(std::abs(f.contact_slip), 1e-12);
  }
  // v_t through 0 with the wheel spinning forwards (a stall) and backwards.
  for (const Line& L : {Line{-3 * eps, 0.5, 6 * eps, 0.0}, Line{-3 * eps, -0.5, 6 * eps, 0.0}}) {
    const int n = 4000;
    double max_step = 0.0, max_slip_step = 0.0, prev = 0.0, prev_slip = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      const auto f = w.evaluate({0.02, 0.0, L.v0 + t * L.dv, L.w0 + t * L.dw});
      if (k > 0) {
        max_step = std::max(max_step, std::abs(f.contact_slip - prev));
        max_slip_step = std::max(max_slip_step, std::abs(f.slip - prev_slip));
      }
      prev = f.contact_slip;
      prev_slip = f.slip;
    }
    EXPECT_GT(max_slip_step, 1.0);  // the generalized slip jumps here
    EXPECT_LT(max_step, 0.01);      // the contact slip does not (C1 blends over >= n/6 samples)
  }
  // The dual-number derivative in the blend band against central differences.
  const WheelState s{0.02, 0.0, 4e-4, 2.5e-4 / r};
  for (int j = 0; j < 2; ++j) {
    WheelState ds;
    (j == 0 ? ds.v_t : ds.omega) = 1.0;
    WheelForces d;
    w.evaluate(s, ds, SoilTangent{}, d);
    const double h = 1e-9;
    WheelState sp = s, sm = s;
    (j == 0 ? sp.v_t : sp.omega) += h;
    (j == 0 ? sm.v_t : sm.omega) -= h;
    const double fd = (w.evaluate(sp).contact_slip - w.evaluate(sm).contact_slip) / (2.0 * h);
    EXPECT_NEAR(d.contact_slip, fd, 1e-5 * std::abs(fd)) << (j == 0 ? "d/dv_t" : "d/domega");
    EXPECT_GT(std::abs(fd), 1.0);
  }
}

}  // namespace regimes_test
