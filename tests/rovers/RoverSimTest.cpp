// The rover_sim tool: --describe JSON of the assembled model, --list-params,
// equation counts through the engine, bad input (exit 2, one stderr line,
// nothing written), and short soft-soil runs of every shipped 3-D rover on
// flat ground and a slope that write history.csv and summary.json with the
// required keys and finite values.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "DescriptionTestSupport.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace rover_sim_test {

using nlohmann::json;
using rover::test::lineOf;
using rover::test::replaced;
using rover::test::source;

namespace {

struct ToolRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

ToolRun roverSim(const rover::test::TestTempDir& dir, const std::string& args) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string cmd = std::string(ROVER_BIN_DIR "/rover_sim ") + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string rcp() { return source("data/rovers/rcp.toml"); }

}  // namespace

TEST(RoverSim, DescribePrintsTheAssembledModel) {
  const rover::test::TestTempDir dir("rover_sim_describe");
  const ToolRun r = roverSim(dir, "--rover " + rcp() + " --describe");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["bodies"].size(), 28u);
  ASSERT_EQ(j["joints"].size(), 28u);  // 27 revolute + the free root
  ASSERT_EQ(j["wheels"].size(), 6u);
  double mass = 0.0;
  for (const auto& b : j["bodies"]) {
    mass += b["mass_kg"].get<double>();
    ASSERT_EQ(b["com_m"].size(), 3u);
    ASSERT_EQ(b["inertia_kgm2"].size(), 3u);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)  // symmetric
        EXPECT_DOUBLE_EQ(b["inertia_kgm2"][i][k].get<double>(), b["inertia_kgm2"][k][i].get<double>());
  }
  EXPECT_NEAR(mass, 145.229, 1e-9);  // bodies + the merged 22.5 kg payload (rcp.toml header)
  int revolute = 0;
  for (const auto& jt : j["joints"]) {
    revolute += jt["type"] == "revolute";
    for (const char* k : {"name", "type", "body_a", "body_b", "point_m", "axis"}) EXPECT_TRUE(jt.contains(k)) << k;
  }
  EXPECT_EQ(revolute, 27);
  for (const auto& w : j["wheels"]) {
    EXPECT_DOUBLE_EQ(w["radius_m"].get<double>(), 0.175);
    EXPECT_DOUBLE_EQ(w["width_m"].get<double>(), 0.15);
    EXPECT_DOUBLE_EQ(w["centre_m"][1].get<double>(), 0.175);
  }
  EXPECT_DOUBLE_EQ(j["gravity_mps2"][1].get<double>(), -9.81);
  EXPECT_EQ(j["equations"], 159);  // soft soil: 27 x 5 + 24 locks

  const ToolRun rigid = roverSim(dir, "--rover " + rcp() + " --ground rigid --describe");
  ASSERT_EQ(rigid.status, 0) << rigid.err;
  EXPECT_EQ(json::parse(rigid.out)["equations"], 183);  // 27 x 5 + 24 + 6 x 4 (L960)
}

TEST(RoverSim, ListParamsPrintsOneLinePerParameter) {
  const rover::test::TestTempDir dir("rover_sim_params");
  const ToolRun r = roverSim(dir, "--rover " + rcp() + " --list-params");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string name, unit;
    double def, lo, hi;
    ASSERT_TRUE(f >> name >> unit >> def >> lo >> hi) << line;
    EXPECT_LE(lo, def);
    EXPECT_LE(def, hi);
    ++n;
  }
  // One line per [[parameters]] table of rcp.toml (counted in the file itself).
  const std::string text = slurp(rcp());
  int tables = 0;
  for (std::size_t at = text.find("\n[[parameters]]"); at != std::string::npos; at = text.find("\n[[parameters]]", at + 1))
    ++tables;
  EXPECT_GE(tables, 11);  // at least the eleven of the first calibration
  EXPECT_EQ(n, tables);
}

