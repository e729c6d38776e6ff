#pragma once
/// \file SoilSampler.hpp
/// Soils drawn from the confidence region of an identification (issue 17,
/// item 2): the freed parameters p ~ N(estimate, covariance) of fitSoil's
/// linearization (SoilFit.hpp; fit.json "covariance_matrix"), truncated to
/// physical bounds, the fixed parameters (and stress-peak, multipass, c_z,
/// ...) those of the identified soil.
///
/// Design (documented choices; the issue asks for a seeded, deterministic
/// Latin hypercube in the principal axes):
///   - Sigma = V diag(lambda) V^T (Eigen's SelfAdjointEigenSolver; lambda < 0
///     from round-off is set to 0, a clearly negative one is an error). One
///     batch of N points: a Latin hypercube on [0, 1)^p (each axis cut into N
///     equal strata, one point per stratum, uniform inside it, strata
///     permuted independently per axis by Fisher-Yates), mapped through the
///     standard normal quantile (Boost.Math) to z, then p = mu + V
///     diag(sqrt(lambda)) z. Along each principal axis the N values are then
///     one per N-quantile of the normal: the sample mean and the variances
///     along the axes converge at O(1/N) instead of O(1/sqrt N) for the
///     additive part of a response (McKay, Beckman & Conover 1979).
///   - Truncation by rejection: points outside the bounds (or giving an
///     invalid soil, validateSoil) are dropped, and further batches (batch b
///     seeded by splitmix64(seed + b)) fill up to N, taken in order. Without
///     truncation (the usual case: the Appendix A intervals are 2-7 % wide)
///     the sample is exactly one Latin hypercube; with it the stratification
///     is only approximate, and `batches`/`rejected` say how much. Fewer than
///     1 in 1000 points accepted is a ComputationError (the bounds exclude
///     practically all of the region).
///   - Random numbers from SeededRandom (mt19937_64 raw output, portable):
///     the same seed gives the same samples with every standard library.
///   - `covariance_scale` multiplies Sigma (1: the fit's region; larger to
///     ask how far the conclusion survives a wider uncertainty).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rover/identify/SoilFit.hpp"
#include "rover/identify/SoilParameters.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::ident {

/// The identified soil and the distribution of its freed parameters (SI).
struct SoilUncertainty {
  terra::Soil nominal;                     ///< the identified soil (estimates in place)
  std::vector<SoilParameter> parameters;   ///< the freed parameters, order of mean/covariance
  Eigen::VectorXd mean;                    ///< estimates [SI]
  Eigen::MatrixXd covariance;              ///< [SI], symmetric positive semi-definite
  std::vector<ParameterBounds> bounds;     ///< truncation box [SI], one per parameter
  std::string source;                      ///< for messages and records
};

/// From a fit in memory: mean = estimates, covariance = covariance_si,
/// bounds = the fit's bounds. InputError when the covariance is missing or a
/// parameter is confounded (no confidence region to sample).
SoilUncertainty uncertaintyFromFit(const FitResult& fit);

/// From identify_soil's output: `path` is fit.json or its directory; the
/// identified soil is soil.toml beside it. InputError (file, field) when a
/// file is missing or malformed, the covariance matrix is null (older fit.json
/// or no covariance), or a parameter is confounded.
SoilUncertainty readSoilUncertainty(const std::filesystem::path& path);

struct SamplerOptions {
  std::size_t samples = 64;       ///< N, in [1, 1e6]
  std::uint64_t seed = 1;
  double covariance_scale = 1.0;  ///< > 0
  /// Replaces the truncation box of the named parameters (must be inside the
  /// physical admissibility of validateBounds).
  std::vector<std::pair<SoilParameter, ParameterBounds>> bounds;
};

struct SoilSamples {
  std::vector<SoilParameter> parameters;
  std::vector<Eigen::VectorXd> values;  ///< N points [SI]
  std::vector<terra::Soil> soils;       ///< the nominal soil with each point's values
  int batches = 0;                      ///< Latin-hypercube batches drawn
  int rejected = 0;                     ///< points dropped by the truncation
};

/// N soils from the region (see the file comment). InputError for bad
/// options or a covariance that is not symmetric positive semi-definite;
/// ComputationError when the truncation accepts almost nothing.
SoilSamples sampleSoils(const SoilUncertainty& u, const SamplerOptions& options);

/// One Latin-hypercube batch of standard normal points in p dimensions (n
/// points), as sampleSoils uses it: exposed for tests of the stratification.
std::vector<Eigen::VectorXd> latinHypercubeNormal(std::size_t n, int p, std::uint64_t seed);

/// Writes soils[k] to dir/sample_<k>.toml (k zero-padded to 4 digits), each
/// atomically, with a comment naming the source, seed and values.
void writeSampleSoils(const std::filesystem::path& dir, const SoilSamples& s, const SoilUncertainty& u,
                      const SamplerOptions& options);

}  // namespace rover::ident
