// calibrate_rcp: calibrates the free geometry of data/rovers/rcp.toml (issue
// 14 item 4). The thesis prints no RCP body masses or joint coordinates
// (CAD only, L958), so the few numbers that set the RCP's load distribution
// are fitted, with NLopt, to exactly three thesis results and nothing else:
//
//   1. NFD of the default configuration, 158.1 N (L1070, Fig. 4.20a): the
//      default configuration is the rover standing on flat ground at zero
//      velocity (L2074), so it is measured at rest on flat soil A (dynamic
//      run, wheels held, steady state), as the 1/(p-1) sample std of the six
//      normal forces (nfd_sample_N of rover_sim), the normalization the
//      thesis's reported NFDs match (THESIS_CH4 A1).
//   2. its maximum slope, 11 deg at 90 % slip (L1070, L982): the steepest
//      slope of soil A climbed at omega = 0.4 rad/s with steady rover slip
//      below 0.9, by bisection on the slope angle with dynamic runs
//      (chapter4::maxClimbableSlope).
//   3. Table 4.5 case 2, part 1 (T = 0): on the 12 deg slope of Table 4.4
//      case 2 (k_phi 1410 kN/m^(n+2), phi 34.1 deg: that case's soil, L1218,
//      not soil A) the NFD during the climb is 153 N and the slip 87 %.
//
// Objective: sum_i w_i ((ours_i - thesis_i) / thesis_i)^2 over the four
// numbers (weights `weights`, default 1 each), plus the validity penalty.
//
// Validity (README Known limits: the first calibration met the 12 deg target
// with the front wheels lifted). Every run a target is read from must be a
// steady state of the rover on all six wheels: steady by the window
// criterion, every wheel's steady mean normal force at least
// `min_load_fraction` of the mean wheel load, the body's mean pitch within
// `max_pitch_deg` (chapter4::RunValidity), and the 12 deg climb not a stall
// (RunCheck::stalled: the wheels spinning at full rate while the rover
// stands, slip ~0.99; before this rule a re-run fitted the 87 % slip of
// Table 4.5 case 2 with one, objective 0.279). The rest run and the 12 deg climb
// add `penalty` x RunCheck::violation (0 when valid, continuous in the loads
// and the pitch) to the objective, so an invalid design cannot meet a
// target: it pays at least `penalty` x (its shortfall) more than the misfit.
// The max-slope search counts an invalid run as not climbed
// (SlopeSearch::require_valid): a rover on five wheels, or tipped, has not
// climbed the slope in the thesis's sense (L982 gives the 90 % slip
// criterion for the six-wheeled rover); so the max slope is the steepest
// slope climbed below 90 % slip on all six wheels, and its passing runs are
// valid by construction.
//
// Sweep model. An optimizer's evaluations are sequential, so the points of
// the sweep are the evaluation indices 0..max_evaluations-1 and point k is
// "evaluation k of the (deterministic) NLopt run": its evaluator replays the
// run from the start, serving evaluations 0..k-1 from a cache (this run's,
// or the journal's rows when resuming: study::runJournal()), and computes
// only evaluation k. The replays are serialized (one at a time; the
// simulations inside an evaluation use the threads). Points after the
// optimizer has stopped repeat its best point with evaluated = 0. The report
// replays the run once more from results.csv alone to name the stop.
#include <algorithm>
#include <cmath>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/ReplayableMinimizer.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace calibrate_rcp_study {
namespace {

// The targets (thesis value, line) in objective order.
struct Target {
  const char* key;
  const char* item;
  double value;
  const char* unit;
  const char* where;
};
const Target kTargets[4] = {
    {"nfd_rest_N", "NFD, default configuration at rest on flat soil A", 158.1, "N",
     "thesis L1070 (Fig. 4.20a); default configuration = flat ground, zero velocity (L2074); sample std 1/(p-1) "
     "(THESIS_CH4 A1)"},
    {"max_slope_deg", "max slope at 90 % slip on six loaded wheels, default configuration, soil A, omega 0.4 rad/s",
     11.0, "deg",
     "thesis L1070 (Fig. 4.20a), criterion L982"},
    {"nfd_slope12_N", "NFD climbing 12 deg, Table 4.4 case 2 soil, T = 0", 153.0, "N", "thesis L1218, Table 4.5 case 2"},
    {"slip_slope12", "slip climbing 12 deg, Table 4.4 case 2 soil, T = 0", 0.87, "1", "thesis L1218, Table 4.5 case 2"},
};

struct FreeParameter {
  std::string name;
  double start = 0, lo = 0, hi = 0;
};

/// What one evaluation measures.
struct Evaluation {
  std::vector<double> x;
  std::vector<double> rest_normal_N;    // per wheel, at rest on flat soil A
  std::vector<double> static_normal_N;  // per wheel, statics of the design pose (StaticWheelLoads)
  std::vector<double> normal12_N;       // per wheel, steady on the 12 deg slope
  double nfd_rest = 0, nfd_rest_population = 0, nfd_static = 0, weight = 0;
  double rest_steady = 0;
  ch4::RunCheck rest_check, check12;
  ch4::SlopeLimit slope;
  double nfd12 = 0, slip12 = 0, steady12 = 0;
  std::vector<double> values() const { return {nfd_rest, slope.max_slope_deg, nfd12, slip12}; }
};

double misfitOf(const std::vector<double>& values, const std::vector<double>& weights) {
  double f = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double r = (values[static_cast<std::size_t>(i)] - kTargets[i].value) / kTargets[i].value;
    f += weights[static_cast<std::size_t>(i)] * r * r;
  }
  return f;
}

