// SoilSampler (issue 17 item 2): the sample's mean and covariance converge to
// the fit's, the truncation is respected (and gives the analytic truncated
// normal mean), the Latin hypercube is stratified, the same seed gives the
// same samples, and fit.json + soil.toml on disk give the same sampler as the
// fit in memory.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "IdentifyTestSupport.hpp"
#include "TestTempDir.hpp"
#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/identify/FitReport.hpp"
#include "rover/identify/SoilSampler.hpp"

using namespace rover;
using namespace rover::ident;
using namespace rover::ident::testing;

namespace {

// A correlated two-parameter region like the Appendix A fit's (k_phi ~ 2e6
// +- 2.6e4, K ~ 0.0149 +- 1.6e-4, correlation -0.6), bounds far away.
SoilUncertainty samplerRegion() {
  SoilUncertainty u;
  u.source = "test region";
  u.nominal = soilFile("A.toml");
  u.parameters = {SoilParameter::k_phi, SoilParameter::K};
  u.mean = Eigen::Vector2d(1.97e6, 0.01487);
  const double s1 = 2.6e4, s2 = 1.6e-4, rho = -0.6;
  u.covariance.resize(2, 2);
  u.covariance << s1 * s1, rho * s1 * s2, rho * s1 * s2, s2 * s2;
  u.bounds = {defaultBounds(SoilParameter::k_phi), defaultBounds(SoilParameter::K)};
  u.nominal.k_phi = u.mean[0];
  u.nominal.K = u.mean[1];
  return u;
}

struct Moments {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};
Moments samplerMoments(const SoilSamples& s) {
  const auto p = s.values.front().size();
  Moments m{Eigen::VectorXd::Zero(p), Eigen::MatrixXd::Zero(p, p)};
  for (const auto& x : s.values) m.mean += x;
  m.mean /= static_cast<double>(s.values.size());
  for (const auto& x : s.values) m.cov += (x - m.mean) * (x - m.mean).transpose();
  m.cov /= static_cast<double>(s.values.size() - 1);
  return m;
}

// Largest entry of L^-1 (S - Sigma) L^-T and |L^-1 (m - mu)|: errors in units
// of the region's own standard deviations.
double whitenedCovarianceError(const SoilUncertainty& u, const Moments& m) {
  const Eigen::MatrixXd L = u.covariance.llt().matrixL();
  const Eigen::MatrixXd W = L.triangularView<Eigen::Lower>().solve(
      L.triangularView<Eigen::Lower>().solve(m.cov - u.covariance).transpose());
  return W.cwiseAbs().maxCoeff();
}
double whitenedMeanError(const SoilUncertainty& u, const Moments& m) {
  const Eigen::MatrixXd L = u.covariance.llt().matrixL();
  return L.triangularView<Eigen::Lower>().solve(m.mean - u.mean).norm();
}

}  // namespace

TEST(SoilSampler, MeanAndCovarianceConvergeToTheFits) {
  const SoilUncertainty u = samplerRegion();
  SamplerOptions o;
  o.seed = 7;
  double previous_cov = 1e300;
  for (std::size_t n : {64, 1024, 16384}) {
    o.samples = n;
    const SoilSamples s = sampleSoils(u, o);
    ASSERT_EQ(s.values.size(), n);
    EXPECT_EQ(s.batches, 1);  // bounds far away: one Latin hypercube, nothing rejected
    EXPECT_EQ(s.rejected, 0);
    const Moments m = samplerMoments(s);
    // LHS in the principal axes: the mean along each axis is within O(1/N)
    // (the stratum widths), far below the 1/sqrt(N) of independent draws.
    EXPECT_LT(whitenedMeanError(u, m), 3.0 / static_cast<double>(n)) << n;
    const double cov_err = whitenedCovarianceError(u, m);
    // Variances along the axes converge at ~1/N; the cross term like an
    // independent sample's correlation, ~1/sqrt(N): 4 of its standard errors.
    EXPECT_LT(cov_err, 4.0 / std::sqrt(static_cast<double>(n))) << n;
    EXPECT_LT(cov_err, previous_cov) << n;
    previous_cov = cov_err;
    // Each sample soil is the nominal one with the sampled values.
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(s.soils[k].k_phi, s.values[k][0]);
      EXPECT_EQ(s.soils[k].K, s.values[k][1]);
      EXPECT_EQ(s.soils[k].c, u.nominal.c);
      EXPECT_EQ(s.soils[k].phi, u.nominal.phi);
    }
  }
}

