// The study executables end to end (run as child processes): thread count,
// shards + merge and MPI give identical results; a SIGKILLed run resumes to
// the same results; failed points are recorded; bad input exits 2 and writes
// nothing; --list-params, the index, progress and the missing-gnuplot path.
// The study is example_quadrature (studies/examples), whose outputs have
// closed forms: I(p) = 1/(p+1), midpoint error -1/(12 n^2) for p = 2.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "ChildProcess.hpp"
#include "rover/core/Csv.hpp"
#include "rover/studies/StudyRunner.hpp"

using namespace rover;
using namespace rover::test;

namespace {

const std::string kQuadrature = bin("example_quadrature");

nlohmann::json meta(const fs::path& dir, const std::string& name = "meta.json") {
  return nlohmann::json::parse(readFile(dir / name));
}

std::size_t lineCount(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

std::string findProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string dir; std::getline(ss, dir, ':');)
    if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0) return dir + "/" + name;
  return {};
}

/// Runs example_quadrature with `args` into `dir`; returns the exit status.
int quadrature(const fs::path& dir, std::vector<std::string> args, std::string* err = nullptr) {
  std::vector<std::string> argv{kQuadrature, "--out", dir.string(), "--quiet"};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, dir.string() + ".log", nullptr, err);
}

/// Removes the scratch directories when the test program ends.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratchRoot(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

}  // namespace

TEST(StudyExecutable, OneAndTwoThreadsGiveIdenticalResults) {
  const fs::path base = scratch("threads");
  const std::vector<std::string> set{"--set", "exponents=0,0.5,1,2,3,4.5", "--set", "intervals=10,100,1000,10000"};
  auto a1 = set, a2 = set;
  a1.insert(a1.end(), {"--threads", "1"});
  a2.insert(a2.end(), {"--threads", "2"});
  ASSERT_EQ(quadrature(base / "t1", a1), 0);
  ASSERT_EQ(quadrature(base / "t2", a2), 0);
  const std::string r1 = readFile(base / "t1" / "results.csv"), r2 = readFile(base / "t2" / "results.csv");
  EXPECT_EQ(lineCount(r1), 1u + 24u);
  EXPECT_EQ(withoutTiming(r1), withoutTiming(r2));
  EXPECT_EQ(meta(base / "t1")["threads"], 1);
  EXPECT_EQ(meta(base / "t2")["threads"], 2);
}

TEST(StudyExecutable, ThreeShardsMergedEqualTheSingleRun) {
  const fs::path base = scratch("shards");
  const std::vector<std::string> set{"--set", "exponents=-1.5,0,0.5,1,2,3", "--set", "intervals=10,100,1000"};
  auto whole = set;
  whole.insert(whole.end(), {"--threads", "2"});
  ASSERT_EQ(quadrature(base / "whole", whole), 1);  // p = -1.5 fails, in every split alike
  const fs::path dir = base / "sharded";
  for (int k = 0; k < 3; ++k) {
    auto a = set;
    a.insert(a.end(), {"--shard", std::to_string(k) + "/3", "--threads", "1"});
    // Ids 0, 1, 2 (p = -1.5) fail: one in each shard.
    EXPECT_EQ(quadrature(dir, a), 1);
    EXPECT_TRUE(fs::exists(dir / ("shard-" + std::to_string(k) + "-of-3.csv")));
    if (k == 1) {
      // Two of three shards: the merge names the missing one and writes nothing.
      std::string err;
      EXPECT_EQ(quadrature(dir, {"--merge"}, &err), 2);
      EXPECT_NE(err.find("shard 2/3 is missing"), std::string::npos) << err;
      EXPECT_FALSE(fs::exists(dir / "results.csv"));
    }
  }
  EXPECT_FALSE(fs::exists(dir / "results.csv"));  // shards write only their own files
  EXPECT_EQ(quadrature(dir, {"--merge"}), 1);     // the failed points are in the merged file too
  EXPECT_EQ(withoutTiming(readFile(dir / "results.csv")), withoutTiming(readFile(base / "whole" / "results.csv")));
  const auto m = meta(dir);
  EXPECT_EQ(m["merged_from"].size(), 3u);
  EXPECT_EQ(m["failed_points"], meta(base / "whole")["failed_points"]);
  EXPECT_EQ(m["fingerprint"], meta(base / "whole")["fingerprint"]);
  EXPECT_TRUE(fs::exists(dir / "midpoint_error.gp"));  // the merge draws the study's plots
}

