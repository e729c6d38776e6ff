// The executables identify_soil and make_synthetic_experiments, run as a user
// would (they must be built: cmake --build <dir> --target identify_soil
// make_synthetic_experiments single_wheel).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "rover/core/AtomicFile.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kSrc = ROVER_SOURCE_DIR;
const std::string kBin = ROVER_BIN_DIR;
const std::string kDataSet = kSrc + "/data/experiments/synthetic_tableA1_rcp.csv";

struct ToolRun {
  int status = -1;
  std::string err;
  std::string out;
};

ToolRun run(const std::string& program, const std::string& args, const fs::path& work) {
  const fs::path exe = fs::path(kBin) / program;
  if (!fs::exists(exe)) {
    ADD_FAILURE() << exe << " is not built";
    return {};
  }
  const std::string cmd = "cd '" + kSrc + "' && '" + exe.string() + "' " + args + " > '" + (work / "stdout").string() +
                          "' 2> '" + (work / "stderr").string() + "'";
  const int raw = std::system(cmd.c_str());
  ToolRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = rover::readTextFile(work / "stderr");
  r.out = rover::readTextFile(work / "stdout");
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("identify_tool_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
}  // namespace

// On the SYNTHETIC Table A.1 data set, starting from soil B: exit 0, fit.json
// shaped as the issue asks, the true Table A.1 values inside the intervals,
// and a soil.toml that loadSoil and single_wheel accept.
TEST(IdentifySoilTool, FitsTheSyntheticDataSet) {
  const fs::path work = scratch("fit");
  const fs::path out = work / "out";
  const ToolRun r = run("identify_soil", "--csv '" + kDataSet + "' --prior data/soils/B.toml --fit k_phi,K --starts 3 --out '" +
                                         out.string() + "' --quiet",
                    work);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty());  // --quiet

  const auto fit = nlohmann::json::parse(rover::readTextFile(out / "fit.json"));
  for (const char* key : {"parameters", "rmse_N", "r2", "iterations", "termination", "confounded"})
    EXPECT_TRUE(fit.contains(key)) << key;
  EXPECT_EQ(fit["termination"], "CONVERGENCE");
  EXPECT_TRUE(fit["confounded"].is_array() && fit["confounded"].empty());
  EXPECT_GT(fit["r2"].get<double>(), 0.95);
  EXPECT_EQ(fit["parameters"].size(), 2u);
  const double truth[] = {2.0e6, 0.015};  // Table A.1, the soil the data were generated from
  int k = 0;
  for (const char* name : {"k_phi", "K"}) {
    const auto& p = fit["parameters"][name];
    ASSERT_TRUE(p["estimate"].is_number()) << name;
    ASSERT_TRUE(p["std_error"].is_number()) << name;
    ASSERT_EQ(p["ci95"].size(), 2u) << name;
    EXPECT_LE(p["ci95"][0].get<double>(), truth[k]) << name;
    EXPECT_GE(p["ci95"][1].get<double>(), truth[k]) << name;
    ++k;
  }

  // The covariance matrix in SI, named rows: its diagonal is std_error^2, it
  // is symmetric, and its correlation is a correlation (|rho| < 1).
  const auto& cm = fit["covariance_matrix"];
  ASSERT_TRUE(cm.is_object());
  ASSERT_EQ(cm["parameter_names"], nlohmann::json::array({"k_phi", "K"}));
  ASSERT_EQ(cm["units"], nlohmann::json::array({"N/m^(n+2)", "m"}));
  ASSERT_EQ(cm["matrix"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(cm["matrix"][i].size(), 2u);
    const double se = fit["parameters"][cm["parameter_names"][i].get<std::string>()]["std_error"].get<double>();
    EXPECT_NEAR(cm["matrix"][i][i].get<double>(), se * se, 1e-12 * se * se);
  }
  const double c01 = cm["matrix"][0][1].get<double>();
  EXPECT_EQ(c01, cm["matrix"][1][0].get<double>());
  EXPECT_LT(std::abs(c01), std::sqrt(cm["matrix"][0][0].get<double>() * cm["matrix"][1][1].get<double>()));

  const rover::terra::Soil soil = rover::terra::loadSoil(out / "soil.toml");
  EXPECT_EQ(soil.k_phi, fit["parameters"]["k_phi"]["estimate"].get<double>());
  EXPECT_EQ(soil.K, fit["parameters"]["K"]["estimate"].get<double>());
  const auto prior = rover::terra::loadSoil(kSrc + "/data/soils/B.toml");
  EXPECT_EQ(soil.c, prior.c);  // fixed from the prior
  EXPECT_EQ(soil.phi, prior.phi);
  EXPECT_TRUE(fs::exists(out / "residuals.csv"));
  EXPECT_TRUE(fs::exists(out / "dbp_slip.gp"));

  const ToolRun sw = run("single_wheel", "--soil '" + (out / "soil.toml").string() +
                                         "' --radius 0.175 --width 0.15 --slip 0.2,0.5 --load 200",
                     work);
  EXPECT_EQ(sw.status, 0) << sw.err;
  fs::remove_all(work);
}

// k_c and k_phi freed with the data set's single wheel width: the tool says
// they are confounded and prints no interval for them (null in fit.json).
TEST(IdentifySoilTool, ReportsConfoundedParameters) {
  const fs::path work = scratch("confounded");
  const fs::path out = work / "out";
  const ToolRun r = run("identify_soil", "--csv '" + kDataSet + "' --prior data/soils/B.toml --fit k_c,k_phi,K --out '" +
                                             out.string() + "'",
                        work);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("confounded: k_c k_phi"), std::string::npos) << r.out;
  const auto fit = nlohmann::json::parse(rover::readTextFile(out / "fit.json"));
  EXPECT_EQ(fit["confounded"], nlohmann::json::array({"k_c", "k_phi"}));
  for (const char* name : {"k_c", "k_phi"}) {
    EXPECT_TRUE(fit["parameters"][name]["std_error"].is_null()) << name;
    EXPECT_TRUE(fit["parameters"][name]["ci95"].is_null()) << name;
  }
  EXPECT_TRUE(fit["parameters"]["K"]["ci95"].is_array());
  EXPECT_NE(rover::readTextFile(out / "soil.toml").find("confounded"), std::string::npos);
  fs::remove_all(work);
}