TEST(SoilSampler, LatinHypercubeHasOnePointPerStratumOnEveryAxis) {
  const std::size_t n = 50;
  const auto z = latinHypercubeNormal(n, 3, 11);
  for (int j = 0; j < 3; ++j) {
    std::vector<int> count(n, 0);
    for (const auto& x : z) {
      const double u = 0.5 * std::erfc(-x[j] / std::numbers::sqrt2);  // standard normal CDF
      ++count[std::min<std::size_t>(n - 1, static_cast<std::size_t>(u * n))];
    }
    for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(count[k], 1) << "axis " << j << " stratum " << k;
  }
}

TEST(SoilSampler, TruncationIsRespectedAndGivesTheTruncatedNormalMean) {
  SoilUncertainty u = samplerRegion();
  u.covariance(0, 1) = u.covariance(1, 0) = 0.0;  // independent axes: the K marginal is a plain normal
  SamplerOptions o;
  o.samples = 20000;
  o.seed = 3;
  const double mu = u.mean[1], sd = std::sqrt(u.covariance(1, 1));
  const double a = 0.5;  // truncate K below at mu + 0.5 sd
  o.bounds = {{SoilParameter::K, {mu + a * sd, 0.2}}};
  const SoilSamples s = sampleSoils(u, o);
  ASSERT_EQ(s.values.size(), o.samples);
  EXPECT_GT(s.batches, 1);
  EXPECT_GT(s.rejected, 0);
  double mean = 0.0;
  for (const auto& x : s.values) {
    EXPECT_GE(x[1], mu + a * sd);
    EXPECT_LE(x[1], 0.2);
    mean += x[1];
  }
  mean /= static_cast<double>(s.values.size());
  // E[X | X > mu + a sd] = mu + sd phi(a) / (1 - Phi(a)).
  const double pdf = std::exp(-0.5 * a * a) / std::sqrt(2.0 * std::numbers::pi);
  const double tail = 0.5 * std::erfc(a / std::numbers::sqrt2);
  const double expected = mu + sd * pdf / tail;
  // Rejection breaks the stratification: independent-sample error, sd' / sqrt(N) with sd' < sd.
  EXPECT_NEAR(mean, expected, 4.0 * sd / std::sqrt(static_cast<double>(o.samples)));
  // Acceptance ~ 1 - Phi(0.5) = 0.3085.
  const double accepted = static_cast<double>(o.samples) / (o.samples + s.rejected);
  EXPECT_NEAR(accepted, tail, 0.02);
}

TEST(SoilSampler, SameSeedSameSamplesOtherSeedOtherSamples) {
  const SoilUncertainty u = samplerRegion();
  SamplerOptions o;
  o.samples = 32;
  o.seed = 42;
  const SoilSamples a = sampleSoils(u, o), b = sampleSoils(u, o);
  o.seed = 43;
  const SoilSamples c = sampleSoils(u, o);
  int differ = 0;
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    EXPECT_EQ(a.values[k], b.values[k]);  // bit for bit
    differ += a.values[k] != c.values[k];
  }
  EXPECT_EQ(differ, 32);
}

