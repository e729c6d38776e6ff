// Non-concave load problems (issue 18): a local solver's KKT point is the
// maximum only when every F_Di is concave. Convex, concave and mixed
// quadratic curves: the exact global enumeration against a brute-force grid
// that knows nothing of multipliers or active sets, and the local solvers
// refusing what they cannot certify.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>

#include "rover/core/Error.hpp"
#include "rover/optimize/loads/Concavity.hpp"
#include "rover/optimize/loads/GlobalLoadSolver.hpp"
#include "rover/optimize/loads/IpoptLoadSolver.hpp"
#include "rover/optimize/loads/MultipassCurves.hpp"
#include "rover/optimize/loads/NloptLoadSolver.hpp"
#include "rover/optimize/loads/QuadraticKkt.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/terramechanics/SoilFile.hpp"
#include "rover/terramechanics/Multipass.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace load_concavity_test {

using namespace rover;
using namespace rover::opt;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

LoadProblem problemOf(const std::vector<std::vector<double>>& coefficients, const std::vector<int>& multiplicity,
                      double total, double max_load = kInf) {
  LoadProblem p;
  p.total_load = total;
  for (std::size_t i = 0; i < coefficients.size(); ++i) {
    WheelGroup g;
    g.name = "w";
    g.name += std::to_string(i);
    g.curve = std::make_shared<PolynomialCurve>(coefficients[i]);
    g.multiplicity = multiplicity[i];
    g.max_load = max_load;
    p.wheels.push_back(g);
  }
  return p;
}

struct Grid {
  double best = -kInf;
  std::vector<double> loads;
};

/// Every distribution on a grid of step h: the loads of all groups but the
/// last on the grid, the last from the balance; bounds and F_D >= 0 checked
/// pointwise.
Grid bruteForce(const LoadProblem& p, double h) {
  const std::size_t n = p.wheels.size();
  Grid g;
  std::vector<double> x(n);
  std::function<void(std::size_t, double)> walk = [&](std::size_t i, double left) {
    const auto& w = p.wheels[i];
    if (i + 1 == n) {
      x[i] = left / w.multiplicity;
      if (x[i] < w.min_load - 1e-9 || x[i] > w.max_load + 1e-9) return;
      double total = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const double fd = p.wheels[k].curve->evaluate(x[k]).drawbar_pull;
        if (fd < 0.0) return;  // Eq. (4.11)
        total += p.wheels[k].multiplicity * fd;
      }
      if (total > g.best) g.best = total, g.loads = x;
      return;
    }
    for (double v = w.min_load; v <= std::min(w.max_load, left / w.multiplicity) + 1e-9; v += h) {
      x[i] = v;
      walk(i + 1, left - w.multiplicity * v);
    }
  };
  walk(0, p.total_load);
  return g;
}

/// A local solver on a non-concave problem either refuses or returns the
/// global maximum: never a stationary point that is not.
void expectGlobalOrRefused(const LoadProblem& p, double global_total) {
  for (int solver = 0; solver < 2; ++solver) {
    try {
      const LoadSolution s = solver == 0 ? maximizeWithIpopt(p) : maximizeWithNlopt(p);
      EXPECT_NEAR(s.total_drawbar_pull, global_total, 1e-6 * (1.0 + std::abs(global_total))) << s.solver;
      EXPECT_FALSE(s.optimality.empty());
    } catch (const NonConcaveProblem&) {
    } catch (const ComputationError&) {  // a local solver may also fail outright: not a wrong answer
    }
  }
}

