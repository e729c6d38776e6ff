// multipass_realized: can the RCP be designed to carry the multipass optimum
// of Section 4.12 (Tables 4.12-4.13), and what does it gain when it drives?
// (issue 17, item 1; beyond the thesis, which stops at the load split.)
//
// One point per thesis case (soil, slip: B at 50 %, A at 60 %):
//   1. the target: the optimum split of the single-wheel analysis
//      (opt::analyzeMultipass as multipass_optimum runs it: 12 sample loads
//      50-600 N, degree-2 fits, Ipopt), per axle, from the fits (the thesis's
//      method) or the wheel model (`target_source`);
//   2. the design whose quasi-static normal forces come closest
//      (opt::realizeLoads, LoadRealization.hpp: least squares over payload_x_m,
//      payload_mass_kg, bogie_torque_Nm in their ranges, NLopt BOBYQA,
//      multi-start), the residual and, when the split is not reached, which
//      constraint binds (binds_<variable>, binds_liftoff);
//   3. the drawbar pull promised by the single-wheel analysis: the fitted
//      curves' total at the reached split minus at the default design's split
//      (and at the target), all six wheels;
//   4. the dynamic check (`dynamic_duration` > 0): the default and the
//      realized design time-stepped at the operating slip (body velocity
//      prescribed), their steady drawbar pulls and the gain beside the
//      promise.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/LoadRealization.hpp"
#include "rover/optimize/loads/LoadProblem.hpp"
#include "rover/optimize/loads/MultipassAnalysis.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace multipass_realized_study {
namespace {

constexpr int kAxles = 3;

// A results cell: NaN for an empty or "nan" cell (a quantity not computed,
// e.g. no dynamic run), which CsvTable::number refuses.
double cell(const CsvTable& t, const CsvRow& row, const std::string& column) {
  return t.numberOrNaN(row, t.column(column));
}

struct Inputs {
  desc::RoverDescription base;
  std::filesystem::path rover_file;
  std::map<std::string, std::filesystem::path> soil_files;
  std::vector<opt::RealizationVariable> variables;
};

Inputs readInputs(const study::Parameters& p) {
  Inputs in;
  in.rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
  in.base = desc::readRoverDescription(in.rover_file);
  if (opt::axlesOf(in.base).size() != static_cast<std::size_t>(kAxles))
    throw InputError("parameter 'rover': multipass_realized needs a rover with 3 axles (the thesis's train of 3 passes)");
  for (const auto& s : p.texts("soils")) in.soil_files.emplace(s, study::dataFile("soils", s, ".toml"));
  in.variables = opt::parseRealizationVariables(in.base, p.texts("variables"));
  if (p.texts("soils").size() != p.numbers("slips").size())
    throw InputError("parameters 'soils' and 'slips': one slip per soil (paired by position)");
  return in;
}

std::vector<std::string> axleColumns(const std::string& what) {
  std::vector<std::string> c;
  for (int k = 1; k <= kAxles; ++k) c.push_back(what + "_Fn" + std::to_string(k) + "_N");
  return c;
}

struct MultipassRealized : study::Study {
  study::StudyInfo info() const override {
    return {"multipass_realized",
            "The RCP design (payload position and mass, side-bogie torque) whose quasi-static normal forces realize "
            "the multipass optimum, and its drawbar pull in the dynamic run against the single-wheel promise",
            "Section 4.12, Tables 4.12-4.13 (beyond the thesis, issue 17)"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description (3 axles)");
    p.addTexts("soils", {"B", "A"}, "-", "soil of each case (thesis: B at 50 %, A at 60 %)");
    p.addNumbers("slips", {0.5, 0.6}, "-", "slip of each case, paired with soils").atLeast(0).below(1);
    p.addText("target_source", "fit", "-", "fit (the thesis's fitted polynomials) | model (the wheel model, no fit)");
    p.addNumber("total_load", 1424.7, "N", "w_t of the single-wheel optimum, Eq. (4.12)").atLeast(1).atMost(1e6);
    p.addTexts("variables", {"payload_x_m", "payload_mass_kg", "bogie_torque_Nm"}, "-",
               "design parameters, 'name' (own range) or 'name:min:max'");
    p.addInteger("starts", 4, "-", "least-squares starts: the default design + Latin-hypercube points").atLeast(1).atMost(100);
    p.addInteger("evaluations", 80, "-", "BOBYQA evaluations per start").atLeast(5).atMost(10000);
    p.addNumber("tolerance", 1.0, "N", "RMS residual below which the split counts as reached").above(0).atMost(1000);
    p.addNumber("dynamic_duration", 4.0, "s", "simulated time of each dynamic check; 0: none").atLeast(0).atMost(60);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const Inputs in = readInputs(p);
    const std::string source = p.text("target_source");
    if (source != "fit" && source != "model") throw InputError("parameter 'target_source': fit or model, got '" + source + "'");
    study::Plan plan;
    plan.inputs = {in.rover_file};
    for (const auto& [k, f] : in.soil_files) plan.inputs.push_back(f);
    std::vector<std::vector<opt::Value>> pts;
    for (std::size_t k = 0; k < p.texts("soils").size(); ++k) pts.push_back({p.texts("soils")[k], p.numbers("slips")[k]});
    plan.sweep = opt::Sweep::list({"soil", "slip"}, pts);
    for (const char* w : {"target", "default", "reached", "dynamic_default", "dynamic_reached"})
      for (const auto& c : axleColumns(w)) plan.outputs.push_back(c);
    for (const auto& v : in.variables) plan.outputs.push_back(v.name);
    for (const auto& v : in.variables) plan.outputs.push_back("binds_" + v.name);
    for (const char* c : {"default_split_source", "promised_gain_vs_uniform_at_target_N",
                          "promised_gain_vs_uniform_at_reached_N"})
      plan.outputs.push_back(c);
    for (const char* c : {"binds_liftoff", "reachable", "residual_rms_N", "default_residual_rms_N",
                          "promised_gain_at_target_N", "promised_gain_at_reached_N", "qs_default_steady", "qs_default_drawbar_pull_N",
                          "qs_reached_drawbar_pull_N", "qs_gain_N", "dynamic_default_drawbar_pull_N",
                          "dynamic_reached_drawbar_pull_N", "dynamic_gain_N", "dynamic_steady", "evaluations",
                          "realization_time_s"})
      plan.outputs.push_back(c);
    opt::RealizationOptions ro;
    ro.starts = static_cast<int>(p.integer("starts"));
    ro.evaluations_per_start = static_cast<int>(p.integer("evaluations"));
    ro.tolerance_N = p.number("tolerance");
    ro.seed = static_cast<std::uint64_t>(p.integer("seed"));
    ro.gravity = in.base.scenario.gravity;
    const double total = p.number("total_load"), duration = p.number("dynamic_duration");
    plan.evaluate = [in, ro, source, total, duration](const opt::Point& x) -> opt::Outputs {
      const terra::Soil soil = terra::loadSoil(in.soil_files.at(x.text("soil")));
      opt::RealizationOptions o = ro;
      o.slip = x.number("slip");
      // 1. The single-wheel optimum, as multipass_optimum computes it.
      opt::MultipassCase c;
      const auto& w0 = in.base.wheels.front();
      c.wheel = {w0.radius, w0.width, 0.0};
      c.soil = soil;
      c.slip = o.slip;
      c.passes = kAxles;
      c.multiplicity = 2;
      c.total_load = total;
      for (int k = 1; k <= 12; ++k) c.sample_loads.push_back(50.0 * k);
      const opt::MultipassAnalysis a = opt::analyzeMultipass(c);
      const std::vector<double> target = (source == "fit" ? a.fit : a.model).ipopt.normal_loads;
      // 2. The design.
      const opt::Realization r = opt::realizeLoads(in.base, soil, target, in.variables, o);
      // 3. The promise, on the fitted curves (the thesis's objective).
      // NaN when the design has no steady state (no split to judge).
      auto total_fd = [&](const std::vector<double>& axle) {
        return axle.size() == static_cast<std::size_t>(kAxles)
                   ? opt::evaluateDistribution(a.fitted_problem, axle).total_drawbar_pull
                   : std::numeric_limits<double>::quiet_NaN();
      };
      opt::Outputs out;
      auto put = [&](const std::string& what, const std::vector<double>& v) {
        const auto cols = axleColumns(what);
        for (int k = 0; k < kAxles; ++k) out.emplace_back(cols[k], k < static_cast<int>(v.size()) ? v[k] : NAN);
      };
      put("target", target);
      put("default", r.at_default.axle_normal_N);
      put("reached", r.reached.axle_normal_N);
      // 4. The dynamic check.
      opt::DynamicDrawbarPull dd, dr;
      dd.drawbar_pull_N = dr.drawbar_pull_N = NAN;
      if (duration > 0.0) {
        desc::Assignments a_default, a_reached;
        for (std::size_t k = 0; k < r.names.size(); ++k) {
          a_default.emplace_back(r.names[k], r.default_design[k]);
          a_reached.emplace_back(r.names[k], r.design[k]);
        }
        dd = opt::dynamicDrawbarPull(desc::applyDesignParameters(in.base, a_default), soil, o.slip, duration);
        dr = opt::dynamicDrawbarPull(desc::applyDesignParameters(in.base, a_reached), soil, o.slip, duration);
      }
      // The default design's split the promise is measured from: its
      // quasi-static one; when it has none (a front wheel lifts off under the
      // drawbar pull's pitching moment: soil B at 50 %), the dynamic run's.
      std::vector<double> default_split = r.at_default.axle_normal_N;
      double split_source = 1.0;
      if (!r.at_default.steady) {
        default_split = dd.steady ? dd.axle_normal_N : std::vector<double>{};
        split_source = dd.steady ? 2.0 : 0.0;
      }
      const double at_default = total_fd(default_split);
      const double uniform = total_fd(std::vector<double>(kAxles, total / (2.0 * kAxles)));
      out.emplace_back("default_split_source", split_source);
      out.emplace_back("promised_gain_vs_uniform_at_target_N", total_fd(target) - uniform);
      out.emplace_back("promised_gain_vs_uniform_at_reached_N", total_fd(r.reached.axle_normal_N) - uniform);
      put("dynamic_default", dd.axle_normal_N);
      put("dynamic_reached", dr.axle_normal_N);
      for (std::size_t k = 0; k < r.names.size(); ++k) out.emplace_back(r.names[k], r.design[k]);
      bool liftoff = false;
      for (std::size_t k = 0; k < r.names.size(); ++k) {
        bool binds = false;
        for (const auto& b : r.binding) binds = binds || b.rfind(r.names[k] + " at ", 0) == 0;
        out.emplace_back("binds_" + r.names[k], binds ? 1.0 : 0.0);
      }
      for (const auto& b : r.binding) liftoff = liftoff || b.rfind("lift-off", 0) == 0;
      out.emplace_back("binds_liftoff", liftoff ? 1.0 : 0.0);
      out.emplace_back("reachable", r.reachable ? 1.0 : 0.0);
      out.emplace_back("residual_rms_N", r.reached.residual_rms_N);
      out.emplace_back("default_residual_rms_N", r.at_default.steady ? r.at_default.residual_rms_N : NAN);
      out.emplace_back("promised_gain_at_target_N", total_fd(target) - at_default);
      out.emplace_back("promised_gain_at_reached_N", total_fd(r.reached.axle_normal_N) - at_default);
      const double qs_default = r.at_default.steady ? r.at_default.drawbar_pull_N : NAN;
      out.emplace_back("qs_default_steady", r.at_default.steady ? 1.0 : 0.0);
      out.emplace_back("qs_default_drawbar_pull_N", qs_default);
      out.emplace_back("qs_reached_drawbar_pull_N", r.reached.drawbar_pull_N);
      out.emplace_back("qs_gain_N", r.reached.drawbar_pull_N - qs_default);
      out.emplace_back("dynamic_default_drawbar_pull_N", dd.drawbar_pull_N);
      out.emplace_back("dynamic_reached_drawbar_pull_N", dr.drawbar_pull_N);
      out.emplace_back("dynamic_gain_N", dr.drawbar_pull_N - dd.drawbar_pull_N);
      out.emplace_back("dynamic_steady", duration > 0.0 && dd.steady && dr.steady ? 1.0 : 0.0);
      out.emplace_back("evaluations", r.evaluations);
      out.emplace_back("realization_time_s", r.time_s);
      return out;
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const Inputs in = readInputs(r.params());
    const CsvTable& t = r.results();
    const std::size_t st = t.column("status"), sc = t.column("soil"), slc = t.column("slip");
    nlohmann::ordered_json cases = nlohmann::ordered_json::array();
    std::vector<std::pair<std::string, PlotSpec>> plots;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[st] != "ok") continue;
      auto num = [&](const std::string& c) {
        const double v = cell(t, row, c);
        return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
      };
      auto axles = [&](const std::string& w) {
        nlohmann::ordered_json a = nlohmann::ordered_json::array();
        for (const auto& c : axleColumns(w)) a.push_back(num(c));
        return a;
      };
      nlohmann::ordered_json c;
      c["soil"] = row.fields[sc];
      c["slip"] = t.number(row, slc);
      c["target_per_wheel_N"] = axles("target");
      c["default_per_wheel_N"] = axles("default");
      c["reached_per_wheel_N"] = axles("reached");
      nlohmann::ordered_json design = nlohmann::ordered_json::object();
      std::vector<std::string> binding;
      for (const auto& v : in.variables) {
        design[v.name] = num(v.name);
        if (t.number(row, t.column("binds_" + v.name)) > 0.5) binding.push_back(v.name);
      }
      if (t.number(row, t.column("binds_liftoff")) > 0.5) binding.push_back("lift-off");
      c["design"] = design;
      c["reachable"] = t.number(row, t.column("reachable")) > 0.5;
      c["residual_rms_N"] = num("residual_rms_N");
      c["binding"] = binding;
      const double src = cell(t, row, "default_split_source");
      c["promised_gain_N"] = {{"at_target", num("promised_gain_at_target_N")},
                              {"at_reached", num("promised_gain_at_reached_N")},
                              {"default_split_from", src == 1.0 ? "quasi_static" : src == 2.0 ? "dynamic" : "none"},
                              {"vs_uniform_at_target", num("promised_gain_vs_uniform_at_target_N")},
                              {"vs_uniform_at_reached", num("promised_gain_vs_uniform_at_reached_N")}};
      c["default_quasi_static_steady"] = cell(t, row, "qs_default_steady") > 0.5;
      c["quasi_static_gain_N"] = num("qs_gain_N");
      c["dynamic"] = {{"default_drawbar_pull_N", num("dynamic_default_drawbar_pull_N")},
                      {"reached_drawbar_pull_N", num("dynamic_reached_drawbar_pull_N")},
                      {"gain_N", num("dynamic_gain_N")},
                      {"default_per_wheel_N", axles("dynamic_default")},
                      {"reached_per_wheel_N", axles("dynamic_reached")},
                      {"steady", t.number(row, t.column("dynamic_steady")) > 0.5}};
      cases.push_back(c);
      PlotSpec p;
      p.title = "Soil " + row.fields[sc] + ", slip " + formatNumber(t.number(row, slc)) + ": normal force per wheel";
      p.xlabel = "Axle (1 = front, first pass) [-]";
      p.ylabel = "Normal force per wheel [N]";
      for (const auto& [w, title] : std::vector<std::pair<std::string, std::string>>{
               {"target", "target (single-wheel optimum)"}, {"default", "default design (quasi-static)"},
               {"reached", "realized design (quasi-static)"}, {"dynamic_reached", "realized design (dynamic)"}}) {
        PlotSeries s{title, {}, {}, "linespoints"};
        const auto cols = axleColumns(w);
        for (int k = 0; k < kAxles; ++k) {
          const double v = cell(t, row, cols[k]);
          if (!std::isfinite(v)) continue;
          s.x.push_back(k + 1);
          s.y.push_back(v);
        }
        p.series.push_back(s);
      }
      p.legend_position = "outside";
      std::string key = row.fields[sc] + "_slip" + formatNumber(t.number(row, slc));
      for (char& ch : key)
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '_';
      plots.emplace_back("split_" + key, p);
      if (!r.quiet()) {
        std::cout << "multipass_realized: soil " << row.fields[sc] << " slip " << t.number(row, slc) << ": target "
                  << c["target_per_wheel_N"] << " reached " << c["reached_per_wheel_N"] << " (rms "
                  << c["residual_rms_N"] << " N, " << (c["reachable"].get<bool>() ? "reached" : "not reached")
                  << (binding.empty() ? "" : ", binding " + nlohmann::json(binding).dump()) << ") design " << design
                  << "; promised gain " << c["promised_gain_N"]["at_reached"] << " N, quasi-static "
                  << c["quasi_static_gain_N"] << " N, dynamic " << c["dynamic"]["gain_N"] << " N\n";
      }
    }
    for (auto& [name, spec] : plots) r.plot(name, spec);
    writeFileAtomic(r.dir() / "realized.json", nlohmann::ordered_json{{"cases", cases}}.dump(2) + "\n");
  }
};

}  // namespace

ROVER_STUDY(MultipassRealized);

}  // namespace multipass_realized_study
