// Sweep engine (issue 5): speed-up of a CPU-bound sweep with the thread count
// and the framework's overhead per point (expansion, scheduling, row
// formatting, journal append with one write(2) per row, sorting and the
// atomic write of the final results file).
//
//   sweep_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Speed-up: the median real time of BM_CpuBoundSweep/threads:1 over that of
// /threads:2 (each point ~1 ms of quasi-static wheel solves). Overhead:
// BM_TrivialSweep's us_per_point (real) and cpu_us_per_point (process CPU
// time, insensitive to other load on the machine), with an evaluation of a
// few nanoseconds; and BM_OneMillisecondSweep's overhead_pct relative to a
// 1 ms evaluation. All on one thread, journal on unless journal:0.
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "rover/optimize/sweep/SweepRunner.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

namespace {

/// The benchmark's scratch directory, removed when the program exits.
std::filesystem::path scratchDir() {
  struct Scratch {
    std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("rover_sweep_bench_" + std::to_string(::getpid()));
    Scratch() { std::filesystem::create_directories(dir); }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// One complete run as a study does it: journal, evaluation, final file.
double runOnce(const opt::Sweep& sweep, const opt::ResultLayout& layout, const opt::Evaluator& f, int threads,
               bool journal) {
  const auto dir = scratchDir();
  opt::SweepRunOptions o;
  o.threads = threads;
  if (journal) o.journal = dir / "results.journal.csv";
  const auto run = opt::runSweep(sweep, layout, f, o);
  opt::writeResultFile(dir / "results.csv", layout.header(), run.results);
  return static_cast<double>(run.results.size());
}

// A realistic CPU-bound point: F_D-vs-F_n curves of the RCP wheel on soil A
// (kSolves quasi-static solves at the point's slip), about 1 ms.
constexpr int kSolves = 128;

double curveWork(const terra::WongReeceWheel& wheel, double slip) {
  double sum = 0.0;
  for (int k = 0; k < kSolves; ++k)
    sum += terra::solveQuasiStatic(wheel, 20.0 + 4.5 * (k % 128), slip).forces.drawbar_pull;
  return sum / kSolves;
}

void BM_CpuBoundSweep(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const terra::WongReeceWheel wheel(terra::Wheel{0.175, 0.15, 0.0},
                                    terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/A.toml"));
  const opt::Sweep sweep = opt::Sweep::range("slip", 0.05, 0.9, 200);
  const opt::ResultLayout layout(sweep.names(), {"mean_drawbar_pull_N"});
  const opt::Evaluator f = [&wheel](const opt::Point& x) -> opt::Outputs {
    return {{"mean_drawbar_pull_N", curveWork(wheel, x.number("slip"))}};
  };
  double points = 0;
  for (auto _ : state) points += runOnce(sweep, layout, f, threads, true);
  state.counters["points_per_s"] = benchmark::Counter(points, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CpuBoundSweep)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The same evaluation alone, for the cost of one point.
void BM_CpuBoundPoint(benchmark::State& state) {
  const terra::WongReeceWheel wheel(terra::Wheel{0.175, 0.15, 0.0},
                                    terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/A.toml"));
  double slip = 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(slip);
    double mean = curveWork(wheel, slip);
    benchmark::DoNotOptimize(mean);
  }
}
BENCHMARK(BM_CpuBoundPoint)->Unit(benchmark::kMicrosecond);

// Overhead per point: an evaluation costing nanoseconds, so the time is the
// framework's. Arg: journal on (1) or off (0). One thread.
void BM_TrivialSweep(benchmark::State& state) {
  const bool journal = state.range(0) != 0;
  const opt::Sweep sweep = opt::Sweep::grid({opt::linspace("a", 0.0, 1.0, 100), opt::linspace("b", 1.0, 2.0, 100)});
  const opt::ResultLayout layout(sweep.names(), {"sum", "product"});
  const opt::Evaluator f = [](const opt::Point& x) -> opt::Outputs {
    const double a = x.number("a"), b = x.number("b");
    return {{"sum", a + b}, {"product", a * b}};
  };
  double points = 0, cpu = 0;
  for (auto _ : state) {
    const double c0 = processCpuSeconds();
    points += runOnce(sweep, layout, f, 1, journal);
    cpu += processCpuSeconds() - c0;
  }
  state.counters["us_per_point"] =
      benchmark::Counter(points * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["cpu_us_per_point"] = 1e6 * cpu / points;
}
BENCHMARK(BM_TrivialSweep)->ArgName("journal")->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond);

// Overhead relative to a 1 ms evaluation (a busy wait of 1 ms on the steady
// clock): overhead_pct = (time per point - 1 ms) / 1 ms, one thread. Arg:
// number of points. BM_OneMillisecondBaseline is the same evaluation in a
// plain loop, without the framework: the machine's own share of the excess
// (clock reads, preemption by other processes, hypervisor steal).
opt::Outputs busyMillisecond(const opt::Point& x) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1)) {
  }
  return {{"y", x.number("x")}};
}

void BM_OneMillisecondSweep(benchmark::State& state) {
  const opt::Sweep sweep = opt::Sweep::range("x", 0.0, 1.0, static_cast<std::size_t>(state.range(0)));
  const opt::ResultLayout layout(sweep.names(), {"y"});
  double points = 0, seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    points += runOnce(sweep, layout, busyMillisecond, 1, true);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["overhead_pct"] = 100.0 * (seconds / points - 1e-3) / 1e-3;
}

void BM_OneMillisecondBaseline(benchmark::State& state) {
  const opt::Sweep sweep = opt::Sweep::range("x", 0.0, 1.0, static_cast<std::size_t>(state.range(0)));
  double points = 0, seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t id = 0; id < sweep.size(); ++id) benchmark::DoNotOptimize(busyMillisecond(sweep.point(id, 0)));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    points += static_cast<double>(sweep.size());
  }
  state.counters["overhead_pct"] = 100.0 * (seconds / points - 1e-3) / 1e-3;
}
BENCHMARK(BM_OneMillisecondBaseline)->ArgName("points")->Arg(2000)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneMillisecondSweep)->ArgName("points")->Arg(500)->Arg(2000)->UseRealTime()->Unit(benchmark::kMillisecond);

// The fixed cost of one run: clearing old journals, creating and locking the
// new one, and writing the final file atomically (temporary file, fsync,
// rename), measured with a single trivial point.
void BM_RunFixedCost(benchmark::State& state) {
  const opt::Sweep sweep = opt::Sweep::range("x", 0.0, 1.0, 1);
  const opt::ResultLayout layout(sweep.names(), {"y"});
  const opt::Evaluator f = [](const opt::Point& x) -> opt::Outputs { return {{"y", x.number("x")}}; };
  for (auto _ : state) runOnce(sweep, layout, f, 1, true);
}
BENCHMARK(BM_RunFixedCost)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