struct Settings {
  std::vector<FreeParameter> free;
  std::vector<double> weights;
  std::string algorithm;
  int max_evaluations = 0;
  double x_tolerance = 0, f_tolerance = 0, initial_step = 0;
  double omega = 0.4;
  ch4::RunValidity validity;
  double penalty = 10.0;
};

double violationOf(const Evaluation& e, const Settings& s) {
  return e.rest_check.violation(s.validity) + e.check12.violation(s.validity);
}
bool validOf(const Evaluation& e, const Settings& s) { return violationOf(e, s) == 0.0; }
double objectiveOf(const Evaluation& e, const Settings& s) {
  return misfitOf(e.values(), s.weights) + s.penalty * violationOf(e, s);
}

/// The NLopt run of the settings, replayed (ReplayableMinimizer.hpp).
opt::ReplayOutcome replay(const Settings& s, std::size_t last, const opt::ReplayObjective& value) {
  opt::ReplayableMinimizerOptions o;
  o.algorithm = s.algorithm;
  for (const FreeParameter& p : s.free) {
    o.start.push_back(p.start);
    o.lower.push_back(p.lo);
    o.upper.push_back(p.hi);
  }
  o.initial_step_fraction = s.initial_step;
  o.x_tolerance_abs = s.x_tolerance;
  o.f_tolerance_abs = s.f_tolerance;
  o.max_evaluations = s.max_evaluations;
  return opt::replayMinimizer(o, last, value);
}

class Calibrator {
 public:
  Calibrator(desc::RoverDescription base, Settings settings, terra::Soil soil_flat, terra::Soil soil12,
             double slope12, ch4::SlopeSearch search, ch4::RoverRunOptions run, double rest_duration)
      : base_(std::move(base)),
        s_(std::move(settings)),
        soil_flat_(std::move(soil_flat)),
        soil12_(std::move(soil12)),
        slope12_(slope12),
        search_(search),
        run_(run),
        rest_duration_(rest_duration) {}

  const Settings& settings() const { return s_; }
  const desc::RoverDescription& base() const { return base_; }