// Bad CSVs: exit 2, one line naming file, line and column, nothing written.
TEST(IdentifySoilTool, BadCsvFailsCleanlyWithTheLocation) {
  const fs::path work = scratch("bad");
  struct Case {
    std::string text, expect;
  };
  const std::string head = "slip,drawbar_pull_N,normal_load_N\n";
  const Case cases[] = {
      {"# missing a column\nslip,normal_load_N\n0.1,100\n", ":2: field 'drawbar_pull_N': missing column"},
      {head + "0.1,5,150\n0.2,x,150\n", ":3: field 'drawbar_pull_N': not a finite number"},
      {head + "0.1,5,150\n0.2,5,150\n1.2,5,150\n", ":4: field 'slip': slip 1.2 is outside [-1, 1]"},
      {head + "0.1,5,-150\n", ":2: field 'normal_load_N': load -150 N is not positive"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path csv = work / ("bad" + std::to_string(k++) + ".csv");
    std::ofstream(csv) << c.text;
    const fs::path out = work / "out";
    const ToolRun r = run("identify_soil", "--csv '" + csv.string() + "' --prior data/soils/B.toml --radius 0.175 "
                                       "--width 0.15 --out '" + out.string() + "'",
                      work);
    EXPECT_EQ(r.status, 2) << c.text;
    EXPECT_NE(r.err.find(csv.string() + c.expect), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output written for a bad CSV";
  }
  fs::remove_all(work);
}

TEST(IdentifySoilTool, BadFlagsExitTwo) {
  const fs::path work = scratch("flags");
  const fs::path out = work / "out";
  const std::string base = "--csv '" + kDataSet + "' --prior data/soils/B.toml --out '" + out.string() + "' ";
  for (const std::string extra : {"--fit k_phi,foo", "--loss huber", "--loss cauchy:-2", "--starts 0",
                                  "--bound K:0:1", "--prior data/soils/missing.toml"}) {
    const ToolRun r = run("identify_soil", base + extra, work);
    EXPECT_EQ(r.status, 2) << extra << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << extra;
  }
  // No geometry anywhere: the CSV lacks the columns and no --radius is given.
  const fs::path csv = work / "nogeom.csv";
  std::ofstream(csv) << "slip,drawbar_pull_N,normal_load_N\n0.1,5,150\n0.3,20,150\n0.5,30,150\n";
  const ToolRun r = run("identify_soil", "--csv '" + csv.string() + "' --prior data/soils/B.toml --out '" + out.string() + "'",
                    work);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("field 'wheel_radius_m'"), std::string::npos) << r.err;
  fs::remove_all(work);
}

// Issue 18: each bad value says what is wrong with it, in one line, exit 2,
// nothing written (no std::bad_alloc for a huge --starts).
TEST(IdentifySoilTool, OutOfRangeFlagsAndSoilValuesNameTheProblem) {
  const fs::path work = scratch("ranges");
  const fs::path out = work / "out";
  const std::string base = "--csv '" + kDataSet + "' --out '" + out.string() + "' ";
  auto soil = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = rover::readTextFile(kSrc + "/data/soils/B.toml");
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    const fs::path p = work / name;
    std::ofstream(p) << text;
    return p.string();
  };
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--prior data/soils/B.toml --starts 1000000000", "--starts: must be in [1, 10000], got 1000000000"},
      {"--prior data/soils/B.toml --sinkage-weight nan", "--sinkage-weight: must be finite"},
      {"--prior data/soils/B.toml --sinkage-weight inf", "--sinkage-weight: must be finite"},
      {"--prior data/soils/B.toml --sinkage-weight -1", "--sinkage-weight: must be non-negative"},
      {"--prior '" + soil("nan.toml", "k_phi = 820000.0", "k_phi = nan") + "'", "field 'k_phi': frictional modulus must be finite"},
      {"--prior '" + soil("inf.toml", "k_phi = 820000.0", "k_phi = inf") + "'", "field 'k_phi': frictional modulus must be finite"},
      {"--prior '" + soil("huge.toml", "k_phi = 820000.0", "k_phi = 1e308") + "'", "field 'k_phi': frictional modulus must be in [0, 1e+12]"},
      // Negative k_c: the data set's wheel (b = 0.15 m) needs k_c > -k_phi b = -123000.
      {"--prior '" + soil("negkc.toml", "k_c = 1400.0", "k_c = -200000.0") + "'", ":8: field 'k_c': k_c/b + k_phi"},
  };
  for (const auto& c : cases) {
    const ToolRun r = run("identify_soil", base + c.args, work);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // A negative k_c that keeps k_c/b + k_phi > 0 at b = 0.15 m is accepted.
  const ToolRun ok = run("identify_soil", base + "--prior '" + soil("negkc_ok.toml", "k_c = 1400.0", "k_c = -50000.0") +
                                              "' --starts 1 --quiet",
                         work);
  EXPECT_EQ(ok.status, 0) << ok.err;
  fs::remove_all(work);
}