// The case: two axles of two wheels on the convex F_D = 1 + 0.2 F_n +
// 0.00025 F_n^2, 500 N. The even split (125 N each, 119.625 N in total) is
// the minimum; all the load on one axle gives 2 F_D(250) + 2 F_D(0) = 135.25 N.
TEST(LoadConcavity, ConvexCurvesPutTheLoadOnOneAxleAndLocalSolversRefuse) {
  const LoadProblem p = problemOf({{1.0, 0.2, 0.00025}, {1.0, 0.2, 0.00025}}, {2, 2}, 500.0);
  const ConcavityReport r = checkConcavity(p);
  EXPECT_FALSE(r.concave);
  EXPECT_FALSE(r.sampled);
  ASSERT_EQ(r.convex.size(), 2u);
  EXPECT_DOUBLE_EQ(r.convex[0].curvature, 0.0005);
  EXPECT_DOUBLE_EQ(r.convex[0].range_hi, 250.0);

  const LoadSolution s = solveGlobalEnumeration(p);
  EXPECT_DOUBLE_EQ(s.total_drawbar_pull, 135.25);
  EXPECT_DOUBLE_EQ(s.uniform_total_drawbar_pull, 119.625);
  EXPECT_DOUBLE_EQ(std::max(s.normal_loads[0], s.normal_loads[1]), 250.0);
  EXPECT_DOUBLE_EQ(std::min(s.normal_loads[0], s.normal_loads[1]), 0.0);
  EXPECT_EQ(s.status, "global_optimum");
  EXPECT_NEAR(s.total_drawbar_pull, bruteForce(p, 0.5).best, 1e-9);

  EXPECT_THROW(maximizeWithIpopt(p), NonConcaveProblem);
  EXPECT_THROW(maximizeWithNlopt(p), NonConcaveProblem);
  EXPECT_THROW(solveQuadraticKkt(p), NonConcaveProblem);
  try {
    maximizeWithIpopt(p);
  } catch (const NonConcaveProblem& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("not concave"), std::string::npos) << m;
    EXPECT_NE(m.find("wheel 'w0'"), std::string::npos) << m;
    EXPECT_NE(m.find("d2F_D/dF_n2 = "), std::string::npos) << m;
    EXPECT_NE(m.find("fails the Lagrangian test"), std::string::npos) << m;
  }
}

// Concave curves (the thesis's soil B, Section 4.12.2): the enumeration, the
// KKT water-filling and Ipopt agree; the grid cannot beat them.
TEST(LoadConcavity, ConcaveCurvesAgreeWithKktIpoptAndTheGrid) {
  const LoadProblem p = problemOf({{1.73338, 0.21549, -0.00025}, {2.28688, 0.25236, -0.00025},
                                   {2.42841, 0.25884, -0.00025}},
                                  {2, 2, 2}, 1424.7, 600.0);
  EXPECT_TRUE(checkConcavity(p).concave);
  const LoadSolution g = solveGlobalEnumeration(p), k = solveQuadraticKkt(p), ip = maximizeWithIpopt(p);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.normal_loads[i], k.normal_loads[i], 1e-9);
    EXPECT_NEAR(g.normal_loads[i], ip.normal_loads[i], 1e-6);
  }
  EXPECT_NEAR(g.marginal_drawbar_pull, k.marginal_drawbar_pull, 1e-12);
  const Grid b = bruteForce(p, 0.5);
  EXPECT_GE(g.total_drawbar_pull, b.best - 1e-9);
  EXPECT_LE(g.total_drawbar_pull - b.best, 1e-3);  // quadratic loss of a half-step
}

// Mixed: a concave wheel, a convex wheel whose F_D >= 0 holds on two separate
// intervals ([0, 55.3] and [144.7, 300] N), and a linear one.
TEST(LoadConcavity, MixedCurvesMatchTheGrid) {
  const LoadProblem p = problemOf({{0.0, 0.3, -0.0004}, {4.0, -0.1, 0.0005}, {2.0, 0.15, 0.0}}, {1, 1, 1}, 400.0,
                                  300.0);
  const ConcavityReport r = checkConcavity(p);
  EXPECT_FALSE(r.concave);
  ASSERT_EQ(r.convex.size(), 1u);
  EXPECT_EQ(r.convex[0].group, 1u);
  const LoadSolution s = solveGlobalEnumeration(p);
  EXPECT_LE(constraintViolation(p, s.normal_loads), 1e-9 * p.total_load);
  expectGlobalOrRefused(p, s.total_drawbar_pull);
  const Grid b = bruteForce(p, 0.25);
  EXPECT_GE(s.total_drawbar_pull, b.best - 1e-9);
  EXPECT_LE(s.total_drawbar_pull - b.best, 0.2);  // slope <= 0.5 times a quarter-newton step
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.normal_loads[i], b.loads[i], 1.0) << i;
}