  std::vector<std::string> columns() const {
    std::vector<std::string> c{"evaluated"};
    for (const FreeParameter& p : s_.free) c.push_back("x_" + p.name);
    for (const desc::Wheel& w : base_.wheels) c.push_back("rest_" + w.name + "_N");
    for (const desc::Wheel& w : base_.wheels) c.push_back("static_" + w.name + "_N");
    for (const desc::Wheel& w : base_.wheels) c.push_back("slope12_" + w.name + "_N");
    for (const char* n : {"rest_weight_N", "nfd_rest_N", "nfd_rest_population_N", "nfd_static_N", "rest_steady",
                          "max_slope_deg", "slope_bracket_lo_deg", "slope_bracket_hi_deg", "slip_at_lo",
                          "slip_at_hi", "slope_bracketed", "slope_runs", "nfd_slope12_N", "slip_slope12",
                          "slope12_steady", "slope12_stalled", "rest_min_normal_N", "rest_mean_normal_N", "rest_pitch_deg",
                          "slope12_min_normal_N", "slope12_mean_normal_N", "slope12_pitch_deg", "rest_valid",
                          "slope12_valid", "valid", "violation", "r_nfd_rest", "r_max_slope", "r_nfd_slope12",
                          "r_slip_slope12", "misfit", "objective", "best_objective"})
      c.emplace_back(n);
    return c;
  }

  opt::Outputs evaluate(std::size_t k) {
    const std::lock_guard<std::mutex> lock(mutex_);
    loadJournal();
    const opt::ReplayOutcome r = replay(s_, k, [this](std::size_t j, const std::vector<double>& x) -> std::optional<double> {
      return objectiveOf(get(j, x), s_);
    });
    const std::size_t n = std::min(r.calls, cache_.size());
    std::size_t best = 0;
    for (std::size_t j = 1; j < n; ++j)
      if (objective(j) < objective(best)) best = j;
    if (r.calls > k) return row(*cache_[k], true, bestUpTo(k));
    return row(*cache_.at(best), false, objective(best));
  }

 private:
  double objective(std::size_t j) const { return objectiveOf(*cache_[j], s_); }
  double bestUpTo(std::size_t k) const {
    double b = objective(0);
    for (std::size_t j = 1; j <= k; ++j) b = std::min(b, objective(j));
    return b;
  }

  const Evaluation& get(std::size_t j, const std::vector<double>& x) {
    if (cache_.size() <= j) cache_.resize(j + 1);
    auto same = [&](const std::vector<double>& a) {
      for (std::size_t i = 0; i < x.size(); ++i)
        if (std::abs(a[i] - x[i]) > 1e-12 * std::max(1.0, std::abs(x[i]))) return false;
      return true;
    };
    if (!cache_[j] || !same(cache_[j]->x)) cache_[j] = compute(x);
    return *cache_[j];
  }

  Evaluation compute(const std::vector<double>& x) const {
    desc::Assignments a{{"wheel_omega_rad_s", s_.omega}};
    for (std::size_t i = 0; i < x.size(); ++i) a.emplace_back(s_.free[i].name, x[i]);
    const desc::RoverDescription d = desc::applyDesignParameters(base_, a);
    Evaluation e;
    e.x = x;
    // The rest run and the 12 deg climb at once, then the slope search (which
    // runs its probes in parallel itself).
    auto rest = std::async(search_.parallel > 1 ? std::launch::async : std::launch::deferred, [&] {
      ch4::RoverRunOptions o = run_;
      o.duration_s = rest_duration_;
      return ch4::runRover(d, soil_flat_, {}, true, o);
    });
    const ch4::SlopeRun s12 = ch4::runSlope(d, soil12_, slope12_, run_);
    const desc::SimulationResult r = rest.get();
    for (const auto& w : r.steady.wheels) {
      e.rest_normal_N.push_back(w.normal);
      e.weight += w.normal;
    }
    e.nfd_rest = r.steady.nfd_sample;
    e.nfd_rest_population = r.steady.nfd_population;
    e.rest_steady = r.steady.reached ? 1 : 0;
    e.rest_check = ch4::checkRun(r);
    const desc::WheelLoads statics = desc::staticWheelLoads(d, d.scenario.gravity);
    e.static_normal_N = statics.normal_N;
    e.nfd_static = desc::sampleNfd(statics);
    e.nfd12 = s12.nfd_sample_N;
    e.slip12 = s12.slip;
    e.steady12 = s12.steady ? 1 : 0;
    e.check12 = s12.check;
    e.normal12_N = s12.normal_N;
    e.normal12_N.resize(base_.wheels.size(), NAN);
    e.slope = ch4::maxClimbableSlope(d, soil_flat_, search_, run_);
    return e;
  }

