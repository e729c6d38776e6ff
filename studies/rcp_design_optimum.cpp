// rcp_design_optimum: the design of a described rover (default the RCP) that
// optimizes one steady-state performance measure of the quasi-static 3-D
// model (solveQuasiStatic), over a few of the description's named design
// parameters (issue 16, items 3-5, first slice).
//
// Global phase: a seeded Latin hypercube over the design box; its points are
// this study's sweep points, so results.csv holds every screening evaluation
// (design, objective, constraint values, status; a design without a steady
// state, e.g. a wheel lifting off, is a failed point with the reason).
// Local phase (in report(), after the sweep): NLopt BOBYQA from the best of
// the screening points and the default design, still on the quasi-static
// model, with the constraints as a penalty (BoundedSearch.hpp). Outputs:
// history.csv (local evaluations), best.json, best.set (the best design as
// `--set name=value` lines for rover_sim / rover_describe), a convergence
// plot and design-vs-objective scatter plots.
//
// Objectives (documented choices where the thesis is silent):
//   min_nfd    NFD (Eq. 4.2, the sample form the thesis's numbers match,
//              THESIS_CH4 A1) on the slope, wheels at the description's
//              motor rates (RCP: 0.4 rad/s, L976)
//   max_slope  steepest slope with rover slip < 0.9 (maxClimbableSlopeQuasiStatic)
//   max_dbp    drawbar pull on the slope at a prescribed 60 % slip: body
//              velocity 0.4 x the mean rim speed omega r of the motors
//   min_slip   rover slip on the slope
//   min_energy energy per metre on the slope, sum_k T_k omega_k / V
//              (RcpModels.hpp: mechanical shaft energy; motor and electrical
//              losses are not modelled, documented choice)
// Variable torque_ratio (not a description parameter: the study's own): the
// wheels become torque-controlled with the front -> middle -> rear split
// alpha^axle (RcpModels.hpp), the total torque the one that climbs steadily
// at torque_speed_m_s; max_dbp is refused with it (the drawbar pull is zero
// by construction), max_slope bisects on the torque-split climb.
// Constraints: every normal force > 0 (solveQuasiStatic fails on lift-off:
// min_normal_N is the margin), every velocity motor's torque <= T_lim
// (motor_torque_margin_Nm; only when the description has velocity motors).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/BoundedSearch.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RimSpeed.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/quasistatic/ClimbableSlope.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/RcpModels.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
namespace qs = rover::quasistatic;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace rcp_design_optimum_study {
namespace {

// Objective name -> the key of its value in best.json and results.csv, and
// whether it is maximized.
struct ObjectiveSpec {
  const char* key;
  bool maximize;
  const char* label;
};
const std::map<std::string, ObjectiveSpec> kObjectives = {
    {"min_nfd", {"nfd_sample_N", false, "NFD (sample) [N]"}},
    {"max_slope", {"max_slope_deg", true, "Max. climbable slope [deg]"}},
    {"max_dbp", {"drawbar_pull_N", true, "Drawbar pull at 60 % slip [N]"}},
    {"min_slip", {"slip", false, "Rover slip [-]"}},
    {"min_energy", {"energy_J_per_m", false, "Energy per metre (shaft) [J/m]"}},
};
namespace ch4 = rover::study::chapter4;
// The study's own design variable (RcpModels.hpp) and its default range
// (documented choice: a factor 4 either way, the Chapter 3 alpha_sweep range).
constexpr const char* kTorqueRatio = "torque_ratio";
constexpr double kTorqueRatioMin = 0.25, kTorqueRatioMax = 4.0;

// The design problem, built from the parameters (plan() and report()).
struct Problem {
  description::RoverDescription base;
  std::filesystem::path rover_file, soil_file;
  std::string objective;
  ObjectiveSpec spec{};
  std::vector<std::string> names;
  std::vector<double> lo, hi, defaults;
  qs::QuasiStaticScenario scenario;
  bool has_torque_limit = false;
  qs::ClimbableSlopeOptions climb;
  int torque_ratio = -1;        // index of torque_ratio in names, -1: the description's drive
  double torque_speed = 0.05;   // [m/s] body speed of the torque-split steady state
};

Problem load(const study::Parameters& p) {
  Problem pr;
  pr.objective = p.text("objective");
  const auto it = kObjectives.find(pr.objective);
  if (it == kObjectives.end())
    throw InputError("parameter 'objective': '" + pr.objective +
                     "' is not one of min_nfd, max_slope, max_dbp, min_slip, min_energy");
  pr.spec = it->second;
  pr.rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
  pr.base = description::readRoverDescription(pr.rover_file);
  pr.soil_file = study::dataFile("soils", p.text("soil"), ".toml");
  for (const std::string& v : p.texts("variables")) {
    // "name" or "name:min:max" (bounds inside the parameter's own range).
    std::string name = v;
    double lo = NAN, hi = NAN;
    if (const auto c = v.find(':'); c != std::string::npos) {
      name = v.substr(0, c);
      const std::string rest = v.substr(c + 1);
      const auto c2 = rest.find(':');
      char* end = nullptr;
      if (c2 == std::string::npos) throw InputError("parameter 'variables': '" + v + "' is not name or name:min:max");
      lo = std::strtod(rest.substr(0, c2).c_str(), &end);
      if (*end) throw InputError("parameter 'variables': bad min in '" + v + "'");
      hi = std::strtod(rest.substr(c2 + 1).c_str(), &end);
      if (*end) throw InputError("parameter 'variables': bad max in '" + v + "'");
    }
    if (name == kTorqueRatio) {
      if (std::isnan(lo)) {
        lo = kTorqueRatioMin;
        hi = kTorqueRatioMax;
      }
      if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && lo < hi))
        throw InputError("parameter 'variables': bounds of 'torque_ratio' must satisfy 0 < min < max");
      if (pr.torque_ratio >= 0) throw InputError("parameter 'variables': 'torque_ratio' given twice");
      pr.torque_ratio = static_cast<int>(pr.names.size());
      pr.names.push_back(name);
      pr.lo.push_back(lo);
      pr.hi.push_back(hi);
      pr.defaults.push_back(std::clamp(1.0, lo, hi));  // equal torques
      continue;
    }
    const int k = pr.base.parameter(name);
    if (k < 0) {
      std::string known;
      for (const auto& d : pr.base.parameters) known += (known.empty() ? "" : ", ") + d.name;
      known += std::string(", ") + kTorqueRatio + " (the study's)";
      throw InputError("parameter 'variables': the rover has no design parameter '" + name + "'; known: " + known);
    }
    if (std::find(pr.names.begin(), pr.names.end(), name) != pr.names.end())
      throw InputError("parameter 'variables': '" + name + "' given twice");
    const description::DesignParameter& d = pr.base.parameters[static_cast<std::size_t>(k)];
    if (std::isnan(lo)) {
      lo = d.min;
      hi = d.max;
    }
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi && lo >= d.min && hi <= d.max))
      throw InputError("parameter 'variables': bounds of '" + name + "' must satisfy " + std::to_string(d.min) +
                       " <= min < max <= " + std::to_string(d.max));
    pr.names.push_back(name);
    pr.lo.push_back(lo);
    pr.hi.push_back(hi);
    pr.defaults.push_back(std::clamp(d.default_value, lo, hi));
  }
  pr.scenario.slope_deg = p.number("slope_deg");
  pr.climb.tolerance_deg = p.number("slope_tolerance_deg");
  pr.scenario.gravity = pr.base.scenario.gravity;
  pr.scenario.soil = terra::loadSoil(pr.soil_file);
  pr.torque_speed = p.number("torque_speed_m_s");
  if (pr.torque_ratio >= 0 && p.integer("dynamic_local_evals") > 0)
    throw InputError("parameter 'dynamic_local_evals': the dynamic local phase is for the description's drive; "
                     "with torque_ratio each dynamic evaluation would need the quasi-static torques first (not offered)");
  if (pr.torque_ratio >= 0 && pr.objective == "max_dbp")
    throw InputError("parameter 'objective': max_dbp is not offered with the variable torque_ratio (the torque-split "
                     "steady state has zero drawbar pull by construction)");
  for (const auto& m : pr.base.motors)
    if (m.kind == description::Motor::Kind::Velocity && pr.torque_ratio < 0) pr.has_torque_limit = true;
  return pr;
}

