// dbp_experiments: Section 4.9 (Table 4.7, Fig. 4.34) against the measured
// Table 4.6 (data/experiments/table4_6_rcp_dbp_vs_nfd.csv). The four
// experiments the thesis simulated (L1300-L1315): the RCP on flat soil A, its
// wheels at omega = 0.4 rad/s and its body held at 0.027 m/s by a rheonomic
// velocity constraint, the winch of the tests (slip 1 - 0.027 / (0.175 x 0.4)
// = 0.614, "close to 60 %", L1236); the drawbar pull is that constraint's
// force (L1300; rover_sim's drawbar_pull_N).
//   1  Rear_Config  (both 11.25 kg elements at the rear attachment), T = 0
//   2  Front_Config (both at the front tip), T = 0
//   3  Front_Config, T = 0 then 9 N m "after the initial period" (L1302)
//   4  Front_Config, T = 0 then 16 N m then 32 N m, "two steps during the
//      motion" (L1315)
// Where the thesis is silent (documented in --list-params and the README):
// the step times (exp. 3: 4 s; exp. 4: 4 s and 8 s), the ramp (0.5 s), the
// duration (12 s); T > 0 is rcp.toml's sign (load from the middle wheels to
// the front and rear, as the 25 N m test of L1247 reports). Steady state per
// stage: StagedRuns.hpp.
//
// thesis_comparison.csv: our NFD of each experiment's last stage beside
// Table 4.7 (141 / 125 / 70 / 63 N); the DBP rise after each torque step in
// experiments 3 and 4 (L1302, L1315) and experiment 2 above experiment 1
// (L1302) as trends; the DBP-vs-NFD ordering over every stage of the four
// experiments as a Spearman rank correlation beside the measured Table 4.6's
// (-1: lower NFD, more DBP, L1288, L1604); and, with the mapping of
// THESIS_CH4 3.9 (an inference: Table 4.6 does not name its tests), our DBP
// beside the measured 268.2 N (Rear_Config, NFD 139.4 N), 272.6 N
// (Front_Config, 113.2 N), 306.8 N (Front + 9 N m, 97.3 N) and 322.9 N
// (Front + 25 N m, 69.0 N; ours at 32 N m).
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/StagedRuns.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace dbp_experiments_study {
namespace {

// Table 4.7 (L1306-L1313).
const double kTable47Nfd[4] = {141, 125, 70, 63};

struct DbpExperiments : study::Study {
  study::StudyInfo info() const override {
    return {"dbp_experiments",
            "RCP drawbar pull at 60 % slip (body at 0.027 m/s) in the four simulated experiments of Table 4.7, "
            "beside the measured Table 4.6",
            "Section 4.9, Table 4.7, Fig. 4.34, Table 4.6"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addText("soil", "A", "-", "soil (L1300: soil A, Table 4.1)");
    p.addText("measured", "table4_6_rcp_dbp_vs_nfd", "-",
              "measured DBP vs NFD (Table 4.6): a name in data/experiments/ or a path");
    p.addNumbers("experiments", {1, 2, 3, 4}, "-", "experiments of Table 4.7 to run").atLeast(1).atMost(4);
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (L1236)").atLeast(0.01).atMost(20);
    p.addNumber("body_velocity", 0.027, "m/s", "prescribed body speed, the winch (L1236, L1300)")
        .atLeast(0.001)
        .atMost(5);
    p.addNumber("exp3_torque", 9.0, "N*m", "experiment 3's bogie torque (Table 4.7)").atLeast(-100).atMost(100);
    p.addNumbers("exp4_torques", {16, 32}, "N*m", "experiment 4's two torque steps (L1315)").atLeast(-100).atMost(100);
    p.addNumbers("step_times", {4, 8}, "s",
                 "times of the torque steps: experiment 3 uses the first, experiment 4 both (not given)")
        .atLeast(0.5)
        .atMost(600);
    p.addNumber("ramp", 0.5, "s", "linear ramp of each torque step (not given)").atLeast(0).atMost(60);
    p.addNumber("duration", 12.0, "s", "simulated time of each experiment (the thesis's is not given)")
        .atLeast(1)
        .atMost(600);
    p.addNumber("history_interval", 0.05, "s", "time between history rows (Fig. 4.34)").atLeast(0.01).atMost(10);
    p.addText("quasi_static", "yes", "-", "also solve each stage quasi-statically (qs_* columns)").oneOf({"yes", "no"});
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    const auto measured = study::dataFile("experiments", p.text("measured"), ".csv");
    (void)CsvTable::read(measured);  // bad input before anything runs
    plan.inputs = {rover_file, soil_file, measured};
    const desc::RoverDescription base = desc::applyDesignParameters(desc::readRoverDescription(rover_file),
                                                                    {{"wheel_omega_rad_s", p.number("omega")}});
    const terra::Soil soil = ch4::loadRoverSoil(soil_file, base);
    const auto& steps = p.numbers("step_times");
    const auto& t4 = p.numbers("exp4_torques");
    if (steps.size() != 2 || t4.size() != 2)
      throw InputError("parameters 'step_times' and 'exp4_torques': two values each (experiment 4's two steps)");
    auto scenarios = std::make_shared<std::vector<ch4::StagedScenario>>();
    for (double e : p.numbers("experiments")) {
      const int k = static_cast<int>(e);
      if (k != e) throw InputError("parameter 'experiments': " + formatNumber(e) + " is not 1, 2, 3 or 4");
      ch4::TorqueProgram prog;
      prog.ramp_s = p.number("ramp");
      if (k <= 2) prog = {{0.0}, {0.0}, prog.ramp_s};
      if (k == 3) prog = {{0.0, steps[0]}, {0.0, p.number("exp3_torque")}, prog.ramp_s};
      if (k == 4) prog = {{0.0, steps[0], steps[1]}, {0.0, t4[0], t4[1]}, prog.ramp_s};
      ch4::checkTorqueProgram(prog, p.number("duration"), 1.0, "parameter 'step_times'");
      ch4::StagedScenario s;
      s.name = "exp" + std::to_string(k);
      for (const auto& o : *scenarios)
        if (o.name == s.name) throw InputError("parameter 'experiments': experiment " + std::to_string(k) + " twice");
      s.desc = ch4::withTorqueProgram(desc::applyConfiguration(base, k == 1 ? "Rear_Config" : "Front_Config"), prog);
      s.soil = soil;
      s.program = prog;
      s.run.duration_s = p.number("duration");
      s.run.body_velocity = p.number("body_velocity");
      s.quasi_static = p.text("quasi_static") == "yes";
      scenarios->push_back(std::move(s));
    }
    ch4::setStagedPlan(plan, scenarios, p.number("history_interval"));
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const auto& p = r.params();
    auto v = [&](const CsvRow* row, const char* col) { return ch4::cellNumber(t, *row, col); };
    auto yes = [&](const CsvRow* row, const char* col) { return v(row, col) == 1.0 ? "yes" : "no"; };
    auto state = [&](const CsvRow* row) {
      return std::string("valid ") + yes(row, "valid") + " (steady " + yes(row, "steady") + ", every wheel loaded " +
             yes(row, "wheels_loaded") + ", body pitch " + study::fourDigits(v(row, "pitch_deg")) + " deg); quasi-static " +
             (v(row, "qs_ok") == 1.0 ? "NFD " + study::fourDigits(v(row, "qs_nfd_N")) + " N, DBP " + study::fourDigits(v(row, "qs_drawbar_pull_N")) +
                                           " N"
                                     : std::string("no steady state"));
    };
    std::vector<study::ThesisComparisonRow> rows;
    std::vector<double> nfd, dbp, qnfd, qdbp;  // valid stages / quasi-static stages of every experiment
    int left_out = 0;
    std::vector<PlotSeries> dbp_series, nfd_series;
    std::ostringstream summary;
    std::map<int, const CsvRow*> last;
    ch4::ValidTrend rises, q_rises;
    for (double e : p.numbers("experiments")) {
      const int k = static_cast<int>(e);
      const std::string name = "exp" + std::to_string(k);
      const auto st = ch4::stageRows(t, name);
      if (st.empty()) continue;
      last[k] = st.back();
      for (std::size_t s = 0; s < st.size(); ++s) {
        if (v(st[s], "valid") == 1.0) {
          nfd.push_back(v(st[s], "nfd_N"));
          dbp.push_back(v(st[s], "drawbar_pull_N"));
        } else {
          ++left_out;
        }
        if (v(st[s], "qs_ok") == 1.0) {
          qnfd.push_back(v(st[s], "qs_nfd_N"));
          qdbp.push_back(v(st[s], "qs_drawbar_pull_N"));
        }
        summary << "  experiment " << k << "  T = " << study::fourDigits(v(st[s], "torque_Nm")) << " N m: NFD "
                << study::fourDigits(v(st[s], "nfd_N")) << " N, DBP " << study::fourDigits(v(st[s], "drawbar_pull_N")) << " N (wheels "
                << study::fourDigits(v(st[s], "wheel_dbp_sum_N")) << " N), slip " << study::fourDigits(v(st[s], "slip")) << ", loads "
                << study::fourDigits(v(st[s], "front_N")) << " / " << study::fourDigits(v(st[s], "middle_N")) << " / " << study::fourDigits(v(st[s], "rear_N"))
                << " N; " << state(st[s]) << "\n";
        if (s == 0) continue;
        const CsvRow *a = st[s - 1], *b = st[s];
        const std::string step = " exp. " + std::to_string(k) + " T " + study::fourDigits(v(a, "torque_Nm")) + " -> " +
                                 study::fourDigits(v(b, "torque_Nm")) + " N m: ";
        rises.add(v(a, "valid") == 1.0 && v(b, "valid") == 1.0, v(b, "drawbar_pull_N") > v(a, "drawbar_pull_N"),
                  step + study::fourDigits(v(a, "drawbar_pull_N")) + " -> " + study::fourDigits(v(b, "drawbar_pull_N")) + " N;");
        q_rises.add(v(a, "qs_ok") == 1.0 && v(b, "qs_ok") == 1.0, v(b, "qs_drawbar_pull_N") > v(a, "qs_drawbar_pull_N"),
                    step + study::fourDigits(v(a, "qs_drawbar_pull_N")) + " -> " + study::fourDigits(v(b, "qs_drawbar_pull_N")) + " N;");
      }
      rows.push_back({"NFD, experiment " + std::to_string(k) + " of Table 4.7 (" +
                          (k == 1 ? "Rear_Config" : "Front_Config") + ", T = " + study::fourDigits(v(st.back(), "torque_Nm")) +
                          " N m)",
                      kTable47Nfd[k - 1], v(st.back(), "nfd_N"), "N",
                      "thesis Table 4.7 (L1306-L1313); ours: the last stage's steady mean, " + state(st.back())});
      dbp_series.push_back(ch4::historySeries(t, name, "drawbar_pull_N", "experiment " + std::to_string(k)));
      nfd_series.push_back(ch4::historySeries(t, name, "nfd_N", "experiment " + std::to_string(k)));
    }
    if (rises.pairs + rises.skipped > 0) {
      rows.push_back(study::trendRow("the drawbar pull rises after each bogie-torque step (experiments 3 and 4)",
                                     rises.holds(), rises.note("torque steps between valid stages") + " thesis L1302, L1315"));
      rows.push_back(study::trendRow("quasi-static: the drawbar pull rises after each bogie-torque step",
                                     q_rises.holds(),
                                     q_rises.note("torque steps", "no quasi-static steady state") +
                                         " thesis L1302, L1315"));
    }
    if (last.count(1) && last.count(2)) {
      const bool both = v(last[1], "valid") == 1.0 && v(last[2], "valid") == 1.0;
      rows.push_back(study::trendRow(
          "experiment 2 (Front_Config) has the lower NFD and the higher drawbar pull than experiment 1 (Rear_Config)",
          both && v(last[2], "nfd_N") < v(last[1], "nfd_N") &&
              v(last[2], "drawbar_pull_N") > v(last[1], "drawbar_pull_N"),
          std::string(both ? "" : "not judged: a stage is not valid; ") + "ours: exp. 1 NFD " +
              study::fourDigits(v(last[1], "nfd_N")) + " N, DBP " + study::fourDigits(v(last[1], "drawbar_pull_N")) + " N (" + state(last[1]) +
              "); exp. 2 NFD " + study::fourDigits(v(last[2], "nfd_N")) + " N, DBP " + study::fourDigits(v(last[2], "drawbar_pull_N")) + " N (" +
              state(last[2]) + "); thesis L1302 (Table 4.7: 141 vs 125 N)"));
    }
    // Measured Table 4.6: DBP vs NFD.
    const CsvTable m = CsvTable::read(study::dataFile("experiments", p.text("measured"), ".csv"));
    std::vector<double> mn, md;
    for (const CsvRow& row : m.rows()) {
      mn.push_back(m.number(row, m.column("nfd_N")));
      md.push_back(m.number(row, m.column("drawbar_pull_N")));
    }
    const double rho_m = mn.size() >= 2 ? opt::spearman(mn, md) : std::nan("");
    const double rho = nfd.size() >= 3 ? opt::spearman(nfd, dbp) : std::nan("");
    rows.push_back(study::trendRow("lower NFD, higher drawbar pull at 60 % slip (Table 4.6, Fig. 4.33)", rho < 0.0,
                                   "Spearman rank correlation of (NFD, DBP) over the " + std::to_string(nfd.size()) +
                                       " valid stages of our experiments (at least 3 needed; " +
                                       std::to_string(left_out) + " left out: not steady, a wheel off the ground or "
                                       "the body tipped) = " + study::fourDigits(rho) + "; measured Table 4.6: " + study::fourDigits(rho_m) +
                                       " over " + std::to_string(mn.size()) + " tests; thesis L1288, L1604"));
    const double qrho = qnfd.size() >= 3 ? opt::spearman(qnfd, qdbp) : std::nan("");
    rows.push_back(study::trendRow("quasi-static: lower NFD, higher drawbar pull at 60 % slip (Table 4.6)", qrho < 0.0,
                                   "Spearman rank correlation of the quasi-static (NFD, DBP) over the " +
                                       std::to_string(qnfd.size()) +
                                       " stages with a quasi-static steady state (at least 3 needed) = " + study::fourDigits(qrho) +
                                       "; measured Table 4.6: " + study::fourDigits(rho_m) + "; thesis L1288, L1604"));
    // Our DBP beside the measured tests of the same configuration (THESIS_CH4 3.9 mapping, an inference).
    struct Map {
      int exp;
      double nfd, dbp;
      const char* what;
    };
    for (const Map& x : {Map{1, 139.4, 268.2, "Rear_Config, T = 0"}, Map{2, 113.2, 272.6, "Front_Config, T = 0"},
                         Map{3, 97.3, 306.8, "Front_Config + 9 N m"},
                         Map{4, 69.0, 322.9, "Front_Config + 25 N m (ours: the last stage of experiment 4, 32 N m)"}})
      if (last.count(x.exp))
        rows.push_back({std::string("drawbar pull at 60 % slip, ") + x.what, x.dbp, v(last[x.exp], "drawbar_pull_N"),
                        "N",
                        "measured Table 4.6 (NFD " + study::fourDigits(x.nfd) +
                            " N; which test is which configuration is an inference, THESIS_CH4 3.9); ours: "
                            "experiment " +
                            std::to_string(x.exp) + ", NFD " + study::fourDigits(v(last[x.exp], "nfd_N")) + " N, " +
                            state(last[x.exp])});
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);

    r.plot("drawbar_pull", {"RCP drawbar pull at " + study::fourDigits(p.number("body_velocity")) + " m/s, omega " +
                                study::fourDigits(p.number("omega")) + " rad/s, flat soil " + p.text("soil") + " (Fig. 4.34b)",
                            "Time [s]", "Drawbar pull [N]", dbp_series, "bottom right", {}});
    r.plot("nfd", {"NFD during the drawbar-pull experiments", "Time [s]", "NFD [N]", nfd_series, "top right", {}});
    PlotSeries ours{"ours, dynamic (valid stages)", nfd, dbp, "points"}, qs{"ours, quasi-static", qnfd, qdbp, "points"},
        meas{"measured (Table 4.6)", mn, md, "linespoints"};
    r.plot("dbp_vs_nfd", {"Drawbar pull vs NFD at 60 % slip (Table 4.6)", "NFD [N]", "Drawbar pull [N]",
                          {ours, qs, meas}, "top right", {}});
    if (!r.quiet()) std::cout << "dbp_experiments (Table 4.7 per stage):\n" << summary.str();
  }
};

}  // namespace

ROVER_STUDY(DbpExperiments);

}  // namespace dbp_experiments_study
