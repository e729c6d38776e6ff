// rcp_design_optimum beyond its smoke case: on a one-variable problem the
// optimizer's answer matches a brute-force fine grid of the quasi-static model
// (an independent path: solveQuasiStatic called here, not through the study);
// the best design written as --set lines reproduces the objective in
// `rover_sim --quasi-static`; refused inputs exit 2 and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ChildProcess.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::test;

namespace {

const std::string kSource = ROVER_SOURCE_DIR;

nlohmann::json runStudy(const fs::path& dir, const std::vector<std::string>& sets) {
  std::vector<std::string> argv = {bin("rcp_design_optimum"), "--out", dir.string(), "--threads", "1", "--quiet"};
  for (const auto& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  std::string err;
  const int rc = run(argv, dir.string() + ".log", nullptr, &err);
  EXPECT_EQ(rc, 0) << err;
  return nlohmann::json::parse(readFile(dir / "best.json"));
}

TEST(RcpDesignOptimum, OneVariableOptimumMatchesABruteForceGrid) {
  const fs::path dir = scratch("rcp_design_optimum_1d");
  const nlohmann::json best = runStudy(dir, {"objective=min_nfd", "variables=bogie_torque_Nm:-60:60", "screen_points=8",
                                             "local_evals=40", "local_xtol=1e-3", "verify_duration=0"});
  const double x_opt = best.at("design").at("bogie_torque_Nm").get<double>();
  const double f_opt = best.at("nfd_sample_N").get<double>();
  // The grid: 0.25 N m over [-60, 60] (481 solves of the same model).
  const auto d = description::readRoverDescription(kSource + "/data/rovers/rcp.toml");
  quasistatic::QuasiStaticScenario s;
  s.slope_deg = 10.0;
  s.gravity = d.scenario.gravity;
  s.soil = terra::loadSoil(kSource + "/data/soils/A.toml");
  double x_grid = 0.0, f_grid = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 480; ++k) {
    const double x = -60.0 + 0.25 * k;
    double f = 0.0;
    try {
      f = quasistatic::solveQuasiStatic(description::applyDesignParameters(d, {{"bogie_torque_Nm", x}}), s).nfd_sample_N;
    } catch (const ComputationError&) {
      continue;  // no steady state: an infeasible design, as in the study
    }
    if (f < f_grid) {
      f_grid = f;
      x_grid = x;
    }
  }
  EXPECT_GT(x_grid, -60.0);  // an interior minimum: the comparison is of a real optimum
  EXPECT_LT(x_grid, 60.0);
  // Within the grid's half step plus the optimizer's tolerance (1e-3 x 120 N m).
  EXPECT_NEAR(x_opt, x_grid, 0.125 + 0.12 + 1e-9);
  // Not worse than the grid beyond what the curvature allows over that
  // distance (NFD'' ~ 0.05 N per (N m)^2 measured: 0.05 x 0.25^2 ~ 3e-3 N).
  EXPECT_LE(f_opt, f_grid + 5e-3);
  // And the optimum's value is the model's at that design (best.json is not stale).
  const double f_check =
      quasistatic::solveQuasiStatic(description::applyDesignParameters(d, {{"bogie_torque_Nm", x_opt}}), s).nfd_sample_N;
  EXPECT_NEAR(f_opt, f_check, 1e-9 * f_check);
}

TEST(RcpDesignOptimum, BestSetReproducesTheObjectiveInRoverSimQuasiStatic) {
  const fs::path dir = scratch("rcp_design_optimum_set");
  const nlohmann::json best =
      runStudy(dir, {"objective=min_slip", "screen_points=6", "local_evals=12", "verify_duration=4",
                     "variables=payload_x_m:-0.3:0.5,bogie_torque_Nm:-20:20"});
  // Inside the box where the quasi-static model is checked against the
  // dynamic one (README, 20 random designs) the dynamic verification
  // (simulateRover, 4 s) reaches its steady state at the quasi-static slip
  // (measured 3e-6 relative). Outside it the optimum need not be reachable
  // dynamically (payload at -0.525 m, -46 N m: quasi-static slip 0.29, the
  // dynamic rover slides back), which is what the verification is for.
  const auto& v = best.at("dynamic_verification");
  ASSERT_TRUE(v.is_object());
  ASSERT_FALSE(v.contains("error")) << v.dump();
  EXPECT_TRUE(v.at("steady_state_reached").get<bool>());
  EXPECT_NEAR(v.at("slip").get<double>(), best.at("slip").get<double>(), 2e-2 * best.at("slip").get<double>());
  std::vector<std::string> argv = {bin("rover_sim"), "--quasi-static", "--rover", kSource + "/data/rovers/rcp.toml",
                                   "--soil", "A", "--terrain", "slope:10", "--out", (dir / "sim").string()};
  std::istringstream set(readFile(dir / "best.set"));
  std::string flag, assignment;
  int lines = 0;
  while (set >> flag >> assignment) {
    EXPECT_EQ(flag, "--set");
    argv.push_back(flag);
    argv.push_back(assignment);
    ++lines;
  }
  EXPECT_EQ(lines, 2);  // payload_x_m, bogie_torque_Nm
  std::string err;
  ASSERT_EQ(run(argv, dir / "sim.log", nullptr, &err), 0) << err;
  const auto summary = nlohmann::json::parse(readFile(dir / "sim" / "summary.json"));
  // %.10g in best.set: the design to 1e-10 relative, the slip to ~1e-9.
  EXPECT_NEAR(summary.at("slip").get<double>(), best.at("slip").get<double>(), 1e-8);
}

TEST(RcpDesignOptimum, RefusedInputsExitTwoAndWriteNothing) {
  for (const std::string& bad : {std::string("objective=fastest"),
                                 std::string("variables=no_such_parameter"),
                                 std::string("variables=payload_x_m:-2:0.3")}) {
    const fs::path dir = scratch("rcp_design_optimum_bad");
    std::string err;
    const int rc = run({bin("rcp_design_optimum"), "--out", dir.string(), "--set", bad}, dir.string() + ".log",
                       nullptr, &err);
    EXPECT_EQ(rc, 2) << bad;
    EXPECT_FALSE(fs::exists(dir / "results.csv")) << bad;
    if (bad == "objective=fastest") {
      EXPECT_NE(err.find("min_energy"), std::string::npos) << err;  // lists the objectives
    }
  }
}

}  // namespace

