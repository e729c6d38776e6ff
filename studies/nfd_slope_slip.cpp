// nfd_slope_slip: Fig. 4.11 (Section 4.5.1, L976-L980). The RCP climbs a
// 10 deg slope of soil A with its wheels at omega = 0.4 rad/s, carrying the
// 22.5 kg movable mass element at different places along its longitudinal
// axis; the slip it needs vs the NFD during the climb. The thesis: "lower
// values of NFD resulted in less slip required to carry out the climbing"
// (L978), no numbers.
//
// Where the thesis is silent (THESIS_CH4 A16): the positions and their number
// are not given; default 9 positions evenly from the rear attachment (the
// rear-bogie joint, x = -0.525 m) to the front one (the front tip, x =
// 0.55 m) of L1057 (parameter payload_x). NFD = 1/(p-1) sample std of the
// steady-state mean normal forces (THESIS_CH4 A1); slip = steady-state rover
// slip (RoverSimulation.hpp criterion; A15). Each point is one dynamic run of
// `duration` s (chapter4::runSlope, rover_sim's settings).
//
// thesis_comparison.csv: one trend row, "lower NFD, lower slip", held when
// Spearman's rank correlation of (NFD, slip) over the points with a steady
// climb (steady state reached, 0 <= slip < 1) is positive; its value is in
// the note. Points where the rover slid back (slip > 1) or tipped are
// plotted apart.
#include <algorithm>
#include <cmath>
#include <map>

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
namespace nfd_slope_slip_study {
namespace {

struct NfdSlopeSlip : study::Study {
  study::StudyInfo info() const override {
    return {"nfd_slope_slip", "slip vs NFD of the RCP climbing 10 deg of soil A, payload moved along x", "Fig. 4.11"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addText("soil", "A", "-", "soil (L976: soil A, Table 4.1)");
    p.addNumber("slope_deg", 10.0, "deg", "slope angle (L976)").atLeast(0).atMost(45);
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (L976)").atLeast(0.01).atMost(20);
    p.addNumber("payload_mass", 22.5, "kg", "movable mass element (L976)").atLeast(0).atMost(45);
    p.addNumbers("payload_x",
                 {-0.525, -0.390625, -0.25625, -0.121875, 0.0125, 0.146875, 0.28125, 0.415625, 0.55}, "m",
                 "x of the element (not given, THESIS_CH4 A16: between the rear and front attachments of L1057)")
        .atLeast(-5)
        .atMost(5);
    p.addNumber("duration", 4.0, "s", "simulated time of each climb").atLeast(1).atMost(60);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    plan.inputs = {rover_file, soil_file};
    const desc::RoverDescription d = desc::applyDesignParameters(
        desc::readRoverDescription(rover_file),
        {{"wheel_omega_rad_s", p.number("omega")}, {"payload_mass_kg", p.number("payload_mass")}});
    const terra::Soil soil = ch4::loadRoverSoil(soil_file, d);
    ch4::RoverRunOptions o;
    o.duration_s = p.number("duration");
    const double slope = p.number("slope_deg");
    plan.sweep = opt::Sweep::grid({opt::numbers("payload_x_m", p.numbers("payload_x"))});
    plan.outputs = {"nfd_N", "slip", "steady", "front_N", "middle_N", "rear_N"};
    plan.evaluate = [d, soil, o, slope](const opt::Point& x) -> opt::Outputs {
      const desc::RoverDescription dx = desc::applyDesignParameters(d, {{"payload_x_m", x.number("payload_x_m")}});
      desc::TerrainSpec t;
      t.kind = desc::TerrainSpec::Kind::Slope;
      t.slope_deg = slope;
      const desc::SimulationResult r = ch4::runRover(dx, soil, t, false, o);
      // Per axle, mean of the two sides (file order: front, middle of each side, then rear).
      std::map<std::string, double> axle;
      for (std::size_t k = 0; k < r.wheel_names.size(); ++k)
        for (const char* a : {"front", "middle", "rear"})
          if (r.wheel_names[k].find(a) != std::string::npos) axle[a] += 0.5 * r.steady.wheels[k].normal;
      return {{"nfd_N", r.steady.nfd_sample}, {"slip", r.steady.rover_slip}, {"steady", r.steady.reached ? 1.0 : 0.0},
              {"front_N", axle["front"]}, {"middle_N", axle["middle"]}, {"rear_N", axle["rear"]}};
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::size_t st = t.column("status"), nc = t.column("nfd_N"), sc = t.column("slip"),
                      xc = t.column("payload_x_m");
    // A climb: steady state reached with 0 <= slip < 1. Otherwise the rover
    // slid back down (slip > 1) or tipped; such points are plotted apart and
    // left out of the trend.
    const std::size_t stc = t.column("steady");
    PlotSeries pts{"climbs", {}, {}, "points"}, lost{"no steady climb (slid back or tipped)", {}, {}, "points"};
    PlotSeries nfd{"NFD", {}, {}, "linespoints"};
    for (const CsvRow& row : t.rows())
      if (row.fields[st] == "ok") {
        const double n = t.number(row, nc), slip = t.number(row, sc);
        const bool climb = t.number(row, stc) == 1.0 && slip >= 0.0 && slip < 1.0;
        (climb ? pts : lost).x.push_back(n);
        (climb ? pts : lost).y.push_back(std::clamp(slip, -0.1, 1.1));
        nfd.x.push_back(t.number(row, xc));
        nfd.y.push_back(n);
      }
    r.plot("slip_vs_nfd", {"RCP on a " + formatNumber(r.params().number("slope_deg")) + " deg slope, soil " +
                               r.params().text("soil") + " (Fig. 4.11)",
                           "NFD [N]", "Slip [-] (clamped to [-0.1, 1.1])", {pts, lost}, "top left", {}});
    r.plot("nfd_vs_payload_x", {"NFD vs payload position", "Payload x [m]", "NFD [N]", {nfd}, "top left", {}});
    const double rho = pts.x.size() >= 2 ? opt::spearman(pts.x, pts.y) : std::nan("");
    study::writeThesisComparison(
        r.dir() / "thesis_comparison.csv",
        {study::trendRow("lower NFD, lower slip on the 10 deg slope (Fig. 4.11)", rho > 0.0,
                         "Spearman rank correlation of (NFD, slip) over the " + std::to_string(pts.x.size()) +
                             " payload positions with a steady climb = " + formatNumber(rho) + " (" +
                             std::to_string(lost.x.size()) + " without: slid back or tipped); thesis L978")});
  }
};

}  // namespace

ROVER_STUDY(NfdSlopeSlip);

}  // namespace nfd_slope_slip_study
