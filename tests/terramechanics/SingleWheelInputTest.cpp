// single_wheel under the bad input of issue 18: non-finite and absurd
// numbers, a directory as --soil or --out, soils by name. Every bad input
// must end with exit 2, one line on stderr and nothing on stdout or disk,
// before anything is computed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestTempDir.hpp"

namespace {
namespace fs = std::filesystem;

struct Run {
  int status = -1;
  std::string out, err;
  double seconds = 0;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Run run(const std::string& args, const rover::test::TestTempDir& dir) {
  const auto out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = std::string(ROVER_BIN_DIR "/single_wheel ") + args + " >" + out.string() + " 2>" + err.string();
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  const int raw = std::system(cmd.c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

const std::string kSoilB = ROVER_SOURCE_DIR "/data/soils/B.toml";
const std::string kWheel = " --radius 0.175 --width 0.15 --slip 0.2 --load 100";

long lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }
}  // namespace

TEST(SingleWheelInput, NonFiniteAndAbsurdNumbersExitTwoNamingTheFlag) {
  const rover::test::TestTempDir dir("single_wheel_ranges");
  const auto out = dir / "never.csv";
  const std::string soil = "--soil " + kSoilB + " --out " + out.string();
  const std::vector<std::pair<std::string, std::string>> cases{
      {" --radius inf --width 0.15 --slip 0.2 --load 100", "--radius: inf: must be finite"},
      {" --radius 1e308 --width 0.15 --slip 0.2 --load 100", "--radius: 1e+308 is out of range [0.01, 2] m"},
      {" --radius 0.175 --width nan --slip 0.2 --load 100", "--width: nan: must be finite"},
      {" --radius 0.175 --width 0.15 --slip 0.2 --load 1e-300", "--load: 1e-300 is out of range [0.1, 100000] N"},
      {" --radius 0.175 --width 0.15 --slip 0.2 --load 100,inf", "--load: 'inf': must be finite"},
      {" --radius 0.175 --width 0.15 --slip 0.2 --load 100 --grouser 5", "--grouser: 5 is out of range [0, 0.2] m"},
      {" --radius 0.175 --width 0.15 --slip 0.2 --load 100 --passes 100000", "--passes: 100000 is out of range"},
  };
  for (const auto& [args, expect] : cases) {
    const auto r = run(soil + args, dir);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("single_wheel: error: " + expect), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(SingleWheelInput, OutputThatCannotBeAFileExitsTwoBeforeComputing) {
  const rover::test::TestTempDir dir("single_wheel_out");
  const auto existing = dir / "a_directory";
  fs::create_directories(existing);
  const auto file = dir / "a_file";
  std::ofstream(file) << "keep\n";
  // 9 slips x 8000 loads on 3 passes take seconds (9.3 s measured on a
  // loaded 2-core machine, where 2 x 4000 took 0.7 s: too close to the
  // bound to tell computing from checking first): a failure
  // after computing shows in the time, while a check made first returns in
  // milliseconds.
  std::string loads = "1";
  for (int k = 2; k <= 8000; ++k) loads.append(",").append(std::to_string(k % 500 + 1));
  const std::string wheel =
      " --radius 0.175 --width 0.15 --slip 0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9 --passes 3 --load " + loads;
  for (const auto& [out, expect] :
       std::vector<std::pair<std::string, std::string>>{{existing.string(), existing.string() + ": is a directory"},
                                                        {(file / "x.csv").string(), file.string() + " is not a directory"},
                                                        {(dir / std::string(300, 'n')).string(), "too long"}}) {
    const auto r = run("--soil " + kSoilB + wheel + " --out " + out, dir);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("single_wheel: error: --out " ), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_LT(r.seconds, 1.0) << "failed only after computing";
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_TRUE(fs::is_empty(existing));
  EXPECT_EQ(slurp(file), "keep\n");
}

TEST(SingleWheelInput, SoilsByNameAsInTheStudiesAndADirectoryIsNotASoil) {
  const rover::test::TestTempDir dir("single_wheel_soil");
  const auto by_path = run("--soil " + kSoilB + kWheel, dir);
  ASSERT_EQ(by_path.status, 0) << by_path.err;
  const auto by_name = run("--soil B" + kWheel, dir);
  ASSERT_EQ(by_name.status, 0) << by_name.err;
  EXPECT_EQ(by_name.out, by_path.out);
  EXPECT_NE(by_name.out.find(",B\n"), std::string::npos) << by_name.out;  // the soil column

  const auto unknown = run("--soil no_such_soil" + kWheel, dir);
  EXPECT_EQ(unknown.status, 2);
  EXPECT_EQ(lines(unknown.err), 1) << unknown.err;
  EXPECT_NE(unknown.err.find("--soil no_such_soil: no shipped soil of that name"), std::string::npos) << unknown.err;

  const auto directory = run("--soil " ROVER_SOURCE_DIR "/data/soils" + kWheel, dir);
  EXPECT_EQ(directory.status, 2);
  EXPECT_EQ(lines(directory.err), 1) << directory.err;
  EXPECT_NE(directory.err.find("is a directory, not a soil file"), std::string::npos) << directory.err;
  EXPECT_TRUE(directory.out.empty());
}

// A negative k_c is admissible only while k_c/b + k_phi > 0 (Eq. 3.11) for
// the wheel width in use: single_wheel knows the width, so it checks it where
// the soil is read (file and line of k_c), before anything is written.
TEST(SingleWheelInput, NegativeKcIsCheckedAgainstTheWheelWidth) {
  const rover::test::TestTempDir dir("single_wheel_kc");
  const auto soil = dir / "negative_kc.toml";
  {
    std::ofstream f(soil);
    f << "name = \"negative k_c\"\nn = 1.0\nc = 800.0\nphi_deg = 30.0\nk_c = -30000.0\nk_phi = 400000.0\nK = 0.015\n";
  }
  const auto out = dir / "never.csv";
  // -k_c/k_phi = 0.075 m: a 0.05 m wide wheel carries no load, a 0.15 m one does.
  const auto bad = run("--soil " + soil.string() + " --radius 0.175 --width 0.05 --slip 0.2 --load 100 --out " +
                           out.string(),
                       dir);
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find(soil.string() + ":5: field 'k_c'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("b > -k_c/k_phi = 0.075 m"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out));
  const auto good = run("--soil " + soil.string() + " --radius 0.175 --width 0.15 --slip 0.2 --load 100 --out " +
                            out.string(),
                        dir);
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_TRUE(fs::exists(out));
}
