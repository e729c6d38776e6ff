// bogie_torque_slopes: Section 4.7, Table 4.4, Table 4.5, Figs. 4.28-4.29.
// The RCP climbs the three slopes of Table 4.4 (data/soils/table4_4_case{1,2,3}
// .toml at 9, 12 and 15 deg) with its wheels at omega = 0.4 rad/s; the bogie
// torque T on both side bogies is 0, then raised to 20 N m, then to 50 N m
// during the climb (L1218), each stage held to steady state. NFD (1/(p-1)
// sample std, THESIS_CH4 A1) and slip (rover slip from the body speed, and per
// axle the wheels' own slips: front, middle, rear) per stage, beside Table 4.5.
//
// Where the thesis is silent (documented here, in --list-params and in the
// README): "increased gradually" (L1218) is a linear ramp of `ramp` s (1 s:
// the thesis's first change starts at 3 s and is steady "after t = 5 s");
// the time of the 50 N m step is not given (stage_starts: 0, 3, 7 s); the
// payload is the default configuration's (22.5 kg movable element at the deck
// centre, as calibrate_rcp used for case 2, A17); Table 4.5's slip is compared
// with the steady rover slip (A15). T > 0 is the rcp.toml sign that moves load
// from the middle to the front wheels (the slope case, L1211, A6).
// Steady state per stage: StagedRuns.hpp (RoverSimulation's window criterion
// inside the stage's hold phase).
//
// Case 2 at T = 0 is a calibration target (calibrate_rcp fitted rcp.toml to
// it): its rows say so. Everything else is a prediction.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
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
namespace bogie_torque_slopes_study {
namespace {

// Table 4.4 (L1196-L1202): slope angle per case; soils in data/soils/.
const double kSlopeDeg[3] = {9.0, 12.0, 15.0};
// Table 4.5 (L1220-L1226): per case, per part: T [N m], NFD [N], slip [-].
struct Part {
  double torque, nfd, slip;
};
const Part kTable45[3][3] = {{{0, 150, 0.89}, {20, 98, 0.53}, {50, 22.4, 0.42}},
                             {{0, 153, 0.87}, {20, 100, 0.60}, {50, 25.0, 0.53}},
                             {{0, 158, 0.84}, {20, 105, 0.67}, {50, 24.4, 0.60}}};

std::string caseName(int k) { return "case" + std::to_string(k); }
std::string constantName(int k, double T) { return caseName(k) + "_T" + formatNumber(T); }

struct BogieTorqueSlopes : study::Study {
  study::StudyInfo info() const override {
    return {"bogie_torque_slopes",
            "RCP climbing the Table 4.4 slopes, side-bogie torque 0 -> 20 -> 50 N m during the climb: NFD and slip "
            "per stage",
            "Tables 4.4-4.5, Figs. 4.28-4.29"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addNumbers("cases", {1, 2, 3}, "-", "cases of Table 4.4 to run (slope 9/12/15 deg, soil table4_4_case<k>)")
        .atLeast(1)
        .atMost(3);
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (L1218)").atLeast(0.01).atMost(20);
    p.addNumbers("torques", {0, 20, 50}, "N*m",
                 "bogie torque of each stage on both side bogies (L1218, Table 4.5; > 0 moves load middle -> front)")
        .atLeast(-100)
        .atMost(100);
    p.addNumbers("stage_starts", {0, 3, 7}, "s",
                 "start of each stage (L1218: the first change at 3 s; the 50 N m step time is not given: 7 s)")
        .atLeast(0)
        .atMost(600);
    p.addNumber("ramp", 1.0, "s", "linear ramp at each stage start (\"increased gradually\", L1218; not given)")
        .atLeast(0)
        .atMost(60);
    p.addNumber("duration", 11.0, "s", "simulated time of each climb (the last stage held 3 s)").atLeast(1).atMost(600);
    p.addNumber("history_interval", 0.05, "s", "time between history rows (Figs. 4.28-4.29)").atLeast(0.01).atMost(10);
    p.addText("quasi_static", "yes", "-", "also solve each stage quasi-statically (qs_* columns)").oneOf({"yes", "no"});
    p.addNumber("constant_duration", 5.0, "s",
                "also run each stage's torque held constant from t = 0 for this long (scenarios case<k>_T<T>; 0: "
                "none): the state each torque gives without the earlier stages")
        .atLeast(0)
        .atMost(600);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    plan.inputs = {rover_file};
    const desc::RoverDescription base = desc::applyDesignParameters(desc::readRoverDescription(rover_file),
                                                                    {{"wheel_omega_rad_s", p.number("omega")}});
    ch4::TorqueProgram prog{p.numbers("stage_starts"), p.numbers("torques"), p.number("ramp")};
    ch4::checkTorqueProgram(prog, p.number("duration"), 1.0, "parameter 'stage_starts'");
    auto scenarios = std::make_shared<std::vector<ch4::StagedScenario>>();
    std::vector<ch4::StagedScenario> constants;
    for (double c : p.numbers("cases")) {
      const int k = static_cast<int>(c);
      if (k != c) throw InputError("parameter 'cases': " + formatNumber(c) + " is not 1, 2 or 3");
      for (const auto& s : *scenarios)
        if (s.name == caseName(k)) throw InputError("parameter 'cases': case " + std::to_string(k) + " twice");
      const auto soil_file = study::dataFile("soils", "table4_4_case" + std::to_string(k), ".toml");
      plan.inputs.push_back(soil_file);
      ch4::StagedScenario s;
      s.name = caseName(k);
      s.desc = ch4::withTorqueProgram(base, prog);
      s.soil = ch4::loadRoverSoil(soil_file, base);
      s.terrain.kind = desc::TerrainSpec::Kind::Slope;
      s.terrain.slope_deg = kSlopeDeg[k - 1];
      s.program = prog;
      s.run.duration_s = p.number("duration");
      s.quasi_static = p.text("quasi_static") == "yes";
      const double constant = p.number("constant_duration");
      if (constant > 0.0)
        for (double T : prog.torque_Nm) {
          ch4::StagedScenario c = s;
          c.name = constantName(k, T);
          if (std::any_of(scenarios->begin(), scenarios->end(), [&](const auto& o) { return o.name == c.name; }))
            continue;  // the same torque twice in the program
          c.program = ch4::TorqueProgram{{0.0}, {T}, 0.0};
          c.desc = ch4::withTorqueProgram(base, c.program);
          c.run.duration_s = constant;
          c.quasi_static = false;  // the sequential scenario's stage rows have it
          constants.push_back(std::move(c));
        }
      scenarios->push_back(std::move(s));
    }
    for (auto& c : constants) scenarios->push_back(std::move(c));
    ch4::setStagedPlan(plan, scenarios, p.number("history_interval"));
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const auto& p = r.params();
    auto v = [&](const CsvRow* row, const char* col) { return ch4::cellNumber(t, *row, col); };
    auto yes = [&](const CsvRow* row, const char* col) { return v(row, col) == 1.0 ? "yes" : "no"; };
    std::vector<study::ThesisComparisonRow> rows;
    // Trends are judged on valid stages only (StagedRuns.hpp: steady, every
    // wheel loaded, body not tipped); the note counts what was left out.
    ch4::ValidTrend middle_most, transfer, nfd_down, slip_down, c_nfd, c_slip, q_nfd, q_slip;
    std::map<int, double> slip_gain;  // slip at the first stage minus at the last, valid stages only
    std::ostringstream summary;
    for (double c : p.numbers("cases")) {
      const int k = static_cast<int>(c);
      const auto st = ch4::stageRows(t, caseName(k));
      if (st.empty()) continue;
      const std::string cs = " case " + std::to_string(k);
      for (std::size_t s = 0; s < st.size(); ++s) {
        const double T = v(st[s], "torque_Nm");
        // The same torque held from t = 0 (constant_duration), if run.
        const auto cst = ch4::stageRows(t, constantName(k, T));
        std::string constant;
        if (!cst.empty())
          constant = "; held from t = 0: NFD " + study::fourDigits(v(cst[0], "nfd_N")) + " N, slip " + study::fourDigits(v(cst[0], "slip")) +
                     ", valid " + yes(cst[0], "valid");
        const std::string state = std::string("ours: valid ") + yes(st[s], "valid") + " (steady " +
                                  yes(st[s], "steady") + ", stalled " + yes(st[s], "stalled") +
                                  ", every wheel loaded " + yes(st[s], "wheels_loaded") + ", front wheels " + study::fourDigits(v(st[s], "front_N")) + " N, body pitch " +
                                  study::fourDigits(v(st[s], "pitch_deg")) + " deg)" + constant + "; quasi-static " +
                                  (v(st[s], "qs_ok") == 1.0 ? "NFD " + study::fourDigits(v(st[s], "qs_nfd_N")) + " N, slip " +
                                                                   study::fourDigits(v(st[s], "qs_slip"))
                                                             : std::string("no steady state"));
        summary << "  case " << k << "  T = " << study::fourDigits(T) << " N m: NFD " << study::fourDigits(v(st[s], "nfd_N")) << " N, slip "
                << study::fourDigits(v(st[s], "slip")) << " (front/middle/rear wheels " << study::fourDigits(v(st[s], "slip_front")) << " / "
                << study::fourDigits(v(st[s], "slip_middle")) << " / " << study::fourDigits(v(st[s], "slip_rear")) << "), loads "
                << study::fourDigits(v(st[s], "front_N")) << " / " << study::fourDigits(v(st[s], "middle_N")) << " / " << study::fourDigits(v(st[s], "rear_N"))
                << " N; " << state.substr(6) << "\n";
        // Compare with Table 4.5 where this stage's torque is the thesis part's.
        if (s < 3 && std::abs(T - kTable45[k - 1][s].torque) < 1e-9) {
          const Part& th = kTable45[k - 1][s];
          const std::string what =
              "Table 4.4 case " + std::to_string(k) + " (" + study::fourDigits(kSlopeDeg[k - 1]) + " deg), T = " + study::fourDigits(T) + " N m";
          const std::string where =
              "thesis Table 4.5 (L1220-L1226)" + std::string(k == 2 ? ", L1218" : "") + "; " + state;
          if (k == 2 && s == 0) {
            rows.push_back(study::calibrationRow("NFD climbing " + what, th.nfd, v(st[s], "nfd_N"), "N",
                                                 "calibrate_rcp; " + where));
            rows.push_back(study::calibrationRow("slip climbing " + what, th.slip, v(st[s], "slip"), "1",
                                                 "calibrate_rcp; rover slip; " + where));
          } else {
            rows.push_back({"NFD climbing " + what, th.nfd, v(st[s], "nfd_N"), "N", where});
            rows.push_back({"slip climbing " + what, th.slip, v(st[s], "slip"), "1", "rover slip; " + where});
          }
        }
        if (s == 0)
          middle_most.add(v(st[s], "valid") == 1.0,
                          v(st[s], "middle_N") > v(st[s], "front_N") && v(st[s], "middle_N") > v(st[s], "rear_N"),
                          cs + " loads " + study::fourDigits(v(st[s], "front_N")) + " / " + study::fourDigits(v(st[s], "middle_N")) + " / " +
                              study::fourDigits(v(st[s], "rear_N")) + " N;");
        if (s == 0) continue;
        const CsvRow *a = st[s - 1], *b = st[s];
        const bool both = v(a, "valid") == 1.0 && v(b, "valid") == 1.0;
        const std::string step = cs + " T " + study::fourDigits(v(a, "torque_Nm")) + " -> " + study::fourDigits(T) + ": ";
        transfer.add(both, v(b, "front_N") > v(a, "front_N") && v(b, "middle_N") < v(a, "middle_N"),
                     step + "front " + study::fourDigits(v(a, "front_N")) + " -> " + study::fourDigits(v(b, "front_N")) + " N, middle " +
                         study::fourDigits(v(a, "middle_N")) + " -> " + study::fourDigits(v(b, "middle_N")) + " N;");
        nfd_down.add(both, v(b, "nfd_N") < v(a, "nfd_N"), step + study::fourDigits(v(a, "nfd_N")) + " -> " + study::fourDigits(v(b, "nfd_N")) + " N;");
        slip_down.add(both, v(b, "slip") < v(a, "slip"), step + study::fourDigits(v(a, "slip")) + " -> " + study::fourDigits(v(b, "slip")) + ";");
        const auto ca = ch4::stageRows(t, constantName(k, v(a, "torque_Nm"))), cb = ch4::stageRows(t, constantName(k, T));
        if (!ca.empty() && !cb.empty()) {
          const bool cv = v(ca[0], "valid") == 1.0 && v(cb[0], "valid") == 1.0;
          c_nfd.add(cv, v(cb[0], "nfd_N") < v(ca[0], "nfd_N"),
                    step + study::fourDigits(v(ca[0], "nfd_N")) + " -> " + study::fourDigits(v(cb[0], "nfd_N")) + " N;");
          c_slip.add(cv, v(cb[0], "slip") < v(ca[0], "slip"),
                     step + study::fourDigits(v(ca[0], "slip")) + " -> " + study::fourDigits(v(cb[0], "slip")) + ";");
        }
        if (std::isfinite(v(a, "qs_ok"))) {
          const bool qv = v(a, "qs_ok") == 1.0 && v(b, "qs_ok") == 1.0;
          q_nfd.add(qv, v(b, "qs_nfd_N") < v(a, "qs_nfd_N"),
                    step + study::fourDigits(v(a, "qs_nfd_N")) + " -> " + study::fourDigits(v(b, "qs_nfd_N")) + " N;");
          q_slip.add(qv, v(b, "qs_slip") < v(a, "qs_slip"), step + study::fourDigits(v(a, "qs_slip")) + " -> " + study::fourDigits(v(b, "qs_slip")) + ";");
        }
      }
      if (v(st.front(), "valid") == 1.0 && v(st.back(), "valid") == 1.0 && st.size() > 1)
        slip_gain[k] = v(st.front(), "slip") - v(st.back(), "slip");

      // Figs. 4.28-4.29 (and the normal forces behind them) for this case.
      const std::string cn = caseName(k), title = "RCP on Table 4.4 case " + std::to_string(k) + " (" +
                                                  study::fourDigits(kSlopeDeg[k - 1]) + " deg), T stepped (stage_starts)";
      r.plot("nfd_" + cn, {title + " (Fig. 4.28)", "Time [s]", "NFD [N] / bogie torque [N m]",
                           {ch4::historySeries(t, cn, "nfd_N", "NFD (sample std)"),
                            ch4::historySeries(t, cn, "torque_Nm", "bogie torque T [N m]", 2)},
                           "top right", {}});
      r.plot("slip_" + cn, {title + " (Fig. 4.29)", "Time [s]", "Slip [-]",
                            {ch4::historySeries(t, cn, "slip_front", "front wheels"),
                             ch4::historySeries(t, cn, "slip_middle", "middle wheels"),
                             ch4::historySeries(t, cn, "slip_rear", "rear wheels"),
                             ch4::historySeries(t, cn, "slip", "rover (body speed)", 2)},
                            "bottom left", {"set yrange [-0.2:1.2]"}});
      r.plot("normal_" + cn, {title, "Time [s]", "Normal force per wheel [N]",
                              {ch4::historySeries(t, cn, "front_N", "front"),
                               ch4::historySeries(t, cn, "middle_N", "middle"),
                               ch4::historySeries(t, cn, "rear_N", "rear"),
                               ch4::historySeries(t, cn, "pitch_deg", "body pitch [deg]", 2)},
                              "top right", {}});
    }
    rows.push_back(study::trendRow("without bogie torque the middle wheels carry most of the weight on the slope",
                                   middle_most.holds(), middle_most.note("valid T = 0 stages") + " thesis L1204"));
    rows.push_back(study::trendRow("each bogie-torque step moves load from the middle to the front wheels",
                                   transfer.holds(), transfer.note("torque steps between valid stages") + " thesis L1204, L1211"));
    rows.push_back(study::trendRow("each torque increase lowers the NFD (Table 4.5)", nfd_down.holds(),
                                   nfd_down.note("torque steps between valid stages") + " thesis Table 4.5, Fig. 4.28"));
    rows.push_back(study::trendRow("each torque increase lowers the slip (Table 4.5)", slip_down.holds(),
                                   slip_down.note("torque steps between valid stages") + " thesis Table 4.5, Fig. 4.29"));
    if (c_nfd.pairs + c_nfd.skipped > 0) {
      rows.push_back(study::trendRow("a larger bogie torque held from the start gives a lower NFD (Table 4.5)",
                                     c_nfd.holds(), c_nfd.note("torque pairs of valid runs at constant T") +
                                                        " thesis Table 4.5"));
      rows.push_back(study::trendRow("a larger bogie torque held from the start gives a lower slip (Table 4.5)",
                                     c_slip.holds(), c_slip.note("torque pairs of valid runs at constant T") +
                                                         " thesis Table 4.5"));
    }
    if (q_nfd.pairs + q_nfd.skipped > 0) {
      rows.push_back(study::trendRow("quasi-static: a larger bogie torque gives a lower NFD (Table 4.5)",
                                     q_nfd.holds(), q_nfd.note("torque steps", "no quasi-static steady state") +
                                                        " thesis Table 4.5"));
      rows.push_back(study::trendRow("quasi-static: a larger bogie torque gives a lower slip (Table 4.5)",
                                     q_slip.holds(), q_slip.note("torque steps", "no quasi-static steady state") +
                                                         " thesis Table 4.5"));
    }
    if (slip_gain.count(1) && slip_gain.count(2) && slip_gain.count(3)) {
      rows.push_back(study::trendRow(
          "the slip gain from the bogie torque is largest on the lowest-k_phi slope (case 1 > 2 > 3)",
          slip_gain[1] > slip_gain[2] && slip_gain[2] > slip_gain[3],
          "slip(first stage) - slip(last stage): " + study::fourDigits(slip_gain[1]) + ", " + study::fourDigits(slip_gain[2]) + ", " +
              study::fourDigits(slip_gain[3]) + "; thesis Table 4.5: 0.47, 0.34, 0.24 (THESIS_CH4 3.8, derived)"));
    } else if (!slip_gain.empty()) {
      // Not judged, and said so: a case without a valid first or last stage
      // (a stall, a lifted wheel) has no slip gain.
      std::string known, missing;
      for (int k = 1; k <= 3; ++k)
        if (slip_gain.count(k))
          known += (known.empty() ? "" : ", ") + ("case " + std::to_string(k) + " " + study::fourDigits(slip_gain[k]));
        else
          missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      rows.push_back(study::trendRow(
          "the slip gain from the bogie torque is largest on the lowest-k_phi slope (case 1 > 2 > 3)", false,
          "not judged: no valid first or last stage on case " + missing + "; slip(first stage) - slip(last stage): " +
              known + "; thesis Table 4.5: 0.47, 0.34, 0.24 (THESIS_CH4 3.8, derived)"));
    }
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
    if (!r.quiet()) std::cout << "bogie_torque_slopes (Table 4.5 per stage):\n" << summary.str();
  }
};

}  // namespace

ROVER_STUDY(BogieTorqueSlopes);

}  // namespace bogie_torque_slopes_study
