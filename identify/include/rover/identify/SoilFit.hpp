#pragma once
/// \file SoilFit.hpp
/// Soil identification from drawbar-pull (and sinkage) measurements by
/// nonlinear least squares in Ceres (thesis Appendix A, done properly).
///
/// Problem. Minimize 1/2 sum_rows rho(|r_row|^2) over the freed parameters,
/// with the residuals of MeasurementModel.hpp, the other parameters fixed at the
/// prior soil (Appendix A's choice: free k_phi and K; n = 1, c and k_c from
/// prior work, phi from the angle of repose), bounds on every freed parameter
/// (SoilParameters.hpp), the scaling x = p / s, and rho the identity or a
/// Huber / Cauchy loss of scale a [N] applied to the row's residual norm.
/// Solver: Levenberg-Marquardt, dense QR, exact Jacobians.
///
/// Multi-start. Start 0 is the prior (clamped into the bounds); starts 1..N-1
/// are drawn from SeededRandom(seed): log-uniform within the bounds when
/// lower > 0 and upper / lower >= 10, uniform otherwise. A drawn start at which
/// the soil cannot carry every load is redrawn (up to 100 times). The best
/// usable solution (lowest cost) is reported; every other start is classified
/// as "same minimum" when its cost is within 1e-6 relative of the best and each
/// parameter within max(1e-3 relative, 0.1 standard errors), else as another
/// minimum.
///
/// Uncertainty. At the best point: identifiability from the SVD of the
/// equilibrated Jacobian (Identifiability.hpp); the covariance of the scaled
/// parameters from ceres::Covariance (DENSE_SVD, the near-null directions
/// dropped, loss function applied), multiplied by s^2 = 2 cost / (N - rank)
/// because Ceres assumes unit-variance residuals; standard errors and 95 %
/// intervals estimate +- t_{0.975, N - rank} std_error (Student t, StudentT.hpp).
/// Confounded parameters get no standard error and no interval. A parameter
/// cannot leave its bounds, but the linearized interval ignores them: on
/// drawbar-pull-only data a poorly determined parameter's interval can run
/// below its own lower bound (even below zero). Such an interval is
/// truncated at the bound and flagged (ci95_truncated; the symmetric
/// interval stays in ci95_linearized). A truncated interval is a warning that
/// the parameter is poorly determined and its true confidence region is not
/// the linearized one; a profile-likelihood interval would be the next step.
/// Estimates at a bound are flagged too (at_bound).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rover/identify/Experiment.hpp"
#include "rover/identify/Identifiability.hpp"
#include "rover/identify/MeasurementModel.hpp"
#include "rover/identify/SoilParameters.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::ident {

enum class LossKind { None, Huber, Cauchy };

struct RobustLoss {
  LossKind kind = LossKind::None;
  double scale = 0.0;  ///< a [N]: residuals beyond ~a are down-weighted
};

/// Parses "huber:SCALE", "cauchy:SCALE" (SCALE > 0, newtons) or "none".
/// Throws InputError naming `what`.
RobustLoss parseLoss(std::string_view text, std::string_view what);
/// "none", "huber", "cauchy".
const char* toString(LossKind kind);

/// Largest number of starting points (FitOptions::starts, --starts): each
/// start costs a few ms on 15 points, so 10,000 starts take tens of seconds;
/// beyond that the outcome table itself would be the problem.
inline constexpr int kMaxStarts = 10000;

struct FitOptions {
  /// Freed parameters (Appendix A: k_phi and K).
  std::vector<SoilParameter> free = {SoilParameter::k_phi, SoilParameter::K};
  /// Bounds replacing defaultBounds() for some parameters.
  std::vector<std::pair<SoilParameter, ParameterBounds>> bounds;
  RobustLoss loss;
  /// lambda of MeasurementModel.hpp [N/m]: 1 mm of sinkage error weighs as
  /// much as lambda * 1e-3 N of drawbar-pull error. 0 ignores sinkage data.
  double sinkage_weight = 2000.0;
  int starts = 1;             ///< number of starting points, in [1, kMaxStarts]
  std::uint64_t seed = 1;     ///< seed of the random starts
  int max_iterations = 200;   ///< per start
  int threads = 1;            ///< Ceres residual-evaluation threads
  double rank_tolerance = 1e-7;  ///< see Identifiability.hpp
  terra::StressModel model = terra::StressModel::WongReece;
};

