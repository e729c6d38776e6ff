#include "rover/identify/SoilFit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/identify/SeededRandom.hpp"
#include "rover/identify/StudentT.hpp"
#include "rover/terramechanics/Multipass.hpp"

namespace rover::ident {

RobustLoss parseLoss(std::string_view text, std::string_view what) {
  if (text == "none") return {};
  const std::size_t colon = text.find(':');
  const std::string_view kind = text.substr(0, colon);
  RobustLoss loss;
  if (kind == "huber") loss.kind = LossKind::Huber;
  else if (kind == "cauchy") loss.kind = LossKind::Cauchy;
  else throw InputError(std::string(what) + ": expected huber:SCALE, cauchy:SCALE or none, got '" + std::string(text) + "'");
  if (colon == std::string_view::npos || !parseNumber(text.substr(colon + 1), loss.scale) || !(loss.scale > 0.0))
    throw InputError(std::string(what) + ": '" + std::string(text) + "' needs a positive scale in newtons, e.g. " +
                     std::string(kind) + ":5");
  return loss;
}

const char* toString(LossKind kind) {
  switch (kind) {
    case LossKind::None: return "none";
    case LossKind::Huber: return "huber";
    case LossKind::Cauchy: return "cauchy";
  }
  return "?";
}

namespace {

ceres::LossFunction* makeLoss(const RobustLoss& loss) {
  switch (loss.kind) {
    case LossKind::None: return nullptr;
    case LossKind::Huber: return new ceres::HuberLoss(loss.scale);
    case LossKind::Cauchy: return new ceres::CauchyLoss(loss.scale);
  }
  return nullptr;
}

// The least-squares problem for one starting point. Owns the parameter vector
// that Ceres works on; the cost functions are owned by the ceres::Problem.
struct LsqProblem {
  std::vector<double> x;
  ceres::Problem problem;
  std::vector<const MeasurementCost*> costs;