namespace {
// Energy per metre recomputed here from the quasi-static result fields
// (sum of motor torque x wheel rate over the body speed), not through the
// study's helper.
double shaftEnergyPerMetre(const quasistatic::QuasiStaticResult& r) {
  double P = 0.0;
  for (const auto& w : r.wheels) P += w.motor_torque_Nm * w.omega_rad_s;
  return P / r.body_speed_m_s;
}
}  // namespace

// min_energy: the best design's energy_J_per_m is the shaft power over the
// speed of the quasi-static state at that design, and no worse than the
// default design's.
TEST(RcpDesignOptimum, MinEnergyIsTheShaftEnergyOfTheBestDesign) {
  const fs::path dir = scratch("rcp_design_optimum_energy");
  const nlohmann::json best = runStudy(dir, {"objective=min_energy", "variables=payload_x_m:-0.3:0.2", "screen_points=6",
                                             "local_evals=15", "verify_duration=0"});
  const double x = best.at("design").at("payload_x_m").get<double>();
  const auto d = description::readRoverDescription(kSource + "/data/rovers/rcp.toml");
  quasistatic::QuasiStaticScenario s;
  s.slope_deg = 10.0;
  s.gravity = d.scenario.gravity;
  s.soil = terra::loadSoil(kSource + "/data/soils/A.toml");
  const auto r = quasistatic::solveQuasiStatic(description::applyDesignParameters(d, {{"payload_x_m", x}}), s);
  const double E = best.at("energy_J_per_m").get<double>();
  EXPECT_NEAR(E, shaftEnergyPerMetre(r), 1e-9 * E);
  EXPECT_LE(E, best.at("default_energy_J_per_m").get<double>());
  // At least the work against gravity per metre on the slope.
  EXPECT_GT(E, r.weight_N * std::sin(10.0 * 3.14159265358979323846 / 180.0));
}

// torque_ratio (the study's variable): the best design's wheel torques are
// in the ratio alpha from axle to axle, the state it describes has zero
// drawbar pull, and best.set leaves it out (no description parameter).
TEST(RcpDesignOptimum, TorqueRatioIsAVariableOfTheTorqueSplitDrive) {
  const fs::path dir = scratch("rcp_design_optimum_torque_ratio");
  const nlohmann::json best =
      runStudy(dir, {"objective=min_energy", "variables=torque_ratio:1:2,bogie_torque_Nm:50:70", "slope_deg=5",
                     "screen_points=4", "local_evals=10", "verify_duration=0"});
  const double alpha = best.at("design").at("torque_ratio").get<double>();
  EXPECT_GE(alpha, 1.0);
  EXPECT_LE(alpha, 2.0);
  const auto& drive = best.at("drive");
  EXPECT_EQ(drive.at("kind"), "torque_split");
  const auto T = drive.at("wheel_torques_Nm").get<std::vector<double>>();
  ASSERT_EQ(T.size(), 6u);
  EXPECT_NEAR(T[1] / T[0], alpha, 1e-9);  // middle / front
  EXPECT_NEAR(T[4] / T[1], alpha, 1e-9);  // rear / middle
  EXPECT_EQ(readFile(dir / "best.set").find("torque_ratio"), std::string::npos);
}

