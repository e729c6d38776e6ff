// The lock of an output directory (opt::RunLock through the study runner):
// a second run into a busy directory exits 2 at once naming the first run's
// pid and start time, and the first run's files stay whole and consistent; a
// lock left by a SIGKILLed run is taken over; shards share a directory but
// not with a whole run; --resume refuses a journal of another shard layout.
// The study is example_quadrature (closed-form outputs, `sleep_ms` to make a
// run last).
#include <gtest/gtest.h>
#include <sys/file.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "ChildProcess.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/sweep/RunLock.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace run_lock_test {

using namespace rover;
using namespace rover::test;

namespace {

const std::string kQuadrature = bin("example_quadrature");

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

/// Waits (up to 20 s) until `file` holds `text`.
bool waitFor(const fs::path& file, const std::string& text) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    if (readFile(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::vector<std::string> quadrature(const fs::path& dir, std::vector<std::string> args) {
  std::vector<std::string> argv{kQuadrature, "--out", dir.string(), "--quiet"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

/// Files in `dir` (names), sorted.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(RunLock, ASecondRunIntoABusyDirectoryExitsTwoAtOnceNamingTheFirst) {
  const fs::path base = scratch("lock_busy");
  const fs::path dir = base / "out";
  // A: 12 points of 150 ms on one thread (~2 s).
  Child a(quadrature(dir, {"--threads", "1", "--set", "sleep_ms=150", "--set", "exponents=0,1,2", "--set",
                           "intervals=10,20,30,40"}),
          base / "a");
  ASSERT_TRUE(waitFor(dir / "run.lock", "pid " + std::to_string(a.pid()))) << "A never took the lock";
  const std::string lock_text = readFile(dir / "run.lock");
  EXPECT_NE(lock_text.find("started "), std::string::npos) << lock_text;
  EXPECT_NE(lock_text.find("run example_quadrature"), std::string::npos) << lock_text;

  // B: other parameters, same directory, while A runs.
  const auto t0 = std::chrono::steady_clock::now();
  std::string out, err;
  const int b = run(quadrature(dir, {"--threads", "1", "--set", "exponents=3"}), base / "b", &out, &err);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(b, 2) << err;
  EXPECT_LT(waited, 1.5) << "B must not wait for A";
  EXPECT_EQ(lines(err), 1u) << err;
  EXPECT_NE(err.find("another run is writing into " + dir.string()), std::string::npos) << err;
  EXPECT_NE(err.find("pid " + std::to_string(a.pid())), std::string::npos) << err;
  EXPECT_NE(err.find(", started 20"), std::string::npos) << err;  // ISO date of A's start
  EXPECT_TRUE(out.empty());

  // A finishes unharmed: 12 ok rows of its own parameters, and a meta.json
  // describing exactly those results (same fingerprint as its journal).
  ASSERT_EQ(a.wait(), 0) << a.err();
  const auto t = CsvTable::read(dir / "results.csv");
  ASSERT_EQ(t.rows().size(), 12u);
  for (const auto& row : t.rows()) {
    EXPECT_EQ(row.fields[t.column("status")], "ok");
    EXPECT_NE(t.number(row, t.column("p")), 3.0) << "a row of B's sweep";
  }
  const auto meta = nlohmann::json::parse(readFile(dir / "meta.json"));
  EXPECT_EQ(meta["parameters"]["exponents"], nlohmann::json::parse("[0, 1, 2]"));
  EXPECT_EQ(meta["evaluated_points"], 12);
  const std::string journal = readFile(dir / "results.journal.csv");
  EXPECT_NE(journal.find("fingerprint " + meta["fingerprint"].get<std::string>()), std::string::npos);
  EXPECT_EQ(lines(journal), 2u + 12u);
  EXPECT_FALSE(fs::exists(dir / "run.lock")) << "released and removed at the end";
}

TEST(RunLock, ALockLeftByAKilledRunIsTakenOver) {
  const fs::path base = scratch("lock_stale");
  const fs::path dir = base / "out";
  const std::vector<std::string> set{"--threads", "1", "--set", "exponents=0,1,2,3", "--set", "intervals=10,20,30"};
  pid_t killed = 0;
  {
    auto argv = quadrature(dir, set);
    argv.insert(argv.end(), {"--set", "sleep_ms=100"});
    Child a(argv, base / "a");
    killed = a.pid();
    ASSERT_TRUE(waitFor(dir / "results.journal.csv", "\n0,"));  // holds the lock, has evaluated a point
    a.kill(SIGKILL);
    EXPECT_EQ(a.wait(), 128 + SIGKILL);
  }
  ASSERT_TRUE(fs::exists(dir / "run.lock"));  // the dead run's file, its flock gone with it
  EXPECT_NE(readFile(dir / "run.lock").find("pid " + std::to_string(killed)), std::string::npos);

  // Not quiet: the note names the dead holder.
  std::vector<std::string> argv{kQuadrature, "--out", dir.string(), "--resume"};
  argv.insert(argv.end(), set.begin(), set.end());
  argv.insert(argv.end(), {"--set", "sleep_ms=100"});
  std::string err;
  ASSERT_EQ(run(argv, base / "b", nullptr, &err), 0) << err;
  EXPECT_NE(err.find("took over the lock"), std::string::npos) << err;
  EXPECT_NE(err.find("pid " + std::to_string(killed)), std::string::npos) << err;
  EXPECT_EQ(CsvTable::read(dir / "results.csv").rows().size(), 12u);
  EXPECT_GE(nlohmann::json::parse(readFile(dir / "meta.json"))["resumed_points"].get<int>(), 1);
  EXPECT_FALSE(fs::exists(dir / "run.lock"));
}

TEST(RunLock, ShardsShareADirectoryButNotWithAWholeRunOrTheSameShard) {
  const fs::path base = scratch("lock_shards");
  const fs::path dir = base / "out";
  // 3 points of 500 ms per shard.
  const std::vector<std::string> set{"--threads", "1",          "--set", "exponents=0,1,2",
                                     "--set",     "intervals=10,20", "--set", "sleep_ms=500"};
  auto shard = [&](const std::string& k) {
    auto a = set;
    a.insert(a.end(), {"--shard", k});
    return quadrature(dir, a);
  };
  Child s0(shard("0/2"), base / "s0");
  ASSERT_TRUE(waitFor(dir / "shard-0-of-2.lock", "pid " + std::to_string(s0.pid())));

  // The same shard again, or a whole run: busy, naming shard 0's pid.
  std::string err;
  for (const auto& argv : {shard("0/2"), quadrature(dir, set)}) {
    EXPECT_EQ(run(argv, base / "busy", nullptr, &err), 2) << err;
    EXPECT_EQ(lines(err), 1u) << err;
    EXPECT_NE(err.find("pid " + std::to_string(s0.pid())), std::string::npos) << err;
  }
  // The other shard runs beside it: both hold their locks at once.
  Child s1(shard("1/2"), base / "s1");
  ASSERT_TRUE(waitFor(dir / "shard-1-of-2.lock", "pid " + std::to_string(s1.pid())));
  EXPECT_NE(readFile(dir / "shard-0-of-2.lock").find("pid " + std::to_string(s0.pid())), std::string::npos)
      << "shard 0 finished before shard 1 started: no overlap shown";
  ASSERT_EQ(s0.wait(), 0) << s0.err();
  ASSERT_EQ(s1.wait(), 0) << s1.err();
  EXPECT_EQ(run(quadrature(dir, {"--merge"}), base / "merge", nullptr, &err), 0) << err;
  EXPECT_EQ(CsvTable::read(dir / "results.csv").rows().size(), 6u);
  for (const auto& name : listing(dir)) EXPECT_EQ(name.find(".lock"), std::string::npos) << name << " left behind";
}

TEST(RunLock, ResumeRefusesTheJournalOfAnotherShardLayoutAndWritesNothing) {
  const fs::path base = scratch("lock_resume");
  const std::vector<std::string> set{"--threads", "1", "--set", "exponents=0,1", "--set", "intervals=10,20"};
  // A whole run's journal, then --shard 0/2 --resume: it would silently start
  // afresh (the shard's journal is another file); it must refuse.
  const fs::path whole = base / "whole";
  ASSERT_EQ(run(quadrature(whole, set), base / "w"), 0);
  const auto before = listing(whole);
  auto shard_resume = set;
  shard_resume.insert(shard_resume.end(), {"--shard", "0/2", "--resume"});
  std::string out, err;
  EXPECT_EQ(run(quadrature(whole, shard_resume), base / "sr", &out, &err), 2) << err;
  EXPECT_EQ(lines(err), 1u) << err;
  EXPECT_NE(err.find("holds the journal of a whole run (results.journal.csv), not of shard 0/2"), std::string::npos)
      << err;
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(listing(whole), before) << "nothing written, the lock file removed";

  // The reverse: a shard's journal does not resume a whole run.
  const fs::path sharded = base / "sharded";
  auto shard = set;
  shard.insert(shard.end(), {"--shard", "1/2"});
  ASSERT_EQ(run(quadrature(sharded, shard), base / "s"), 0);
  auto resume = set;
  resume.push_back("--resume");
  EXPECT_EQ(run(quadrature(sharded, resume), base / "r", nullptr, &err), 2) << err;
  EXPECT_NE(err.find("holds the journal of shard 1/2"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(sharded / "results.csv"));

  // Nothing at all to resume is not an error, but says so.
  const fs::path fresh = base / "fresh";
  std::vector<std::string> argv{kQuadrature, "--out", fresh.string(), "--resume"};
  argv.insert(argv.end(), set.begin(), set.end());
  EXPECT_EQ(run(argv, base / "f", nullptr, &err), 0) << err;
  EXPECT_NE(err.find("nothing to resume"), std::string::npos) << err;
}

TEST(RunLock, TheLockFileNamesItsHolderAndIsRemovedOnRelease) {
  const fs::path dir = scratch("lock_unit");
  {
    opt::RunLock lock(dir, "", "unit test");
    EXPECT_TRUE(lock.takenOver().empty());
    const std::string text = readFile(dir / "run.lock");
    EXPECT_EQ(opt::describeLockHolder(text).rfind("pid " + std::to_string(::getpid()) + " on ", 0), 0u) << text;
    EXPECT_NE(text.find("run unit test\n"), std::string::npos);
    // Another descriptor of this process conflicts too (flock is per open file).
    EXPECT_THROW(opt::RunLock(dir, "", "second"), InputError);
    EXPECT_THROW(opt::RunLock(dir, "shard-0-of-2", "shard"), InputError);
  }
  EXPECT_FALSE(fs::exists(dir / "run.lock"));
  // A lock file nobody holds (its writer died) is taken over and reported.
  std::ofstream(dir / "run.lock") << opt::lockFileText("dead run");
  {
    opt::RunLock lock(dir, "", "heir");
    EXPECT_NE(lock.takenOver().find("(dead run)"), std::string::npos) << lock.takenOver();
  }
  // Two shards at once, then the last one out removes the shared run.lock.
  {
    opt::RunLock a(dir, "shard-0-of-2", "a");
    opt::RunLock b(dir, "shard-1-of-2", "b");
    EXPECT_THROW(opt::RunLock(dir, "shard-0-of-2", "a again"), InputError);
    a.release();
    EXPECT_TRUE(fs::exists(dir / "run.lock"));
  }
  EXPECT_TRUE(listing(dir).empty()) << listing(dir).front();
}

}  // namespace run_lock_test
