#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <iostream>
#include <vector>

#include "IdentifyTestSupport.hpp"
#include "rover/identify/MeasurementModel.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"

using namespace rover;
using namespace rover::ident;

namespace {
// The full double pipeline, independent of MeasurementCost: multipass soil,
// quasi-static solve to a much tighter tolerance than the default, forces at
// the solved sinkage.
std::vector<double> pipelineResiduals(const SoilParameterization& param, const std::vector<double>& x,
                                      const Measurement& m, double lambda) {
  const terra::Soil seen = terra::multipassSoil(param.soilAt(x.data()), m.pass - 1, m.slip);
  const terra::WongReeceWheel wheel(terra::Wheel{m.radius, m.width, 0.0}, seen);
  terra::QuasiStaticOptions opt;
  opt.load_tolerance = 1e-13;  // 1000x tighter than the default, still above rounding
  const auto qs = terra::solveQuasiStatic(wheel, m.normal_load, m.slip, opt);
  std::vector<double> r = {std::sqrt(m.weight) * (qs.forces.drawbar_pull - m.drawbar_pull)};
  if (m.sinkage) r.push_back(std::sqrt(m.weight) * lambda * (qs.sinkage - *m.sinkage));
  return r;
}

terra::Soil generalSoil(double n) {
  terra::Soil s;
  s.name = "derivative test";
  s.n = n;
  s.c = 500.0;
  s.phi = terra::degToRad(30.0);
  s.k_c = 5000.0;
  s.k_phi = 1.2e6;
  s.K = 0.012;
  return s;
}

std::vector<Measurement> rows() {
  std::vector<Measurement> out;
  auto add = [&](double slip, double load, double width, int pass, bool sinkage, double weight) {
    Measurement m;
    m.slip = slip;
    m.normal_load = load;
    m.drawbar_pull = 12.0;
    m.radius = 0.175;
    m.width = width;
    m.pass = pass;
    m.weight = weight;
    if (sinkage) m.sinkage = 0.02;
    out.push_back(m);
  };
  add(0.3, 200.0, 0.15, 1, true, 1.0);     // driving, with sinkage
  add(0.05, 120.0, 0.15, 1, false, 1.0);   // near free rolling
  add(0.85, 300.0, 0.12, 1, true, 2.0);    // high slip, weighted
  add(-0.4, 250.0, 0.15, 1, true, 1.0);    // braking: shear mobilized backwards
  add(0.5, 180.0, 0.15, 3, true, 1.0);     // third pass: multipass soil
  return out;
}
}  // namespace

// Exact Jacobian (one Newton step in Jets through the implicit sinkage)
// against central differences of the full double pipeline, for all six
// parameters freed, n = 1 (pow short-cut) and n = 0.8 (general pow).
TEST(MeasurementDerivatives, MatchCentralDifferencesOfThePipeline) {
  const std::vector<SoilParameter> all(kAllSoilParameters.begin(), kAllSoilParameters.end());
  const double lambda = 2000.0;
  double worst = 0.0;  // largest |exact - central| / (|central| + 1e-8 max|J|) seen
  for (double n : {1.0, 0.8}) {
    const SoilParameterization param(generalSoil(n), all);
    // A point away from the prior, so that x != 1 everywhere.
    const std::vector<double> x = {0.97, 1.1, 0.95, 1.2, 0.9, 1.05};
    for (const Measurement& m : rows()) {
      const MeasurementCost cost(param, m, lambda);
      const int R = cost.num_residuals();
      ASSERT_EQ(R, m.sinkage ? 2 : 1);
      std::vector<double> r(R), J(R * 6);
      const double* blocks[] = {x.data()};
      double* jacs[] = {J.data()};
      ASSERT_TRUE(cost.Evaluate(blocks, r.data(), jacs));

      // Residual values agree with the pipeline (one extra Newton step apart).
      const auto r_ref = pipelineResiduals(param, x, m, lambda);
      for (int k = 0; k < R; ++k) EXPECT_NEAR(r[k], r_ref[k], 1e-8 * (1.0 + std::abs(r_ref[k])));

      // And the value without Jacobians is the same as with them.
      std::vector<double> r_plain(R);
      ASSERT_TRUE(cost.Evaluate(blocks, r_plain.data(), nullptr));
      for (int k = 0; k < R; ++k) EXPECT_NEAR(r_plain[k], r[k], 1e-12 * (1.0 + std::abs(r[k])));

      double scale = 0.0;
      for (double v : J) scale = std::max(scale, std::abs(v));
      for (int j = 0; j < 6; ++j) {
        // Fourth-order central differences: truncation ~h^4, rounding ~1e-13 F / h.
        const double h = 1e-3;
        auto at = [&](double step) {
          auto xs = x;
          xs[j] += step;
          return pipelineResiduals(param, xs, m, lambda);
        };
        const auto rm2 = at(-2 * h), rm1 = at(-h), rp1 = at(h), rp2 = at(2 * h);
        for (int k = 0; k < R; ++k) {
          const double fd = (rm2[k] - 8.0 * rm1[k] + 8.0 * rp1[k] - rp2[k]) / (12.0 * h);
          const double ad = J[k * 6 + j];
          worst = std::max(worst, std::abs(ad - fd) / (std::abs(fd) + 1e-8 * scale));
          EXPECT_NEAR(ad, fd, 1e-7 * std::abs(fd) + 1e-8 * scale)
              << "n=" << n << " slip=" << m.slip << " pass=" << m.pass << " residual " << k << " d/d "
              << parameterName(all[j]);
        }
      }
    }
  }
  std::cout << "[ info     ] worst relative difference exact vs central differences: " << worst << "\n";
}

