// online_actuation: Fig. 4.32 (Section 4.8.1, L1262-L1265). The RCP in
// Front_Config (both 11.25 kg elements at the front tip of the main body, no
// movable element: rcp.toml's configuration, L1057) drives straight on flat
// soil A, wheels at omega = 0.4 rad/s, body held at 0.027 m/s as in the
// winch tests ("the angular and translational velocities ... the same as in
// the previous experiments", L1262); the side-bogie torque is 0, then 16 N m,
// then 32 N m during the motion. The starboard normal forces and the NFD vs
// time (Figs. 4.32a-c) and the NFD per stage.
//
// Where the thesis is silent: the experiment switched at t = 120 s and 160 s;
// the thesis simulated "the same scenario ... for a shorter period of time"
// (L1265) without its times, so here 4 s and 8 s (stage_starts), a 0.5 s ramp,
// 12 s in all (documented in --list-params and the README). T > 0 is rcp.toml's
// sign (load from the middle wheels to the front and rear, as L1262 reports).
// Steady state per stage: StagedRuns.hpp. By symmetry port = starboard, so the
// per-axle means are the starboard sensors' readings.
//
// thesis_comparison.csv: the NFD at T = 0 beside Table 4.7's Front_Config
// (125 N; the Fig. 4.30b test gave 113 N), at 32 N m beside Table 4.7's
// experiment 4 (63 N), the drop between them; trends: the NFD falls after each
// step (L1265) and the middle wheels' load falls while the front and rear
// wheels' rise (L1262).
#include <cmath>
#include <iostream>
#include <sstream>