// Random quadratics of both curvature signs: the enumeration is never beaten
// by the grid and never far above it.
TEST(LoadConcavity, RandomQuadraticsMatchTheGrid) {
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> c0(-2.0, 5.0), c1(0.0, 0.4), c2(-0.0008, 0.0008);
  int non_concave = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::vector<double>> c;
    for (int i = 0; i < 3; ++i) c.push_back({c0(rng), c1(rng), c2(rng)});
    const LoadProblem p = problemOf(c, {1, 1, 1}, 300.0, 200.0);
    const Grid b = bruteForce(p, 0.5);
    LoadSolution s;
    try {
      s = solveGlobalEnumeration(p);
    } catch (const InputError&) {
      EXPECT_EQ(b.best, -kInf) << "trial " << trial << ": the grid found a feasible point";
      continue;
    }
    if (!checkConcavity(p).concave) ++non_concave;
    expectGlobalOrRefused(p, s.total_drawbar_pull);
    EXPECT_LE(constraintViolation(p, s.normal_loads), 1e-9 * p.total_load) << trial;
    EXPECT_GE(s.total_drawbar_pull, b.best - 1e-9) << trial;
    EXPECT_LE(s.total_drawbar_pull - b.best, 0.5) << trial;
  }
  EXPECT_GE(non_concave, 10);  // the sample exercises the non-concave case
}

TEST(LoadConcavity, GlobalSolverNeedsDegreeAtMostTwo) {
  const LoadProblem p = problemOf({{0.0, 0.3, -0.0004, 1e-7}, {0.0, 0.3, -0.0004}}, {1, 1}, 300.0, 200.0);
  EXPECT_FALSE(globalEnumerationApplies(p));
  EXPECT_THROW(solveGlobalEnumeration(p), InputError);
}

/// A non-polynomial curve: F_D = a (exp(x / s) - 1) + b x, convex for a > 0.
class ExpCurve final : public DrawbarPullCurve {
 public:
  ExpCurve(double a, double s, double b) : a_(a), s_(s), b_(b) {}
  CurveValue evaluate(double x) const override {
    const double e = std::exp(x / s_);
    return {a_ * (e - 1.0) + b_ * x, a_ * e / s_ + b_, a_ * e / (s_ * s_)};
  }
  std::string describe() const override { return "exponential test curve"; }

 private:
  double a_, s_, b_;
};