  opt::Outputs row(const Evaluation& e, bool evaluated, double best) const {
    const std::vector<std::string> c = columns();
    std::vector<double> v{evaluated ? 1.0 : 0.0};
    v.insert(v.end(), e.x.begin(), e.x.end());
    v.insert(v.end(), e.rest_normal_N.begin(), e.rest_normal_N.end());
    v.insert(v.end(), e.static_normal_N.begin(), e.static_normal_N.end());
    v.insert(v.end(), e.normal12_N.begin(), e.normal12_N.end());
    const auto vals = e.values();
    const ch4::RunValidity& V = s_.validity;
    v.insert(v.end(), {e.weight, e.nfd_rest, e.nfd_rest_population, e.nfd_static, e.rest_steady,
                       e.slope.max_slope_deg, e.slope.lo_deg, e.slope.hi_deg, e.slope.slip_lo, e.slope.slip_hi,
                       e.slope.bracketed ? 1.0 : 0.0, static_cast<double>(e.slope.runs.size()), e.nfd12, e.slip12,
                       e.steady12, e.check12.stalled ? 1.0 : 0.0, e.rest_check.min_normal_N, e.rest_check.mean_normal_N, e.rest_check.pitch_deg,
                       e.check12.min_normal_N, e.check12.mean_normal_N, e.check12.pitch_deg,
                       e.rest_check.valid(V) ? 1.0 : 0.0, e.check12.valid(V) ? 1.0 : 0.0, validOf(e, s_) ? 1.0 : 0.0,
                       violationOf(e, s_)});
    for (int i = 0; i < 4; ++i) v.push_back((vals[static_cast<std::size_t>(i)] - kTargets[i].value) / kTargets[i].value);
    v.push_back(misfitOf(vals, s_.weights));
    v.push_back(objectiveOf(e, s_));
    v.push_back(best);
    opt::Outputs out;
    for (std::size_t i = 0; i < c.size(); ++i) out.emplace_back(c[i], v[i]);
    return out;
  }

  /// Seeds the cache from the journal of this run (or the run it resumes).
  void loadJournal() {
    if (journal_loaded_) return;
    journal_loaded_ = true;
    const auto& path = study::runJournal();
    std::error_code ec;
    if (path.empty() || !std::filesystem::exists(path, ec)) return;
    try {
      const CsvTable t = CsvTable::read(path);
      const std::size_t id = t.column("id"), status = t.column("status"), ev = t.column("evaluated");
      auto col = [&](const std::string& n) { return t.column(n); };
      for (const CsvRow& row : t.rows()) {
        if (row.fields[status] != "ok" || t.number(row, ev) != 1.0) continue;
        Evaluation e;
        for (const FreeParameter& p : s_.free) e.x.push_back(t.number(row, col("x_" + p.name)));
        for (const desc::Wheel& w : base_.wheels) {
          e.rest_normal_N.push_back(t.number(row, col("rest_" + w.name + "_N")));
          e.static_normal_N.push_back(t.number(row, col("static_" + w.name + "_N")));
          e.normal12_N.push_back(t.numberOrNaN(row, col("slope12_" + w.name + "_N")));
        }
        e.weight = t.number(row, col("rest_weight_N"));
        e.nfd_rest = t.number(row, col("nfd_rest_N"));
        e.nfd_rest_population = t.number(row, col("nfd_rest_population_N"));
        e.nfd_static = t.number(row, col("nfd_static_N"));
        e.rest_steady = t.number(row, col("rest_steady"));
        e.slope.max_slope_deg = t.number(row, col("max_slope_deg"));
        e.slope.lo_deg = t.number(row, col("slope_bracket_lo_deg"));
        e.slope.hi_deg = t.number(row, col("slope_bracket_hi_deg"));
        e.slope.slip_lo = t.number(row, col("slip_at_lo"));
        e.slope.slip_hi = t.number(row, col("slip_at_hi"));
        e.slope.bracketed = t.number(row, col("slope_bracketed")) == 1.0;
        e.slope.runs.resize(static_cast<std::size_t>(t.number(row, col("slope_runs"))));
        e.nfd12 = t.number(row, col("nfd_slope12_N"));
        e.slip12 = t.number(row, col("slip_slope12"));
        e.steady12 = t.number(row, col("slope12_steady"));
        e.rest_check.steady = e.rest_steady == 1.0;
        e.rest_check.min_normal_N = t.number(row, col("rest_min_normal_N"));
        e.rest_check.mean_normal_N = t.number(row, col("rest_mean_normal_N"));
        e.rest_check.pitch_deg = t.number(row, col("rest_pitch_deg"));
        e.check12.steady = e.steady12 == 1.0;
        e.check12.stalled = t.number(row, col("slope12_stalled")) == 1.0;
        e.check12.min_normal_N = t.number(row, col("slope12_min_normal_N"));
        e.check12.mean_normal_N = t.number(row, col("slope12_mean_normal_N"));
        e.check12.pitch_deg = t.number(row, col("slope12_pitch_deg"));
        const auto j = static_cast<std::size_t>(t.integer(row, id));
        if (cache_.size() <= j) cache_.resize(j + 1);
        cache_[j] = std::move(e);
      }
    } catch (const Error&) {
      // An unreadable journal only costs time: the evaluations are recomputed.
      cache_.clear();
    }
  }