// One evaluation of a design: the objective and the constraint values.
struct Evaluation {
  double objective = 0.0;       // natural units, sign as named (max_* larger is better)
  double min_normal_N = 0.0;    // lift-off margin
  double torque_margin_Nm = std::numeric_limits<double>::infinity();  // min over velocity motors of T_lim - T
  double nfd_sample_N = 0.0, rover_slip = 0.0, slope_deg = 0.0, energy_J_per_m = 0.0;
  double total_torque_Nm = std::numeric_limits<double>::quiet_NaN();  // torque split only
  std::vector<double> wheel_torques_Nm;                                // torque split only
  double body_speed_m_s = 0.0;
  int solves = 0;
  bool feasible() const { return min_normal_N > 0.0 && torque_margin_Nm >= 0.0; }
};

// The description of design x (torque_ratio is not one of its parameters).
description::RoverDescription designOf(const Problem& pr, const std::vector<double>& x) {
  description::Assignments a;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (static_cast<int>(k) != pr.torque_ratio) a.emplace_back(pr.names[k], x[k]);
  return description::applyDesignParameters(pr.base, a);
}

Evaluation evaluate(const Problem& pr, const std::vector<double>& x) {
  const description::RoverDescription d = designOf(pr, x);
  Evaluation e;
  qs::QuasiStaticResult r;
  qs::QuasiStaticScenario s = pr.scenario;
  if (pr.torque_ratio >= 0) {
    const double alpha = x[static_cast<std::size_t>(pr.torque_ratio)];
    ch4::TorqueSplitState st;
    if (pr.objective == "max_slope") {
      const ch4::TorqueSplitSlope c =
          ch4::maxClimbableSlopeTorqueSplit(d, s, alpha, pr.torque_speed, pr.climb.tolerance_deg, pr.climb.slip_limit,
                                            pr.climb.max_slope_deg);
      st = c.state;
      e.objective = e.slope_deg = c.slope_deg;
      e.solves = c.solves;
    } else {
      st = ch4::solveTorqueSplit(d, s, alpha, pr.torque_speed);
      e.slope_deg = s.slope_deg;
      e.solves = st.solves;
    }
    r = st.state;
    e.total_torque_Nm = st.total_torque_Nm;
    e.wheel_torques_Nm = st.wheel_torques_Nm;
    e.energy_J_per_m = ch4::energyPerMetre(r);
    if (pr.objective == "min_nfd") e.objective = r.nfd_sample_N;
    else if (pr.objective == "min_slip") e.objective = r.rover_slip;
    else if (pr.objective == "min_energy") e.objective = e.energy_J_per_m;
  } else if (pr.objective == "max_slope") {
    const qs::ClimbableSlope c = qs::maxClimbableSlopeQuasiStatic(d, s, pr.climb);
    r = c.state;
    e.objective = c.slope_deg;
    e.slope_deg = c.slope_deg;
    e.solves = c.solves;
  } else {
    if (pr.objective == "max_dbp") s.body_velocity = 0.4 * description::meanRimSpeed(d);  // 60 % slip
    r = qs::solveQuasiStatic(d, s);
    e.slope_deg = s.slope_deg;
    e.solves = 1;
    e.energy_J_per_m = ch4::energyPerMetre(r);
    e.objective = pr.objective == "min_nfd"    ? r.nfd_sample_N
                  : pr.objective == "max_dbp"  ? r.drawbar_pull_N
                  : pr.objective == "min_slip" ? r.rover_slip
                                               : e.energy_J_per_m;
  }
  if (pr.objective == "max_slope" && pr.torque_ratio < 0) e.energy_J_per_m = ch4::energyPerMetre(r);
  e.body_speed_m_s = r.body_speed_m_s;
  e.nfd_sample_N = r.nfd_sample_N;
  e.rover_slip = r.rover_slip;
  e.min_normal_N = std::numeric_limits<double>::infinity();
  for (const auto& w : r.wheels) e.min_normal_N = std::min(e.min_normal_N, w.normal_N);
  for (const auto& m : d.motors) {
    if (m.kind != description::Motor::Kind::Velocity) continue;
    for (std::size_t k = 0; k < d.wheels.size(); ++k)
      if (d.wheels[k].joint == m.joint)
        e.torque_margin_Nm = std::min(e.torque_margin_Nm, m.T_lim - r.wheels[k].motor_torque_Nm);
  }
  return e;
}

