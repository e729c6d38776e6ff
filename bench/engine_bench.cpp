// Cost of one step of the multibody engine (issue 4): augmented Lagrangian
// formulation with projections + trapezoidal rule at h = 1 ms.
//   BM_ChainStep/n        pendulum chain of n rods (SyntheticModels.hpp)
//   BM_RoverLikeTree28    28 bodies, 183 equations, redundant (SyntheticModels.hpp)
//   BM_RoverLikeTree28FactorEveryStep  the same with refactor_interval = 1: the
//                         lead matrix is factored at every step, so the gain of
//                         reusing a factorization is the difference of the two
//   BM_SoftSoilRover28    the RCP of data/rovers/rcp.toml built by buildRoverModel
//                         (28 bodies, 159 equations) on soil A, 10 degree slope,
//                         six WheelSoilForce wheels with the Ishigami (2007)
//                         lateral force, wheels under torque-limited velocity
//                         motors; default integrator options (Auto -> Newton)
// The stage benchmarks (BM_Stage*) split the rover step into its parts.
#include <benchmark/benchmark.h>

#include "rover/multibody/Simulator.hpp"
#include "rover/multibody/SyntheticModels.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

#include <algorithm>
#include <vector>

#include <Eigen/SparseCholesky>

using namespace rover::mbd;

namespace {
FormulationOptions alf() {
  FormulationOptions f;
  f.kind = Formulation::AugmentedLagrangian;
  return f;
}
IntegratorOptions trapezoidal() {
  IntegratorOptions i;
  i.kind = Integrator::Trapezoidal;
  i.step = 1e-3;
  return i;
}

void reportStats(benchmark::State& state, const Simulator& sim) {
  const auto& st = sim.stats();
  const double steps = static_cast<double>(std::max<long>(st.steps, 1));
  state.counters["corr_it"] = static_cast<double>(st.corrector_iterations) / steps;
  state.counters["alf_it"] = static_cast<double>(st.formulation_iterations) / steps;
  state.counters["factor"] = static_cast<double>(st.factorizations) / steps;
  state.counters["caps"] = static_cast<double>(st.corrector_cap_hits + st.formulation_cap_hits);
}
}  // namespace

// The chain starts straight at 30 degrees from the vertical and swings; the
// state is reset every 1000 steps (1 s, timing paused) so that every chain
// length is measured over the same motion.
static void BM_ChainStep(benchmark::State& state) {
  MultibodySystem sys;
  buildChain(sys, static_cast<int>(state.range(0)));
  Simulator sim(sys, alf(), trapezoidal());
  sim.setWarningHandler({});
  const State s0 = sys.initialState();
  State s = s0;
  sim.initialize(s);
  int k = 0;
  for (auto _ : state) {
    if (++k == 1000) {
      state.PauseTiming();
      s = s0;
      sim.initialize(s);
      k = 0;
      state.ResumeTiming();
    }
    sim.step(s);
    benchmark::DoNotOptimize(s.q.data());
  }
  reportStats(state, sim);
  state.counters["bodies"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_ChainStep)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);

