// calibrate_rcp on a tiny budget (grid=fast, 2 evaluations): the optimizer's
// bookkeeping and the resume path. The physics of one evaluation is checked by
// its smoke case (PredefinedStudiesSmokeTest).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ChildProcess.hpp"
#include "rover/core/Csv.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"

using namespace rover;
using namespace rover::test;

namespace {

std::vector<std::string> args(const fs::path& out) {
  return {bin("calibrate_rcp"), "--out", out.string(), "--threads", "1", "--quiet", "--set", "grid=fast",
          "--set", "max_evaluations=2", "--set", "slope_parallel=1"};
}

/// results.csv without its eval_time_s column (the only one that depends on the machine).
std::string withoutTimes(const fs::path& file) {
  const CsvTable t = CsvTable::read(file);
  const std::size_t tc = t.column("eval_time_s");
  std::ostringstream s;
  for (const CsvRow& r : t.rows()) {
    for (std::size_t i = 0; i < r.fields.size(); ++i)
      if (i != tc) s << r.fields[i] << ',';
    s << '\n';
  }
  return s.str();
}

}  // namespace

TEST(CalibrateRcp, BestIsNoWorseThanTheStartAndResumeGivesTheSameRun) {
  const fs::path dir = scratch("calibrate_rcp") / "out";
  std::string err;
  ASSERT_EQ(run(args(dir), dir.string() + ".log", nullptr, &err), 0) << err;
  const CsvTable t = CsvTable::read(dir / "results.csv");
  ASSERT_EQ(t.rows().size(), 2u);
  const std::size_t fc = t.column("objective"), bc = t.column("best_objective"), ec = t.column("evaluated");
  const double f0 = t.number(t.rows()[0], fc), f1 = t.number(t.rows()[1], fc);
  EXPECT_EQ(t.number(t.rows()[0], ec), 1.0);
  // Nelder-Mead's second point is the start moved by the initial step in the first variable.
  const std::size_t x0 = t.column("x_main_com_x_m");
  EXPECT_NE(t.number(t.rows()[0], x0), t.number(t.rows()[1], x0));
  EXPECT_DOUBLE_EQ(t.number(t.rows()[1], bc), std::min(f0, f1));

  const auto cal = nlohmann::json::parse(readFile(dir / "calibration.json"));
  EXPECT_LE(cal.at("objective_final").get<double>(), cal.at("objective_start").get<double>());
  EXPECT_DOUBLE_EQ(cal.at("objective_start").get<double>(), f0);
  EXPECT_EQ(cal.at("optimizer").at("stop"), "MAXEVAL_REACHED");
  for (const auto& p : cal.at("free_parameters")) {
    EXPECT_GE(p.at("final").get<double>(), p.at("min").get<double>());
    EXPECT_LE(p.at("final").get<double>(), p.at("max").get<double>());
  }
  // Each residual is (ours - thesis) / thesis of the value reported.
  for (const auto& g : cal.at("targets"))
    EXPECT_NEAR(g.at("relative_residual").get<double>(),
                (g.at("reached").get<double>() - g.at("thesis").get<double>()) / g.at("thesis").get<double>(), 1e-12);
  const CsvTable cmp = CsvTable::read(dir / "thesis_comparison.csv");
  ASSERT_EQ(cmp.rows().size(), 4u);
  for (const CsvRow& r : cmp.rows()) EXPECT_EQ(r.fields[cmp.column("note")].rfind("calibration target", 0), 0u);

  // Interrupt after the first evaluation: keep the journal's preamble, header
  // and first row, drop the results; --resume must evaluate only the second
  // point and give the same table.
  const std::string before = withoutTimes(dir / "results.csv");
  const fs::path journal = dir / "results.journal.csv";
  std::istringstream in(readFile(journal));
  std::string kept, line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line.rfind("id,", 0) != 0 && ++rows > 1) break;
    kept += line + '\n';
  }
  ASSERT_EQ(rows, 2);
  std::ofstream(journal, std::ios::trunc) << kept;
  fs::remove(dir / "results.csv");
  auto resume = args(dir);
  resume.push_back("--resume");
  ASSERT_EQ(run(resume, dir.string() + ".resume.log", nullptr, &err), 0) << err;
  EXPECT_EQ(withoutTimes(dir / "results.csv"), before);
  const auto meta = nlohmann::json::parse(readFile(dir / "meta.json"));
  EXPECT_EQ(meta.at("resumed_points"), 1);
}

namespace {

/// The one results row of a one-evaluation calibrate_rcp run from `start`
/// (full-length runs, a two-slope max-slope search to keep it short).
CsvTable calibrateOnce(const std::string& name, const std::string& start) {
  const fs::path dir = scratch("calibrate_rcp_validity") / name;
  std::string err;
  const std::vector<std::string> a{bin("calibrate_rcp"), "--out", dir.string(), "--threads", "1", "--quiet", "--set",
                                   "max_evaluations=1", "--set", "start=" + start, "--set", "slope_lo=7",
                                   "--set", "slope_hi=7.5", "--set", "slope_tolerance=1"};
  EXPECT_EQ(run(a, dir.string() + ".log", nullptr, &err), 0) << err;
  return CsvTable::read(dir / "results.csv");
}

}  // namespace