TEST(StudyExecutable, MpiRunEqualsTheSingleProcessRun) {
  if (!study::mpiRunnerBuilt()) GTEST_SKIP() << "built without MPI (ROVER_HAVE_MPI=OFF)";
  const std::string mpirun = findProgram("mpirun");
  ASSERT_FALSE(mpirun.empty()) << "MPI was built but mpirun is not on PATH";
  const fs::path base = scratch("mpi");
  const std::vector<std::string> set{"--set", "exponents=-1.5,0,0.5,1,2,3,4", "--set", "intervals=10,100,1000"};
  auto single = set;
  single.insert(single.end(), {"--threads", "1"});
  ASSERT_EQ(quadrature(base / "single", single), 1);
  std::vector<std::string> argv{
      mpirun,  "--allow-run-as-root",   "--oversubscribe", "-np",       "2", bin("studies_mpi"), "example_quadrature",
      "--out", (base / "mpi").string(), "--quiet",         "--threads", "1"};
  argv.insert(argv.end(), set.begin(), set.end());
  std::string err;
  EXPECT_EQ(run(argv, base / "mpirun", nullptr, &err, {"OMPI_MCA_rmaps_base_oversubscribe=1"}), 1) << err;
  EXPECT_EQ(withoutTiming(readFile(base / "mpi" / "results.csv")),
            withoutTiming(readFile(base / "single" / "results.csv")));
  EXPECT_EQ(meta(base / "mpi")["mpi_ranks"], 2);
  // Both ranks evaluated points (each journal has rows beyond its two-line preamble).
  EXPECT_GT(completeLines(base / "mpi" / "results.journal.csv"), 2u);
  EXPECT_GT(completeLines(base / "mpi" / "results.journal.rank1.csv"), 2u);
}

TEST(StudyExecutable, SigkilledRunResumesToTheUninterruptedResults) {
  const fs::path base = scratch("kill");
  const std::vector<std::string> set{"--set", "exponents=0,0.25,0.5,0.75,1,1.25,1.5,1.75,2,2.25,2.5,2.75,3,3.5,4,5",
                                     "--set", "intervals=10,100,1000"};
  const std::size_t total = 16 * 3;
  auto ref = set;
  ref.insert(ref.end(), {"--threads", "1"});
  ASSERT_EQ(quadrature(base / "ref", ref), 0);

  const fs::path dir = base / "killed";
  std::vector<std::string> argv{kQuadrature, "--out", dir.string(), "--quiet",
                                "--threads", "2",     "--set",      "sleep_ms=20"};
  argv.insert(argv.end(), set.begin(), set.end());
  {
    Child child(argv, base / "killed_run");
    const auto journal = dir / "results.journal.csv";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (completeLines(journal) < 2 + 10 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    child.kill(SIGKILL);
    EXPECT_EQ(child.wait(), 128 + SIGKILL);
  }
  EXPECT_FALSE(fs::exists(dir / "results.csv"));
  const std::string journal = readFile(dir / "results.journal.csv");
  const std::size_t rows = lineCount(journal) - 2;
  ASSERT_GE(rows, 10u);
  ASSERT_LT(rows, total) << "the run finished before the kill";
  // Every complete line is a whole row (the kill never leaves a corrupt one).
  const auto table = CsvTable::parse(journal.substr(0, journal.rfind('\n') + 1), "journal");
  for (const auto& row : table.rows()) EXPECT_TRUE(row.fields[table.column("status")] == "ok");

  auto resume = argv;
  resume.push_back("--resume");
  ASSERT_EQ(run(resume, base / "resumed_run"), 0);
  const auto m = meta(dir);
  EXPECT_EQ(m["resumed_points"], rows);
  EXPECT_EQ(m["evaluated_points"], total - rows);
  EXPECT_EQ(withoutTiming(readFile(dir / "results.csv")), withoutTiming(readFile(base / "ref" / "results.csv")));
}

TEST(StudyExecutable, ThrowingPointsAreRecordedAndTheOthersFinish) {
  const fs::path dir = scratch("throwing") / "out";
  std::string err;
  Child c({kQuadrature, "--out", dir.string(), "--set", "exponents=-1.5,-1,0,2", "--set", "intervals=10,100"},
          dir.string() + ".log");
  EXPECT_EQ(c.wait(), 1);  // some points failed
  EXPECT_NE(c.err().find("4 failed"), std::string::npos) << c.err();
  const auto t = CsvTable::read(dir / "results.csv");
  ASSERT_EQ(t.rows().size(), 8u);
  for (const auto& row : t.rows()) {
    const double p = t.number(row, t.column("p")), n = t.number(row, t.column("n"));
    if (p <= -1) {
      EXPECT_EQ(row.fields[t.column("status")], "failed");
      EXPECT_EQ(row.fields[t.column("error")],
                "x^p is not integrable on (0, 1] for p <= -1 (p = " + formatNumber(p) + ")");
      EXPECT_EQ(row.fields[t.column("midpoint")], "");
      continue;
    }
    EXPECT_EQ(row.fields[t.column("status")], "ok");
    EXPECT_EQ(t.number(row, t.column("exact")), 1.0 / (p + 1.0));
    if (p == 2) {
      EXPECT_NEAR(t.number(row, t.column("midpoint_error")), -1.0 / (12.0 * n * n), 1e-15);
    }
    if (p == 0) {
      EXPECT_NEAR(t.number(row, t.column("midpoint_error")), 0.0, 1e-15);
    }
    // Monte Carlo with 1000 draws: standard deviation of U^2 is 0.298, of the mean 0.0094.
    EXPECT_LT(std::abs(t.number(row, t.column("monte_carlo_error"))), 5 * 0.0094);
  }
  EXPECT_EQ(meta(dir)["failed_points"], 4);
}

TEST(StudyExecutable, MalformedSetExitsTwoWithOneLineAndWritesNothing) {
  const fs::path base = scratch("bad_set");
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--set", "exponents=0,x"},
                                              {"--set", "exponent=1"},
                                              {"--set", "samples"},
                                              {"--set", "samples=0"},
                                              {"--set", "intervals=10.5"},
                                              {"--threads", "0"},
                                              {"--shard", "3/3"},
                                              {"--bogus"}}) {
    const fs::path dir = base / "out";
    std::string err;
    std::vector<std::string> argv{kQuadrature, "--out", dir.string()};
    argv.insert(argv.end(), bad.begin(), bad.end());
    EXPECT_EQ(run(argv, base / "log", nullptr, &err), 2) << bad.back();
    EXPECT_EQ(lineCount(err), 1u) << err;
    EXPECT_EQ(err.rfind("example_quadrature: error: ", 0), 0u) << err;
    EXPECT_FALSE(fs::exists(dir)) << bad.back();
  }
}

