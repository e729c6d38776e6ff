// max_slope_vs_nfd: Figs. 4.12 and 4.20 (Sections 4.5.2, 4.6.3). The
// steepest slope of soil A the RCP climbs with its steady slip below 90 %
// (L982), found by bisection on the slope angle with dynamic runs
// (chapter4::maxClimbableSlope, shared with calibrate_rcp), vs the NFD of
// the configuration. Points:
//   - `default`: the default configuration (Fig. 4.20a: eta 158.1 N, 11 deg,
//     L1070). These two numbers are calibrate_rcp's targets, so they are
//     calibration rows here, not predictions;
//   - `forward_torque`: CoM shifted forward and 60 N m on each side-bogie
//     joint (Fig. 4.20b: eta 24.2 N, 14.5 deg, L1070), a prediction. The
//     thesis does not give the shift (THESIS_CH4 A5): the 22.5 kg element at
//     `forward_payload_x` (default the front tip, 0.55 m, L1057); the torque's
//     sense moves load from the middle to the front wheels (A6: the sense
//     that lowers the NFD when the middle wheels carry most, L1204);
//   - `payload`: the element at each of `payload_x` (Fig. 4.12's cloud; the
//     positions are not given, A16).
// NFD of a point: as the thesis's 158.1 N of the default configuration, at
// rest on flat soil A (L2074), 1/(p-1) sample std (A1). The slope runs
// carry the same configuration and torque.
// thesis_comparison.csv: the two calibration rows, the two Fig. 4.20b
// numbers, and the Fig. 4.12 trend "lower NFD, steeper slope" (Spearman
// rank correlation of (NFD, max slope) over all points negative).
#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace max_slope_vs_nfd_study {
namespace {

struct MaxSlopeVsNfd : study::Study {
  study::StudyInfo info() const override {
    return {"max_slope_vs_nfd", "max slope at 90 % slip vs NFD of the RCP on soil A (bisection on the slope)",
            "Figs. 4.12, 4.20"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addText("soil", "A", "-", "soil (L982: soil A)");
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (L976)").atLeast(0.01).atMost(20);
    p.addNumbers("payload_x", {-0.525, -0.25, 0.0, 0.25, 0.55}, "m",
                 "x of the 22.5 kg element for the Fig. 4.12 cloud (not given, THESIS_CH4 A16)")
        .atLeast(-5)
        .atMost(5);
    p.addNumber("forward_payload_x", 0.55, "m", "Fig. 4.20b CoM shift: the element's x (not given, A5; front tip L1057)")
        .atLeast(-5)
        .atMost(5);
    p.addNumber("forward_torque", 60.0, "N*m", "Fig. 4.20b torque on each side bogie (L1070), middle -> front")
        .atLeast(-100)
        .atMost(100);
    p.addNumber("slip_limit", 0.9, "-", "failure criterion (L982)").above(0).below(1);
    p.addNumber("slope_lo", 6.0, "deg", "bisection bracket, low end").atLeast(0).atMost(45);
    p.addNumber("slope_hi", 19.5, "deg", "bisection bracket, high end").atLeast(0).atMost(45);
    p.addNumber("slope_tolerance", 0.6, "deg", "bisection stops at this bracket width (then linear interpolation)")
        .above(0)
        .atMost(20);
    p.addNumber("duration", 4.0, "s", "simulated time of each climb").atLeast(1).atMost(60);
    p.addNumber("rest_duration", 1.5, "s", "simulated time at rest for the NFD").atLeast(0.5).atMost(60);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    plan.inputs = {rover_file, soil_file};
    const desc::RoverDescription base =
        desc::applyDesignParameters(desc::readRoverDescription(rover_file), {{"wheel_omega_rad_s", p.number("omega")}});
    double default_x = 0.0;
    for (const auto& q : base.parameters)
      if (q.name == "payload_x_m") default_x = q.value;
    std::vector<std::vector<opt::Value>> points{{std::string("default"), default_x, 0.0},
                                                {std::string("forward_torque"), p.number("forward_payload_x"),
                                                 p.number("forward_torque")}};
    for (double x : p.numbers("payload_x")) points.push_back({std::string("payload"), x, 0.0});
    plan.sweep = opt::Sweep::list({"case", "payload_x_m", "bogie_torque_Nm"}, points);
    plan.outputs = {"nfd_rest_N", "max_slope_deg", "bracket_lo_deg", "bracket_hi_deg", "bracketed", "slope_runs"};
    const terra::Soil soil = ch4::loadRoverSoil(soil_file, base);
    ch4::SlopeSearch search;
    search.slip_limit = p.number("slip_limit");
    search.lo_deg = p.number("slope_lo");
    search.hi_deg = p.number("slope_hi");
    if (!(search.lo_deg < search.hi_deg)) throw InputError("slope_lo must be below slope_hi");
    search.tolerance_deg = p.number("slope_tolerance");
    search.parallel = 1;  // the sweep runs the points in parallel
    ch4::RoverRunOptions run;
    run.duration_s = p.number("duration");
    const double rest = p.number("rest_duration");
    plan.evaluate = [base, soil, search, run, rest](const opt::Point& x) -> opt::Outputs {
      const desc::RoverDescription d = desc::applyDesignParameters(
          base, {{"payload_x_m", x.number("payload_x_m")}, {"bogie_torque_Nm", x.number("bogie_torque_Nm")}});
      ch4::RoverRunOptions o = run;
      o.duration_s = rest;
      const desc::SimulationResult r = ch4::runRover(d, soil, {}, true, o);
      const ch4::SlopeLimit s = ch4::maxClimbableSlope(d, soil, search, run);
      return {{"nfd_rest_N", r.steady.nfd_sample}, {"max_slope_deg", s.max_slope_deg}, {"bracket_lo_deg", s.lo_deg},
              {"bracket_hi_deg", s.hi_deg},         {"bracketed", s.bracketed ? 1.0 : 0.0},
              {"slope_runs", static_cast<double>(s.runs.size())}};
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::size_t st = t.column("status"), cc = t.column("case"), nc = t.column("nfd_rest_N"),
                      mc = t.column("max_slope_deg");
    PlotSeries cloud{"payload positions", {}, {}, "points"}, def{"default (Fig. 4.20a)", {}, {}, "points"},
        fwd{"CoM forward + bogie torque (Fig. 4.20b)", {}, {}, "points"},
        thesis{"thesis (L1070)", {158.1, 24.2}, {11.0, 14.5}, "points"};
    std::vector<double> all_n, all_m;
    double d_n = NAN, d_m = NAN, f_n = NAN, f_m = NAN;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[st] != "ok") continue;
      const double n = t.number(row, nc), m = t.number(row, mc);
      all_n.push_back(n);
      all_m.push_back(m);
      const std::string& c = row.fields[cc];
      PlotSeries& s = c == "default" ? def : c == "forward_torque" ? fwd : cloud;
      s.x.push_back(n);
      s.y.push_back(m);
      if (c == "default") d_n = n, d_m = m;
      if (c == "forward_torque") f_n = n, f_m = m;
    }
    r.plot("max_slope_vs_nfd", {"RCP, soil " + r.params().text("soil") + ": max slope at 90 % slip vs NFD (Figs. 4.12, 4.20)",
                                "NFD at rest on flat ground [N]", "Max slope [deg]", {cloud, def, fwd, thesis},
                                "top right", {}});
    const double rho = all_n.size() >= 2 ? opt::spearman(all_n, all_m) : std::nan("");
    study::writeThesisComparison(
        r.dir() / "thesis_comparison.csv",
        {study::calibrationRow("NFD, default configuration", 158.1, d_n, "N", "calibrate_rcp; thesis L1070"),
         study::calibrationRow("max slope at 90 % slip, default configuration", 11.0, d_m, "deg",
                               "calibrate_rcp; thesis L1070"),
         {"NFD, CoM forward + 60 N m on each side bogie", 24.2, f_n, "N",
          "thesis L1070 (Fig. 4.20b); CoM shift not given: element at forward_payload_x"},
         {"max slope at 90 % slip, CoM forward + 60 N m", 14.5, f_m, "deg", "thesis L1070 (Fig. 4.20b)"},
         study::trendRow("lower NFD, steeper max slope (Fig. 4.12)", rho < 0.0,
                         "Spearman rank correlation of (NFD, max slope) over " + std::to_string(all_n.size()) +
                             " points = " + formatNumber(rho) + "; thesis L982")});
  }
};

}  // namespace

ROVER_STUDY(MaxSlopeVsNfd);

}  // namespace max_slope_vs_nfd_study