// Drawbar pull alone (--sinkage-weight 0) with c freed as well: c is poorly
// determined and its linearized interval runs below c's lower bound 0. It is
// reported truncated at the bound and flagged, in fit.json and on stdout;
// the well-determined K keeps its symmetric interval.
TEST(IdentifySoilTool, IntervalsAreTruncatedAtTheBoundsAndFlagged) {
  const fs::path work = scratch("truncated");
  const fs::path out = work / "out";
  const ToolRun r = run("identify_soil", "--csv '" + kDataSet + "' --prior data/soils/B.toml --fit c,k_phi,K "
                                         "--sinkage-weight 0 --starts 1 --out '" + out.string() + "'",
                        work);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto fit = nlohmann::json::parse(rover::readTextFile(out / "fit.json"));
  const auto& c = fit["parameters"]["c"];
  ASSERT_TRUE(c["ci95"].is_array()) << c;
  const double lower_bound = c["bounds"][0].get<double>();
  EXPECT_TRUE(c["ci95_truncated"].get<bool>()) << c;
  EXPECT_LT(c["ci95_linearized"][0].get<double>(), lower_bound) << c;
  EXPECT_DOUBLE_EQ(c["ci95"][0].get<double>(), lower_bound);
  EXPECT_DOUBLE_EQ(c["ci95"][1].get<double>(), c["ci95_linearized"][1].get<double>());
  const auto& K = fit["parameters"]["K"];
  EXPECT_FALSE(K["ci95_truncated"].get<bool>());
  EXPECT_EQ(K["ci95"], K["ci95_linearized"]);
  EXPECT_NE(r.out.find("TRUNCATED"), std::string::npos) << r.out;
  EXPECT_NE(rover::readTextFile(out / "soil.toml").find("truncated"), std::string::npos);
  fs::remove_all(work);
}