TEST(StudyExecutable, BadConfigFileExitsTwoNamingFileAndLineAndWritesNothing) {
  const fs::path base = scratch("bad_config");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"exponents = [0, 1]\nsample = 10\n", ":2: field 'sample': unknown parameter"},
      {"samples = \"many\"\n", ":1: field 'samples': 'many' is not an integer"},
      {"\n\nexponents = [0, 1\n", ":3: "},
      {"intervals = [0]\n", ":1: field 'intervals': 0 is out of range"}};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const fs::path cfg = base / (std::string("c") + std::to_string(k) + ".toml");
    std::ofstream(cfg) << cases[k].first;
    const fs::path dir = base / "out";
    std::string err;
    EXPECT_EQ(run({kQuadrature, "--out", dir.string(), "--config", cfg.string()}, base / "log", nullptr, &err), 2);
    EXPECT_EQ(lineCount(err), 1u) << err;
    EXPECT_NE(err.find(cfg.string() + cases[k].second), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir));
  }
}

TEST(StudyExecutable, BadInputLeavesEarlierResultsUntouched) {
  const fs::path dir = scratch("keep") / "out";
  ASSERT_EQ(quadrature(dir, {}), 0);
  const std::string before = readFile(dir / "results.csv"), meta_before = readFile(dir / "meta.json");
  EXPECT_EQ(quadrature(dir, {"--set", "samples=-3"}), 2);
  // A resume with other parameters is refused too: the journal is another sweep's.
  std::string err;
  EXPECT_EQ(quadrature(dir, {"--resume", "--set", "samples=10"}, &err), 2);
  EXPECT_NE(err.find("journal written by a different sweep"), std::string::npos) << err;
  EXPECT_EQ(readFile(dir / "results.csv"), before);
  EXPECT_EQ(readFile(dir / "meta.json"), meta_before);
}

