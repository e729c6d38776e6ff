#include <gtest/gtest.h>

#include <cmath>

#include "rover/terramechanics/WongReeceWheel.hpp"

using namespace rover::terra;

namespace {
Soil frictionlessSoil(double n) {
  Soil s;
  s.name = "closed-form";
  s.n = n;
  s.c = 0.0;
  s.phi = 0.0;  // tau = c + sigma tan(phi) = 0
  s.k_c = 1400.0;
  s.k_phi = 820e3;
  s.K = 0.015;
  return s;
}
}  // namespace

// Without the rear region and with tau = 0, substituting u = r(cos theta - cos theta_1)
// in Eq. (3.7) gives R_c = b (k_c/b + k_phi) z^(n+1) / (n+1).
TEST(ClosedForm, CompactionResistanceLiteralModel) {
  const Wheel wheel{0.175, 0.15, 0.0};
  WheelModelOptions opt;
  opt.stress = StressModel::Literal;
  for (double n : {0.5, 0.7, 1.0, 1.3, 1.5}) {
    const Soil soil = frictionlessSoil(n);
    const WongReeceWheel w(wheel, soil, opt);
    for (double z : {1e-4, 3e-3, 0.02, 0.08}) {
      const double expected = wheel.width * soil.pressureModulus(wheel.width) * std::pow(z, n + 1) / (n + 1);
      const auto f = w.evaluateAtSlip(z, 0.3);
      EXPECT_NEAR(f.resistance, expected, 1e-6 * expected) << "n=" << n << " z=" << z;
      EXPECT_EQ(f.traction, 0.0);
      EXPECT_EQ(f.resisting_torque, 0.0);
    }
  }
}
