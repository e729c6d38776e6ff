// calibrate_rcp on a tiny budget (grid=fast, 2 evaluations): the optimizer's
// bookkeeping and the resume path. The physics of one evaluation is checked by
// its smoke case (PredefinedStudiesSmokeTest).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ChildProcess.hpp"
#include "rover/core/Csv.hpp"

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