// The sinkage derivative is the implicit-function one: dz/dk_phi = -(dF_n/dk_phi)/(dF_n/dz).
// With n = 1, no shear (phi = c = 0) and the literal stress model, F_n depends on
// k = k_c/b + k_phi only as F_n = k g(z), so dz/dk = -F_n / (k dF_n/dz): a check
// that does not use finite differences at all.
TEST(MeasurementDerivatives, SinkageDerivativeIsTheImplicitFunctionOne) {
  terra::Soil s = generalSoil(1.0);
  s.c = 0.0;
  s.phi = 0.0;
  const SoilParameterization param(s, {SoilParameter::k_phi});
  Measurement m;
  m.slip = 0.4;
  m.normal_load = 220.0;
  m.radius = 0.175;
  m.width = 0.15;
  m.sinkage = 0.01;
  const double lambda = 1.0;
  const MeasurementCost cost(param, m, lambda, terra::StressModel::Literal);
  const std::vector<double> x = {1.3};
  std::vector<double> r(2), J(2);
  const double* blocks[] = {x.data()};
  double* jacs[] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(blocks, r.data(), jacs));

  terra::WheelModelOptions opt;
  opt.stress = terra::StressModel::Literal;
  const terra::Soil soil = param.soilAt(x.data());
  const terra::WongReeceWheel wheel(terra::Wheel{m.radius, m.width, 0.0}, soil, opt);
  const auto qs = terra::solveQuasiStatic(wheel, m.normal_load, m.slip);
  double Fn = 0.0, dFn_dz = 0.0;
  terra::normalForceAndDerivative(wheel, qs.sinkage, m.slip, Fn, dFn_dz);
  const double k = soil.pressureModulus(m.width);
  const double dz_dkphi = -Fn / (k * dFn_dz);
  // d residual / d x = lambda * dz/dk_phi * scale(k_phi).
  EXPECT_NEAR(J[1], lambda * dz_dkphi * param.scale(0), 1e-9 * std::abs(J[1]));
}

// A trial point at which the soil cannot carry the load makes Evaluate return
// false (Ceres then shortens the step) instead of throwing.
TEST(MeasurementDerivatives, InfeasiblePointIsRejected) {
  const SoilParameterization param(generalSoil(1.0), {SoilParameter::k_phi, SoilParameter::K});
  Measurement m;
  m.slip = 0.3;
  m.normal_load = 300.0;
  m.radius = 0.175;
  m.width = 0.15;
  const MeasurementCost cost(param, m, 0.0);
  const std::vector<double> x = {1e-4, 1.0};  // k_phi = 120 N/m^2: sinks past the radius
  double r = 0.0, J[2];
  const double* blocks[] = {x.data()};
  double* jacs[] = {J};
  EXPECT_FALSE(cost.Evaluate(blocks, &r, jacs));
  EXPECT_FALSE(cost.Evaluate(blocks, &r, nullptr));
}
