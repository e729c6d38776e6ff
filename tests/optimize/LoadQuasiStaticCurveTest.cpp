// The model-based objective source: F_D(W) by the quasi-static solver, its
// exact first and second derivatives by the implicit function theorem through
// the second-order dual number, checked against finite differences and
// against the first-order dual number of the engine (an independent path).
#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/optimize/loads/SecondOrderDual.hpp"
#include "rover/terramechanics/Dual.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/SoilFile.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace load_quasi_static_curve_test {

using namespace rover;
using namespace rover::opt;

namespace {
terra::Soil soil(const std::string& name) {
  return terra::loadSoil(std::string(ROVER_SOURCE_DIR) + "/data/soils/" + name + ".toml");
}
const terra::Wheel kRcpWheel{0.175, 0.15, 0.0};
}  // namespace

// Dual2 arithmetic against closed forms: f(x) = exp(sin x) / sqrt(x) + acos(x/2) log(x).
TEST(LoadSecondOrderDual, MatchesClosedFormDerivatives) {
  const double x0 = 0.7;
  const Dual2 x = Dual2::variable(x0);
  const Dual2 f = exp(sin(x)) / sqrt(x) + acos(x / Dual2(2.0)) * log(x) - x * x * cos(x);
  auto F = [](double t) { return std::exp(std::sin(t)) / std::sqrt(t) + std::acos(t / 2) * std::log(t) - t * t * std::cos(t); };
  EXPECT_NEAR(f.v, F(x0), 1e-15);
  // Central differences with h = 1e-4: errors ~h^2 f''' ~ 1e-8.
  const double h = 1e-4;
  EXPECT_NEAR(f.d, (F(x0 + h) - F(x0 - h)) / (2 * h), 1e-7);
  EXPECT_NEAR(f.dd, (F(x0 + h) - 2 * F(x0) + F(x0 - h)) / (h * h), 1e-5);
}

// First derivatives of the patch through Dual2 equal the engine's own
// first-order dual number (rover::terra::Dual) to round-off, for F_n and F_D.
TEST(LoadQuasiStaticCurve, SinkageDerivativesAgreeWithTheEngineDualNumber) {
  for (const char* name : {"A", "B"}) {
    const terra::WongReeceWheel w(kRcpWheel, soil(name));
    for (double slip : {0.2, 0.5, 0.6, 0.9})
      for (double z : {0.005, 0.02, 0.06}) {
        const SinkageDerivatives s = sinkageDerivatives(w, z, slip);
        double Fn = 0.0, dFn = 0.0;
        terra::normalForceAndDerivative(w, z, slip, Fn, dFn);
        EXPECT_NEAR(s.normal, Fn, 1e-12 * Fn);
        EXPECT_NEAR(s.normal_dz, dFn, 1e-12 * std::abs(dFn));
        const auto& p = w.params();
        const terra::SoilParamsT<terra::Dual> dp{p.n, p.c, p.tan_phi, p.k_c, p.k_phi, p.K, p.a0, p.a1};
        const auto f = terra::patchForces<terra::Dual>(dp, terra::Dual(0.175), terra::Dual(0.15), terra::Dual(z, 1.0),
                                                        terra::Dual(slip), w.options().stress);
        EXPECT_NEAR(s.drawbar_pull, f.traction.v - f.resistance.v, 1e-12 * (1 + std::abs(s.drawbar_pull)));
        EXPECT_NEAR(s.drawbar_pull_dz, f.traction.d - f.resistance.d, 1e-10 * (1 + std::abs(s.drawbar_pull_dz)));
        // The value is the wheel model's F_D.
        EXPECT_NEAR(s.drawbar_pull, w.evaluateAtSlip(z, slip).drawbar_pull, 1e-10);
      }
  }
}

