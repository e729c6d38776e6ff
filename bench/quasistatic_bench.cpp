// Issue 16 item 1: the quasi-static steady state of the RCP against the
// dynamic run to steady state (the target is a ratio >= 100). RCP of
// data/rovers/rcp.toml on its soil A, 10 degree slope, the file's 0.4 rad/s
// wheel rates; the dynamic run is what rover_sim runs (settling phase, 1 ms
// steps, Azimi damping 600 N s/m) for 4 s, where its steady-state detector
// (0.5 s windows) has found the steady state on every design of the
// agreement test (tests/rovers_long).
#include <benchmark/benchmark.h>

#include <cmath>

#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/quasistatic/ClimbableSlope.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::description;

namespace {
const RoverDescription& rcp() {
  static const RoverDescription d = readRoverDescription(ROVER_SOURCE_DIR "/data/rovers/rcp.toml");
  return d;
}
}  // namespace

// Everything from the description: the model build, the start and Newton.
static void BM_QuasiStaticRCP(benchmark::State& state) {
  const RoverDescription& d = rcp();
  quasistatic::QuasiStaticScenario s;
  s.slope_deg = 10.0;
  s.gravity = d.scenario.gravity;
  s.soil = terra::loadSoil(d.scenario.soil);
  int iterations = 0;
  for (auto _ : state) {
    const auto r = quasistatic::solveQuasiStatic(d, s);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.rover_slip);
  }
  state.counters["newton_iterations"] = iterations;
  // Design evaluations per second of the quasi-static model (issue 16 item 6:
  // one min_nfd / min_slip / min_energy evaluation of rcp_design_optimum).
  state.counters["evaluations_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_QuasiStaticRCP)->Unit(benchmark::kMillisecond);

// One max_slope evaluation of rcp_design_optimum: the quasi-static slope
// bisection to 0.01 deg (about 15 solves).
static void BM_QuasiStaticMaxSlopeRCP(benchmark::State& state) {
  const RoverDescription& d = rcp();
  quasistatic::QuasiStaticScenario s;
  s.gravity = d.scenario.gravity;
  s.soil = terra::loadSoil(d.scenario.soil);
  int solves = 0;
  for (auto _ : state) {
    const auto c = quasistatic::maxClimbableSlopeQuasiStatic(d, s);
    solves = c.solves;
    benchmark::DoNotOptimize(c.slope_deg);
  }
  state.counters["solves"] = solves;
  state.counters["evaluations_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_QuasiStaticMaxSlopeRCP)->Unit(benchmark::kMillisecond);

// The dynamic run to steady state (4 s simulated), for the ratio.
static void BM_DynamicRCPToSteadyState(benchmark::State& state) {
  const RoverDescription& d = rcp();
  BuildOptions o;
  o.gravity = d.scenario.gravity;
  o.soil = terra::loadSoil(d.scenario.soil);
  o.soil.c_z = 600.0;
  o.terrain.kind = TerrainSpec::Kind::Slope;
  o.terrain.slope_deg = 10.0;
  SimulationOptions so;
  so.duration = 4.0;
  so.integrator.absolute_tolerance = 1e-12;
  for (auto _ : state) {
    const RoverModel m = buildRoverModel(d, o);
    const SimulationResult r = simulateRover(d, m, so);
    if (!r.steady.reached) state.SkipWithError("steady state not reached");
    benchmark::DoNotOptimize(r.steady.rover_slip);
  }
  // Dynamic design evaluations per second (one run to steady state: the
  // dynamic local phase's min_* evaluation, the verification run).
  state.counters["evaluations_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DynamicRCPToSteadyState)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
