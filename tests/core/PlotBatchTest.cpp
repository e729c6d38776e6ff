// One gnuplot process for all figures of a run (core/Plot: drawPlotScripts):
// the batch draws byte for byte what drawing each script in its own process
// draws (each script starts with `reset`, so a log-scale figure drawn before
// another does not leak into it); a failing script costs only its own figure
// and leaves no empty or half-written image; without gnuplot the scripts are
// still written and the warning is the one of before.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "TestTempDir.hpp"
#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/Plot.hpp"

using namespace rover;
namespace fs = std::filesystem;

namespace {

PlotSpec batchTestSpec(const std::string& title, double scale, std::vector<std::string> extra) {
  PlotSpec spec;
  spec.title = title;
  spec.xlabel = "x [m]";
  spec.ylabel = "y [N]";
  spec.extra = std::move(extra);
  PlotSeries a{"a", {}, {}}, b{"b", {}, {}, "lines", 2};
  for (int k = 1; k <= 50; ++k) {
    a.x.push_back(0.1 * k);
    a.y.push_back(scale * k * k);
    b.x.push_back(0.1 * k);
    b.y.push_back(scale * (100.0 + k));
  }
  spec.series = {a, b};
  return spec;
}

// The figures of one run: a log-scale one with a fixed range first, so that
// a script inheriting its settings would draw the next ones differently; a
// name starting with '-' (an option if passed bare) and one in a subfolder.
std::vector<std::pair<std::string, PlotSpec>> batchTestPlots() {
  return {{"first_log", batchTestSpec("log", 1.0, {"set logscale y", "set yrange [1:1e5]", "set xrange [0:3]"})},
          {"-e second", batchTestSpec("second", 2.0, {})},
          {"sub/third", batchTestSpec("third", -1.0, {"set key bottom left"})}};
}

bool batchTestIsPng(const fs::path& p) { return readTextFile(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

std::vector<std::string> batchTestLeftovers(const fs::path& dir) {
  std::vector<std::string> tmp;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().rfind(".plots.tmp", 0) == 0) tmp.push_back(e.path().string());
  return tmp;
}

}  // namespace

TEST(PlotBatch, DrawsTheSameFilesAsOneProcessPerScript) {
  if (gnuplotProgram().empty()) GTEST_SKIP() << "gnuplot not installed";
  const rover::test::TestTempDir scratch("plotbatch");
  const fs::path batch = scratch / "batch", single = scratch / "single";
  const auto plots = batchTestPlots();
  testing::internal::CaptureStderr();
  ASSERT_TRUE(writePlots(batch, plots));
  for (const auto& [name, spec] : plots) ASSERT_TRUE(writePlot(single, name, spec));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  for (const auto& [name, spec] : plots) {
    SCOPED_TRACE(name);
    for (const char* ext : {".dat", ".gp", ".png", ".svg"}) {
      ASSERT_TRUE(fs::exists(batch / (name + ext))) << ext;
      EXPECT_GT(fs::file_size(batch / (name + ext)), 100u) << ext;
      // cairo and gnuplot's SVG writer are deterministic: identical bytes
      // mean the batch drew exactly what a fresh process draws.
      EXPECT_EQ(readTextFile(batch / (name + ext)), readTextFile(single / (name + ext))) << ext;
    }
    EXPECT_TRUE(batchTestIsPng(batch / (name + ".png")));
    EXPECT_NE(readTextFile(batch / (name + ".svg")).find("<svg"), std::string::npos);
    // The script runs on its own and starts from gnuplot's defaults.
    const std::string gp = readTextFile(batch / (name + ".gp"));
    EXPECT_EQ(gp.substr(gp.find('\n') + 1, 6), "reset\n");
  }
  EXPECT_EQ(batchTestLeftovers(scratch.path()), std::vector<std::string>{});
}

TEST(PlotBatch, FailingScriptLosesOnlyItsOwnFigureAndLeavesNoImage) {
  if (gnuplotProgram().empty()) GTEST_SKIP() << "gnuplot not installed";
  const rover::test::TestTempDir scratch("plotbatch");
  const fs::path dir = scratch / "out";
  auto plots = batchTestPlots();
  // An unknown style fails in the plot command, after `set output` has
  // opened bad.png: drawn in place this left an empty bad.png.
  PlotSpec bad = batchTestSpec("bad", 1.0, {});
  bad.series[0].style = "no_such_style";
  plots.insert(plots.begin() + 1, {"bad", bad});
  // Images of an earlier run: they would not match the new bad.dat.
  writeFileAtomic(dir / "bad.png", "old");
  writeFileAtomic(dir / "bad.svg", "old");
  testing::internal::CaptureStderr();
  EXPECT_FALSE(writePlots(dir, plots));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "warning: gnuplot failed on " + (dir / "bad.gp").string() + "\n");
  EXPECT_TRUE(fs::exists(dir / "bad.gp"));
  EXPECT_TRUE(fs::exists(dir / "bad.dat"));
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  EXPECT_FALSE(fs::exists(dir / "bad.svg"));
  for (const auto& [name, spec] : plots) {
    if (name == "bad") continue;
    EXPECT_TRUE(batchTestIsPng(dir / (name + ".png"))) << name;
    EXPECT_GT(fs::file_size(dir / (name + ".svg")), 100u) << name;
  }
  EXPECT_EQ(drawPlotScripts(dir, {"first_log", "bad", "-e second"}), std::vector<std::string>{"bad"});
  EXPECT_EQ(batchTestLeftovers(scratch.path()), std::vector<std::string>{});
}

TEST(PlotBatch, WithoutGnuplotWritesTheScriptsAndWarnsOnce) {
  const rover::test::TestTempDir scratch("plotbatch");
  const fs::path dir = scratch / "out", empty_bin = scratch / "bin";
  fs::create_directories(empty_bin);
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", empty_bin.c_str(), 1);
  ASSERT_EQ(gnuplotProgram(), "");
  const auto plots = batchTestPlots();
  testing::internal::CaptureStderr();
  const bool drew = writePlots(dir, plots);
  const std::string err = testing::internal::GetCapturedStderr();
  const auto failed = drawPlotScripts(dir, {"first_log", "sub/third"});
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(drew);
  EXPECT_EQ(err, "warning: gnuplot not found; wrote " + (dir / "first_log.gp").string() +
                     " (and others) but no image (apt-get install gnuplot-nox)\n");
  EXPECT_EQ(failed, (std::vector<std::string>{"first_log", "sub/third"}));
  for (const auto& [name, spec] : plots) {
    EXPECT_TRUE(fs::exists(dir / (name + ".gp"))) << name;
    EXPECT_TRUE(fs::exists(dir / (name + ".dat"))) << name;
    EXPECT_FALSE(fs::exists(dir / (name + ".png"))) << name;
  }
}

TEST(PlotBatch, NameOutsideThePlotFolderIsRefusedBeforeAnythingIsWritten) {
  const rover::test::TestTempDir scratch("plotbatch");
  const fs::path dir = scratch / "out";
  const PlotSpec spec = batchTestSpec("x", 1.0, {});
  for (const std::string name : {"../escape", "sub/../../escape", "/abs/escape", ""}) {
    EXPECT_THROW(writePlotScript(dir, name, spec), Error) << name;
    EXPECT_THROW(drawPlotScripts(dir, {name}), Error) << name;
  }
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_FALSE(fs::exists(scratch / "escape.gp"));
}