TEST(SoilSampler, CovarianceScaleWidensTheRegion) {
  const SoilUncertainty u = samplerRegion();
  SamplerOptions o;
  o.samples = 4096;
  o.covariance_scale = 9.0;
  const Moments m = samplerMoments(sampleSoils(u, o));
  EXPECT_NEAR(std::sqrt(m.cov(0, 0)), 3.0 * std::sqrt(u.covariance(0, 0)), 0.05 * 3.0 * std::sqrt(u.covariance(0, 0)));
  EXPECT_NEAR(std::sqrt(m.cov(1, 1)), 3.0 * std::sqrt(u.covariance(1, 1)), 0.05 * 3.0 * std::sqrt(u.covariance(1, 1)));
}

TEST(SoilSampler, BadRegionsAndOptionsAreInputErrors) {
  SoilUncertainty u = samplerRegion();
  SamplerOptions o;
  o.samples = 0;
  EXPECT_THROW(sampleSoils(u, o), InputError);
  o.samples = 8;
  o.covariance_scale = -1.0;
  EXPECT_THROW(sampleSoils(u, o), InputError);
  o.covariance_scale = 1.0;
  SoilUncertainty bad = u;
  bad.covariance(0, 0) = -bad.covariance(0, 0);  // indefinite
  EXPECT_THROW(sampleSoils(bad, o), InputError);
  bad = u;
  bad.covariance(0, 1) *= 2.0;  // not symmetric
  EXPECT_THROW(sampleSoils(bad, o), InputError);
  o.bounds = {{SoilParameter::c, {0.0, 10.0}}};  // not a sampled parameter
  EXPECT_THROW(sampleSoils(u, o), InputError);
  o.bounds = {{SoilParameter::K, {0.5, 0.6}}};  // excludes the whole region
  EXPECT_THROW(sampleSoils(u, o), ComputationError);
}

// fit.json + soil.toml written by identify's own writer read back as the same
// region as the fit in memory; the sample files load as soils with the values.
TEST(SoilSampler, FitOnDiskGivesTheSameSamplerAsTheFitInMemory) {
  const terra::Soil truth = soilFile("A.toml");
  const ExperimentSet data = synthetic(truth, appendixDesign(), 2.0, 0.001, true, 5);
  FitOptions opt;
  opt.free = {SoilParameter::k_phi, SoilParameter::K};
  const FitResult fit = fitSoil(data, soilFile("B.toml"), opt);
  const SoilUncertainty mem = uncertaintyFromFit(fit);
  const rover::test::TestTempDir tmp("soil_sampler");
  const std::filesystem::path dir = tmp.path();
  writeFitOutputs(dir / "fit", fit, opt, data, {"synthetic", "B.toml"}, true);
  const SoilUncertainty disk = readSoilUncertainty(dir / "fit");
  ASSERT_EQ(disk.parameters, mem.parameters);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(disk.mean[i], mem.mean[i]);
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(disk.covariance(i, j), mem.covariance(i, j), 1e-15 * std::abs(mem.covariance(i, i)));
  }
  SamplerOptions o;
  o.samples = 5;
  const SoilSamples a = sampleSoils(mem, o), b = sampleSoils(disk, o);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR((a.values[k] - b.values[k]).norm(), 0.0, 1e-9 * a.values[k].norm());
  writeSampleSoils(dir / "soils", b, disk, o);
  const terra::Soil s2 = terra::loadSoil(dir / "soils" / "sample_0002.toml");
  EXPECT_EQ(s2.k_phi, b.values[2][0]);
  EXPECT_EQ(s2.K, b.values[2][1]);
  EXPECT_EQ(s2.phi, disk.nominal.phi);
  // A fit.json without the matrix (older format) is refused with the field named.
  std::filesystem::create_directories(dir / "old");
  std::filesystem::copy_file(dir / "fit" / "soil.toml", dir / "old" / "soil.toml");
  rover::writeFileAtomic(dir / "old" / "fit.json", R"({"covariance_matrix": null, "confounded": []})");
  try {
    readSoilUncertainty(dir / "old");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("covariance_matrix"), std::string::npos) << e.what();
  }
}