TEST(RoverSim, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const rover::test::TestTempDir dir("rover_sim_bad");
  // The copies live in a temporary folder: the soil by absolute path.
  const std::string text = replaced(slurp(rcp()), "soil = \"../soils/A.toml\"",
                                    "soil = \"" + source("data/soils/A.toml") + "\"");
  struct Case {
    std::string file_text, args, expect;
  };
  const std::string mass_line = "mass = 6.0                  # [kg] assumed: aluminium beam";
  const std::string motor_lock =
      "type = \"lock\"               # rheonomic lock, its multiplier the motor torque (L960)\n"
      "joint = \"wheel_front_starboard\"\nomega = 0.4                 # [rad/s] thesis L976, L1236\n";
  const std::string motor_velocity = "type = \"velocity\"\njoint = \"wheel_front_starboard\"\nomega_ref = 0.4\n";
  const std::vector<Case> cases = {
      {replaced(text, mass_line, mass_line + "\ncolour = 1"), "", ":" + std::to_string(lineOf(text, mass_line) + 1)},
      {replaced(text, "child = \"bogie_port\"", "child = \"no_such_body\""), "", "no_such_body"},
      {text, "--set no_such_param=1", "no_such_param"},
      {text, "--terrain hill:3", "--terrain"},
      {text, "--ground mud", "--ground"},
      {text, "--soil no_such_soil", "--soil"},
      // A velocity motor (Eq. 4.4) with a zero gain: file, line and field (the
      // motor's type, joint and omega_ref lines, then k on the fourth; the
      // appended lines end in a newline, as the calibrated rcp.toml puts the
      // next [[locks]] table right after the motor).
      {replaced(text, motor_lock, motor_velocity + "k = 0.0\n"), "",
       ":" + std::to_string(lineOf(text, motor_lock) + 3) + ": field 'motors.motor_front_starboard.k'"},
      {replaced(text, motor_lock, motor_velocity + "k = 1000.0\nT_lim = -1.0\n"), "",
       ":" + std::to_string(lineOf(text, motor_lock) + 4) + ": field 'motors.motor_front_starboard.T_lim'"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(cases[k].args + " case " + std::to_string(k));
    const auto file = rover::test::writeFile(dir, "r" + std::to_string(k) + ".toml", cases[k].file_text);
    const auto out = dir.path() / ("out" + std::to_string(k));
    const ToolRun r = roverSim(dir, "--rover " + file.string() + " --duration 0.1 --out " + out.string() + " " + cases[k].args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(cases[k].expect), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

// Every shipped 3-D rover runs on flat soft soil and on a 10 degree slope.
TEST(RoverSim, ShortSoftSoilRunsWriteHistoryAndSummary) {
  const rover::test::TestTempDir dir("rover_sim_run");
  for (const char* rover : {"rcp", "juno3d", "mer_class"})
    for (const char* terrain : {"flat", "slope:10"}) {
      SCOPED_TRACE(std::string(rover) + " " + terrain);
      const auto out = dir.path() / (std::string(rover) + terrain);
      const ToolRun r = roverSim(dir, "--rover " + source(std::string("data/rovers/") + rover + ".toml") +
                                      " --soil A --terrain " + terrain + " --duration 0.5 --window 0.1 --out " +
                                      out.string());
      ASSERT_EQ(r.status, 0) << r.err;
      const json s = json::parse(slurp(out / "summary.json"));
      for (const char* k : {"wheels", "nfd_sample_N", "nfd_population_N", "slip", "drawbar_pull_N", "steady_state",
                            "equations", "realtime_factor"})
        EXPECT_TRUE(s.contains(k)) << k;
      for (const auto& w : s["wheels"])
        for (const char* k : {"normal_force_N", "slip", "sinkage_m", "drawbar_pull_N", "motor_torque_Nm"}) {
          ASSERT_TRUE(w[k].is_number()) << k;
          EXPECT_TRUE(std::isfinite(w[k].get<double>())) << k;
        }
      for (const char* k : {"from_s", "to_s", "criterion"}) EXPECT_TRUE(s["steady_state"].contains(k)) << k;
      EXPECT_GT(s["realtime_factor"].get<double>(), 0.0);
      // The wheels carry the rover: the mean normal forces sum to about its
      // weight times cos(slope) once it has sunk in.
      double sum = 0.0;
      for (const auto& w : s["wheels"]) sum += w["normal_force_N"].get<double>();
      EXPECT_GT(sum, 0.0);
      const std::string h = slurp(out / "history.csv");
      const std::string head = h.substr(0, h.find('\n'));
      for (const char* k : {"time_s", "normal_N", "traction_N", "resistance_N", "resisting_torque_Nm", ".slip",
                            "sinkage_m", ".pass", "motor_torque_Nm", "body_x_m", "nfd_N"})
        EXPECT_NE(head.find(k), std::string::npos) << k;
      EXPECT_GT(std::count(h.begin(), h.end(), '\n'), 40);
      EXPECT_EQ(h.find("nan"), std::string::npos);
    }
}

}  // namespace rover_sim_test