#include "rover/core/Error.hpp"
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
namespace online_actuation_study {
namespace {

struct OnlineActuation : study::Study {
  study::StudyInfo info() const override {
    return {"online_actuation",
            "RCP in Front_Config, side-bogie torque 0 -> 16 -> 32 N m during a drawbar-pull run: normal forces and "
            "NFD vs time",
            "Fig. 4.32"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addText("soil", "A", "-", "soil (the Mars Dome estimate, Table 4.1 / A.1)");
    p.addText("configuration", "Front_Config", "-", "configuration of the rover file (L1262: Front_Config)");
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (L1236, L1262)").atLeast(0.01).atMost(20);
    p.addNumber("body_velocity", 0.027, "m/s", "prescribed body speed, the winch (L1236, L1262)")
        .atLeast(0.001)
        .atMost(5);
    p.addNumbers("torques", {0, 16, 32}, "N*m", "bogie torque of each stage on both side bogies (L1262)")
        .atLeast(-100)
        .atMost(100);
    p.addNumbers("stage_starts", {0, 4, 8}, "s",
                 "start of each stage (experiment: 120 s and 160 s; the simulation's times are not given)")
        .atLeast(0)
        .atMost(600);
    p.addNumber("ramp", 0.5, "s", "linear ramp at each stage start (not given)").atLeast(0).atMost(60);
    p.addNumber("duration", 12.0, "s", "simulated time").atLeast(1).atMost(600);
    p.addNumber("history_interval", 0.05, "s", "time between history rows (Fig. 4.32)").atLeast(0.01).atMost(10);
    p.addText("quasi_static", "yes", "-", "also solve each stage quasi-statically (qs_* columns)").oneOf({"yes", "no"});
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    plan.inputs = {rover_file, soil_file};
    const desc::RoverDescription base = desc::applyConfiguration(
        desc::applyDesignParameters(desc::readRoverDescription(rover_file), {{"wheel_omega_rad_s", p.number("omega")}}),
        p.text("configuration"));
    ch4::TorqueProgram prog{p.numbers("stage_starts"), p.numbers("torques"), p.number("ramp")};
    ch4::checkTorqueProgram(prog, p.number("duration"), 1.0, "parameter 'stage_starts'");
    ch4::StagedScenario s;
    s.name = p.text("configuration");
    s.desc = ch4::withTorqueProgram(base, prog);
    s.soil = ch4::loadRoverSoil(soil_file, base);
    s.program = prog;
    s.run.duration_s = p.number("duration");
    s.run.body_velocity = p.number("body_velocity");
    s.quasi_static = p.text("quasi_static") == "yes";
    auto scenarios = std::make_shared<std::vector<ch4::StagedScenario>>(1, std::move(s));
    ch4::setStagedPlan(plan, scenarios, p.number("history_interval"));
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::string name = r.params().text("configuration");
    const auto st = ch4::stageRows(t, name);
    auto v = [&](const CsvRow* row, const char* col) { return ch4::cellNumber(t, *row, col); };
    std::vector<study::ThesisComparisonRow> rows;
    std::ostringstream summary;
    ch4::ValidTrend nfd_down, transfer, q_nfd;
    for (std::size_t s = 0; s < st.size(); ++s) {
      summary << "  T = " << study::fourDigits(v(st[s], "torque_Nm")) << " N m: NFD " << study::fourDigits(v(st[s], "nfd_N"))
              << " N, starboard loads front / middle / rear " << study::fourDigits(v(st[s], "front_N")) << " / "
              << study::fourDigits(v(st[s], "middle_N")) << " / " << study::fourDigits(v(st[s], "rear_N")) << " N, DBP "
              << study::fourDigits(v(st[s], "drawbar_pull_N")) << " N, steady " << (v(st[s], "steady") == 1.0 ? "yes" : "no")
              << ", every wheel loaded " << (v(st[s], "wheels_loaded") == 1.0 ? "yes" : "no") << "; quasi-static "
              << (v(st[s], "qs_ok") == 1.0 ? "NFD " + study::fourDigits(v(st[s], "qs_nfd_N")) + " N, loads " +
                                                 study::fourDigits(v(st[s], "qs_front_N")) + " / " + study::fourDigits(v(st[s], "qs_middle_N")) +
                                                 " / " + study::fourDigits(v(st[s], "qs_rear_N")) + " N"
                                           : std::string("no steady state"))
              << "\n";
      if (s > 0) {
        const CsvRow *a = st[s - 1], *b = st[s];
        const bool both = v(a, "valid") == 1.0 && v(b, "valid") == 1.0;
        const std::string step = " T " + study::fourDigits(v(a, "torque_Nm")) + " -> " + study::fourDigits(v(b, "torque_Nm")) + " N m: ";
        nfd_down.add(both, v(b, "nfd_N") < v(a, "nfd_N"), step + study::fourDigits(v(a, "nfd_N")) + " -> " + study::fourDigits(v(b, "nfd_N")) + " N;");
        transfer.add(both,
                     v(b, "middle_N") < v(a, "middle_N") && v(b, "front_N") > v(a, "front_N") &&
                         v(b, "rear_N") > v(a, "rear_N"),
                     step + "loads " + study::fourDigits(v(a, "front_N")) + " / " + study::fourDigits(v(a, "middle_N")) + " / " + study::fourDigits(v(a, "rear_N")) +
                         " -> " + study::fourDigits(v(b, "front_N")) + " / " + study::fourDigits(v(b, "middle_N")) + " / " + study::fourDigits(v(b, "rear_N")) +
                         " N;");
        q_nfd.add(v(a, "qs_ok") == 1.0 && v(b, "qs_ok") == 1.0, v(b, "qs_nfd_N") < v(a, "qs_nfd_N"),
                  step + study::fourDigits(v(a, "qs_nfd_N")) + " -> " + study::fourDigits(v(b, "qs_nfd_N")) + " N;");
      }
    }
    auto state = [&](const CsvRow* row) {
      return std::string("; ours: valid ") + (v(row, "valid") == 1.0 ? "yes" : "no") + " (steady " +
             (v(row, "steady") == 1.0 ? "yes" : "no") + ", every wheel loaded " +
             (v(row, "wheels_loaded") == 1.0 ? "yes" : "no") + ", body pitch " + study::fourDigits(v(row, "pitch_deg")) +
             " deg); quasi-static " +
             (v(row, "qs_ok") == 1.0 ? "NFD " + study::fourDigits(v(row, "qs_nfd_N")) + " N" : std::string("no steady state"));
    };
    if (!st.empty()) {
      const bool zero_first = v(st.front(), "torque_Nm") == 0.0, t32_last = v(st.back(), "torque_Nm") == 32.0;
      if (zero_first)
        rows.push_back({"NFD, Front_Config, no bogie torque (Fig. 4.32 first part)", 125, v(st.front(), "nfd_N"), "N",
                        "thesis Table 4.7 experiment 2 (L1310); the Fig. 4.30b test gave 113 N (L1238)" +
                            state(st.front())});
      if (t32_last)
        rows.push_back({"NFD, Front_Config + 32 N m on each side bogie (Fig. 4.32 last part)", 63,
                        v(st.back(), "nfd_N"), "N", "thesis Table 4.7 experiment 4 (L1313)" + state(st.back())});
      if (zero_first && t32_last)
        rows.push_back({"NFD drop from 0 to 32 N m, Front_Config", 125 - 63,
                        v(st.front(), "nfd_N") - v(st.back(), "nfd_N"), "N",
                        "thesis Table 4.7 experiments 2 and 4 (125 - 63 N; Fig. 4.32b has no printed values)" +
                            state(st.front()) + state(st.back())});
    }
    if (st.size() >= 2) {
      rows.push_back(study::trendRow("the NFD falls after each bogie-torque step (Fig. 4.32b)", nfd_down.holds(),
                                     nfd_down.note("torque steps between valid stages") + " thesis L1265"));
      rows.push_back(study::trendRow(
          "each torque step moves load from the middle wheels to the front and rear wheels (Fig. 4.32a)",
          transfer.holds(), transfer.note("torque steps between valid stages") + " starboard per-axle steady loads; thesis L1262"));
      rows.push_back(study::trendRow("quasi-static: the NFD falls after each bogie-torque step", q_nfd.holds(),
                                     q_nfd.note("torque steps", "no quasi-static steady state") + " thesis L1265"));
    }
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
    const std::string title = "RCP " + name + ", T stepped " + "(stage_starts), 0.027 m/s on flat soil " +
                              r.params().text("soil");
    r.plot("normal_forces", {title + " (Fig. 4.32c)", "Time [s]", "Starboard normal force [N]",
                             {ch4::historySeries(t, name, "front_N", "front"),
                              ch4::historySeries(t, name, "middle_N", "middle"),
                              ch4::historySeries(t, name, "rear_N", "rear"),
                              ch4::historySeries(t, name, "torque_Nm", "bogie torque T [N m]", 2)},
                             "top right", {}});
    r.plot("body_pitch", {title, "Time [s]", "Main-body pitch [deg]", {ch4::historySeries(t, name, "pitch_deg", "pitch")},
                          "top right", {}});
    r.plot("nfd", {title + " (Fig. 4.32b)", "Time [s]", "NFD [N] / bogie torque [N m]",
                   {ch4::historySeries(t, name, "nfd_N", "NFD (sample std)"),
                    ch4::historySeries(t, name, "torque_Nm", "bogie torque T [N m]", 2)},
                   "top right", {}});
    if (!r.quiet()) std::cout << "online_actuation (per stage):\n" << summary.str();
  }
};

}  // namespace

ROVER_STUDY(OnlineActuation);

}  // namespace online_actuation_study