static void BM_RoverLikeTree28(benchmark::State& state) {
  MultibodySystem sys;
  buildRoverLikeTree(sys);
  Simulator sim(sys, alf(), trapezoidal());
  sim.setWarningHandler({});
  State s = sys.initialState();
  sim.initialize(s);
  for (int k = 0; k < 200; ++k) sim.step(s);
  for (auto _ : state) {
    sim.step(s);
    benchmark::DoNotOptimize(s.q.data());
  }
  reportStats(state, sim);
  state.counters["equations"] = sys.layout().m;
  state.counters["realtime_x"] =
      benchmark::Counter(1e-3 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RoverLikeTree28)->Unit(benchmark::kMicrosecond);

static void BM_RoverLikeTree28FactorEveryStep(benchmark::State& state) {
  MultibodySystem sys;
  buildRoverLikeTree(sys);
  IntegratorOptions io = trapezoidal();
  io.refactor_interval = 1;  // factor L at the predictor evaluation of every step
  Simulator sim(sys, alf(), io);
  sim.setWarningHandler({});
  State s = sys.initialState();
  sim.initialize(s);
  for (int k = 0; k < 200; ++k) sim.step(s);
  for (auto _ : state) {
    sim.step(s);
    benchmark::DoNotOptimize(s.q.data());
  }
  reportStats(state, sim);
  state.counters["equations"] = sys.layout().m;
  state.counters["realtime_x"] =
      benchmark::Counter(1e-3 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RoverLikeTree28FactorEveryStep)->Unit(benchmark::kMicrosecond);

// The RCP on soft soil (issue 13 item 9). Wheel motors: the description's
// lock motors (omega = 0.4 rad/s) replaced by Eq. (4.4) velocity motors,
// omega_ref = 0.4 rad/s, k = 1000 N m s/rad, T_lim = 100 N m: a stiff gain
// and a limit well above the need, as a geared wheel drive would have
// (THESIS_CH4 A10: T_lim is not given; 24 N m is the step-climbing figure).
// The calibrated RCP's middle wheels carry ~530 N each on this slope: with
// T_lim = 40 N m (the value used before the calibration) they saturate, the
// rover slides back and the set-up fails (Known limits).
// Soil A with the rover_sim default Azimi damping c_z = 600 N s/m (the file
// gives none). Set-up (not timed): 0.2 s at 0.1 ms and 2.8 s at 1 ms from
// the design pose, the wheels sink in and the rover reaches steady
// climbing (rover_sim's steady-state criterion holds from 1.2 s on this case); then each
// iteration is one 1 ms step. Counters are per timed step (caps: corrector
// and ALF cap hits in the timed steps, must be 0).
static void BM_SoftSoilRover28(benchmark::State& state) {
  using namespace rover::description;
  RoverDescription d = readRoverDescription(ROVER_SOURCE_DIR "/data/rovers/rcp.toml");
  for (Motor& m : d.motors)
    for (const Wheel& w : d.wheels)
      if (w.joint == m.joint) {
        m.kind = Motor::Kind::Velocity;
        m.omega = 0.4;
        m.k = 1000.0;
        m.T_lim = 100.0;
      }
  BuildOptions bo;
  bo.gravity = d.scenario.gravity;
  bo.terrain.kind = TerrainSpec::Kind::Slope;
  bo.terrain.slope_deg = 10.0;
  std::vector<double> widths;
  for (const Wheel& w : d.wheels) widths.push_back(w.width);
  bo.soil = rover::terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/A.toml", widths);
  if (bo.soil.c_z == 0.0) bo.soil.c_z = 600.0;
  bo.wheel_options.lateral = rover::terra::LateralModel::Ishigami2007;
  const RoverModel model = buildRoverModel(d, bo);
  IntegratorOptions io;  // defaults: trapezoidal, Auto corrector
  io.step = 1e-3;
  Simulator sim(*model.system, FormulationOptions{}, io);
  sim.setWarningHandler({});
  State s = model.system->initialState();
  // rover_sim's start-up: 0.2 s at 0.1 ms while the wheels sink in (from
  // the design pose at 1 ms the corrector fails on the first steps), then
  // 1 ms; the fixed point chosen at 0.1 ms fails at 1 ms (h k / J = 25 for
  // these motors) and Auto switches to Newton there.
  sim.integratorOptions().step = 1e-4;
  sim.initialize(s);
  for (int k = 0; k < 2000; ++k) sim.step(s);
  sim.integratorOptions().step = 1e-3;
  for (int k = 0; k < 2800; ++k) sim.step(s);
  const SimulatorStats before = sim.stats();
  for (auto _ : state) {
    sim.step(s);
    benchmark::DoNotOptimize(s.q.data());
  }
  const SimulatorStats& st = sim.stats();
  const double steps = static_cast<double>(std::max<long>(st.steps - before.steps, 1));
  state.counters["corr_it"] = static_cast<double>(st.corrector_iterations - before.corrector_iterations) / steps;
  state.counters["alf_it"] = static_cast<double>(st.formulation_iterations - before.formulation_iterations) / steps;
  state.counters["factor"] = static_cast<double>(st.factorizations - before.factorizations) / steps;
  state.counters["newton_f"] = static_cast<double>(st.newton_factorizations - before.newton_factorizations) / steps;
  state.counters["jac"] = static_cast<double>(st.jacobian_evaluations - before.jacobian_evaluations) / steps;
  state.counters["caps"] = static_cast<double>(st.corrector_cap_hits + st.formulation_cap_hits -
                                               before.corrector_cap_hits - before.formulation_cap_hits);
  state.counters["setup_caps"] = static_cast<double>(before.corrector_cap_hits + before.formulation_cap_hits);
  state.counters["newton"] = sim.newtonActive() ? 1.0 : 0.0;
  state.counters["realtime_x"] =
      benchmark::Counter(1e-3 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SoftSoilRover28)->Unit(benchmark::kMicrosecond);

// ---- stages of the rover step
// The rover-like tree at its initial state with all its terms evaluated:
// what every stage benchmark starts from.
struct RoverTree {
  MultibodySystem sys;
  std::unique_ptr<SystemData> data;
  State s;
  Terms t;
  RoverTree() {
    buildRoverLikeTree(sys);
    data = sys.makeData();
    s = sys.initialState();
    t.resize(sys.layout());
    evaluate(eval::kAll);
  }
  void evaluate(unsigned what) { sys.evaluate(s.t, s.q, s.v, what, t, *data); }
};

static void BM_StageEvaluate(benchmark::State& state) {
  RoverTree r;
  for (auto _ : state) {
    r.evaluate(eval::kAll);
    benchmark::DoNotOptimize(r.t.A.data());
  }
}
BENCHMARK(BM_StageEvaluate)->Unit(benchmark::kMicrosecond);

static void BM_StageConstraintsOnly(benchmark::State& state) {
  RoverTree r;
  for (auto _ : state) {
    r.evaluate(eval::kPositions | eval::kJacobian | eval::kVelocity);
    benchmark::DoNotOptimize(r.t.A.data());
  }
}
BENCHMARK(BM_StageConstraintsOnly)->Unit(benchmark::kMicrosecond);

static void BM_StageAssembleFactor(benchmark::State& state) {
  RoverTree r;
  const MultibodySystem& sys = r.sys;
  const Terms& t = r.t;
  LeadMatrix L;
  L.analyze(sys.layout());
  Eigen::VectorXd alpha = Eigen::VectorXd::Constant(sys.layout().m, 1e5);
  const bool factor = state.range(0) != 0;
  for (auto _ : state) {
    L.assemble(sys.layout(), t, alpha);
    if (factor) L.factorize();
    benchmark::ClobberMemory();
  }
  state.SetLabel(factor ? "assemble+factorize" : "assemble");
}
BENCHMARK(BM_StageAssembleFactor)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

static void BM_StageSolve(benchmark::State& state) {
  RoverTree r;
  const MultibodySystem& sys = r.sys;
  const Terms& t = r.t;
  LeadMatrix L;
  L.analyze(sys.layout());
  Eigen::VectorXd alpha = Eigen::VectorXd::Constant(sys.layout().m, 1e5);
  L.assemble(sys.layout(), t, alpha);
  L.factorize();
  Eigen::VectorXd x = Eigen::VectorXd::Ones(sys.layout().nv());
  for (auto _ : state) {
    L.solveInPlace(x);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_StageSolve)->Unit(benchmark::kMicrosecond);

// For comparison: the same L = M + A^T alpha A as an Eigen sparse matrix,
// factored by SimplicialLDLT with the pattern analyzed once (values only per
// iteration; the product is formed once, outside the timing).
static void BM_StageEigenSimplicialLDLT(benchmark::State& state) {
  RoverTree r;
  const MultibodySystem& sys = r.sys;
  const Terms& t = r.t;
  const Eigen::SparseMatrix<double> A = jacobianMatrix(sys.layout(), t);
  const Eigen::SparseMatrix<double> M = massMatrix(sys.layout(), t);
  const Eigen::SparseMatrix<double> L0 = M + 1e5 * Eigen::SparseMatrix<double>(A.transpose() * A);
  // The pattern must hold for every orientation: full 6 x 6 blocks wherever a
  // constraint couples two bodies (explicit zeros are structural entries).
  const Eigen::MatrixXd dense(L0);
  std::vector<Eigen::Triplet<double>> trip;
  const BlockLayout& lay = sys.layout();
  std::vector<std::pair<int, int>> pairs;
  for (int b = 0; b < lay.num_blocks; ++b) pairs.emplace_back(b, b);
  for (const auto& rb : lay.row_blocks)
    for (int p = rb.first_slot; p < rb.first_slot + rb.num_slots; ++p)
      for (int q = rb.first_slot; q < rb.first_slot + rb.num_slots; ++q)
        if (p != q) pairs.emplace_back(lay.slot_block[p], lay.slot_block[q]);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& [bi, bj] : pairs)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) trip.emplace_back(6 * bi + i, 6 * bj + j, dense(6 * bi + i, 6 * bj + j));
  Eigen::SparseMatrix<double> L(L0.rows(), L0.cols());
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.analyzePattern(L);
  for (auto _ : state) {
    ldlt.factorize(L);
    benchmark::ClobberMemory();
  }
  state.counters["nnz"] = static_cast<double>(L.nonZeros());
}
BENCHMARK(BM_StageEigenSimplicialLDLT)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
