// juno_configurations: the experiment of thesis Section 3.5 (Figs. 3.6 and
// 3.8). The Juno-like rover (data/rovers/juno.toml: 317.5 kg + 111.4 kg of
// movable mass) in configuration A (mass elements at the front tip) and B
// (moved 0.91 m back):
//   observative the front-rear normal-force difference of Eqs. (3.25)-(3.26)
//               at constant speed (the thesis: 1571.6 N for A, 812.3 N for
//               B) and the ranking it implies (the more even, the better);
//   predictive  the drawbar pull of the coupled-wheel rover at the
//               experiment's wheel speed (0.5 rad/s) for a few slips, on the
//               Table 3.1 soil and its variants (Juno's soil is not given).
// Report: ranking.csv (per soil and slip: both configurations' drawbar pulls
// and normal differences, and whether the observative model, the predictive
// model and the measurement, ~290 N for A and ~340 N for B, rank B above A);
// drawbar pull vs slip for A and B with the measured values. With two
// configurations the trend agreement is the agreement of the two rankings
// (ranking.csv), per soil and slip.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/ModelComparison.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter3/Chapter3Study.hpp"

using namespace rover;
namespace ch3 = rover::study::chapter3;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace juno_configurations_study {
namespace {

struct JunoConfigurations : study::Study {
  study::StudyInfo info() const override {
    return {"juno_configurations",
            "Juno configurations A and B: observative normal-force difference vs predictive and measured drawbar pull",
            "Section 3.5, Figs. 3.6 and 3.8"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "juno", "-", "rover file with a [payload] at configuration A: name in data/rovers/ or path");
    p.addNumber("shift", 0.91, "m", "rearward move of the payload from A to B (thesis: 0.91 m)")
        .atLeast(-5)
        .atMost(5);
    ch3::declareSoilVariants(p, "base soil: name in data/soils/ or path");
    p.addNumbers("slips", {0.1, 0.2, 0.3, 0.4}, "-", "slips of the coupled axles").atLeast(0).below(1);
    p.addNumber("omega", 0.5, "rad/s", "wheel rolling rate (the experiment: 0.5 rad/s)").atLeast(0.01).atMost(20);
    p.addNumbers("measured_drawbar_pull", {290, 340}, "N",
                 "drawbar pulls measured in the thesis for A and B (Fig. 3.8), for the ranking check only")
        .atLeast(-1e5)
        .atMost(1e5);
    ch3::declareDrawbarRun(p);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const ch3::RoverOnSoils setup = ch3::loadRoverOnSoils(p);
    const rovers::RoverDescription& rover = setup.rover;
    if (!(rover.payload.mass > 0.0))
      throw InputError(setup.rover_file.string(), 0, "payload", "the Juno study needs a rover with a [payload] table");
    if (p.numbers("measured_drawbar_pull").size() != 2)
      throw InputError("parameter 'measured_drawbar_pull': give two values, A then B");
    const std::map<std::string, rovers::PlanarRoverParameters> configs = {
        {"A", rover.roverWithPayloadAt(rover.payload.x)},
        {"B", rover.roverWithPayloadAt(rover.payload.x - p.number("shift"))}};
    for (const auto& [name, c] : configs)
      if (c.b1 < 0.0 || c.b2 < 0.0)
        throw InputError("parameter 'shift': configuration " + name + " puts the CoM outside the wheelbase");
    const rovers::DrawbarRunOptions o = ch3::drawbarRunOptions(p);
    study::Plan plan;
    plan.inputs = setup.inputs();
    plan.sweep = opt::Sweep::grid({setup.soilDimension(), opt::numbers("slip", p.numbers("slips")),
                                   opt::texts("configuration", {"A", "B"})});
    plan.outputs = opt::coupledComparisonColumns();
    plan.outputs.push_back("payload_x_m");
    plan.outputs.push_back("b1_m");
    plan.outputs.push_back("b2_m");
    const double xA = rover.payload.x, shift = p.number("shift");
    plan.evaluate = [setup, configs, o, xA, shift](const opt::Point& x) {
      rovers::DrawbarRunOptions run = o;
      run.slip = x.number("slip");
      const std::string& c = x.text("configuration");
      const rovers::PlanarRoverParameters& q = configs.at(c);
      opt::Outputs out = opt::coupledComparisonOutputs(opt::compareCoupled(q, setup.contact(x), run, 0.0));
      out.emplace_back("payload_x_m", c == "A" ? xA : xA - shift);
      out.emplace_back("b1_m", q.b1);
      out.emplace_back("b2_m", q.b2);
      return out;
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const auto& measured = r.params().numbers("measured_drawbar_pull");
    const std::size_t soil = t.column("soil"), slip = t.column("slip"), conf = t.column("configuration"),
                      status = t.column("status"), dp = t.column("drawbar_pull_N"),
                      dn = t.column("normal_difference_obs_N"), dnp = t.column("normal_difference_pred_N");
    // (soil, slip) -> config -> row
    std::map<std::pair<std::string, std::string>, std::map<std::string, const CsvRow*>> cases;
    std::vector<std::pair<std::string, std::string>> order;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[status] != "ok") continue;
      const auto key = std::make_pair(row.fields[soil], row.fields[slip]);
      if (!cases.count(key)) order.push_back(key);
      cases[key][row.fields[conf]] = &row;
    }
    std::ostringstream o;
    writeCsvRow(o, {"soil", "slip", "normal_difference_A_N", "normal_difference_B_N", "observative_ranks_B_above_A",
                    "predictive_normal_difference_A_N", "predictive_normal_difference_B_N", "drawbar_pull_A_N",
                    "drawbar_pull_B_N", "predictive_ranks_B_above_A", "measured_ranks_B_above_A",
                    "observative_agrees_with_measurement", "predictive_agrees_with_measurement"});
    const bool measured_B = measured[1] > measured[0];
    for (const auto& key : order) {
      const auto& m = cases[key];
      if (!m.count("A") || !m.count("B")) continue;
      const CsvRow &a = *m.at("A"), &b = *m.at("B");
      const double dnA = t.number(a, dn), dnB = t.number(b, dn), dpA = t.number(a, dp), dpB = t.number(b, dp);
      const bool obs = std::abs(dnB) < std::abs(dnA), pred = dpB > dpA;
      writeCsvRow(o, {csvField(key.first), key.second, formatNumber(dnA), formatNumber(dnB), obs ? "1" : "0",
                      formatNumber(t.number(a, dnp)), formatNumber(t.number(b, dnp)), formatNumber(dpA),
                      formatNumber(dpB), pred ? "1" : "0", measured_B ? "1" : "0", obs == measured_B ? "1" : "0",
                      pred == measured_B ? "1" : "0"});
    }
    writeFileAtomic(r.dir() / "ranking.csv", o.str());
    // Drawbar pull vs slip per configuration and soil, with the measurement.
    const std::vector<std::string> soils = opt::groupsOf(t, "soil");
    PlotSpec s;
    s.title = "Juno: drawbar pull vs slip, A solid, B dashed, measured dotted";
    s.xlabel = "Slip i [-]";
    s.ylabel = "Drawbar pull [N]";
    double lo = 1e300, hi = -1e300;
    for (const auto& sl : soils)
      for (const char* c : {"A", "B"}) {
        PlotSeries ps;
        ps.title = sl + " " + c;
        ps.dash = std::string(c) == "A" ? 1 : 2;
        for (const CsvRow& row : t.rows())
          if (row.fields[status] == "ok" && row.fields[soil] == sl && row.fields[conf] == c) {
            ps.x.push_back(t.number(row, slip));
            ps.y.push_back(t.number(row, dp));
            lo = std::min(lo, ps.x.back());
            hi = std::max(hi, ps.x.back());
          }
        s.series.push_back(ps);
      }
    if (lo <= hi)
      for (int k = 0; k < 2; ++k) {
        PlotSeries ps;
        ps.title = std::string("measured ") + (k == 0 ? "A" : "B") + " (thesis Fig. 3.8, slip not reported)";
        ps.x = {lo, hi};
        ps.y = {measured[static_cast<std::size_t>(k)], measured[static_cast<std::size_t>(k)]};
        ps.style = "lines";
        ps.dash = 3;
        s.series.push_back(ps);
      }
    s.legend_position = "outside right";
    s.extra = {"set yrange [0:*]"};
    r.plot("drawbar_pull", s);
  }
};

}  // namespace

ROVER_STUDY(JunoConfigurations);

}  // namespace juno_configurations_study