  LsqProblem(const SoilParameterization& param, const ExperimentSet& data, const FitOptions& options,
             const std::vector<double>& x0, const std::vector<ParameterBounds>& scaled_bounds)
      : x(x0) {
    // One loss object for every row: the problem reference-counts and deletes it once.
    ceres::LossFunction* loss = makeLoss(options.loss);
    for (const auto& m : data.rows) {
      auto* cost = new MeasurementCost(param, m, options.sinkage_weight, options.model);
      costs.push_back(cost);
      problem.AddResidualBlock(cost, loss, x.data());
    }
    for (int j = 0; j < param.size(); ++j) {
      problem.SetParameterLowerBound(x.data(), j, scaled_bounds[j].lower);
      problem.SetParameterUpperBound(x.data(), j, scaled_bounds[j].upper);
    }
  }
};

}  // namespace

namespace {

/// The bounds of the freed parameters in SI and scaled (x = p / s).
struct FitBounds {
  std::vector<ParameterBounds> si, scaled;
};

/// Checks options and data before any solve; returns the bounds and sets the
/// number of residuals N.
FitBounds validateFit(const ExperimentSet& data, const terra::Soil& prior, const FitOptions& options,
                      const SoilParameterization& param, int& residual_count) {
  const int p = param.size();
  for (const auto& [q, b] : options.bounds)
    if (std::find(options.free.begin(), options.free.end(), q) == options.free.end())
      throw InputError(std::string("--bound: ") + parameterName(q) + " is not among the freed parameters (--fit)");
  FitBounds bounds{std::vector<ParameterBounds>(p), std::vector<ParameterBounds>(p)};
  for (int j = 0; j < p; ++j) {
    bounds.si[j] = defaultBounds(options.free[j]);
    for (const auto& [q, b] : options.bounds)
      if (q == options.free[j]) bounds.si[j] = b;
    validateBounds(options.free[j], bounds.si[j], "--bound");
    bounds.scaled[j] = {bounds.si[j].lower / param.scale(j), bounds.si[j].upper / param.scale(j)};
  }
  residual_count = 0;
  for (const auto& m : data.rows) {
    terra::validateSoilForWidth(prior, m.width, "prior soil");  // k_c/b + k_phi > 0 (a negative k_c is allowed)
    residual_count += (m.sinkage && options.sinkage_weight > 0.0) ? 2 : 1;
    const double f = terra::multipassFactor(prior.multipass, m.pass - 1, m.slip);
    if (!(2.0 - f > 0.0))
      throw InputError(data.source, m.line, "pass",
                       "pass " + std::to_string(m.pass) + " gives the multipass factor f = " + formatNumber(f) +
                           " >= 2, so K (2 - f) <= 0 (Eq. 4.10)");
  }
  if (residual_count <= p)
    throw InputError(data.source, 0, "",
                     std::to_string(residual_count) + " residuals cannot determine " + std::to_string(p) +
                         " parameters with an error estimate: need at least " + std::to_string(p + 1));
  return bounds;
}

/// Start 0 is the prior clamped into the bounds; the others are seeded
/// random draws at which the soil carries every load (SoilFit.hpp). A start
/// without a feasible draw gets a note and is skipped by the solves.
std::vector<std::vector<double>> startingPoints(const ExperimentSet& data, const terra::Soil& prior,
                                                const FitOptions& options, const SoilParameterization& param,
                                                const FitBounds& bounds, std::vector<StartOutcome>& outcomes) {
  const int p = param.size();
  auto feasible = [&](const std::vector<double>& x) {
    std::vector<double> r(2);
    for (const auto& m : data.rows) {
      MeasurementCost cost(param, m, options.sinkage_weight, options.model);
      const double* blocks[] = {x.data()};
      if (!cost.Evaluate(blocks, r.data(), nullptr)) return false;
    }
    return true;
  };
  std::vector<std::vector<double>> x_starts(options.starts);
  std::vector<double> x0 = param.scaled(prior);
  for (int j = 0; j < p; ++j) x0[j] = std::clamp(x0[j], bounds.scaled[j].lower, bounds.scaled[j].upper);
  x_starts[0] = x0;
  SeededRandom rng(options.seed);
  for (int s = 1; s < options.starts; ++s) {
    std::vector<double> x(p);
    bool ok = false;
    for (int attempt = 0; attempt < 100 && !ok; ++attempt) {
      for (int j = 0; j < p; ++j) {
        const auto& b = bounds.si[j];
        const bool log_uniform = b.lower > 0.0 && b.upper / b.lower >= 10.0;
        const double v =
            log_uniform ? std::exp(rng.uniform(std::log(b.lower), std::log(b.upper))) : rng.uniform(b.lower, b.upper);
        x[j] = std::clamp(v / param.scale(j), bounds.scaled[j].lower, bounds.scaled[j].upper);
      }
      ok = feasible(x);
    }
    x_starts[s] = x;
    if (!ok) outcomes[s].note = "no feasible random start in 100 draws (the soil could not carry the loads)";
  }
  if (!feasible(x_starts[0])) outcomes[0].note = "the prior soil cannot carry every load";
  return x_starts;
}

ceres::Solver::Options solverOptions(const FitOptions& options) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.num_threads = std::max(1, options.threads);
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

/// Runs every usable start; fills the outcomes and the final scaled points,
/// returns the index of the best (lowest cost). Throws ComputationError when
/// no start gives a usable solution.
int solveStarts(const ExperimentSet& data, const FitOptions& options, const SoilParameterization& param,
                const FitBounds& bounds, const std::vector<std::vector<double>>& x_starts,
                std::vector<StartOutcome>& outcomes, std::vector<std::vector<double>>& x_final) {
  const int p = param.size();
  const ceres::Solver::Options so = solverOptions(options);
  auto toSI = [&](const std::vector<double>& x) {
    std::vector<double> v(p);
    for (int j = 0; j < p; ++j) v[j] = x[j] * param.scale(j);
    return v;
  };
  int best = -1;
  x_final.assign(options.starts, {});
  for (int s = 0; s < options.starts; ++s) {
    StartOutcome& out = outcomes[s];
    out.start = toSI(x_starts[s]);
    if (!out.note.empty()) continue;
    LsqProblem lsq(param, data, options, x_starts[s], bounds.scaled);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &lsq.problem, &summary);
    out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    out.termination = ceres::TerminationTypeToString(summary.termination_type);
    out.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
    if (!out.usable) {
      out.note = summary.message;
      continue;
    }
    out.cost = summary.final_cost;
    out.estimate = toSI(lsq.x);
    x_final[s] = lsq.x;
    if (best < 0 || out.cost < outcomes[best].cost) best = s;
  }
  if (best < 0) {
    std::string why = outcomes[0].note.empty() ? "" : " (start 0: " + outcomes[0].note + ")";
    if (options.starts == 1) why += "; more starting points (--starts N) may find a feasible one";
    throw ComputationError("soil identification: no starting point gave a usable solution" + why);
  }
  return best;
}

/// The Jacobian of every residual at scaled point x (N x p).
Eigen::MatrixXd jacobianAt(const LsqProblem& lsq, int residual_count, int p) {
  Eigen::MatrixXd J(residual_count, p);
  int row = 0;
  std::vector<double> r(2), jac(2 * p);
  const double* blocks[] = {lsq.x.data()};
  double* jacs[] = {jac.data()};
  for (const MeasurementCost* cost : lsq.costs) {
    if (!cost->Evaluate(blocks, r.data(), jacs))
      throw ComputationError("soil identification: the model failed at the optimum");
    for (int k = 0; k < cost->num_residuals(); ++k, ++row)
      for (int j = 0; j < p; ++j) J(row, j) = jac[k * p + j];
  }
  return J;
}

/// Identifiability, covariance, standard errors and intervals at the best
/// point (SoilFit.hpp, "Uncertainty"); fills res.parameters.
void uncertaintyAtBest(const ExperimentSet& data, const terra::Soil& prior, const FitOptions& options,
                       const SoilParameterization& param, const FitBounds& bounds, const std::vector<double>& x_best,
                       FitResult& res) {
  const int p = param.size();
  LsqProblem lsq(param, data, options, x_best, bounds.scaled);
  res.identifiability = analyzeIdentifiability(jacobianAt(lsq, res.residual_count, p), options.rank_tolerance);
  res.rank = res.identifiability.rank;
  res.degrees_of_freedom = res.residual_count - res.rank;
  const double s2 = res.degrees_of_freedom > 0 ? 2.0 * res.cost / res.degrees_of_freedom : 0.0;
  res.residual_std_error = std::sqrt(s2);
  res.t975 = res.degrees_of_freedom > 0 ? studentTQuantile(0.975, res.degrees_of_freedom) : 0.0;

  std::vector<double> cov(p * p, 0.0);
  if (res.rank > 0 && res.degrees_of_freedom > 0) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = p - res.rank;
    co.apply_loss_function = true;
    co.num_threads = std::max(1, options.threads);
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{lsq.x.data(), lsq.x.data()}};
    res.covariance_ok = covariance.Compute(blocks, &lsq.problem) &&
                        covariance.GetCovarianceBlock(lsq.x.data(), lsq.x.data(), cov.data());
  }

  if (res.covariance_ok) {
    res.covariance_si.resize(p, p);
    for (int i = 0; i < p; ++i)
      for (int j = 0; j < p; ++j) res.covariance_si(i, j) = s2 * param.scale(i) * param.scale(j) * cov[i * p + j];
  }
  for (int j = 0; j < p; ++j) {
    ParameterEstimate e;
    e.parameter = options.free[j];
    e.prior = parameterValue(prior, e.parameter);
    e.estimate = x_best[j] * param.scale(j);
    e.bounds = bounds.si[j];
    const double xj = x_best[j];
    const auto& sb = bounds.scaled[j];
    e.at_bound = std::abs(xj - sb.lower) <= 1e-6 * std::max(1.0, std::abs(sb.lower)) ||
                 std::abs(xj - sb.upper) <= 1e-6 * std::max(1.0, std::abs(sb.upper));
    e.confounded = std::find(res.identifiability.confounded.begin(), res.identifiability.confounded.end(), j) !=
                   res.identifiability.confounded.end();
    if (e.confounded) res.confounded.emplace_back(parameterName(e.parameter));
    if (res.covariance_ok && !e.confounded && cov[j * p + j] >= 0.0) {
      const double se = param.scale(j) * std::sqrt(s2 * cov[j * p + j]);
      e.std_error = se;
      e.ci95_linearized = std::array<double, 2>{e.estimate - res.t975 * se, e.estimate + res.t975 * se};
      // The parameter cannot leave its bounds, so neither can its interval:
      // a linearized interval that crosses one is cut there and flagged.
      e.ci95 = std::array<double, 2>{std::max((*e.ci95_linearized)[0], e.bounds.lower),
                                     std::min((*e.ci95_linearized)[1], e.bounds.upper)};
      e.ci95_truncated = *e.ci95 != *e.ci95_linearized;
    }
    res.parameters.push_back(e);
  }
}

