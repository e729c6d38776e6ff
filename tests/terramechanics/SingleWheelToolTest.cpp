// The single_wheel executable: its output contract (columns scripts rely on),
// exit statuses, and that nothing is written on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestTempDir.hpp"
#include "rover/core/Csv.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace single_wheel_tool_test {

namespace {
struct Run {
  int status = -1;
  std::string out, err;
};
Run run(const std::string& args, const rover::test::TestTempDir& dir) {
  const auto out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = std::string(ROVER_BIN_DIR "/single_wheel ") + args + " >" + out.string() + " 2>" + err.string();
  Run r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}
const std::string kSoilB = ROVER_SOURCE_DIR "/data/soils/B.toml";
}  // namespace

TEST(SingleWheelTool, ColumnsAndRows) {
  const rover::test::TestTempDir dir("single_wheel");
  const auto r = run("--soil " + kSoilB + " --radius 0.175 --width 0.15 --slip 0.2,0.5 --load 100,300 --passes 2", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto t = rover::CsvTable::parse(r.out, "stdout");
  const std::vector<std::string> first = {"pass", "slip", "load_N", "sinkage_m", "theta1_rad", "drawbar_pull_N",
                                          "traction_N", "resistance_N", "resisting_torque_Nm"};
  ASSERT_GE(t.columns().size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(t.columns()[i], first[i]);
  EXPECT_EQ(t.rows().size(), 8u);  // 2 passes x 2 slips x 2 loads
  // drawbar pull = traction - resistance in every row
  for (const auto& row : t.rows())
    EXPECT_NEAR(t.number(row, 5), t.number(row, 6) - t.number(row, 7), 1e-9);
}

TEST(SingleWheelTool, OverloadIsARowErrorWithStatusOne) {
  const rover::test::TestTempDir dir("single_wheel");
  const auto r = run("--soil " + kSoilB + " --radius 0.175 --width 0.15 --slip 0.5 --load 100,1e4", dir);  // 1e4 N: beyond the capacity (2.2 kN), within --load's range
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot carry"), std::string::npos) << r.err;
  const auto t = rover::CsvTable::parse(r.out, "stdout");
  EXPECT_EQ(t.rows().size(), 1u);  // the 100 N row is still written
}

TEST(SingleWheelTool, BadInputExitsTwoAndWritesNothing) {
  const rover::test::TestTempDir dir("single_wheel");
  const auto out = dir / "never.csv";
  const std::string base = " --radius 0.175 --width 0.15 --slip 0.5 --load 100 --out " + out.string();
  for (const std::string& args :
       {"--soil " + kSoilB + " --radius 0.175 --width 0.15 --slip 0.5 --load 100 --bogus 1 --out " + out.string(),
        "--soil /nonexistent.toml" + base, "--soil " + kSoilB + " --radius 0.175 --width 0.15 --slip x --load 100",
        "--soil " + kSoilB + " --radius 0.175 --width 0.15 --slip 1.5 --load 100",
        "--soil " + kSoilB + " --radius 0.175 --width 0.15 --slip 0.5 --load -3",
        "--soil " + kSoilB + base + " --model wrong"}) {
    const auto r = run(args, dir);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one-line error: " << r.err;
  }
}

TEST(SingleWheelTool, BadSoilFileNamesFileLineAndField) {
  const rover::test::TestTempDir dir("single_wheel");
  const auto soil = dir / "bad_soil.toml";
  std::ofstream(soil) << "name = \"x\"\nn = 1.0\nc = 1.0\nphi_deg = 30.0\nk_c = 1.0\nk_phi = -5.0\nK = 0.01\n";
  const auto r = run("--soil " + soil.string() + " --radius 0.175 --width 0.15 --slip 0.5 --load 100", dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(soil.string() + ":6: field 'k_phi'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

}  // namespace single_wheel_tool_test
