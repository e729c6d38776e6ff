// Run time of soil identification (issue 8): a fit of k_phi and K to
// synthetic drawbar-pull data from the Table A.1 soil (RCP wheel, slips
// 0.05-0.9, loads 150/225/300 N, noise 2 N), starting from soil B, one start,
// covariance and identifiability included (everything fitSoil does).
#include <benchmark/benchmark.h>

#include "rover/identify/MeasurementModel.hpp"
#include "rover/identify/SoilFit.hpp"
#include "rover/identify/Synthetic.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::ident;

namespace {
ExperimentSet dataSet(int points, bool sinkage) {
  const terra::Soil truth = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/tableA_1.toml");
  NoiseModel noise;
  noise.drawbar_pull_sd = 2.0;
  noise.sinkage_sd = 0.001;
  noise.with_sinkage = sinkage;
  noise.seed = 2015;
  return synthesizeExperiments(truth, slipLoadDesign(points, 0.05, 0.9, {150.0, 225.0, 300.0}, 0.175, 0.15), noise);
}
}  // namespace

// Whole fit: Arg = number of measurements; the second argument 1 adds sinkage.
static void BM_FitKphiK(benchmark::State& state) {
  const ExperimentSet data = dataSet(static_cast<int>(state.range(0)), state.range(1) != 0);
  const terra::Soil prior = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/B.toml");
  FitOptions options;  // k_phi, K; one start
  int iterations = 0;
  for (auto _ : state) {
    const FitResult r = fitSoil(data, prior, options);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["lm_iterations"] = iterations;
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_FitKphiK)->Args({15, 0})->Args({15, 1})->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMillisecond);

// One residual with its exact Jacobian (quasi-static solve + two Jet patch
// evaluations), Arg = number of freed parameters.
static void BM_MeasurementJacobian(benchmark::State& state) {
  const terra::Soil prior = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/tableA_1.toml");
  const std::vector<SoilParameter> all(kAllSoilParameters.begin(), kAllSoilParameters.end());
  const SoilParameterization param(prior, std::vector<SoilParameter>(all.begin(), all.begin() + state.range(0)));
  Measurement m;
  m.slip = 0.5;
  m.normal_load = 225.0;
  m.radius = 0.175;
  m.width = 0.15;
  m.drawbar_pull = 40.0;
  const MeasurementCost cost(param, m, 0.0);
  std::vector<double> x(state.range(0), 1.0), J(state.range(0));
  double r = 0.0;
  const double* blocks[] = {x.data()};
  double* jacs[] = {J.data()};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    cost.Evaluate(blocks, &r, jacs);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MeasurementJacobian)->Arg(2)->Arg(6);

BENCHMARK_MAIN();
