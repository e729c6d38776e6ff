// uncertain_design: a design conclusion of rcp_design_optimum under the
// uncertainty of the identified soil (issue 17, item 2). Soils are drawn from
// the confidence region of a soil identification (identify/SoilSampler.hpp:
// multivariate normal of fit.json's covariance, truncated to the fit's
// bounds, Latin hypercube in its principal axes, seeded); for every sampled
// soil and the nominal one, every design of a fixed set is evaluated with the
// quasi-static RCP model (the model rcp_design_optimum optimizes, within ~1 %
// of the dynamics and ~350x faster):
//   - `baseline`: the description's default design (Fig. 4.20a);
//   - `alternative`: a named design, default the thesis's "CoM forward +
//     60 N m" (payload element at the front tip 0.55 m, 60 N m on each side
//     bogie: Fig. 4.20b, L1070; as max_slope_vs_nfd);
//   - `candidates`: a seeded Latin hypercube over the design variables' box
//     (the parameters' own ranges), the discrete design space in which the
//     optimum of each soil, the nominal optimum and the robust optimum are
//     sought (documented choice: common random numbers, every design on every
//     soil, so differences between designs carry no sampling noise of the
//     soil; the per-sample optimum is the best of this set, not a continuous
//     optimization).
// Points of the sweep: (soil, design), soil -1 the nominal one (the
// estimates). report() writes uncertainty.json: sample size, seed, the
// probability that the alternative beats the baseline (binomial standard
// error, conservative for a Latin hypercube), percentiles of (a) the
// objective at the nominal optimum, the baseline and the alternative and
// (b) the per-sample optimum (value and design), each with a seeded
// bootstrap standard error; the robust optimum (the candidate with the best
// 10th percentile); linear sensitivities of the objectives to one standard
// deviation of each sampled parameter. Plots: empirical CDFs and the samples
// in parameter space marked by whether the nominal conclusion holds.
//
// The identification: `fit` names an identify_soil output (fit.json with its
// covariance matrix and soil.toml beside it); empty (default), the study
// identifies `fit_parameters` itself from `experiments` with `prior`, as the
// main job's identify_soil line does (Ceres, 4 starts, seed 1), and writes
// that fit to DIR/fit/.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <numeric>