// dF_D/dW and d2F_D/dW2 against central differences of the solved curve,
// for passes 1-3 of both thesis cases.
TEST(LoadQuasiStaticCurve, ImplicitDerivativesMatchFiniteDifferences) {
  struct Case {
    const char* soil;
    double slip;
  };
  for (const Case& c : {Case{"B", 0.5}, Case{"A", 0.6}})
    for (int pass = 1; pass <= 3; ++pass) {
      const QuasiStaticCurve curve(passWheel(kRcpWheel, soil(c.soil), pass, c.slip), c.slip);
      for (double W : {80.0, 240.0, 550.0}) {
        const CurveValue v = curve.evaluate(W);
        // Central differences, Richardson-extrapolated (error O(h^4)).
        auto d1 = [&](auto f, double h) {
          auto c = [&](double s) { return (f(W + s) - f(W - s)) / (2 * s); };
          return (4 * c(h / 2) - c(h)) / 3;
        };
        auto d2 = [&](auto f, double h) {
          auto c = [&](double s) { return (f(W + s) - 2 * f(W) + f(W - s)) / (s * s); };
          return (4 * c(h / 2) - c(h)) / 3;
        };
        auto fd = [&](double x) { return curve.evaluate(x).drawbar_pull; };
        auto slope = [&](double x) { return curve.evaluate(x).slope; };
        const double h = 0.02 * W;
        EXPECT_NEAR(v.slope, d1(fd, h), 1e-7 + 1e-6 * std::abs(v.slope)) << c.soil << " pass " << pass << " W " << W;
        EXPECT_NEAR(v.curvature, d1(slope, h), 1e-6 * std::abs(v.curvature)) << c.soil << " pass " << pass << " W " << W;
        EXPECT_NEAR(v.curvature, d2(fd, h), 1e-4 * std::abs(v.curvature)) << c.soil << " pass " << pass << " W " << W;
        // The curve's value is the test bed's steady state.
        EXPECT_DOUBLE_EQ(v.drawbar_pull,
                         terra::solveQuasiStatic(curve.wheel(), W, c.slip, {1e-12, 60}).forces.drawbar_pull);
      }
    }
}

// Pass k sees the untouched soil compacted k - 1 times (Eqs. 4.8-4.10): more
// drawbar pull at the same load on every later pass (Fig. 4.48a).
TEST(LoadQuasiStaticCurve, LaterPassesDevelopMoreDrawbarPull) {
  const terra::Soil b = soil("B");
  EXPECT_EQ(passWheel(kRcpWheel, b, 1, 0.5).soil().c, b.c);
  const double f = terra::multipassFactor(b.multipass, 1, 0.5);
  EXPECT_NEAR(passWheel(kRcpWheel, b, 2, 0.5).soil().c, f * b.c, 1e-12);
  for (double W : {100.0, 300.0, 550.0}) {
    double previous = -1e9;
    for (int pass = 1; pass <= 3; ++pass) {
      const double fd = QuasiStaticCurve(passWheel(kRcpWheel, b, pass, 0.5), 0.5).evaluate(W).drawbar_pull;
      EXPECT_GT(fd, previous) << "pass " << pass << " W " << W;
      previous = fd;
    }
  }
  EXPECT_THROW(passWheel(kRcpWheel, b, 0, 0.5), InputError);
}

TEST(LoadQuasiStaticCurve, DomainIsBoundedByTheSoilCapacity) {
  const terra::WongReeceWheel w(kRcpWheel, soil("B"));
  const QuasiStaticCurve curve(w, 0.5);
  EXPECT_NEAR(curve.capacity(), terra::loadCapacity(w, 0.5), 1e-9);
  EXPECT_LT(curve.maxLoad(), curve.capacity());
  EXPECT_EQ(curve.minLoad(), 1.0);
  EXPECT_THROW(curve.evaluate(0.5), InputError);
  EXPECT_THROW(curve.evaluate(curve.capacity() * 1.01), InputError);
  EXPECT_THROW(QuasiStaticCurve(w, 1.5), InputError);
  EXPECT_THROW(QuasiStaticCurve(w, 0.5, 0.0), InputError);
}

}  // namespace load_quasi_static_curve_test
