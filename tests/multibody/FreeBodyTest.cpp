// A free rigid body: under gravity (exact parabola) and torque-free
// (conservation of energy and angular momentum, and the analytic precession
// of a symmetric top). Unconstrained formulation (B.13).
#include <gtest/gtest.h>

#include "Models.hpp"
#include "rover/multibody/PostProcessing.hpp"

using namespace rover::mbd;
using namespace rover::mbd::testing;

namespace {
FormulationOptions unconstrained() {
  FormulationOptions f;
  f.kind = Formulation::Unconstrained;
  return f;
}
IntegratorOptions integrator(Integrator kind, double h) {
  IntegratorOptions i;
  i.kind = kind;
  i.step = h;
  return i;
}
Vec3 comPosition(const State& s) { return s.q.head<3>(); }
Mat3 rotation(const State& s) {
  Quat q;
  q.coeffs() = s.q.segment<4>(3);
  return q.toRotationMatrix();
}
}  // namespace

// p(t) = p0 + v0 t + g t^2 / 2. The trapezoidal rule integrates a constant
// acceleration exactly; the forward Euler of Eq. (B.33) (position updated
// with v_(k+1)) overshoots by exactly g h t / 2.
TEST(FreeBody, FallsOnTheExactParabola) {
  const Vec3 g(0.0, 0.0, -9.81);
  const Vec3 p0(0.3, -0.2, 1.0), v0(1.0, 0.5, 4.0), w0(3.0, -2.0, 1.0);
  const double h = 1e-3, T = 1.0;
  for (Integrator kind : {Integrator::Trapezoidal, Integrator::ForwardEuler, Integrator::Newmark}) {
    SCOPED_TRACE(toString(kind));
    MultibodySystem sys;
    Body b;
    b.name = "brick";
    b.mass = 2.0;
    b.inertia_B = Vec3(0.02, 0.03, 0.04).asDiagonal();
    sys.addBody(b, p0, Mat3::Identity(), v0, w0);
    sys.addForce(std::make_unique<Gravity>(g));
    sys.finalize();
    Simulator sim(sys, unconstrained(), integrator(kind, h));
    State s = sys.initialState();
    sim.advance(s, T);
    ASSERT_NEAR(s.t, T, 1e-12);
    Vec3 exact = p0 + v0 * T + 0.5 * g * T * T;
    if (kind == Integrator::ForwardEuler) exact += 0.5 * g * h * T;
    EXPECT_LT((comPosition(s) - exact).norm(), 1e-10);
    EXPECT_LT((s.v.head<3>() - (v0 + g * T)).norm(), 1e-10);
  }
}

// Symmetric top, I = diag(I1, I1, I3): in the body frame omega precesses
// about the symmetry axis at Omega = (I3 - I1)/I1 omega3 (Euler's
// equations), while T and the world angular momentum stay constant.
TEST(FreeBody, TorqueFreeSymmetricTopPrecessesAtTheAnalyticRate) {
  const double I1 = 0.2, I3 = 0.5, w_perp = 1.0, w3 = 4.0;
  const double Omega = (I3 - I1) / I1 * w3;  // 6 rad/s
  MultibodySystem sys;
  Body b;
  b.name = "top";
  b.mass = 1.0;
  b.inertia_B = Vec3(I1, I1, I3).asDiagonal();
  const Mat3 R0 = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 w0_B(w_perp, 0.0, w3);
  sys.addBody(b, Vec3::Zero(), R0, Vec3::Zero(), R0 * w0_B);
  sys.finalize();
  const double h = 1e-3;
  Simulator sim(sys, unconstrained(), integrator(Integrator::Trapezoidal, h));
  State s = sys.initialState();
  const Vec3 L0 = R0 * (b.inertia_B * w0_B);
  const double T0 = 0.5 * w0_B.dot(b.inertia_B * w0_B);
  double max_angle_error = 0.0;
  while (s.t < 2.0 - 0.5 * h) {
    sim.step(s);
    const Vec3 wB = rotation(s).transpose() * s.v.segment<3>(3);
    const double angle = std::atan2(wB.y(), wB.x());
    max_angle_error = std::max(max_angle_error, std::abs(wrapAngle(angle - Omega * s.t)));
    EXPECT_NEAR(wB.z(), w3, 1e-9);  // omega3 is constant for a symmetric top
  }
  // Trapezoidal phase error over 12 rad of precession: O((|omega| h)^2 Omega t)
  // = (4.1e-3)^2 x 12 ~ 2e-4 (measured 1.6e-4); 1e-3 rad is the bound asserted.
  EXPECT_LT(max_angle_error, 1e-3);
  const Vec3 wW = s.v.segment<3>(3);
  const Mat3 R = rotation(s);
  const Vec3 L = R * b.inertia_B * R.transpose() * wW;
  EXPECT_LT((L - L0).norm() / L0.norm(), 1e-6);
  EXPECT_NEAR(mechanicalEnergy(sys, s) / T0, 1.0, 1e-6);
}

// Asymmetric body spinning near its intermediate axis (tumbling): no closed
// form, but energy and angular momentum are invariants; the trapezoidal rule
// with the exponential map keeps both to O((omega h)^2).
TEST(FreeBody, TorqueFreeTumblingConservesEnergyAndMomentum) {
  MultibodySystem sys;
  Body b;
  b.name = "tumbler";
  b.mass = 1.0;
  b.inertia_B = Vec3(0.1, 0.2, 0.3).asDiagonal();
  const Vec3 w0_B(0.05, 5.0, 0.05);
  sys.addBody(b, Vec3::Zero(), Mat3::Identity(), Vec3::Zero(), w0_B);
  sys.finalize();
  Simulator sim(sys, unconstrained(), integrator(Integrator::Trapezoidal, 1e-3));
  State s = sys.initialState();
  const Vec3 L0 = b.inertia_B * w0_B;
  const double E0 = mechanicalEnergy(sys, s);
  double max_dE = 0.0, max_dL = 0.0;
  while (s.t < 10.0 - 0.5e-3) {
    sim.step(s);
    const Mat3 R = rotation(s);
    const Vec3 L = R * b.inertia_B * R.transpose() * s.v.segment<3>(3);
    max_dL = std::max(max_dL, (L - L0).norm() / L0.norm());
    max_dE = std::max(max_dE, std::abs(mechanicalEnergy(sys, s) / E0 - 1.0));
  }
  // Both errors are O((|omega| h)^2) = 2.5e-5, the bound asserted (measured:
  // 2e-6 and 5e-6).
  EXPECT_LT(max_dE, 2.5e-5);
  EXPECT_LT(max_dL, 2.5e-5);
}