#include <Eigen/Dense>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/identify/Experiment.hpp"
#include "rover/identify/FitReport.hpp"
#include "rover/identify/SoilFit.hpp"
#include "rover/identify/SoilSampler.hpp"
#include "rover/optimize/sweep/Sweep.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/quasistatic/ClimbableSlope.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
namespace qs = rover::quasistatic;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace uncertain_design_study {
namespace {

struct QuestionSpec {
  const char* key;
  bool maximize;
  const char* label;
};
// The rcp_design_optimum objectives offered here (max_dbp is not: it needs
// the prescribed-velocity scenario; documented in the README).
const std::map<std::string, QuestionSpec> kQuestions = {
    {"max_slope", {"max_slope_deg", true, "Max. climbable slope [deg]"}},
    {"min_nfd", {"nfd_sample_N", false, "NFD (sample) [N]"}},
    {"min_slip", {"slip", false, "Rover slip [-]"}},
};

// One design: name and assignments.
struct Design {
  std::string name;
  desc::Assignments values;
};

// What plan() and report() both rebuild from the parameters (deterministic).
struct Setup {
  std::string question;
  QuestionSpec spec{};
  desc::RoverDescription base;
  std::vector<std::filesystem::path> inputs;
  ident::SoilUncertainty region;
  std::optional<ident::FitResult> fit;  // when identified here
  ident::FitOptions fit_options;
  std::optional<ident::ExperimentSet> data;
  ident::SamplerOptions sampler;
  ident::SoilSamples samples;
  std::vector<std::string> variables;
  std::vector<Design> designs;  // baseline, alternative, candidates
  qs::QuasiStaticScenario scenario;
  qs::ClimbableSlopeOptions climb;
};

desc::Assignments parseAssignments(const std::vector<std::string>& items, const desc::RoverDescription& base,
                                   const std::string& what) {
  desc::Assignments a;
  for (const std::string& s : items) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw InputError("parameter '" + what + "': '" + s + "' is not name=value");
    const std::string name = s.substr(0, eq);
    char* end = nullptr;
    const double v = std::strtod(s.c_str() + eq + 1, &end);
    if (*end || eq + 1 == s.size() || !std::isfinite(v))
      throw InputError("parameter '" + what + "': '" + s + "' has no finite number after '='");
    if (base.parameter(name) < 0) throw InputError("parameter '" + what + "': the rover has no design parameter '" + name + "'");
    a.emplace_back(name, v);
  }
  return a;
}

Setup load(const study::Parameters& p) {
  Setup s;
  s.question = p.text("question");
  const auto q = kQuestions.find(s.question);
  if (q == kQuestions.end())
    throw InputError("parameter 'question': '" + s.question + "' is not one of max_slope, min_nfd, min_slip");
  s.spec = q->second;
  const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
  s.base = desc::readRoverDescription(rover_file);
  s.inputs.push_back(rover_file);

  if (p.text("fit").empty()) {
    const auto csv = study::dataFile("experiments", p.text("experiments"), ".csv");
    const auto prior_file = study::dataFile("soils", p.text("prior"), ".toml");
    s.inputs.push_back(csv);
    s.inputs.push_back(prior_file);
    s.data = ident::readExperiments(csv);
    std::vector<double> widths;
    for (const auto& m : s.data->rows)
      if (std::find(widths.begin(), widths.end(), m.width) == widths.end()) widths.push_back(m.width);
    const terra::Soil prior = terra::loadSoil(prior_file, widths);
    std::string list;
    for (const auto& t : p.texts("fit_parameters")) list += (list.empty() ? "" : ",") + t;
    s.fit_options.free = ident::parseParameterList(list, "fit_parameters");
    s.fit_options.starts = 4;  // identify_soil's defaults
    s.fit_options.seed = 1;
    s.fit_options.sinkage_weight = p.number("sinkage_weight");
    s.fit = ident::fitSoil(*s.data, prior, s.fit_options);
    s.region = ident::uncertaintyFromFit(*s.fit);
    s.region.source = "identification of " + csv.string() + " (prior " + prior_file.string() + ")";
  } else {
    std::filesystem::path f = p.text("fit");
    s.region = ident::readSoilUncertainty(f);
    if (std::filesystem::is_directory(f)) f /= "fit.json";
    s.inputs.push_back(f);
    s.inputs.push_back(f.parent_path() / "soil.toml");
  }
  s.sampler.samples = static_cast<std::size_t>(p.integer("samples"));
  s.sampler.seed = static_cast<std::uint64_t>(p.integer("seed"));
  s.sampler.covariance_scale = p.number("covariance_scale");
  s.samples = ident::sampleSoils(s.region, s.sampler);

  s.variables = p.texts("variables");
  std::vector<opt::Interval> box;
  for (const auto& v : s.variables) {
    const int k = s.base.parameter(v);
    if (k < 0) throw InputError("parameter 'variables': the rover has no design parameter '" + v + "'");
    const auto& d = s.base.parameters[static_cast<std::size_t>(k)];
    box.push_back({v, d.min, d.max});
  }
  s.designs.push_back({"baseline", {}});
  s.designs.push_back({"alternative", parseAssignments(p.texts("alternative"), s.base, "alternative")});
  const auto m = static_cast<std::size_t>(p.integer("candidates"));
  if (m > 0) {
    if (box.empty()) throw InputError("parameter 'variables': candidates need at least one design variable");
    // The candidates' own seed stream (not the soils'): changing `samples` keeps the designs.
    const opt::Sweep lhs = opt::Sweep::latinHypercube(box, m, opt::splitmix64(s.sampler.seed ^ 0x5eed5eedULL));
    for (std::size_t k = 0; k < m; ++k) {
      Design d{"candidate_" + std::to_string(k), {}};
      for (std::size_t j = 0; j < s.variables.size(); ++j)
        d.values.emplace_back(s.variables[j], std::get<double>(lhs.value(k, j)));
      s.designs.push_back(d);
    }
  }
  s.scenario.slope_deg = p.number("slope_deg");
  s.scenario.gravity = s.base.scenario.gravity;
  s.climb.slip_limit = p.number("slip_limit");
  s.climb.tolerance_deg = p.number("slope_tolerance_deg");
  return s;
}

// The value of the design question on one soil; NaN when there is no steady
// state (a wheel lifts off, the rover slides back) = the design fails there.
struct Outcome {
  double objective = std::numeric_limits<double>::quiet_NaN();
  double nfd = std::numeric_limits<double>::quiet_NaN(), slip = std::numeric_limits<double>::quiet_NaN();
  double min_normal = std::numeric_limits<double>::quiet_NaN();
  int solves = 0;
  bool steady = false;
};

Outcome evaluateDesign(const Setup& s, const desc::RoverDescription& d, const terra::Soil& soil) {
  Outcome o;
  qs::QuasiStaticScenario sc = s.scenario;
  sc.soil = soil;
  try {
    qs::QuasiStaticResult r;
    if (s.question == "max_slope") {
      const qs::ClimbableSlope c = qs::maxClimbableSlopeQuasiStatic(d, sc, s.climb);
      r = c.state;
      o.objective = c.slope_deg;
      o.solves = c.solves;
    } else {
      r = qs::solveQuasiStatic(d, sc);
      o.objective = s.question == "min_nfd" ? r.nfd_sample_N : r.rover_slip;
      o.solves = 1;
    }
    o.nfd = r.nfd_sample_N;
    o.slip = r.rover_slip;
    o.min_normal = std::numeric_limits<double>::infinity();
    for (const auto& w : r.wheels) o.min_normal = std::min(o.min_normal, w.normal_N);
    o.steady = true;
  } catch (const ComputationError&) {
    o.objective = std::numeric_limits<double>::quiet_NaN();
  }
  return o;
}

// Percentile (linear interpolation between order statistics, the "type 7" of
// R / numpy's default) of sorted values.
double percentileSorted(const std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(v.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Percentiles with seeded-bootstrap standard errors (Monte Carlo error of a
// percentile: the spread of the percentile over resamples of the N samples).
nlohmann::ordered_json percentiles(std::vector<double> v, std::uint64_t seed, bool maximize) {
  // A failed design on a soil is the worst outcome: -inf when maximizing, +inf when minimizing.
  for (double& x : v)
    if (std::isnan(x)) x = maximize ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  static const double qs[] = {0.05, 0.10, 0.25, 0.50, 0.75, 0.90, 0.95};
  constexpr int kBoot = 1000;
  opt::SplitMix64 rng(seed);
  std::vector<std::vector<double>> boot(std::size(qs));
  std::vector<double> r(v.size());
  for (int b = 0; b < kBoot; ++b) {
    for (auto& x : r) x = v[rng.below(v.size())];
    std::sort(r.begin(), r.end());
    for (std::size_t k = 0; k < std::size(qs); ++k) boot[k].push_back(percentileSorted(r, qs[k]));
  }
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < std::size(qs); ++k) {
    double m = 0.0, m2 = 0.0;
    bool finite = true;
    for (double x : boot[k]) {
      finite = finite && std::isfinite(x);
      m += x / kBoot;
    }
    for (double x : boot[k]) m2 += (x - m) * (x - m) / (kBoot - 1);
    char name[8];
    std::snprintf(name, sizeof name, "p%02d", static_cast<int>(std::lround(qs[k] * 100)));
    out[name] = {{"value", num(percentileSorted(sorted, qs[k]))},
                 {"bootstrap_std_error", finite ? num(std::sqrt(m2)) : nlohmann::ordered_json(nullptr)}};
  }
  double mean = 0.0, var = 0.0;
  int finite = 0;
  for (double x : v)
    if (std::isfinite(x)) mean += x, ++finite;
  mean /= std::max(1, finite);
  for (double x : v)
    if (std::isfinite(x)) var += (x - mean) * (x - mean);
  var /= std::max(1, finite - 1);
  out["mean"] = num(finite > 0 ? mean : NAN);
  // Independent-sample standard error s/sqrt(N): conservative for a Latin hypercube.
  out["mean_std_error"] = num(finite > 1 ? std::sqrt(var / finite) : NAN);
  out["failed"] = static_cast<int>(v.size()) - finite;
  return out;
}

struct UncertainDesign : study::Study {
  study::StudyInfo info() const override {
    return {"uncertain_design",
            "A design conclusion of rcp_design_optimum (default: CoM forward + 60 N m beats the default on the max "
            "slope) over soils sampled from the identified soil's confidence region",
            "Fig. 4.20 with Appendix A's identification (beyond the thesis, issue 17)"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("question", "max_slope", "-", "objective of rcp_design_optimum: max_slope | min_nfd | min_slip");
    p.addText("rover", "rcp", "-", "rover description (name in data/rovers/ or path)");
    p.addText("fit", "", "-",
              "identify_soil output (fit.json or its directory, soil.toml beside it); empty: identify here from "
              "'experiments' and 'prior'");
    p.addText("experiments", "synthetic_tableA1_rcp", "-", "experiment CSV (name in data/experiments/ or path)");
    p.addText("prior", "B", "-", "prior soil of the identification (the main job's identify_soil line: B)");
    p.addTexts("fit_parameters", {"k_phi", "K"}, "-", "identified parameters (Appendix A: k_phi, K)");
    p.addNumber("sinkage_weight", 2000.0, "N/m", "identification: sinkage residual weight (0: drawbar pull only)")
        .atLeast(0)
        .atMost(1e9);
    p.addInteger("samples", 64, "-", "soils drawn from the confidence region (Latin hypercube)").atLeast(2).atMost(100000);
    p.addNumber("covariance_scale", 1.0, "-", "factor on the fit's covariance (1: the fit's region)")
        .above(0)
        .atMost(1e4);
    p.addTexts("alternative", {"payload_x_m=0.55", "bogie_torque_Nm=60"}, "-",
               "the design compared with the default one, name=value (Fig. 4.20b: CoM forward + 60 N m)");
    p.addTexts("variables", {"payload_x_m", "bogie_torque_Nm"}, "-",
               "design parameters spanned by the candidates (each over its own range)");
    p.addInteger("candidates", 16, "-", "Latin-hypercube candidate designs (nominal, per-sample and robust optima)")
        .atLeast(0)
        .atMost(10000);
    p.addNumber("slope_deg", 10.0, "deg", "slope of min_nfd and min_slip (max_slope ignores it)").atLeast(0).atMost(45);
    p.addNumber("slip_limit", 0.9, "-", "max_slope: climbing means rover slip below this (L982)").above(0).below(1);
    p.addNumber("slope_tolerance_deg", 0.002, "deg",
                "max_slope: bisection bracket at the stop (resolution of the slope differences)")
        .atLeast(1e-6)
        .atMost(1);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const Setup s = load(p);
    study::Plan plan;
    plan.inputs = s.inputs;
    std::vector<std::string> names = {"soil_sample"};
    for (auto q : s.samples.parameters) names.push_back(ident::parameterName(q));
    names.push_back("design");
    for (const auto& v : s.variables) names.push_back(v);
    std::vector<std::vector<opt::Value>> points;
    auto designValue = [&](const Design& d, const std::string& v) {
      for (const auto& [n, x] : d.values)
        if (n == v) return x;
      return s.base.parameters[static_cast<std::size_t>(s.base.parameter(v))].value;
    };
    for (int k = -1; k < static_cast<int>(s.samples.values.size()); ++k) {
      for (const Design& d : s.designs) {
        std::vector<opt::Value> row{static_cast<double>(k)};
        for (Eigen::Index j = 0; j < s.region.mean.size(); ++j)
          row.emplace_back(k < 0 ? s.region.mean[j] : s.samples.values[static_cast<std::size_t>(k)][j]);
        row.emplace_back(d.name);
        for (const auto& v : s.variables) row.emplace_back(designValue(d, v));
        points.push_back(std::move(row));
      }
    }
    plan.sweep = opt::Sweep::list(names, points);
    plan.outputs = {s.spec.key, "steady_state", "nfd_sample_N", "rover_slip", "min_normal_N", "solves"};
    if (std::string(s.spec.key) == "nfd_sample_N") plan.outputs.erase(plan.outputs.begin() + 2);
    std::vector<terra::Soil> soils = s.samples.soils;
    soils.insert(soils.begin(), s.region.nominal);
    std::map<std::string, desc::RoverDescription> rovers;
    for (const Design& d : s.designs) {
      desc::Assignments a = d.values;
      rovers.emplace(d.name, desc::applyDesignParameters(s.base, a));
    }
    auto shared = std::make_shared<const Setup>(s);
    plan.evaluate = [shared, soils, rovers](const opt::Point& x) -> opt::Outputs {
      const auto k = static_cast<std::size_t>(x.number("soil_sample") + 1.0);
      const Outcome o = evaluateDesign(*shared, rovers.at(x.text("design")), soils.at(k));
      opt::Outputs out = {{shared->spec.key, o.objective},
                          {"steady_state", o.steady ? 1.0 : 0.0},
                          {"nfd_sample_N", o.nfd},
                          {"rover_slip", o.slip},
                          {"min_normal_N", o.min_normal},
                          {"solves", static_cast<double>(o.solves)}};
      if (std::string(shared->spec.key) == "nfd_sample_N") out.erase(out.begin() + 2);
      return out;
    };
    return plan;
  }

  void report(study::Report& r) const override;
};

void UncertainDesign::report(study::Report& r) const {
  const Setup s = load(r.params());
  const CsvTable& t = r.results();
  const std::size_t n = s.samples.values.size(), m = s.designs.size();
  const std::size_t sc = t.column("soil_sample"), dc = t.column("design"), oc = t.column(s.spec.key),
                    st = t.column("status");
  std::map<std::string, std::size_t> design_index;
  for (std::size_t k = 0; k < m; ++k) design_index[s.designs[k].name] = k;
  // Y(soil + 1, design): NaN = no steady state (or a failed point).
  Eigen::MatrixXd Y = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n + 1), static_cast<Eigen::Index>(m), NAN);
  for (const CsvRow& row : t.rows()) {
    if (row.fields[st] != "ok") continue;
    const auto i = static_cast<Eigen::Index>(t.number(row, sc) + 1.0);
    const auto j = static_cast<Eigen::Index>(design_index.at(row.fields[dc]));
    // A design without a steady state has "nan" in its row (an ok point: an infeasible design, not a failure).
    const std::string& f = row.fields[oc];
    Y(i, j) = f.empty() || f.find("nan") != std::string::npos ? NAN : t.number(row, oc);
  }
  const bool maxi = s.spec.maximize;
  // "a better than b" in the question's sense; a failed design is worse than any other.
  auto better = [maxi](double a, double b) {
    if (std::isnan(a)) return false;
    if (std::isnan(b)) return true;
    return maxi ? a > b : a < b;
  };
  auto argBest = [&](Eigen::Index row) {
    Eigen::Index best = 0;
    for (Eigen::Index j = 1; j < static_cast<Eigen::Index>(m); ++j)
      if (better(Y(row, j), Y(row, best))) best = j;
    return best;
  };
  auto column = [&](Eigen::Index j) {
    std::vector<double> v;
    for (std::size_t k = 1; k <= n; ++k) v.push_back(Y(static_cast<Eigen::Index>(k), j));
    return v;
  };
  const Eigen::Index nominal_opt = argBest(0);
  std::vector<double> per_sample_best;
  std::vector<Eigen::Index> per_sample_arg;
  int alt_wins = 0, opt_wins = 0, same_opt = 0;
  std::vector<double> diff;
  for (std::size_t k = 1; k <= n; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const Eigen::Index b = argBest(i);
    per_sample_arg.push_back(b);
    per_sample_best.push_back(Y(i, b));
    alt_wins += better(Y(i, 1), Y(i, 0));
    opt_wins += better(Y(i, nominal_opt), Y(i, 0));
    same_opt += b == nominal_opt;
    diff.push_back(Y(i, 1) - Y(i, 0));
  }
  // Robust optimum: the design with the best 10th percentile (for a minimized
  // question, the best 90th percentile: the bad tail either way).
  Eigen::Index robust = 0;
  double robust_q = NAN;
  std::vector<double> tail_q(m);
  for (std::size_t j = 0; j < m; ++j) {
    std::vector<double> v = column(static_cast<Eigen::Index>(j));
    for (double& x : v)
      if (std::isnan(x)) x = maxi ? -INFINITY : INFINITY;
    std::sort(v.begin(), v.end());
    tail_q[j] = percentileSorted(v, maxi ? 0.10 : 0.90);
    if (j == 0 || (maxi ? tail_q[j] > robust_q : tail_q[j] < robust_q)) {
      robust = static_cast<Eigen::Index>(j);
      robust_q = tail_q[j];
    }
  }
  // A probability over N samples: binomial standard error sqrt(p (1 - p) / N),
  // floored at 0.5 / N (with 0 or N wins the formula says 0, which is no error
  // estimate), and the Wilson 95 % score interval, which stays meaningful at
  // p = 0 or 1 (there its far end is 3.84 / (N + 3.84), the "rule of three").
  auto probability = [n](int wins) {
    const double N = static_cast<double>(n), pr = wins / N, z = 1.959963984540054;
    const double centre = (pr + z * z / (2 * N)) / (1 + z * z / N);
    const double half = z / (1 + z * z / N) * std::sqrt(pr * (1 - pr) / N + z * z / (4 * N * N));
    return nlohmann::ordered_json{{"value", pr},
                                  {"std_error", std::sqrt(std::max(pr * (1.0 - pr), 0.25 / N) / N)},
                                  {"wilson95", {std::max(0.0, centre - half), std::min(1.0, centre + half)}},
                                  {"wins", wins},
                                  {"samples", n}};
  };
  // Linear sensitivity: least squares of y on the standardized parameters
  // (z_j = (p_j - mean_j) / sd_j): the change of y per standard deviation.
  auto sensitivity = [&](const std::vector<double>& y) {
    const auto p = static_cast<Eigen::Index>(s.samples.parameters.size());
    std::vector<std::size_t> rows;
    for (std::size_t k = 0; k < n; ++k)
      if (std::isfinite(y[k])) rows.push_back(k);
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    if (rows.size() < static_cast<std::size_t>(p) + 2) return out;
    Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), p + 1);
    Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto i = static_cast<Eigen::Index>(r);
      X(i, 0) = 1.0;
      for (Eigen::Index j = 0; j < p; ++j)
        X(i, j + 1) = (s.samples.values[rows[r]][j] - s.region.mean[j]) /
                      std::sqrt(s.sampler.covariance_scale * s.region.covariance(j, j));
      b[i] = y[rows[r]];
    }
    const Eigen::VectorXd c = X.colPivHouseholderQr().solve(b);
    const double rss = (X * c - b).squaredNorm(), tss = (b.array() - b.mean()).square().sum();
    for (Eigen::Index j = 0; j < p; ++j)
      out[std::string("per_sd_of_") + ident::parameterName(s.samples.parameters[static_cast<std::size_t>(j)])] = c[j + 1];
    out["r2"] = tss > 0 ? 1.0 - rss / tss : NAN;
    return out;
  };
  auto designJson = [&](Eigen::Index j) {
    nlohmann::ordered_json d = nlohmann::ordered_json::object();
    d["name"] = s.designs[static_cast<std::size_t>(j)].name;
    for (const auto& v : s.variables) {
      double x = s.base.parameters[static_cast<std::size_t>(s.base.parameter(v))].value;
      for (const auto& [nm, val] : s.designs[static_cast<std::size_t>(j)].values)
        if (nm == v) x = val;
      d[v] = x;
    }
    d["nominal_" + std::string(s.spec.key)] = std::isfinite(Y(0, j)) ? nlohmann::ordered_json(Y(0, j)) : nullptr;
    return d;
  };
  const std::uint64_t seed = s.sampler.seed;
  nlohmann::ordered_json j;
  j["question"] = s.question;
  j["objective_key"] = s.spec.key;
  j["maximize"] = maxi;
  j["model"] = "quasi_static";
  j["samples"] = n;
  j["seed"] = seed;
  j["covariance_scale"] = s.sampler.covariance_scale;
  j["sampler"] = {{"method", "Latin hypercube in the principal axes, truncated by rejection to the fit's bounds"},
                  {"batches", s.samples.batches},
                  {"rejected", s.samples.rejected}};
  nlohmann::ordered_json region = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < s.samples.parameters.size(); ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    region[ident::parameterName(s.samples.parameters[k])] = {
        {"estimate", s.region.mean[kk]}, {"std_error", std::sqrt(s.region.covariance(kk, kk))},
        {"unit", ident::parameterUnit(s.samples.parameters[k])}};
  }
  if (s.samples.parameters.size() == 2)
    region["correlation"] = s.region.covariance(0, 1) / std::sqrt(s.region.covariance(0, 0) * s.region.covariance(1, 1));
  region["source"] = s.region.source;
  j["soil_region"] = region;
  j["designs"] = {{"baseline", designJson(0)}, {"alternative", designJson(1)}, {"candidates", m - 2}};
  j["nominal"] = {{"baseline", Y(0, 0)}, {"alternative", Y(0, 1)}, {"optimum", designJson(nominal_opt)}};
  j["probability_alternative_beats_baseline"] = probability(alt_wins);
  j["probability_nominal_optimum_beats_baseline"] = probability(opt_wins);
  j["probability_per_sample_optimum_is_nominal_optimum"] = probability(same_opt);
  j["alternative_minus_baseline"] = percentiles(diff, seed + 1, maxi);
  j["baseline"] = percentiles(column(0), seed + 2, maxi);
  j["alternative"] = percentiles(column(1), seed + 3, maxi);
  j["at_nominal_optimum"] = percentiles(column(nominal_opt), seed + 4, maxi);
  j["per_sample_optimum"] = percentiles(per_sample_best, seed + 5, maxi);
  {
    // Where the per-sample optimum lies: percentiles of each design variable.
    nlohmann::ordered_json where = nlohmann::ordered_json::object();
    for (const auto& v : s.variables) {
      std::vector<double> x;
      for (Eigen::Index a : per_sample_arg) {
        double val = s.base.parameters[static_cast<std::size_t>(s.base.parameter(v))].value;
        for (const auto& [nm, y] : s.designs[static_cast<std::size_t>(a)].values)
          if (nm == v) val = y;
        x.push_back(val);
      }
      where[v] = percentiles(x, seed + 6, true);
    }
    j["per_sample_optimum_design"] = where;
  }
  nlohmann::ordered_json rob = designJson(robust);
  rob[maxi ? "p10" : "p90"] = robust_q;
  rob["nominal_optimum_" + std::string(maxi ? "p10" : "p90")] = tail_q[static_cast<std::size_t>(nominal_opt)];
  j["robust_optimum"] = rob;
  j["sensitivity"] = {{"baseline", sensitivity(column(0))},
                      {"alternative", sensitivity(column(1))},
                      {"alternative_minus_baseline", sensitivity(diff)}};
  if (s.fit) {
    ident::writeFitOutputs(r.dir() / "fit", *s.fit, s.fit_options, *s.data,
                           {r.params().text("experiments"), r.params().text("prior")}, true);
    j["fit"] = "fit/fit.json";
  }
  writeFileAtomic(r.dir() / "uncertainty.json", j.dump(2) + "\n");

  // Plots: empirical CDFs over the sampled soils, and the samples in
  // parameter space (the first two parameters) marked by the conclusion.
  {
    PlotSpec p;
    p.title = "Over " + std::to_string(n) + " soils of the confidence region (seed " + std::to_string(seed) + ")";
    p.xlabel = s.spec.label;
    p.ylabel = "Empirical CDF [-]";
    auto cdf = [&](const std::string& title, std::vector<double> v) {
      PlotSeries ser{title, {}, {}, "lines"};
      v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
      std::sort(v.begin(), v.end());
      for (std::size_t k = 0; k < v.size(); ++k) {
        ser.x.push_back(v[k]);
        ser.y.push_back(static_cast<double>(k + 1) / static_cast<double>(n));
      }
      return ser;
    };
    p.series = {cdf("baseline (default design)", column(0)), cdf("alternative (" + r.params().texts("alternative").front() + ", ...)", column(1)),
                cdf("at the nominal optimum (" + s.designs[static_cast<std::size_t>(nominal_opt)].name + ")", column(nominal_opt)),
                cdf("per-sample optimum", per_sample_best)};
    p.legend_position = "outside";
    r.plot("distributions", p);
  }
  if (s.samples.parameters.size() >= 2) {
    PlotSpec p;
    p.title = "Sampled soils: does the alternative beat the baseline?";
    p.xlabel = std::string(ident::parameterName(s.samples.parameters[0])) + " [" + ident::parameterUnit(s.samples.parameters[0]) + "]";
    p.ylabel = std::string(ident::parameterName(s.samples.parameters[1])) + " [" + ident::parameterUnit(s.samples.parameters[1]) + "]";
    PlotSeries yes{"alternative better", {}, {}, "points"}, no{"not better", {}, {}, "points"},
        nom{"estimate", {s.region.mean[0]}, {s.region.mean[1]}, "points"};
    for (std::size_t k = 0; k < n; ++k) {
      PlotSeries& ser = better(Y(static_cast<Eigen::Index>(k + 1), 1), Y(static_cast<Eigen::Index>(k + 1), 0)) ? yes : no;
      ser.x.push_back(s.samples.values[k][0]);
      ser.y.push_back(s.samples.values[k][1]);
    }
    p.series = {yes, no, nom};
    p.legend_position = "outside";
    r.plot("samples", p);
  }
  if (!r.quiet()) {
    const auto& pa = j["probability_alternative_beats_baseline"];
    const auto& d = j["alternative_minus_baseline"];
    std::cout << "uncertain_design: " << s.question << " over " << n << " sampled soils (seed " << seed
              << "): P(alternative beats baseline) = " << pa["value"].get<double>() << " +- "
              << pa["std_error"].get<double>() << "; difference median " << d["p50"]["value"] << ", 5-95 % ["
              << d["p05"]["value"] << ", " << d["p95"]["value"] << "]; nominal " << Y(0, 0) << " vs " << Y(0, 1)
              << "; robust optimum " << s.designs[static_cast<std::size_t>(robust)].name << "\n";
  }
}

}  // namespace

ROVER_STUDY(UncertainDesign);

}  // namespace uncertain_design_study