// Dynamic local phase (issue 16 item 4): history.csv names the model of each
// evaluation (the quasi-static screening's local phase, then the dynamic
// BOBYQA from the quasi-static optimum); the dynamic best is the smallest
// dynamic row and no worse than the dynamic value at its start (BOBYQA
// evaluates the start first); the verification run is of that design.
TEST(RcpDesignOptimum, DynamicLocalPhaseRowsNameTheirModel) {
  const fs::path dir = scratch("rcp_design_optimum_dynamic_local");
  const nlohmann::json best =
      runStudy(dir, {"objective=min_slip", "variables=payload_x_m:-0.3:0.2,bogie_torque_Nm:10:20", "screen_points=4",
                     "local_evals=8", "dynamic_local_evals=3", "dynamic_starts=1"});
  const CsvTable h = CsvTable::read(dir / "history.csv");
  const std::size_t model = h.column("model"), slip = h.column("slip");
  std::vector<double> dyn;
  int qs = 0;
  for (const CsvRow& row : h.rows()) {
    if (row.fields[model] == "dynamic") dyn.push_back(h.number(row, slip));
    else if (row.fields[model] == "quasi_static") ++qs;
    else ADD_FAILURE() << "model " << row.fields[model];
  }
  ASSERT_EQ(dyn.size(), 3u);
  EXPECT_GE(qs, 1);
  const auto& dl = best.at("dynamic_local");
  EXPECT_EQ(dl.at("evaluations").get<int>(), 3);
  const double dyn_best = dl.at("slip").get<double>();
  // history.csv has 10 significant digits.
  EXPECT_NEAR(dyn_best, *std::min_element(dyn.begin(), dyn.end()), 1e-9);
  EXPECT_LE(dyn_best, dyn.front() + 1e-9);
  // The start is the quasi-static optimum, where the two models agree.
  EXPECT_NEAR(dyn.front(), best.at("slip").get<double>(), 2e-2 * best.at("slip").get<double>());
  EXPECT_DOUBLE_EQ(best.at("dynamic_verification").at("rover_slip").get<double>(), dyn_best);
}

// Item 6: with max_slope the best design's and the thesis design's max
// slopes are also found by dynamic bisection; thesis_comparison.csv holds
// them beside the thesis's 14.5 deg (L1070), the quasi-static row equals
// best.json, and each dynamic value lies in its final bracket.
TEST(RcpDesignOptimum, MaxSlopeIsCheckedDynamicallyAgainstTheThesisDesign) {
  const fs::path dir = scratch("rcp_design_optimum_slope_check");
  const nlohmann::json best = runStudy(dir, {"objective=max_slope", "variables=bogie_torque_Nm:40:80", "screen_points=2",
                                             "local_evals=3", "verify_duration=0", "dynamic_slope_tolerance_deg=1.5"});
  const CsvTable t = CsvTable::read(dir / "thesis_comparison.csv");
  const std::size_t item = t.column("item"), ours = t.column("our_value"), thesis = t.column("thesis_value");
  int rows = 0;
  for (const CsvRow& row : t.rows()) {
    const std::string& name = row.fields[item];
    if (name.rfind("max slope", 0) != 0) continue;
    ++rows;
    EXPECT_DOUBLE_EQ(t.number(row, thesis), 14.5) << name;
    if (name == "max slope, optimizer best design (quasi-static)") {
      EXPECT_DOUBLE_EQ(t.number(row, ours), best.at("max_slope_deg").get<double>());
    }
  }
  EXPECT_EQ(rows, 4);
  for (const char* which : {"best", "thesis_design"}) {
    const auto& d = best.at("dynamic_max_slope").at(which);
    ASSERT_TRUE(d.at("max_slope_deg").is_number()) << d.dump();
    EXPECT_GE(d.at("max_slope_deg").get<double>(), d.at("lo_deg").get<double>() - 1e-9);
    EXPECT_LE(d.at("max_slope_deg").get<double>(), d.at("hi_deg").get<double>() + 1e-9);
  }
}