// The model-based objective: the quasi-static wheel on the thesis's soil B
// at 50 % slip (passes 1-3 of the RCP, Section 4.12.2) is concave on the
// feasible range by the sampled check, so the local solvers run. A convex
// non-polynomial curve is found by the same sampling and refused; no global
// method applies to it.
TEST(LoadConcavity, ModelCurvesAreCheckedBySampling) {
  const terra::Soil soil = terra::loadSoil(std::string(ROVER_SOURCE_DIR) + "/data/soils/B.toml");
  const terra::Wheel rcp{0.175, 0.15, 0.0};
  std::vector<std::shared_ptr<const DrawbarPullCurve>> model;
  for (int pass = 1; pass <= 3; ++pass)
    model.push_back(std::make_shared<QuasiStaticCurve>(passWheel(rcp, soil, pass, 0.5), 0.5));
  const LoadProblem p = trainProblem(model, 2, 1424.7, 600.0);
  const ConcavityReport r = checkConcavity(p);
  EXPECT_TRUE(r.sampled);
  EXPECT_TRUE(r.concave) << describeNonConcavity(p, r);
  EXPECT_EQ(maximizeWithIpopt(p).optimality, "concave");
  // The other shipped case, soil A at 60 % slip (Table 4.13): convex at the
  // lightest loads (F_D'' > 0 at 1 N), its optimum certified by the test.
  const terra::Soil soil_a = terra::loadSoil(std::string(ROVER_SOURCE_DIR) + "/data/soils/A.toml");
  std::vector<std::shared_ptr<const DrawbarPullCurve>> model_a;
  for (int pass = 1; pass <= 3; ++pass)
    model_a.push_back(std::make_shared<QuasiStaticCurve>(passWheel(rcp, soil_a, pass, 0.6), 0.6));
  const LoadProblem pa = trainProblem(model_a, 2, 1424.7, 600.0);
  EXPECT_FALSE(checkConcavity(pa).concave);
  EXPECT_EQ(maximizeWithIpopt(pa).optimality, "lagrangian_sampled");

  // At 30 % slip the model bends upwards at the lightest loads (F_D'' > 0
  // near 6 N): not concave, but the optimum, far from there, passes the
  // sampled Lagrangian test.
  std::vector<std::shared_ptr<const DrawbarPullCurve>> low_slip;
  for (int pass = 1; pass <= 3; ++pass)
    low_slip.push_back(std::make_shared<QuasiStaticCurve>(passWheel(rcp, soil, pass, 0.3), 0.3));
  const LoadProblem q = trainProblem(low_slip, 2, 1424.7, 600.0);
  const ConcavityReport rq = checkConcavity(q);
  EXPECT_FALSE(rq.concave);
  ASSERT_FALSE(rq.convex.empty());
  EXPECT_LT(rq.convex[0].load, 50.0);
  const LoadSolution sq = maximizeWithIpopt(q);
  EXPECT_EQ(sq.optimality, "lagrangian_sampled");
  EXPECT_EQ(maximizeWithNlopt(q).optimality, "lagrangian_sampled");

  // Lighter (876.9 N in all): Ipopt stops with the front wheels at 31 N, and
  // the Lagrangian test fails at the 1 N bound. The refusal is right: the
  // grid finds a better distribution with the front wheels at 1 N than any
  // with them near Ipopt's 31 N.
  const LoadProblem light = trainProblem(low_slip, 2, 876.9230769230769, 600.0);
  EXPECT_THROW(maximizeWithIpopt(light), NonConcaveProblem);
  auto bestWithFront = [&](double front) {
    const double side = light.total_load / 2.0;
    double best = -kInf;
    for (double x2 = 1.0; x2 <= side - front - 1.0; x2 += 1.0)
      best = std::max(best, 2.0 * (low_slip[0]->evaluate(front).drawbar_pull + low_slip[1]->evaluate(x2).drawbar_pull +
                                   low_slip[2]->evaluate(side - front - x2).drawbar_pull));
    return best;
  };
  const double at_bound = bestWithFront(1.0);
  for (double front = 26.0; front <= 36.0; front += 1.0) EXPECT_GT(at_bound, bestWithFront(front)) << front;

  LoadProblem convex;
  convex.total_load = 300.0;
  for (int i = 0; i < 2; ++i) {
    WheelGroup g;
    g.name = i ? "rear" : "front";
    g.curve = std::make_shared<ExpCurve>(1.0, 100.0, 0.1);
    g.max_load = 200.0;
    convex.wheels.push_back(g);
  }
  const ConcavityReport c = checkConcavity(convex);
  EXPECT_TRUE(c.sampled);
  EXPECT_FALSE(c.concave);
  ASSERT_EQ(c.convex.size(), 2u);
  EXPECT_DOUBLE_EQ(c.convex[0].load, 200.0);  // the largest sampled curvature, at the top of [100, 200] N
  EXPECT_DOUBLE_EQ(c.convex[0].range_lo, 100.0);
  EXPECT_THROW(maximizeWithIpopt(convex), NonConcaveProblem);
  EXPECT_THROW(maximizeWithNlopt(convex), NonConcaveProblem);
  EXPECT_FALSE(globalEnumerationApplies(convex));
}

}  // namespace

}  // namespace load_concavity_test