/// Marks which usable starts reached the best minimum (SoilFit.hpp).
void classifyStarts(const ExperimentSet& data, const FitOptions& options, FitResult& res) {
  const int p = static_cast<int>(res.parameters.size());
  double data_scale = 0.0;
  for (const auto& m : data.rows) data_scale += 0.5 * m.weight * m.drawbar_pull * m.drawbar_pull;
  const double cost_tol = 1e-6 * res.cost + 1e-12 * (1.0 + data_scale);
  for (int s = 0; s < options.starts; ++s) {
    StartOutcome& out = res.starts[s];
    if (!out.usable) continue;
    out.same_cost = out.cost <= res.cost + cost_tol;
    bool same = out.same_cost;
    for (int j = 0; j < p && same; ++j) {
      const double ref = res.parameters[j].estimate;
      double tol = 1e-3 * std::abs(ref);
      if (res.parameters[j].std_error) tol = std::max(tol, 0.1 * *res.parameters[j].std_error);
      same = std::abs(out.estimate[j] - ref) <= tol;
    }
    out.same_as_best = same;
    if (same) ++res.starts_at_best;
  }
}

/// Predictions, rmse and R^2 at the estimate.
void fitStatistics(const ExperimentSet& data, const FitOptions& options, FitResult& res) {
  double ss_res = 0.0, ss_tot = 0.0, mean = 0.0, ss_z = 0.0;
  int nz = 0;
  for (const auto& m : data.rows) mean += m.drawbar_pull;
  mean /= static_cast<double>(data.rows.size());
  for (const auto& m : data.rows) {
    const Prediction pr = predictMeasurement(res.soil, m, options.model);
    res.predictions.push_back(pr);
    ss_res += (pr.drawbar_pull - m.drawbar_pull) * (pr.drawbar_pull - m.drawbar_pull);
    ss_tot += (m.drawbar_pull - mean) * (m.drawbar_pull - mean);
    if (m.sinkage) {
      ss_z += (pr.sinkage - *m.sinkage) * (pr.sinkage - *m.sinkage);
      ++nz;
    }
  }
  res.rmse_dbp = std::sqrt(ss_res / static_cast<double>(data.rows.size()));
  res.r2_dbp = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::numeric_limits<double>::quiet_NaN();
  if (nz > 0) res.rmse_sinkage = std::sqrt(ss_z / nz);
}

}  // namespace