  desc::RoverDescription base_;
  Settings s_;
  terra::Soil soil_flat_, soil12_;
  double slope12_;
  ch4::SlopeSearch search_;
  ch4::RoverRunOptions run_;
  double rest_duration_;
  std::mutex mutex_;
  bool journal_loaded_ = false;
  std::vector<std::optional<Evaluation>> cache_;
};

/// Settings from the parameters (and the free parameters' bounds and starts
/// from the rover file).
Settings settingsOf(const study::Parameters& p, const desc::RoverDescription& d) {
  Settings s;
  for (const std::string& name : p.texts("free")) {
    const auto it = std::find_if(d.parameters.begin(), d.parameters.end(),
                                 [&](const desc::DesignParameter& q) { return q.name == name; });
    if (it == d.parameters.end())
      throw InputError("free: " + name + " is not a design parameter of " + d.file + " (see rover_describe --list-params)");
    s.free.push_back({name, it->value, it->min, it->max});
  }
  const auto& start = p.numbers("start");
  if (start.size() != s.free.size())
    throw InputError("start: need one value per free parameter (" + std::to_string(s.free.size()) + "), got " +
                     std::to_string(start.size()));
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start[i] < s.free[i].lo || start[i] > s.free[i].hi)
      throw InputError("start: " + s.free[i].name + " = " + formatNumber(start[i]) + " is outside its range [" +
                       formatNumber(s.free[i].lo) + ", " + formatNumber(s.free[i].hi) + "] in " + d.file);
    s.free[i].start = start[i];
  }
  s.weights = p.numbers("weights");
  if (s.weights.size() != 4)
    throw InputError("weights: need 4 values (NFD at rest, max slope, NFD at 12 deg, slip at 12 deg), got " +
                     std::to_string(s.weights.size()));
  s.algorithm = p.text("algorithm");
  const bool fast = p.text("grid") == "fast";
  s.max_evaluations = static_cast<int>(fast ? std::min<long long>(p.integer("max_evaluations"), 3)
                                            : p.integer("max_evaluations"));
  s.x_tolerance = p.number("x_tolerance");
  s.f_tolerance = p.number("f_tolerance");
  s.initial_step = p.number("initial_step");
  s.omega = p.number("omega");
  s.validity.min_load_fraction = p.number("min_load_fraction");
  s.validity.max_pitch_deg = p.number("max_pitch_deg");
  s.penalty = p.number("penalty");
  return s;
}

