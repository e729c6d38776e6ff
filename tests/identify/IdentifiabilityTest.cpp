#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "IdentifyTestSupport.hpp"

using namespace rover;
using namespace rover::ident;
using namespace rover::ident::testing;

TEST(Identifiability, ProportionalColumnsAreConfounded) {
  Eigen::MatrixXd J(5, 3);
  J << 1, 0.3, 2, 2, -1, 4, 3, 0.5, 6, -1, 2, -2, 0.5, 1, 1;  // column 2 = 2 * column 0
  const auto rep = analyzeIdentifiability(J);
  EXPECT_EQ(rep.rank, 2);
  EXPECT_EQ(rep.confounded, (std::vector<int>{0, 2}));
  EXPECT_LT(rep.singular_values[2], 1e-12);
}

TEST(Identifiability, ZeroColumnIsConfoundedAlone) {
  Eigen::MatrixXd J(4, 3);
  J << 1, 0, 2, 2, 0, -1, 3, 0, 0.5, -1, 0, 2;
  const auto rep = analyzeIdentifiability(J);
  EXPECT_EQ(rep.rank, 2);
  EXPECT_EQ(rep.confounded, (std::vector<int>{1}));
}

TEST(Identifiability, BadlyScaledButIndependentColumnsAreNot) {
  // Units differ by 1e8 between the columns: equilibration removes that.
  Eigen::MatrixXd J(4, 2);
  J << 1e-4, 3e4, 2e-4, -1e4, 0.5e-4, 2e4, -1e-4, 1e4;
  const auto rep = analyzeIdentifiability(J);
  EXPECT_EQ(rep.rank, 2);
  EXPECT_TRUE(rep.confounded.empty());
}

// k_c and k_phi freed with a single wheel width act only through k_c/b + k_phi
// (Eq. 3.11): the tool names them as confounded and prints no interval for
// them, while K keeps the interval of the identifiable two-parameter fit.
TEST(Identifiability, KcAndKphiWithOneWidthAreConfounded) {
  const terra::Soil truth = soilFile("tableA_1.toml");
  const ExperimentSet data = synthetic(truth, appendixDesign(), 2.0, 0.001, true, 5);
  FitOptions three;
  three.free = {SoilParameter::k_c, SoilParameter::k_phi, SoilParameter::K};
  const FitResult r3 = fitSoil(data, truth, three);
  EXPECT_EQ(r3.confounded, (std::vector<std::string>{"k_c", "k_phi"}));
  EXPECT_EQ(r3.rank, 2);
  EXPECT_FALSE(estimateOf(r3, SoilParameter::k_c).ci95.has_value());
  EXPECT_FALSE(estimateOf(r3, SoilParameter::k_phi).std_error.has_value());
  const auto& K3 = estimateOf(r3, SoilParameter::K);
  ASSERT_TRUE(K3.ci95.has_value());

  const FitResult r2 = fitSoil(data, truth);  // k_phi, K
  const auto& K2 = estimateOf(r2, SoilParameter::K);
  EXPECT_NEAR(K3.estimate, K2.estimate, 1e-6 * K2.estimate);
  EXPECT_NEAR(*K3.std_error, *K2.std_error, 1e-4 * *K2.std_error);
  // The fitted combination k_c/b + k_phi is what the data determine.
  const double b = 0.15;
  EXPECT_NEAR(r3.soil.pressureModulus(b), r2.soil.pressureModulus(b), 1e-5 * r2.soil.pressureModulus(b));
}

// With two wheel widths (0.12 m and 0.20 m) the split is identifiable.
TEST(Identifiability, TwoWidthsSeparateKcFromKphi) {
  terra::Soil truth = soilFile("table4_10_senatore_sandu.toml");  // k_c = 22131: a sizeable k_c/b
  auto design = appendixDesign(15, 0.12);
  for (const auto& t : appendixDesign(15, 0.2)) design.push_back(t);
  const ExperimentSet data = synthetic(truth, design, 0.0, 0.0, true, 1);
  FitOptions opt;
  opt.free = {SoilParameter::k_c, SoilParameter::k_phi, SoilParameter::K};
  terra::Soil prior = truth;
  prior.k_c = 5000.0;
  const FitResult r = fitSoil(data, prior, opt);
  EXPECT_TRUE(r.confounded.empty());
  EXPECT_EQ(r.rank, 3);
  EXPECT_NEAR(estimateOf(r, SoilParameter::k_c).estimate, truth.k_c, 0.01 * truth.k_c);
  EXPECT_NEAR(estimateOf(r, SoilParameter::k_phi).estimate, truth.k_phi, 0.01 * truth.k_phi);
}

// ceres::Covariance scaled by s^2 against an independent computation: the
// inverse of J^T J from the cost functions' exact Jacobians, by Eigen.
TEST(Identifiability, CeresCovarianceMatchesNormalEquations) {
  const terra::Soil truth = soilFile("B.toml");
  const ExperimentSet data = synthetic(truth, appendixDesign(), 2.0, 0.001, true, 3);
  FitOptions opt;
  opt.free = {SoilParameter::phi, SoilParameter::k_phi, SoilParameter::K};
  const FitResult r = fitSoil(data, truth, opt);
  ASSERT_TRUE(r.covariance_ok);

  const SoilParameterization param(truth, opt.free);
  const std::vector<double> x = param.scaled(r.soil);
  Eigen::MatrixXd J(r.residual_count, 3);
  double cost = 0.0;
  int row = 0;
  for (const auto& m : data.rows) {
    const MeasurementCost c(param, m, opt.sinkage_weight);
    double res[2], jac[6];
    const double* blocks[] = {x.data()};
    double* jacs[] = {jac};
    ASSERT_TRUE(c.Evaluate(blocks, res, jacs));
    for (int k = 0; k < c.num_residuals(); ++k, ++row) {
      cost += 0.5 * res[k] * res[k];
      for (int j = 0; j < 3; ++j) J(row, j) = jac[k * 3 + j] / param.scale(j);  // per SI unit
    }
  }
  ASSERT_EQ(row, r.residual_count);
  EXPECT_NEAR(cost, r.cost, 1e-9 * r.cost);
  const double s2 = 2.0 * cost / (r.residual_count - 3);
  const Eigen::MatrixXd C = s2 * (J.transpose() * J).ldlt().solve(Eigen::MatrixXd::Identity(3, 3));
  for (int j = 0; j < 3; ++j) {
    const auto& e = r.parameters[j];
    EXPECT_NEAR(*e.std_error, std::sqrt(C(j, j)), 1e-6 * std::sqrt(C(j, j))) << parameterName(e.parameter);
    // Interval: estimate +- t_{0.975, N-3} se.
    EXPECT_NEAR((*e.ci95)[1] - e.estimate, r.t975 * *e.std_error, 1e-12 * std::abs(e.estimate));
  }
  // The whole SI matrix (fit.json "covariance_matrix"), off-diagonal terms
  // included, against the same independent inverse; symmetric.
  ASSERT_EQ(r.covariance_si.rows(), 3);
  ASSERT_EQ(r.covariance_si.cols(), 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double scale = std::sqrt(C(i, i) * C(j, j));
      EXPECT_NEAR(r.covariance_si(i, j), C(i, j), 1e-6 * scale) << i << "," << j;
      EXPECT_EQ(r.covariance_si(i, j), r.covariance_si(j, i));
    }
}