// The data set in data/experiments/ is reproduced byte for byte by the command
// recorded in its header (apart from that line, which names the output file).
TEST(IdentifySoilTool, DataSetIsReproducibleFromItsHeader) {
  const std::string text = rover::readTextFile(kDataSet);
  EXPECT_NE(text.find("SYNTHETIC"), std::string::npos);
  const std::string tag = "# command: make_synthetic_experiments ";
  const auto at = text.find(tag);
  ASSERT_NE(at, std::string::npos);
  std::string args = text.substr(at + tag.size(), text.find('\n', at) - at - tag.size());
  const auto out_flag = args.find("--out ");
  ASSERT_NE(out_flag, std::string::npos);
  args = args.substr(0, out_flag);
  const fs::path work = scratch("regen");
  const fs::path regen = work / "regen.csv";
  const ToolRun r = run("make_synthetic_experiments", args + "--out '" + regen.string() + "'", work);
  ASSERT_EQ(r.status, 0) << r.err;
  auto dropCommand = [&](const std::string& s) {
    std::istringstream in(s);
    std::string all, line;
    while (std::getline(in, line))
      if (line.rfind("# command:", 0) != 0) all += line + "\n";
    return all;
  };
  EXPECT_EQ(dropCommand(rover::readTextFile(regen)), dropCommand(text));
  // 15 points, as in Appendix A.
  int rows = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 16);  // header + 15
  fs::remove_all(work);
}

// sample_soils on identify_soil's output: exit 0, N soil files every tool
// reads, values inside the fit's bounds and equal to samples.csv, the same
// seed gives byte-identical files; a fit.json without the covariance matrix
// is bad input (exit 2, one line, nothing written).
TEST(IdentifySoilTool, SampleSoilsWritesReproducibleSoilFiles) {
  const fs::path work = scratch("sample_soils");
  const fs::path fit = work / "fit";
  ASSERT_EQ(run("identify_soil", "--csv '" + kDataSet + "' --prior data/soils/B.toml --fit k_phi,K --quiet --out '" +
                                     fit.string() + "'", work).status, 0);
  for (const char* d : {"a", "b"}) {
    const ToolRun r = run("sample_soils", "--fit '" + fit.string() + "' --samples 5 --seed 9 --quiet --out '" +
                                              (work / d).string() + "'", work);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const auto j = nlohmann::json::parse(rover::readTextFile(fit / "fit.json"));
  for (int k = 0; k < 5; ++k) {
    const std::string name = "sample_000" + std::to_string(k) + ".toml";
    EXPECT_EQ(rover::readTextFile(work / "a" / name), rover::readTextFile(work / "b" / name)) << name;
    const rover::terra::Soil s = rover::terra::loadSoil(work / "a" / name);
    const auto& kb = j["parameters"]["k_phi"]["bounds"];
    EXPECT_GE(s.k_phi, kb[0].get<double>());
    EXPECT_LE(s.k_phi, kb[1].get<double>());
    EXPECT_NE(s.k_phi, j["parameters"]["k_phi"]["estimate"].get<double>());
    // Within 5 standard errors of the estimate (N = 5 points of a Latin hypercube: at most ~1.3 sd out).
    EXPECT_NEAR(s.K, j["parameters"]["K"]["estimate"].get<double>(), 5 * j["parameters"]["K"]["std_error"].get<double>());
  }
  EXPECT_EQ(rover::readTextFile(work / "a" / "samples.csv"), rover::readTextFile(work / "b" / "samples.csv"));
  // An old fit.json (no matrix): exit 2, one line naming the field, no output directory.
  fs::create_directories(work / "old");
  fs::copy_file(fit / "soil.toml", work / "old" / "soil.toml");
  rover::writeFileAtomic(work / "old" / "fit.json", R"({"confounded": [], "covariance_matrix": null})");
  const ToolRun bad = run("sample_soils", "--fit '" + (work / "old").string() + "' --out '" + (work / "c").string() + "'", work);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("covariance_matrix"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(fs::exists(work / "c"));
  fs::remove_all(work);
}