struct CalibrateRcp : study::Study {
  study::StudyInfo info() const override {
    return {"calibrate_rcp",
            "calibrates the RCP's free geometry (NLopt) to NFD 158.1 N, max slope 11 deg, Table 4.5 case 2 at T = 0",
            "Fig. 4.20a, Table 4.5 (calibration)"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addTexts("free", {"main_com_x_m", "side_bogie_pivot_x_m", "main_com_y_m", "side_bogie_pivot_y_m"}, "-",
               "design parameters calibrated (bounds = the file's min/max)");
    p.addNumbers("start", {0.0, 0.20, 0.60, 0.46}, "m",
                 "start point, one value per free parameter: default the uncalibrated guesses rcp.toml had before "
                 "the calibration (so the calibration run is reproducible after its result was written into the file)")
        .atLeast(-10)
        .atMost(10);
    p.addNumbers("weights", {1.0, 1.0, 1.0, 1.0}, "-",
                 "weights of the squared relative misfits: NFD at rest, max slope, NFD at 12 deg, slip at 12 deg")
        .atLeast(0)
        .atMost(1000);
    p.addNumber("min_load_fraction", 0.10, "-",
                "validity: every wheel's steady normal force >= this fraction of the mean wheel load, in the rest run, "
                "the 12 deg climb and every climb the max-slope search counts")
        .atLeast(0)
        .below(1);
    p.addNumber("max_pitch_deg", 10.0, "deg", "validity: |mean body pitch| relative to the terrain at most this")
        .above(0)
        .atMost(90);
    p.addNumber("penalty", 10.0, "-",
                "objective penalty per unit of validity violation (RunCheck::violation) of the rest and 12 deg runs")
        .atLeast(0)
        .atMost(1e6);
    p.addText("algorithm", "neldermead", "-", "NLopt derivative-free local algorithm")
        .oneOf({"neldermead", "bobyqa", "cobyla", "sbplx"});
    p.addInteger("max_evaluations", 70, "-", "optimizer budget = sweep points").atLeast(1).atMost(1000);
    p.addText("grid", "full", "-", "fast: at most 3 evaluations, 2 s runs, 3 deg slope tolerance (smoke test)")
        .oneOf({"full", "fast"});
    p.addNumber("x_tolerance", 0.003, "m", "NLopt absolute x tolerance").atLeast(1e-6).atMost(1);
    p.addNumber("f_tolerance", 1e-4, "-", "NLopt absolute objective tolerance").atLeast(0).atMost(1);
    p.addNumber("initial_step", 0.15, "-", "initial simplex step, fraction of each bound range").above(0).atMost(1);
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (L976, L1218)").atLeast(0.01).atMost(20);
    p.addText("soil", "A", "-", "soil of the rest and max-slope targets (L1070: soil A, Table 4.1)");
    p.addText("soil_slope12", "table4_4_case2", "-", "soil of the Table 4.5 case 2 target (Table 4.4 case 2, L1218)");
    p.addNumber("slope12_deg", 12.0, "deg", "slope of Table 4.5 case 2 (Table 4.4)").atLeast(0).atMost(45);
    p.addNumber("slip_limit", 0.9, "-", "max-slope failure criterion: steady slip >= this (L982)").above(0).below(1);
    p.addNumber("slope_lo", 6.0, "deg", "bisection bracket, low end").atLeast(0).atMost(45);
    p.addNumber("slope_hi", 19.5, "deg", "bisection bracket, high end").atLeast(0).atMost(45);
    p.addNumber("slope_tolerance", 0.6, "deg",
                "bisection stops at this bracket width (the slope inside it is interpolated linearly in the slip)").above(0).atMost(20);
    p.addInteger("slope_parallel", 2, "-", "slopes simulated at once in each bisection round (threads of one evaluation)")
        .atLeast(1)
        .atMost(16);
    p.addNumber("duration", 4.0, "s", "simulated time of each climb (steady state by the 0.5 s window criterion)")
        .atLeast(1)
        .atMost(60);
    p.addNumber("rest_duration", 2.5, "s",
                "simulated time at rest (settling into the soil; 1.5 s does not reach the window criterion's steady state)").atLeast(0.5).atMost(60);
  }

  static std::shared_ptr<Calibrator> calibrator(const study::Parameters& p, std::vector<std::filesystem::path>* inputs) {
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    desc::RoverDescription d = desc::readRoverDescription(rover_file);
    Settings s = settingsOf(p, d);
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    const auto soil12_file = study::dataFile("soils", p.text("soil_slope12"), ".toml");
    if (inputs) *inputs = {rover_file, soil_file, soil12_file};
    const bool fast = p.text("grid") == "fast";
    ch4::SlopeSearch search;
    search.slip_limit = p.number("slip_limit");
    search.lo_deg = p.number("slope_lo");
    search.hi_deg = p.number("slope_hi");
    search.parallel = static_cast<int>(p.integer("slope_parallel"));
    search.tolerance_deg = fast ? std::max(3.0, p.number("slope_tolerance")) : p.number("slope_tolerance");
    search.require_valid = s.validity;
    if (!(search.lo_deg < search.hi_deg)) throw InputError("slope_lo must be below slope_hi");
    ch4::RoverRunOptions run;
    run.duration_s = fast ? std::min(2.0, p.number("duration")) : p.number("duration");
    const double rest = fast ? std::min(1.0, p.number("rest_duration")) : p.number("rest_duration");
    return std::make_shared<Calibrator>(d, s, ch4::loadRoverSoil(soil_file, d), ch4::loadRoverSoil(soil12_file, d),
                                        p.number("slope12_deg"), search, run, rest);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    std::shared_ptr<Calibrator> c = calibrator(p, &plan.inputs);
    plan.sweep = opt::Sweep::range("evaluation", 0, c->settings().max_evaluations - 1,
                                   static_cast<std::size_t>(c->settings().max_evaluations));
    plan.outputs = c->columns();
    plan.evaluate = [c](const opt::Point& x) { return c->evaluate(x.id()); };
    return plan;
  }

  void report(study::Report& r) const override {
    const auto& p = r.params();
    const CsvTable& t = r.results();
    const desc::RoverDescription d = desc::readRoverDescription(study::dataFile("rovers", p.text("rover"), ".toml"));
    const Settings s = settingsOf(p, d);
    // Evaluations by index (evaluated rows only).
    const std::size_t idc = t.column("id"), stc = t.column("status"), evc = t.column("evaluated"),
                      fc = t.column("objective");
    std::map<std::size_t, const CsvRow*> rows;
    for (const CsvRow& row : t.rows())
      if (row.fields[stc] == "ok" && t.number(row, evc) == 1.0) rows[static_cast<std::size_t>(t.integer(row, idc))] = &row;
    if (rows.empty()) return;
    std::vector<std::size_t> xcol;
    for (const FreeParameter& q : s.free) xcol.push_back(t.column("x_" + q.name));
    const opt::ReplayOutcome rp = replay(s, static_cast<std::size_t>(s.max_evaluations),
                             [&](std::size_t j, const std::vector<double>&) -> std::optional<double> {
                               const auto it = rows.find(j);
                               if (it == rows.end()) return std::nullopt;
                               return t.number(*it->second, fc);
                             });
    std::string stop = rp.stop;
    if (rp.stopped_by_caller)
      stop = "evaluation " + std::to_string(rp.calls) + " missing or failed (replay stopped there)";
    const CsvRow* best = rows.begin()->second;
    const CsvRow* start = rows.count(0) ? rows.at(0) : best;
    for (const auto& [j, row] : rows)
      if (t.number(*row, fc) < t.number(*best, fc)) best = row;

    nlohmann::ordered_json j;
    j["rover"] = d.file;
    j["objective"] =
        "sum_i w_i ((ours_i - thesis_i) / thesis_i)^2 + penalty x (violation of the rest run + violation of the 12 deg "
        "climb)";
    const bool best_valid = t.number(*best, t.column("valid")) == 1.0;
    std::size_t valid_count = 0;
    for (const auto& [k, row] : rows)
      if (t.number(*row, t.column("valid")) == 1.0) ++valid_count;
    j["validity"] = {{"min_load_fraction", s.validity.min_load_fraction},
                     {"max_pitch_deg", s.validity.max_pitch_deg},
                     {"penalty", s.penalty},
                     {"max_slope_counts_valid_climbs_only", true},
                     {"valid_evaluations", valid_count},
                     {"valid_at_best", best_valid},
                     {"violation_at_best", t.number(*best, t.column("violation"))},
                     {"rest_min_normal_N", t.number(*best, t.column("rest_min_normal_N"))},
                     {"slope12_min_normal_N", t.number(*best, t.column("slope12_min_normal_N"))},
                     {"rest_pitch_deg", t.number(*best, t.column("rest_pitch_deg"))},
                     {"slope12_pitch_deg", t.number(*best, t.column("slope12_pitch_deg"))}};
    nlohmann::ordered_json loads = nlohmann::ordered_json::object();
    for (const desc::Wheel& w : d.wheels)
      loads[w.name] = {{"static_N", t.number(*best, t.column("static_" + w.name + "_N"))},
                       {"rest_N", t.number(*best, t.column("rest_" + w.name + "_N"))},
                       {"slope12_N", t.numberOrNaN(*best, t.column("slope12_" + w.name + "_N"))}};
    j["wheel_loads_at_best"] = loads;
    const std::string validity_note =
        std::string("; best evaluation valid: ") + (best_valid ? "yes" : "no") + " (every wheel >= " +
        formatNumber(s.validity.min_load_fraction) + " x mean load, |pitch| <= " + formatNumber(s.validity.max_pitch_deg) +
        " deg, steady, 12 deg climb not stalled; smallest 12 deg wheel load " + formatNumber(t.number(*best, t.column("slope12_min_normal_N"))) +
        " N)";
    nlohmann::ordered_json targets = nlohmann::ordered_json::array();
    std::vector<study::ThesisComparisonRow> cmp;
    for (int i = 0; i < 4; ++i) {
      const double ours = t.number(*best, t.column(kTargets[i].key));
      const double at_start = t.number(*start, t.column(kTargets[i].key));
      targets.push_back({{"name", kTargets[i].key},
                         {"item", kTargets[i].item},
                         {"thesis", kTargets[i].value},
                         {"unit", kTargets[i].unit},
                         {"where", kTargets[i].where},
                         {"weight", s.weights[static_cast<std::size_t>(i)]},
                         {"start", at_start},
                         {"reached", ours},
                         {"relative_residual", (ours - kTargets[i].value) / kTargets[i].value}});
      cmp.push_back(study::calibrationRow(kTargets[i].item, kTargets[i].value, ours, kTargets[i].unit,
                                          std::string("calibrate_rcp; ") + kTargets[i].where + validity_note));
    }
    j["targets"] = targets;
    nlohmann::ordered_json free = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < s.free.size(); ++i)
      free.push_back({{"name", s.free[i].name},
                      {"start", s.free[i].start},
                      {"min", s.free[i].lo},
                      {"max", s.free[i].hi},
                      {"final", t.number(*best, xcol[i])}});
    j["free_parameters"] = free;
    j["objective_start"] = t.number(*start, fc);
    j["objective_final"] = t.number(*best, fc);
    j["misfit_final"] = t.number(*best, t.column("misfit"));
    j["best_evaluation"] = t.integer(*best, idc);
    j["optimizer"] = {{"library", "NLopt"},
                      {"algorithm", "LN_" + s.algorithm},
                      {"max_evaluations", s.max_evaluations},
                      {"evaluations", rows.size()},
                      {"x_tolerance_abs", s.x_tolerance},
                      {"f_tolerance_abs", s.f_tolerance},
                      {"initial_step_fraction", s.initial_step},
                      {"stop", stop}};
    j["static_nfd_at_best_N"] = t.number(*best, t.column("nfd_static_N"));
    writeFileAtomic(r.dir() / "calibration.json", j.dump(2) + "\n");
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", cmp);

    PlotSpec ps{"calibrate_rcp: objective vs evaluation", "Evaluation", "Objective (weighted squared relative misfits)",
                {}, "top right", {"set logscale y"}};
    PlotSeries all{"evaluation", {}, {}, "points"}, run{"best so far", {}, {}, "lines"};
    double b = INFINITY;
    for (const auto& [k, row] : rows) {
      const double f = t.number(*row, fc);
      b = std::min(b, f);
      all.x.push_back(static_cast<double>(k));
      all.y.push_back(std::max(f, 1e-12));
      run.x.push_back(static_cast<double>(k));
      run.y.push_back(std::max(b, 1e-12));
    }
    ps.series = {all, run};
    r.plot("objective", ps);
  }
};

}  // namespace

ROVER_STUDY(CalibrateRcp);

}  // namespace calibrate_rcp_study