FitResult fitSoil(const ExperimentSet& data, const terra::Soil& prior, const FitOptions& options) {
  const auto t_begin = std::chrono::steady_clock::now();
  terra::validateSoil(prior, "prior soil");
  if (options.starts < 1 || options.starts > kMaxStarts)
    throw InputError("--starts: must be in [1, " + std::to_string(kMaxStarts) + "], got " +
                     std::to_string(options.starts));
  if (options.max_iterations < 1) throw InputError("max_iterations: must be at least 1");
  if (!std::isfinite(options.sinkage_weight))
    throw InputError("--sinkage-weight: must be finite, got " + formatNumber(options.sinkage_weight));
  if (options.sinkage_weight < 0.0)
    throw InputError("--sinkage-weight: must be non-negative (N/m), got " + formatNumber(options.sinkage_weight));
  if (options.loss.kind != LossKind::None && !(options.loss.scale > 0.0))
    throw InputError("--loss: the scale must be positive");
  if (data.rows.empty()) throw InputError(data.source, 0, "", "no measurements");
  const SoilParameterization param(prior, options.free);
  int residual_count = 0;
  const FitBounds bounds = validateFit(data, prior, options, param, residual_count);

  std::vector<StartOutcome> outcomes(options.starts);
  const auto x_starts = startingPoints(data, prior, options, param, bounds, outcomes);
  std::vector<std::vector<double>> x_final;
  const int best = solveStarts(data, options, param, bounds, x_starts, outcomes, x_final);

  FitResult res;
  res.starts = outcomes;
  res.best_start = best;
  res.iterations = outcomes[best].iterations;
  res.termination = outcomes[best].termination;
  res.cost = outcomes[best].cost;
  res.measurement_count = static_cast<int>(data.rows.size());
  res.residual_count = residual_count;
  res.soil = param.soilAt(x_final[best].data());
  uncertaintyAtBest(data, prior, options, param, bounds, x_final[best], res);
  classifyStarts(data, options, res);
  fitStatistics(data, options, res);
  res.run_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return res;
}

}  // namespace rover::ident
