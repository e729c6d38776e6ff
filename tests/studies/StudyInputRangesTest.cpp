// Bad input a demanding user tries (issue 18), through the study executables:
// non-finite and absurd --set / config values, --threads far beyond the
// machine, --out paths that cannot be written, studies_mpi without a study.
// Each must end at once with exit 2, one line on stderr, nothing on stdout
// and nothing on disk; and every study must declare a range for every
// numeric parameter (the runner refuses to start otherwise).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "ChildProcess.hpp"
#include "rover/optimize/sweep/SweepRunner.hpp"
#include "rover/studies/StudyRunner.hpp"

using namespace rover;
using namespace rover::test;

namespace {

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

struct Outcome {
  int status = -1;
  std::string out, err;
  double seconds = 0;
};

Outcome runTool(const std::vector<std::string>& argv, const fs::path& log, const std::vector<std::string>& env = {}) {
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  o.status = run(argv, log, &o.out, &o.err, env);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

/// The predefined studies (from the index) and the examples.
std::vector<std::string> allStudies(const fs::path& log) {
  std::string out;
  run({bin("studies"), "--names"}, log, &out);
  std::vector<std::string> names{"example_quadrature", "example_sinkage"};
  std::istringstream in(out);
  for (std::string n; std::getline(in, n);)
    if (!n.empty()) names.push_back(n);
  return names;
}

}  // namespace

TEST(StudyInputRanges, EveryStudyDeclaresARangeForEveryNumericParameter) {
  const fs::path base = scratch("ranges_declared");
  const auto studies = allStudies(base / "names");
  ASSERT_GE(studies.size(), 11u);
  for (const auto& s : studies) {
    const auto r = runTool({bin(s), "--list-params"}, base / s);
    // The runner throws before listing when a numeric parameter lacks a bound.
    EXPECT_EQ(r.status, 0) << s << ": " << r.err;
    std::istringstream in(r.out);
    std::string line;
    std::getline(in, line);  // "<study>: purpose"
    std::getline(in, line);  // blank
    std::getline(in, line);  // header
    for (; std::getline(in, line);) {
      std::istringstream f(line);
      std::string name, type;
      f >> name >> type;
      if (type == "number" || type == "integer" || type == "numbers") {
        const bool lower = line.find("[>") != std::string::npos, upper = line.find(", <") != std::string::npos;
        EXPECT_TRUE(lower && upper) << s << ": " << line;
      }
    }
  }
}

TEST(StudyInputRanges, NonFiniteAndAbsurdValuesExitTwoWithOneLineAndNothingWritten) {
  const fs::path base = scratch("ranges_values");
  struct Case {
    std::string study, set, expect;
  };
  const std::vector<Case> cases{
      {"fd_vs_fn", "wheel_radius=inf", "field 'wheel_radius': 'inf': must be finite"},
      {"fd_vs_fn", "wheel_radius=1e308", "field 'wheel_radius': 1e+308 is out of range: must be >= 0.01, <= 2"},
      {"fd_vs_fn", "loads=20,1e-320", "field 'loads': 1e-320 is out of range"},
      {"fd_vs_fn", "loads=nan", "must be finite"},
      {"fd_vs_fn", "slips=-inf", "must be finite"},
      {"fd_vs_fn", "wheel_width=1e309", "is not a finite number"},  // overflows: not a double at all
      {"multipass_fig447", "duration=1e9", "field 'duration': 1e+09 is out of range: must be >= 0.1, <= 60"},
      {"multipass_fig447", "wheel_mass=0", "out of range"},
      {"alpha_sweep", "step=1e-9", "field 'step': 1e-09 is out of range"},
      {"radius_sweep", "radii=0.2,50", "field 'radii': 50 is out of range"},
      {"com_sweep", "omega=1e-300", "field 'omega': 1e-300 is out of range"},
      {"multipass_optimum", "total_loads=1e300", "out of range"},
      {"example_quadrature", "sleep_ms=infinity", "must be finite"},
  };
  for (const auto& c : cases) {
    const fs::path dir = base / "out";
    const auto r = runTool({bin(c.study), "--out", dir.string(), "--set", c.set}, base / "log");
    EXPECT_EQ(r.status, 2) << c.study << " " << c.set << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind(c.study + ": error: --set: field '", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.set << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(dir)) << c.set;
  }
  // A directory given as a soil names that fault (it read as an empty file).
  const auto soil_dir = runTool({bin("fd_vs_fn"), "--out", (base / "out").string(), "--set",
                                 "soils=A," + std::string(ROVER_SOURCE_DIR) + "/data/soils"},
                                base / "soil_dir");
  EXPECT_EQ(soil_dir.status, 2);
  EXPECT_EQ(lines(soil_dir.err), 1u) << soil_dir.err;
  EXPECT_NE(soil_dir.err.find("/data/soils: is a directory, not a .toml file"), std::string::npos) << soil_dir.err;
  EXPECT_FALSE(fs::exists(base / "out"));

  // The same from a config file: TOML inf and nan are numbers to toml++.
  const fs::path cfg = base / "inf.toml";
  std::ofstream(cfg) << "exponents = [0, 1]\nsleep_ms = inf\n";
  const auto r = runTool({bin("example_quadrature"), "--out", (base / "out").string(), "--config", cfg.string()},
                         base / "cfg");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(cfg.string() + ":2: field 'sleep_ms': inf: must be finite"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(base / "out"));
}

TEST(StudyInputRanges, HugeThreadCountsAreRefusedAndMoreThanTheProcessorsCapped) {
  const fs::path base = scratch("ranges_threads");
  const std::string quad = bin("example_quadrature");
  // 10^5 threads crashed libgomp (SIGSEGV) and left a journal behind.
  for (const char* n : {"100000", "1025", "-1", "1e9"}) {
    const auto r = runTool({bin("fd_vs_fn"), "--out", (base / "out").string(), "--threads", n}, base / "huge");
    EXPECT_EQ(r.status, 2) << n << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_FALSE(fs::exists(base / "out")) << n;
  }
  const auto refused = runTool({quad, "--out", (base / "out").string(), "--threads", "100000"}, base / "msg");
  EXPECT_NE(refused.err.find("--threads: 100000 is out of range [1, 1024]"), std::string::npos) << refused.err;

  // Within the limit but beyond this process's processors: capped, with a note.
  const int procs = opt::availableProcessors();
  const std::string many = std::to_string(std::min(1024, procs + 6));
  const auto capped = runTool({quad, "--out", (base / "capped").string(), "--threads", many}, base / "capped");
  ASSERT_EQ(capped.status, 0) << capped.err;
  EXPECT_NE(capped.err.find("note: --threads " + many + ": this process can run on " + std::to_string(procs) +
                            " processors; using " + std::to_string(procs)),
            std::string::npos)
      << capped.err;
  EXPECT_EQ(nlohmann::json::parse(readFile(base / "capped" / "meta.json"))["threads"], procs);
  // The OpenMP default is capped alike (OMP_NUM_THREADS=100000 crashed too).
  const auto env = runTool({quad, "--out", (base / "env").string(), "--quiet"}, base / "env", {"OMP_NUM_THREADS=100000"});
  EXPECT_EQ(env.status, 0) << env.err;
  EXPECT_EQ(nlohmann::json::parse(readFile(base / "env" / "meta.json"))["threads"], procs);
}

TEST(StudyInputRanges, OutputPathsThatCannotBeWrittenExitTwoBeforeAnyComputation) {
  const fs::path base = scratch("ranges_out");
  const std::string quad = bin("example_quadrature");
  const fs::path file = base / "a_file";
  std::ofstream(file) << "precious\n";
  std::vector<std::pair<fs::path, std::string>> cases{
      {file / "out", file.string() + " is not a directory"},
      {file, "exists and is not a directory"},
      {base / std::string(300, 'd') / "out", "a name of 300 characters is too long (at most 255)"},
  };
  // Unwritable: a read-only directory, except for root, which access() lets
  // through everywhere; for root a directory in sysfs, where mkdir fails.
  fs::path readonly = base / "readonly";
  fs::create_directories(readonly);
  if (::geteuid() != 0) {
    ::chmod(readonly.c_str(), 0555);
    cases.push_back({readonly / "out", "is not writable"});
  } else if (fs::is_directory("/sys/kernel")) {
    cases.push_back({fs::path("/sys/kernel") / ("rover_test_" + std::to_string(::getpid())) / "out", "cannot create"});
  }
  // A directory where the run writes a file.
  const fs::path clash = base / "clash";
  fs::create_directories(clash / "meta.json");
  cases.push_back({clash, (clash / "meta.json").string() + " is a directory where the run writes a file"});

  for (const auto& [out, expect] : cases) {
    // sleep_ms makes a run that computed anything take 5 s or more; a check
    // made first returns in milliseconds (2 s of margin for a loaded machine).
    const auto r = runTool({quad, "--out", out.string(), "--set", "sleep_ms=5000"}, base / "log");
    EXPECT_EQ(r.status, 2) << out << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_LT(r.seconds, 2.0) << "failed only after computing";
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_EQ(readFile(file), "precious\n");
  EXPECT_EQ(fs::directory_iterator(clash / "meta.json"), fs::directory_iterator()) << "nothing written into it";
  EXPECT_EQ(std::distance(fs::directory_iterator(clash), fs::directory_iterator()), 1);
  std::error_code ec;
  EXPECT_FALSE(fs::exists(base / std::string(300, 'd'), ec));
  ::chmod(readonly.c_str(), 0755);
  EXPECT_TRUE(fs::is_empty(readonly));
}

TEST(StudyInputRanges, StudiesMpiWithoutAStudyPrintsOneLine) {
  if (!study::mpiRunnerBuilt()) GTEST_SKIP() << "built without MPI";
  const fs::path base = scratch("ranges_mpi");
  const auto r = runTool({bin("studies_mpi")}, base / "none");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("studies_mpi: error: no study given"), std::string::npos) << r.err;
  const auto help = runTool({bin("studies_mpi"), "--help"}, base / "help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("fd_vs_fn"), std::string::npos) << "--help keeps the listing";
}

TEST(StudyInputRanges, ASweepOfOneLongPointStillShowsProgress) {
  // One point of 0.8 s: no point finishes for most of the run, yet progress
  // lines (elapsed time) appear every ROVER_PROGRESS_SECONDS.
  const fs::path base = scratch("ranges_progress");
  const auto r = runTool({bin("example_quadrature"), "--out", (base / "out").string(), "--threads", "1", "--set",
                          "exponents=1", "--set", "intervals=10", "--set", "sleep_ms=800"},
                         base / "log", {"ROVER_PROGRESS_SECONDS=0.1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("example_quadrature: 0/1 points (0.0%)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" elapsed)"), std::string::npos) << r.err;
}