TEST(StudyExecutable, ListParamsShowsEveryParameterAndHelpTheFlags) {
  const fs::path base = scratch("list");
  std::string out;
  EXPECT_EQ(run({kQuadrature, "--list-params", "--out", (base / "out").string()}, base / "list", &out), 0);
  for (const char* s : {"exponents", "0,0.5,1,2,3", "intervals", "10,100,1000", "samples", "1000", "sleep_ms", "ms",
                        "seed", "Monte Carlo draws per point"})
    EXPECT_NE(out.find(s), std::string::npos) << s << "\n" << out;
  EXPECT_EQ(run({kQuadrature, "--help"}, base / "help", &out), 0);
  for (const char* s :
       {"--out", "--threads", "--set", "--config", "--list-params", "--resume", "--quiet", "--shard", "--merge"})
    EXPECT_NE(out.find(s), std::string::npos) << s;
  EXPECT_FALSE(fs::exists(base / "out"));  // listing writes nothing
}

TEST(StudyExecutable, IndexListsThePredefinedStudiesWithTheirThesisFigures) {
  const fs::path base = scratch("index");
  std::string out;
  EXPECT_EQ(run({bin("studies")}, base / "index", &out), 0);
  EXPECT_NE(out.find("fd_vs_fn"), std::string::npos) << out;
  EXPECT_NE(out.find("Figs. 4.3 and 4.4"), std::string::npos) << out;
  EXPECT_EQ(out.find("example_quadrature"), std::string::npos) << "examples are not predefined studies";
  EXPECT_EQ(run({bin("studies"), "--names"}, base / "names", &out), 0);
  EXPECT_NE(out.find("fd_vs_fn\n"), std::string::npos);
}

// The predefined studies are one multi-call executable (studies/CMakeLists.txt):
// bin/<study> is a link to `studies`, which runs the study named by argv[0],
// or by its first argument. Each name must reach its own study: the parameter
// listing (defaults and descriptions are the study's own) is the same both
// ways, and differs from every other study's.
TEST(StudyExecutable, EveryPredefinedStudyRunsUnderItsNameAndAsAStudiesArgument) {
  const fs::path base = scratch("multicall");
  std::string names;
  ASSERT_EQ(run({bin("studies"), "--names"}, base / "names", &names), 0);
  std::istringstream in(names);
  std::set<std::string> listings;
  int count = 0;
  for (std::string name; std::getline(in, name);) {
    ++count;
    EXPECT_TRUE(fs::is_symlink(bin(name))) << name;
    std::string direct, through;
    ASSERT_EQ(run({bin(name), "--list-params"}, base / (name + "_direct"), &direct), 0) << name;
    ASSERT_EQ(run({bin("studies"), name, "--list-params"}, base / (name + "_through"), &through), 0) << name;
    EXPECT_EQ(direct, through) << name;
    EXPECT_NE(direct.find("seed"), std::string::npos) << name << "\n" << direct;
    listings.insert(direct);
  }
  EXPECT_GE(count, 20);
  EXPECT_EQ(listings.size(), static_cast<std::size_t>(count)) << "two names ran the same study";
}

TEST(StudyExecutable, ProgressGoesToStderrUnlessQuiet) {
  const fs::path base = scratch("progress");
  const std::vector<std::string> args{"--set", "sleep_ms=15", "--set", "exponents=0,1", "--threads", "1"};
  std::vector<std::string> argv{kQuadrature, "--out", (base / "loud").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string err;
  ASSERT_EQ(run(argv, base / "loud", nullptr, &err, {"ROVER_PROGRESS_SECONDS=0.02"}), 0);
  EXPECT_NE(err.find("example_quadrature: "), std::string::npos);
  EXPECT_NE(err.find("/6 points ("), std::string::npos) << err;
  EXPECT_NE(err.find("points/s, ETA "), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos) << "stderr is a file: plain lines";
  argv.push_back("--quiet");
  argv[2] = (base / "quiet").string();
  ASSERT_EQ(run(argv, base / "quiet", nullptr, &err, {"ROVER_PROGRESS_SECONDS=0.02"}), 0);
  EXPECT_EQ(err, "");
}

TEST(StudyExecutable, WithoutGnuplotAStudySucceedsWithOneWarning) {
  const fs::path base = scratch("nognuplot");
  std::string err;
  EXPECT_EQ(run({kQuadrature, "--out", (base / "out").string(), "--quiet"}, base / "log", nullptr, &err,
                {"PATH=/nonexistent"}),
            0);
  EXPECT_EQ(lineCount(err), 1u) << err;
  EXPECT_NE(err.find("warning: gnuplot not found"), std::string::npos) << err;
  EXPECT_TRUE(fs::exists(base / "out" / "midpoint_error.gp"));
  EXPECT_TRUE(fs::exists(base / "out" / "midpoint_error.dat"));
  EXPECT_FALSE(fs::exists(base / "out" / "midpoint_error.png"));
  EXPECT_TRUE(fs::exists(base / "out" / "results.csv"));
}