// The value BOBYQA minimizes: the objective with the sign of a minimization.
double minimized(const Problem& pr, double objective) { return pr.spec.maximize ? -objective : objective; }

// A design without a steady state or violating a constraint: worse than any
// feasible design (objectives are O(1)-O(1e3)), larger the more it violates.
double penalty(double violation) { return 1e6 + violation; }

std::string numberText(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// One dynamic run of design d on `slope_deg` as rover_sim runs it
// (chapter4::runRover: Azimi damping 600 N s/m for the start-up when the
// soil gives none, corrector tolerance 1e-12); body_velocity NaN: free.
description::SimulationResult runDynamic(const Problem& pr, const description::RoverDescription& d, double slope_deg,
                                         double body_velocity, double duration) {
  description::TerrainSpec terrain;
  terrain.kind = description::TerrainSpec::Kind::Slope;
  terrain.slope_deg = slope_deg;
  ch4::RoverRunOptions ro;
  ro.duration_s = duration;
  ro.body_velocity = body_velocity;
  return ch4::runRover(d, ch4::withRoverDamping(pr.scenario.soil), terrain, false, ro);
}

// The steepest slope design d climbs dynamically (bisection of rover_sim
// runs, slip limit 0.9, L982; bracket 6-19.5 deg, two probes per round).
ch4::SlopeLimit dynamicMaxSlope(const Problem& pr, const description::RoverDescription& d, double duration,
                                double tolerance_deg) {
  ch4::SlopeSearch search;
  search.tolerance_deg = tolerance_deg;
  ch4::RoverRunOptions ro;
  ro.duration_s = duration;
  return ch4::maxClimbableSlope(d, ch4::withRoverDamping(pr.scenario.soil), search, ro);
}

// The objective of design x in the dynamic model (description drive):
// max_slope by the dynamic bisection of chapter4::maxClimbableSlope (slip
// limit 0.9, L982), the others from one run on the objective's slope.
struct DynamicEvaluation {
  double objective = std::numeric_limits<double>::quiet_NaN();
  bool steady = false;
  double slip = std::numeric_limits<double>::quiet_NaN(), nfd = std::numeric_limits<double>::quiet_NaN();
  double min_normal_N = std::numeric_limits<double>::quiet_NaN(), energy = std::numeric_limits<double>::quiet_NaN();
  int runs = 0;
};
DynamicEvaluation evaluateDynamic(const Problem& pr, const std::vector<double>& x, double duration,
                                  double slope_tolerance_deg) {
  const description::RoverDescription d = designOf(pr, x);
  DynamicEvaluation e;
  if (pr.objective == "max_slope") {
    const ch4::SlopeLimit lim = dynamicMaxSlope(pr, d, duration, slope_tolerance_deg);
    e.objective = lim.max_slope_deg;
    e.steady = lim.bracketed;
    e.slip = lim.slip_lo;
    e.runs = static_cast<int>(lim.runs.size());
    return e;
  }
  const double V = pr.objective == "max_dbp" ? 0.4 * description::meanRimSpeed(d) : std::numeric_limits<double>::quiet_NaN();
  const description::SimulationResult sim = runDynamic(pr, d, pr.scenario.slope_deg, V, duration);
  const auto& st = sim.steady;
  e.runs = 1;
  e.steady = st.reached;
  e.slip = st.rover_slip;
  e.nfd = st.nfd_sample;
  e.min_normal_N = std::numeric_limits<double>::infinity();
  for (const auto& w : st.wheels) e.min_normal_N = std::min(e.min_normal_N, w.normal);
  try {
    e.energy = ch4::dynamicEnergyPerMetre(d, st);
  } catch (const Error&) {
  }
  e.objective = pr.objective == "min_nfd"    ? st.nfd_sample
                : pr.objective == "min_slip" ? st.rover_slip
                : pr.objective == "max_dbp"  ? st.drawbar_pull
                                             : e.energy;
  return e;
}

struct RcpDesignOptimum : study::Study {
  study::StudyInfo info() const override {
    return {"rcp_design_optimum",
            "Design of a described rover optimizing a quasi-static steady-state objective (Latin hypercube + NLopt "
            "BOBYQA over named design parameters)",
            "Sections 4.10-4.11 (design for slopes; CoM forward + 60 N m bogie torque, 14.5 deg)"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("objective", "max_slope", "-",
              "min_nfd | max_slope | max_dbp | min_slip | min_energy (shaft energy per metre, no motor losses)");
    p.addText("rover", "rcp", "-", "rover description (name in data/rovers/ or path)");
    p.addText("soil", "A", "-", "soil (name in data/soils/ or path)");
    p.addNumber("slope_deg", 10.0, "deg", "slope of min_nfd, max_dbp, min_slip (max_slope ignores it)")
        .atLeast(0)
        .atMost(45);
    p.addNumber("slope_tolerance_deg", 0.01, "deg",
                "max_slope: bisection stops at this bracket width (the objective's resolution: it is piecewise "
                "constant on this scale, which is also what stops BOBYQA)")
        .atLeast(1e-6)
        .atMost(1);
    p.addTexts("variables", {"payload_x_m", "bogie_torque_Nm"}, "-",
               "design parameters of the description, each 'name' (its own min/max) or 'name:min:max'");
    p.addNumber("torque_speed_m_s", 0.05, "m/s",
                "variable torque_ratio: body speed of the torque-split steady state (free with constant torques; "
                "enters only through the wheel model's 1 mm/s speed regularization)")
        .above(0)
        .atMost(1);
    p.addInteger("screen_points", 64, "-", "Latin hypercube size of the global phase").atLeast(1).atMost(100000);
    p.addInteger("local_evals", 60, "-", "evaluation budget of the local phase (BOBYQA)").atLeast(1).atMost(100000);
    p.addNumber("verify_duration", 4.0, "s",
                "dynamic verification of the best design (simulateRover, as rover_sim) over this long; 0: none")
        .atLeast(0)
        .atMost(60);
    p.addInteger("dynamic_local_evals", 0, "-",
                 "dynamic local phase: BOBYQA on the dynamic model (simulateRover; max_slope: a dynamic slope "
                 "bisection per evaluation) from the best dynamic_starts quasi-static designs, this many dynamic "
                 "evaluations in all; 0: none")
        .atLeast(0)
        .atMost(1000);
    p.addInteger("dynamic_starts", 2, "-", "dynamic local phase: quasi-static designs it starts from").atLeast(1).atMost(10);
    p.addNumber("dynamic_slope_tolerance_deg", 0.2, "deg",
                "max_slope: bracket width of the dynamic slope bisections (dynamic phase, verification)")
        .above(0)
        .atMost(2);
    p.addInteger("verify_max_slope", 1, "-",
                 "max_slope: 1 = also find the best design's (and the thesis design's) max slope by dynamic "
                 "bisection and write thesis_comparison.csv (RCP); 0: no")
        .atLeast(0)
        .atMost(1);
    p.addNumber("local_xtol", 1e-3, "-", "local stop: step below this fraction of each variable's range")
        .above(0)
        .atMost(0.5);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const Problem pr = load(p);
    study::Plan plan;
    plan.inputs = {pr.rover_file, pr.soil_file};
    std::vector<opt::Interval> box;
    for (std::size_t k = 0; k < pr.names.size(); ++k) box.push_back({pr.names[k], pr.lo[k], pr.hi[k]});
    plan.sweep = opt::Sweep::latinHypercube(box, static_cast<std::size_t>(p.integer("screen_points")),
                                            static_cast<std::uint64_t>(p.integer("seed")));
    plan.outputs = {pr.spec.key,  "objective_minimized", "feasible", "steady_state", "min_normal_N",
                    "nfd_sample_N", "rover_slip",   "slope_deg",          "solves", "energy_J_per_m"};
    if (pr.has_torque_limit) plan.outputs.push_back("motor_torque_margin_Nm");
    if (pr.torque_ratio >= 0) plan.outputs.push_back("total_torque_Nm");
    // min_nfd's objective column is nfd_sample_N itself: once.
    auto dedup = [](opt::Outputs out) {
      for (std::size_t k = 1; k < out.size(); ++k)
        if (out[k].first == out[0].first) out.erase(out.begin() + static_cast<std::ptrdiff_t>(k--));
      return out;
    };
    plan.outputs = [&] {
      std::vector<std::string> o;
      for (const auto& n : plan.outputs)
        if (std::find(o.begin(), o.end(), n) == o.end()) o.push_back(n);
      return o;
    }();
    plan.evaluate = [pr, dedup](const opt::Point& x) -> opt::Outputs {
      std::vector<double> v;
      for (const auto& n : pr.names) v.push_back(x.number(n));
      const double nan = std::numeric_limits<double>::quiet_NaN();
      // A design without a steady state is an infeasible design, not a failed
      // point (the run's exit status 1 is for failures of the machinery): its
      // row says steady_state = 0, the objective and constraint values nan.
      try {
        const Evaluation e = evaluate(pr, v);
        opt::Outputs out = {{pr.spec.key, e.objective},
                            {"objective_minimized", e.feasible() ? minimized(pr, e.objective) : penalty(0.0)},
                            {"feasible", e.feasible() ? 1.0 : 0.0},
                            {"steady_state", 1.0},
                            {"min_normal_N", e.min_normal_N},
                            {"nfd_sample_N", e.nfd_sample_N},
                            {"rover_slip", e.rover_slip},
                            {"slope_deg", e.slope_deg},
                            {"solves", static_cast<double>(e.solves)},
                            {"energy_J_per_m", e.energy_J_per_m}};
        if (pr.has_torque_limit) out.emplace_back("motor_torque_margin_Nm", e.torque_margin_Nm);
        if (pr.torque_ratio >= 0) out.emplace_back("total_torque_Nm", e.total_torque_Nm);
        return dedup(out);
      } catch (const ComputationError&) {
        opt::Outputs out = {{pr.spec.key, nan},   {"objective_minimized", penalty(0.0)},
                            {"feasible", 0.0},    {"steady_state", 0.0},
                            {"min_normal_N", nan}, {"nfd_sample_N", nan},
                            {"rover_slip", nan},  {"slope_deg", nan},
                            {"solves", nan},      {"energy_J_per_m", nan}};
        if (pr.has_torque_limit) out.emplace_back("motor_torque_margin_Nm", nan);
        if (pr.torque_ratio >= 0) out.emplace_back("total_torque_Nm", nan);
        return dedup(out);
      }
    };
    return plan;
  }

  void report(study::Report& r) const override;
};

void RcpDesignOptimum::report(study::Report& r) const {
  const Problem pr = load(r.params());
  const CsvTable& t = r.results();
  const std::size_t status = t.column("status"), fc = t.column("objective_minimized"), oc = t.column(pr.spec.key),
                    tc = t.column("eval_time_s"), feas = t.column("feasible");
  auto feasibleRow = [&](const CsvRow& row) { return row.fields[status] == "ok" && t.number(row, feas) > 0.5; };
  std::vector<std::size_t> vc;
  for (const auto& n : pr.names) vc.push_back(t.column(n));

  // Best screening point (feasible, ok).
  std::vector<double> best_screen;
  double best_screen_f = std::numeric_limits<double>::infinity(), screen_time = 0.0;
  int screen_ok = 0, screen_feasible = 0;
  for (const CsvRow& row : t.rows()) {
    if (!row.fields[tc].empty()) screen_time += t.number(row, tc);
    if (row.fields[status] != "ok") continue;
    ++screen_ok;
    if (!feasibleRow(row)) continue;
    ++screen_feasible;
    const double f = t.number(row, fc);
    if (f < best_screen_f) {
      best_screen_f = f;
      best_screen.clear();
      for (std::size_t c : vc) best_screen.push_back(t.number(row, c));
    }
  }

  // The default design, evaluated here (it is not a screening point).
  auto objectiveOf = [&](const std::vector<double>& x, Evaluation& e, std::string& error) -> double {
    try {
      e = evaluate(pr, x);
      if (e.feasible()) return minimized(pr, e.objective);
      return penalty(std::max(0.0, -e.min_normal_N) + std::max(0.0, -e.torque_margin_Nm));
    } catch (const ComputationError& ex) {
      error = ex.what();
      return penalty(0.0);
    }
  };
  Evaluation default_eval;
  std::string default_error;
  const double default_f = objectiveOf(pr.defaults, default_eval, default_error);

  std::vector<double> start = best_screen;
  double start_f = best_screen_f;
  std::string start_from = "screening";
  if (start.empty() || default_f < best_screen_f) {
    start = pr.defaults;
    start_f = default_f;
    start_from = "default";
  }
  if (start_f >= penalty(0.0))
    throw ComputationError("rcp_design_optimum: no feasible design among the " + std::to_string(t.rows().size()) +
                           " screening points and the default design");

  // Local phase, every evaluation recorded.
  std::ostringstream hist;
  hist << "evaluation";
  for (const auto& n : pr.names) hist << ',' << n;
  hist << ',' << pr.spec.key
       << ",objective_minimized,min_normal_N,nfd_sample_N,rover_slip,energy_J_per_m,feasible,model,time_s,error\n";
  int evals = 0;
  std::vector<double> conv_x, conv_best, conv_f;
  std::vector<std::vector<double>> local_x;
  std::vector<double> local_obj;
  double running = start_f;
  const auto local_start = std::chrono::steady_clock::now();
  auto f = [&](const std::vector<double>& x) {
    const auto t0 = std::chrono::steady_clock::now();
    Evaluation e;
    std::string error;
    const double v = objectiveOf(x, e, error);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++evals;
    hist << evals;
    for (double xi : x) hist << ',' << numberText(xi);
    const bool ok = error.empty();
    for (char& c : error)
      if (c == ',' || c == '\n' || c == '"') c = ';';
    hist << ',' << (ok ? numberText(e.objective) : "") << ',' << numberText(v) << ','
         << (ok ? numberText(e.min_normal_N) : "") << ',' << (ok ? numberText(e.nfd_sample_N) : "") << ','
         << (ok ? numberText(e.rover_slip) : "") << ',' << (ok ? numberText(e.energy_J_per_m) : "") << ','
         << (ok && e.feasible() ? 1 : 0) << ",quasi_static,"
         << numberText(dt) << ',' << error << '\n';
    running = std::min(running, v);
    conv_x.push_back(evals);
    conv_best.push_back(running);
    conv_f.push_back(v);
    if (ok && e.feasible()) {
      local_x.push_back(x);
      local_obj.push_back(e.objective);
    }
    return v;
  };
  opt::LocalSearchOptions lo;
  lo.max_evaluations = static_cast<int>(r.params().integer("local_evals"));
  lo.x_rel_tolerance = r.params().number("local_xtol");
  const opt::LocalSearchResult best = opt::localBoundedSearch(f, start, pr.lo, pr.hi, lo);
  const double local_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - local_start).count();
  std::vector<double> best_x = best.x;
  double best_f = best.f;
  if (start_f <= best_f) {  // never worse than the start (BOBYQA's evaluations include x0)
    best_x = start;
    best_f = start_f;
  }
  Evaluation be;
  std::string be_error;
  objectiveOf(best_x, be, be_error);

  // Dynamic local phase (issue 16 item 4): BOBYQA on the dynamic model from
  // the best few distinct quasi-static designs (5 % of a range apart at
  // least), a small budget; history.csv rows say model = dynamic.
  const double verify_s = r.params().number("verify_duration");
  const double dyn_tol = r.params().number("dynamic_slope_tolerance_deg");
  const int dyn_budget = static_cast<int>(r.params().integer("dynamic_local_evals"));
  nlohmann::ordered_json dynamic_local = nullptr;
  std::vector<double> verify_x = best_x;
  Evaluation verify_e = be;
  if (dyn_budget > 0) {
    const double duration = verify_s > 0.0 ? verify_s : 4.0;
    std::vector<std::pair<double, std::vector<double>>> cands = {{best_f, best_x}};
    for (std::size_t k = 0; k < local_x.size(); ++k) cands.emplace_back(minimized(pr, local_obj[k]), local_x[k]);
    for (const CsvRow& row : t.rows())
      if (feasibleRow(row)) {
        std::vector<double> xs;
        for (std::size_t c : vc) xs.push_back(t.number(row, c));
        cands.emplace_back(t.number(row, fc), xs);
      }
    std::stable_sort(cands.begin(), cands.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
    std::vector<std::vector<double>> starts;
    const auto want = static_cast<std::size_t>(r.params().integer("dynamic_starts"));
    for (const auto& [fv, xs] : cands) {
      if (starts.size() >= want) break;
      bool distinct = true;
      for (const auto& st : starts) {
        bool far = false;
        for (std::size_t k = 0; k < xs.size(); ++k) far = far || std::abs(xs[k] - st[k]) > 0.05 * (pr.hi[k] - pr.lo[k]);
        distinct = distinct && far;
      }
      if (distinct) starts.push_back(xs);
    }
    double dyn_best_f = std::numeric_limits<double>::infinity();
    std::vector<double> dyn_best_x;
    int dyn_evals = 0, dyn_runs = 0;
    const auto dyn_t0 = std::chrono::steady_clock::now();
    auto fdyn = [&](const std::vector<double>& x) {
      const auto t0 = std::chrono::steady_clock::now();
      DynamicEvaluation e;
      std::string error;
      try {
        e = evaluateDynamic(pr, x, duration, dyn_tol);
      } catch (const ComputationError& ex) {
        error = ex.what();
      }
      dyn_runs += e.runs;
      const bool ok = error.empty() && e.steady && std::isfinite(e.objective);
      const double v = ok ? minimized(pr, e.objective) : penalty(0.0);
      ++evals;
      ++dyn_evals;
      hist << evals;
      for (double xi : x) hist << ',' << numberText(xi);
      for (char& c : error)
        if (c == ',' || c == '\n' || c == '"') c = ';';
      if (error.empty() && !e.steady) error = "no dynamic steady state";
      hist << ',' << (std::isfinite(e.objective) ? numberText(e.objective) : "") << ',' << numberText(v) << ','
           << (std::isfinite(e.min_normal_N) ? numberText(e.min_normal_N) : "") << ','
           << (std::isfinite(e.nfd) ? numberText(e.nfd) : "") << ',' << (std::isfinite(e.slip) ? numberText(e.slip) : "")
           << ',' << (std::isfinite(e.energy) ? numberText(e.energy) : "") << ',' << (ok ? 1 : 0) << ",dynamic,"
           << numberText(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) << ',' << error
           << '\n';
      if (v < dyn_best_f) {
        dyn_best_f = v;
        dyn_best_x = x;
      }
      return v;
    };
    nlohmann::ordered_json start_list = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < starts.size(); ++i) {
      opt::LocalSearchOptions dlo;
      dlo.max_evaluations = dyn_budget / static_cast<int>(starts.size()) +
                            (i == 0 ? dyn_budget % static_cast<int>(starts.size()) : 0);
      if (dlo.max_evaluations < 1) continue;
      dlo.x_rel_tolerance = r.params().number("local_xtol");
      dlo.initial_step = 0.05;  // near the quasi-static optimum: a smaller first step
      const opt::LocalSearchResult dr = opt::localBoundedSearch(fdyn, starts[i], pr.lo, pr.hi, dlo);
      nlohmann::ordered_json js = nlohmann::ordered_json::object();
      for (std::size_t k = 0; k < pr.names.size(); ++k) js[pr.names[k]] = starts[i][k];
      start_list.push_back({{"start", js}, {"stop", dr.stop}, {"evaluations", dr.evaluations}});
    }
    dynamic_local = {{"model", "dynamic"}, {"starts", start_list}, {"evaluations", dyn_evals}, {"runs", dyn_runs},
                     {"time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - dyn_t0).count()}};
    if (dyn_best_f < penalty(0.0)) {
      nlohmann::ordered_json jd = nlohmann::ordered_json::object();
      for (std::size_t k = 0; k < pr.names.size(); ++k) jd[pr.names[k]] = dyn_best_x[k];
      dynamic_local["design"] = jd;
      dynamic_local[pr.spec.key] = pr.spec.maximize ? -dyn_best_f : dyn_best_f;
      verify_x = dyn_best_x;
      std::string err;
      objectiveOf(verify_x, verify_e, err);
      dynamic_local["quasi_static_" + std::string(pr.spec.key)] = err.empty() ? nlohmann::json(verify_e.objective)
                                                                             : nlohmann::json(nullptr);
    } else {
      dynamic_local["design"] = nullptr;  // no start reached a dynamic steady state
    }
  }
  writeFileAtomic(r.dir() / "history.csv", hist.str());

  // Dynamic verification of the best design: the same description and
  // scenario time-stepped as rover_sim does (Azimi damping 600 N s/m for the
  // start-up only when the soil gives none; it vanishes at steady state).
  // max_slope: the run climbs the best design's limiting slope, and its slip
  // is compared (a dynamic max slope would need a bisection of dynamic runs).
  nlohmann::ordered_json verification = nullptr;
  if (verify_s > 0.0) {
    const description::RoverDescription d =
        pr.torque_ratio >= 0 ? ch4::torqueDrivenDescription(designOf(pr, verify_x), verify_e.wheel_torques_Nm)
                             : designOf(pr, verify_x);
    double V = std::numeric_limits<double>::quiet_NaN();
    if (pr.objective == "max_dbp") V = 0.4 * description::meanRimSpeed(d);
    // Torque split: constant wheel torques (internal torques on the wheels) at
    // the prescribed body speed; the drawbar pull should be ~0.
    if (pr.torque_ratio >= 0) V = pr.torque_speed;
    const auto t0 = std::chrono::steady_clock::now();
    verification = {{"model", "dynamic"}, {"duration_s", verify_s}, {"slope_deg", verify_e.slope_deg}};
    try {
      const description::SimulationResult sim = runDynamic(pr, d, verify_e.slope_deg, V, verify_s);
      const auto& st = sim.steady;
      verification["steady_state_reached"] = st.reached;
      verification["rover_slip"] = st.rover_slip;
      verification["nfd_sample_N"] = st.nfd_sample;
      verification["drawbar_pull_N"] = std::isfinite(V) ? nlohmann::json(st.drawbar_pull)
                                                                       : nlohmann::json(nullptr);
      if (pr.torque_ratio < 0) verification["energy_J_per_m"] = ch4::dynamicEnergyPerMetre(d, st);
      verification["quasi_static"] = {{"rover_slip", verify_e.rover_slip}, {"nfd_sample_N", verify_e.nfd_sample_N},
                                      {"energy_J_per_m", verify_e.energy_J_per_m}, {pr.spec.key, verify_e.objective}};
      if (pr.objective == "min_nfd") verification[pr.spec.key] = st.nfd_sample;
      else if (pr.objective == "min_slip") verification[pr.spec.key] = st.rover_slip;
      else if (pr.objective == "max_dbp") verification[pr.spec.key] = st.drawbar_pull;
      else if (pr.objective == "min_energy" && pr.torque_ratio < 0) verification[pr.spec.key] = verification["energy_J_per_m"];
    } catch (const ComputationError& e) {
      verification["error"] = e.what();
    }
    verification["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Item 6 of issue 16: the max-slope optimum against the thesis's "CoM
  // forward + 60 N m" design (14.5 deg, L1070), both by dynamic bisection
  // (chapter4::maxClimbableSlope) beside the quasi-static numbers; the
  // thesis design is the movable mass at the front tip (payload_x_m = 0.55,
  // L1057) with 60 N m on each side bogie.
  nlohmann::ordered_json slope_check = nullptr;
  if (pr.objective == "max_slope" && pr.torque_ratio < 0 && r.params().integer("verify_max_slope") == 1) {
    const double duration = verify_s > 0.0 ? verify_s : 4.0;
    const auto t0 = std::chrono::steady_clock::now();
    auto dyn = [&](const description::RoverDescription& d) -> nlohmann::ordered_json {
      try {
        const ch4::SlopeLimit lim = dynamicMaxSlope(pr, d, duration, dyn_tol);
        return {{"max_slope_deg", lim.max_slope_deg}, {"bracketed", lim.bracketed}, {"lo_deg", lim.lo_deg},
                {"hi_deg", lim.hi_deg}, {"runs", lim.runs.size()}};
      } catch (const ComputationError& e) {
        return {{"max_slope_deg", nullptr}, {"error", e.what()}};
      }
    };
    slope_check = {{"best", dyn(designOf(pr, verify_x))}};
    slope_check["best"]["quasi_static_max_slope_deg"] = verify_e.objective;
    std::vector<study::ThesisComparisonRow> rows;
    auto num = [](const nlohmann::ordered_json& v) {
      return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
    };
    std::string where;
    for (std::size_t k = 0; k < pr.names.size(); ++k)
      where += (k ? ", " : "") + pr.names[k] + " = " + numberText(verify_x[k]);
    const bool thesis_rover = pr.base.name == "RCP" && pr.base.parameter("payload_x_m") >= 0 &&
                              pr.base.parameter("bogie_torque_Nm") >= 0;
    if (thesis_rover) {
      const description::RoverDescription td =
          description::applyDesignParameters(pr.base, {{"payload_x_m", 0.55}, {"bogie_torque_Nm", 60.0}});
      slope_check["thesis_design"] = dyn(td);
      double td_qs = std::numeric_limits<double>::quiet_NaN();
      try {
        qs::QuasiStaticScenario sc = pr.scenario;
        td_qs = qs::maxClimbableSlopeQuasiStatic(td, sc, pr.climb).slope_deg;
      } catch (const ComputationError&) {
      }
      slope_check["thesis_design"]["quasi_static_max_slope_deg"] = std::isfinite(td_qs) ? nlohmann::json(td_qs)
                                                                                        : nlohmann::json(nullptr);
      const double best_dyn = num(slope_check["best"]["max_slope_deg"]);
      const double td_dyn = num(slope_check["thesis_design"]["max_slope_deg"]);
      rows.push_back({"max slope, optimizer best design (quasi-static)", 14.5, verify_e.objective, "deg",
                      "thesis L1070: CoM forward + 60 N m, 14.5 deg; ours: the optimum over " + where +
                          " (bounds in best.json)"});
      rows.push_back({"max slope, optimizer best design (dynamic bisection)", 14.5, best_dyn, "deg",
                      "thesis L1070; ours: chapter4::maxClimbableSlope of the same design (slip limit 0.9, bracket "
                      "width " + numberText(dyn_tol) + " deg)"});
      rows.push_back({"max slope, thesis design CoM forward + 60 N m (quasi-static)", 14.5, td_qs, "deg",
                      "thesis L1070; ours: payload_x_m = 0.55 (front tip, L1057), bogie_torque_Nm = 60"});
      rows.push_back({"max slope, thesis design CoM forward + 60 N m (dynamic bisection)", 14.5, td_dyn, "deg",
                      "thesis L1070; ours: the same design, dynamic bisection"});
      if (std::isfinite(best_dyn) && std::isfinite(td_dyn))
        rows.push_back(study::trendRow("the optimizer's design climbs at least the thesis design's slope (dynamic)",
                                       best_dyn >= td_dyn - dyn_tol,
                                       "dynamic max slope of the optimum " + numberText(best_dyn) + " deg >= the thesis "
                                       "design's " + numberText(td_dyn) + " deg within the bracket width " +
                                           numberText(dyn_tol) + " deg; thesis L1070: the optimized design climbs "
                                           "steeper than the default"));
      study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
    }
    slope_check["time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // best.json and best.set.
  nlohmann::ordered_json j;
  j["objective"] = pr.objective;
  j[pr.spec.key] = be.objective;
  j["rover"] = pr.base.name;
  j["rover_file"] = pr.rover_file.string();
  j["soil_file"] = pr.soil_file.string();
  j["slope_deg"] = pr.objective == "max_slope" ? nlohmann::json(nullptr) : nlohmann::json(pr.scenario.slope_deg);
  j["model"] = "quasi_static";
  j["energy_J_per_m"] = be.energy_J_per_m;
  j["energy_note"] = "mechanical shaft energy sum T omega / V; motor and electrical losses not modelled";
  if (pr.torque_ratio >= 0)
    j["drive"] = {{"kind", "torque_split"},
                  {"torque_ratio", best_x[static_cast<std::size_t>(pr.torque_ratio)]},
                  {"body_speed_m_s", pr.torque_speed},
                  {"total_torque_Nm", be.total_torque_Nm},
                  {"wheel_torques_Nm", be.wheel_torques_Nm}};
  else
    j["drive"] = {{"kind", "description"}};
  nlohmann::ordered_json design = nlohmann::ordered_json::object(), def = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < pr.names.size(); ++k) {
    design[pr.names[k]] = best_x[k];
    def[pr.names[k]] = pr.defaults[k];
  }
  j["design"] = design;
  j["constraints"] = {{"min_normal_N", be.min_normal_N},
                      {"motor_torque_margin_Nm", pr.has_torque_limit ? nlohmann::json(be.torque_margin_Nm)
                                                                      : nlohmann::json(nullptr)}};
  j["default_design"] = def;
  j["default_" + std::string(pr.spec.key)] =
      default_error.empty() ? nlohmann::json(default_eval.objective) : nlohmann::json(nullptr);
  j["best_screening_" + std::string(pr.spec.key)] =
      best_screen.empty() ? nlohmann::json(nullptr)
                          : nlohmann::json(pr.spec.maximize ? -best_screen_f : best_screen_f);
  j["local_start"] = start_from;
  j["screening"] = {{"points", t.rows().size()}, {"ok", screen_ok}, {"feasible", screen_feasible},
                    {"evaluation_time_s", screen_time}};
  j["local"] = {{"evaluations", evals}, {"stop", best.stop}, {"time_s", local_time},
                {"evaluations_per_s", local_time > 0 ? evals / local_time : 0.0}};
  j["dynamic_verification"] = verification;
  j["dynamic_local"] = dynamic_local;
  j["dynamic_max_slope"] = slope_check;
  writeFileAtomic(r.dir() / "best.json", j.dump(2) + "\n");
  std::string set;
  // torque_ratio is the study's variable, not a description parameter: it
  // stays in best.json only.
  for (std::size_t k = 0; k < pr.names.size(); ++k)
    if (static_cast<int>(k) != pr.torque_ratio) set += "--set " + pr.names[k] + "=" + numberText(best_x[k]) + "\n";
  writeFileAtomic(r.dir() / "best.set", set);

  // Convergence plot.
  {
    PlotSpec s;
    s.title = "Local phase (BOBYQA, quasi-static model): " + pr.objective;
    s.xlabel = "Evaluation";
    s.ylabel = std::string(pr.spec.label) + (pr.spec.maximize ? " (negated, minimized)" : "");
    PlotSeries run{"best so far", conv_x, conv_best, "lines"};
    PlotSeries each{"evaluation (feasible)", {}, {}, "points"};
    for (std::size_t k = 0; k < conv_f.size(); ++k)
      if (conv_f[k] < penalty(0.0)) {
        each.x.push_back(conv_x[k]);
        each.y.push_back(conv_f[k]);
      }
    s.series = {run, each};
    s.legend_position = "top right";
    r.plot("convergence", s);
  }
  // Design vs objective, one scatter per variable.
  for (std::size_t k = 0; k < pr.names.size(); ++k) {
    PlotSpec s;
    s.title = pr.objective + " vs " + pr.names[k];
    s.xlabel = pr.names[k];
    s.ylabel = pr.spec.label;
    PlotSeries sc{"screening (feasible)", {}, {}, "points"}, loc{"local phase", {}, {}, "points"},
        bst{"best", {best_x[k]}, {be.objective}, "points"};
    for (const CsvRow& row : t.rows())
      if (feasibleRow(row)) {
        sc.x.push_back(t.number(row, vc[k]));
        sc.y.push_back(t.number(row, oc));
      }
    for (std::size_t i = 0; i < local_x.size(); ++i) {
      loc.x.push_back(local_x[i][k]);
      loc.y.push_back(local_obj[i]);
    }
    s.series = {sc, loc, bst};
    s.legend_position = "outside";
    r.plot("scatter_" + pr.names[k], s);
  }
  if (!r.quiet()) {
    std::cout << "rcp_design_optimum: " << pr.objective << " best " << pr.spec.key << " = " << be.objective << " at";
    for (std::size_t k = 0; k < pr.names.size(); ++k) std::cout << ' ' << pr.names[k] << '=' << best_x[k];
    std::cout << " (default design: "
              << (default_error.empty() ? numberText(default_eval.objective) : "no steady state") << "; screening "
              << screen_ok << '/' << t.rows().size() << " ok; local " << evals << " evaluations in " << local_time
              << " s, " << best.stop << ")\n";
  }
}

}  // namespace

ROVER_STUDY(RcpDesignOptimum);

}  // namespace rcp_design_optimum_study
