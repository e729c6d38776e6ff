#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/terramechanics/NormalForceDispersion.hpp"
#include "rover/terramechanics/PolynomialFit.hpp"

using namespace rover::terra;

// A polynomial is recovered exactly from its own samples, even far from the origin
// (the fit works in scaled coordinates).
TEST(PolynomialFit, RecoversAnExactPolynomial) {
  const std::vector<double> c = {1.73338, 0.21549, -0.00025};  // thesis, soil B pass 1
  std::vector<double> x, y;
  for (double f = 50; f <= 600; f += 50) {
    x.push_back(f);
    y.push_back(evaluatePolynomial(c, f));
  }
  const auto fit = fitPolynomial(x, y, 2);
  ASSERT_EQ(fit.coefficients.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit.coefficients[k], c[k], 1e-10 * (1 + std::abs(c[k])));
  EXPECT_LT(fit.rms_residual, 1e-10);
  EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(fit.derivative(300), 0.21549 - 2 * 0.00025 * 300, 1e-12);
  EXPECT_NEAR(fit.secondDerivative(300), -0.0005, 1e-12);
}

// Least squares of a line through points symmetric about it: the residual is the offset.
TEST(PolynomialFit, LeastSquaresResidual) {
  const std::vector<double> x = {0, 0, 1, 1, 2, 2};
  const std::vector<double> y = {1, -1, 3, 1, 5, 3};  // 2x +- 1
  const auto fit = fitPolynomial(x, y, 1);
  EXPECT_NEAR(fit.coefficients[0], 0.0, 1e-12);
  EXPECT_NEAR(fit.coefficients[1], 2.0, 1e-12);
  EXPECT_NEAR(fit.rms_residual, 1.0, 1e-12);
  EXPECT_NEAR(fit.max_residual, 1.0, 1e-12);
}

TEST(PolynomialFit, TooFewSamplesIsAnError) {
  EXPECT_THROW(fitPolynomial({1, 2}, {1, 2}, 2), rover::InputError);
  EXPECT_THROW(fitPolynomial({1, 2, 3}, {1, 2}, 1), rover::InputError);
}

// Eq. (4.2): population standard deviation, and the sample form. The thesis's
// NFDs of the optimum distributions (43.7 N for Table 4.12, 66.6 N for Table
// 4.13) are the sample form over the six wheels of the RCP (each side carries
// F_n1, F_n2, F_n3); the population form over the six gives 39.9 N and 60.8 N.
TEST(NormalForceDispersion, PopulationAndSampleForms) {
  EXPECT_DOUBLE_EQ(normalForceDispersion({100, 100, 100}), 0.0);
  EXPECT_NEAR(normalForceDispersion({1, 3}), 1.0, 1e-15);
  EXPECT_NEAR(normalForceDispersion({1, 3}, DispersionForm::Sample), std::sqrt(2.0), 1e-15);
  EXPECT_EQ(normalForceDispersion({}), 0.0);
  EXPECT_EQ(normalForceDispersion({5.0}, DispersionForm::Sample), 0.0);
  const std::vector<double> t412 = {181.5, 259.1, 271.8, 181.5, 259.1, 271.8};
  const std::vector<double> t413 = {152.2, 270.5, 289.7, 152.2, 270.5, 289.7};
  EXPECT_NEAR(normalForceDispersion(t412, DispersionForm::Sample), 43.7, 0.05);
  EXPECT_NEAR(normalForceDispersion(t413, DispersionForm::Sample), 66.6, 0.05);
  EXPECT_NEAR(normalForceDispersion(t412), 39.9, 0.05);
  EXPECT_NEAR(normalForceDispersion(t413), 60.8, 0.05);
}
