// The load-distribution drivers of the multipass optimum (issue 7): one
// maximization of Eq. (4.11) for the RCP (3 axles x 2 sides, w_t = 1424.7 N)
// with the thesis's printed quadratics (soil B, 50 % slip) and with the wheel
// model itself as the objective, by each solver.
#include <benchmark/benchmark.h>

#include <memory>

#include "rover/optimize/loads/IpoptLoadSolver.hpp"
#include "rover/optimize/loads/MultipassAnalysis.hpp"
#include "rover/optimize/loads/NloptLoadSolver.hpp"
#include "rover/optimize/loads/QuadraticKkt.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::opt;

namespace {
const terra::Wheel kRcpWheel{0.175, 0.15, 0.0};

terra::Soil soilB() { return terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/B.toml"); }

// Section 4.12.2, below Table 4.12.
LoadProblem thesisQuadratics() {
  std::vector<std::shared_ptr<const DrawbarPullCurve>> curves;
  for (const auto& c : std::vector<std::vector<double>>{
           {1.73338, 0.21549, -0.00025}, {2.28688, 0.25236, -0.00025}, {2.42841, 0.25884, -0.00025}})
    curves.push_back(std::make_shared<PolynomialCurve>(c));
  return trainProblem(curves, 2, 1424.7, 600.0);
}

LoadProblem modelCurves() {
  std::vector<std::shared_ptr<const DrawbarPullCurve>> curves;
  const auto soil = soilB();
  for (int pass = 1; pass <= 3; ++pass)
    curves.push_back(std::make_shared<QuasiStaticCurve>(passWheel(kRcpWheel, soil, pass, 0.5), 0.5));
  return trainProblem(curves, 2, 1424.7, 600.0);
}
}  // namespace

static void BM_KktThesisQuadratics(benchmark::State& state) {
  const auto p = thesisQuadratics();
  for (auto _ : state) benchmark::DoNotOptimize(solveQuadraticKkt(p));
}
BENCHMARK(BM_KktThesisQuadratics);

static void BM_IpoptThesisQuadratics(benchmark::State& state) {
  const auto p = thesisQuadratics();
  for (auto _ : state) benchmark::DoNotOptimize(maximizeWithIpopt(p));
}
BENCHMARK(BM_IpoptThesisQuadratics)->Unit(benchmark::kMillisecond);

static void BM_NloptSlsqpThesisQuadratics(benchmark::State& state) {
  const auto p = thesisQuadratics();
  for (auto _ : state) benchmark::DoNotOptimize(maximizeWithNlopt(p));
}
BENCHMARK(BM_NloptSlsqpThesisQuadratics)->Unit(benchmark::kMicrosecond);

static void BM_IpoptModelCurves(benchmark::State& state) {
  const auto p = modelCurves();
  for (auto _ : state) benchmark::DoNotOptimize(maximizeWithIpopt(p));
}
BENCHMARK(BM_IpoptModelCurves)->Unit(benchmark::kMillisecond);

static void BM_IpoptModelCurvesLbfgs(benchmark::State& state) {
  const auto p = modelCurves();
  IpoptLoadOptions options;
  options.exact_hessian = false;
  for (auto _ : state) benchmark::DoNotOptimize(maximizeWithIpopt(p, options));
}
BENCHMARK(BM_IpoptModelCurvesLbfgs)->Unit(benchmark::kMillisecond);

static void BM_NloptSlsqpModelCurves(benchmark::State& state) {
  const auto p = modelCurves();
  for (auto _ : state) benchmark::DoNotOptimize(maximizeWithNlopt(p));
}
BENCHMARK(BM_NloptSlsqpModelCurves)->Unit(benchmark::kMillisecond);

// One F_D(W), dF_D/dW, d2F_D/dW2 of the model source (a quasi-static solve plus the implicit derivatives).
static void BM_QuasiStaticCurveEvaluate(benchmark::State& state) {
  const QuasiStaticCurve curve(passWheel(kRcpWheel, soilB(), 2, 0.5), 0.5);
  double load = 100.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(curve.evaluate(load));
    load = load > 500.0 ? 100.0 : load + 7.3;
  }
}
BENCHMARK(BM_QuasiStaticCurveEvaluate)->Unit(benchmark::kMicrosecond);

// The study's pipeline for one case without the Fig. 4.49 families: 3 passes x 30 samples, fits, optimizations.
static void BM_AnalyzeMultipassNoFamilies(benchmark::State& state) {
  MultipassCase c;
  c.wheel = kRcpWheel;
  c.soil = soilB();
  c.slip = 0.5;
  for (int k = 1; k <= 30; ++k) c.sample_loads.push_back(20.0 * k);
  for (auto _ : state) benchmark::DoNotOptimize(analyzeMultipass(c));
}
BENCHMARK(BM_AnalyzeMultipassNoFamilies)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