// The validity constraint bites. The geometry the first calibration accepted
// (pivot x at its old lower bound 0.05 m, main-body CoM 0.69 m high) stands on
// six wheels at rest, but on the 12 deg climb of Table 4.5 case 2 its front
// wheels carry less than 10 % of the mean wheel load (they lift off): that
// run is invalid, its violation is at least the front wheels' load shortfall,
// and the objective is the misfit plus penalty x violation. The uncalibrated
// geometry (pivot x 0.20 m, CoM 0.60 m high) keeps every wheel loaded: valid,
// no penalty. The objective's bookkeeping is checked against the row's own
// columns (an independent recomputation from the loads).
TEST(CalibrateRcp, ValidityConstraintPenalizesTheLiftedFrontWheelDesign) {
  const CsvTable bad = calibrateOnce("old_optimum", "0.120417,0.050898,0.694878,0.46");
  const CsvTable good = calibrateOnce("uncalibrated", "0,0.20,0.60,0.46");
  ASSERT_EQ(bad.rows().size(), 1u);
  ASSERT_EQ(good.rows().size(), 1u);
  auto num = [](const CsvTable& t, const std::string& c) { return t.number(t.rows()[0], t.column(c)); };
  const double fraction = 0.10, penalty = 10.0;  // the defaults (calibrate_rcp --describe)

  // The old optimum: at rest every wheel carries > 10 % of the mean load ...
  EXPECT_EQ(num(bad, "rest_valid"), 1.0);
  EXPECT_GT(num(bad, "rest_min_normal_N"), fraction * num(bad, "rest_mean_normal_N"));
  // ... on the 12 deg climb the front wheels do not.
  const double front = std::max(num(bad, "slope12_wheel_front_starboard_N"), num(bad, "slope12_wheel_front_port_N"));
  const double need = fraction * num(bad, "slope12_mean_normal_N");
  EXPECT_LT(front, need);
  EXPECT_EQ(num(bad, "slope12_valid"), 0.0);
  EXPECT_EQ(num(bad, "valid"), 0.0);
  EXPECT_GE(num(bad, "violation"), 1.0 - front / need - 1e-12);
  EXPECT_NEAR(num(bad, "objective"), num(bad, "misfit") + penalty * num(bad, "violation"), 1e-9);
  EXPECT_GT(num(bad, "objective"), num(bad, "misfit") + penalty * (1.0 - front / need) - 1e-9);

  // The uncalibrated geometry: valid, objective = misfit.
  EXPECT_EQ(num(good, "valid"), 1.0);
  EXPECT_EQ(num(good, "violation"), 0.0);
  for (const char* w : {"front_starboard", "middle_starboard", "front_port", "middle_port", "rear_starboard",
                        "rear_port"})
    EXPECT_GE(num(good, std::string("slope12_wheel_") + w + "_N"), fraction * num(good, "slope12_mean_normal_N")) << w;
  EXPECT_DOUBLE_EQ(num(good, "objective"), num(good, "misfit"));
  // The penalty puts the old optimum behind the uncalibrated start, though its misfit is smaller.
  EXPECT_LT(num(bad, "misfit"), num(good, "misfit"));
  EXPECT_GT(num(bad, "objective"), num(good, "objective"));
}

// RunCheck::violation is 0 exactly when the run is valid and otherwise the
// sum of the documented shortfalls: (1 - min / (fraction x mean))^+ +
// (|pitch| / max - 1)^+ + 1 if not steady, continuous at the thresholds.
TEST(CalibrateRcp, RunCheckViolationIsZeroExactlyWhenValid) {
  namespace ch4 = rover::study::chapter4;
  const ch4::RunValidity v{0.10, 10.0};
  ch4::RunCheck c;
  c.steady = true;
  c.mean_normal_N = 240.0;
  c.min_normal_N = 24.0;  // exactly 10 % of the mean
  c.pitch_deg = -10.0;    // exactly at the bound
  EXPECT_TRUE(c.valid(v));
  EXPECT_EQ(c.violation(v), 0.0);
  c.min_normal_N = 6.0;  // a quarter of the threshold
  EXPECT_FALSE(c.loaded(v));
  EXPECT_DOUBLE_EQ(c.violation(v), 0.75);
  c.pitch_deg = 15.0;
  EXPECT_FALSE(c.level(v));
  EXPECT_DOUBLE_EQ(c.violation(v), 1.25);
  c.steady = false;
  EXPECT_DOUBLE_EQ(c.violation(v), 2.25);
  c.min_normal_N = 0.0;  // lifted off
  EXPECT_DOUBLE_EQ(c.violation(v), 2.5);
  // Continuity at the load threshold.
  c = ch4::RunCheck{true, 24.0 * (1.0 - 1e-9), 240.0, 0.0};
  EXPECT_FALSE(c.valid(v));
  EXPECT_NEAR(c.violation(v), 0.0, 1e-8);
  // A stall (the wheels spinning, the rover standing) is no valid run and
  // costs 1, as an unsteady one does.
  c = ch4::RunCheck{true, 240.0, 240.0, 0.0};
  EXPECT_TRUE(c.valid(v));
  c.stalled = true;
  EXPECT_FALSE(c.valid(v));
  EXPECT_DOUBLE_EQ(c.violation(v), 1.0);
}