/// One freed parameter at the optimum (SI units).
struct ParameterEstimate {
  SoilParameter parameter{};
  double prior = 0.0;
  double estimate = 0.0;
  std::optional<double> std_error;           ///< absent when confounded or no covariance
  /// estimate -+ t std_error, cut to the bounds (see the file comment)
  std::optional<std::array<double, 2>> ci95;
  /// estimate -+ t std_error, as the linearization gives it (may cross a bound)
  std::optional<std::array<double, 2>> ci95_linearized;
  bool ci95_truncated = false;  ///< ci95 differs from ci95_linearized
  ParameterBounds bounds;
  bool at_bound = false;
  bool confounded = false;
};

/// What one start did.
struct StartOutcome {
  std::vector<double> start;     ///< SI values of the freed parameters
  std::vector<double> estimate;  ///< SI values at the end (empty if not usable)
  double cost = 0.0;
  int iterations = 0;
  std::string termination;  ///< Ceres termination type, e.g. "CONVERGENCE"
  bool usable = false;
  bool same_as_best = false;
  bool same_cost = false;  ///< cost equal to the best's (within 1e-6 relative), parameters maybe not
  std::string note;  ///< why a start was not usable
};

struct FitResult {
  terra::Soil soil;  ///< the prior with the estimates
  std::vector<ParameterEstimate> parameters;  ///< in the order of FitOptions::free
  std::vector<std::string> confounded;        ///< names of confounded parameters
  IdentifiabilityReport identifiability;
  bool covariance_ok = false;  ///< ceres::Covariance succeeded
  /// Covariance of the freed parameters in SI (order of FitOptions::free):
  /// s^2 S C S with C the scaled parameters' ceres::Covariance and S the
  /// scales, so its diagonal is std_error^2. Empty (0 x 0) when the
  /// covariance could not be computed; rows and columns of confounded
  /// parameters are the pseudo-inverse's (not a confidence statement).
  Eigen::MatrixXd covariance_si;

  int measurement_count = 0;
  int residual_count = 0;      ///< N: rows plus sinkage residuals
  int rank = 0;
  int degrees_of_freedom = 0;  ///< N - rank
  double cost = 0.0;           ///< final Ceres cost, 1/2 sum rho(r^2) [N^2]
  double residual_std_error = 0.0;  ///< s = sqrt(2 cost / (N - rank)) [N]
  double t975 = 0.0;           ///< t_{0.975, N - rank}

  double rmse_dbp = 0.0;       ///< sqrt(mean (F_D,model - F_D)^2), unweighted [N]
  double r2_dbp = 0.0;         ///< 1 - SS_res / SS_tot of the drawbar pull (NaN when SS_tot = 0)
  std::optional<double> rmse_sinkage;  ///< [m], when sinkage was measured
  std::vector<Prediction> predictions; ///< per row, at the estimate

  int iterations = 0;          ///< of the best start
  std::string termination;     ///< of the best start
  std::vector<StartOutcome> starts;
  int best_start = 0;
  int starts_at_best = 0;      ///< starts (including the best) that reached its minimum
  double run_time_s = 0.0;     ///< wall time of fitSoil (all starts and the covariance)
};

/// Identifies the freed parameters. Throws InputError for bad options or data
/// (starts outside [1, kMaxStarts], a sinkage weight that is not finite or is
/// negative, a prior with k_c/b + k_phi <= 0 at a row's wheel width, no freed
/// parameter, bounds, a bound on a parameter that is not freed, fewer
/// residuals than freed parameters plus one, a pass whose multipass factor
/// makes K <= 0), ComputationError when no start produces a usable solution.
/// Cost: per start about 2 (iterations + 1) evaluations of every row (one
/// quasi-static solve each, ~10-15 us with the Jacobian on this machine class),
/// plus 4 more at the best point (Jacobian, covariance, predictions); a
/// 15-point fit takes a few ms, a 1,000-point fit a few tenths of a second
/// per start (bench/identify_bench.cpp).
FitResult fitSoil(const ExperimentSet& data, const terra::Soil& prior, const FitOptions& options = {});

}  // namespace rover::ident
