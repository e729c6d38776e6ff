// Active bounds in the load-distribution maximization (Eq. 4.11): a heavy
// rover whose even load makes the front wheel's drawbar pull negative, and
// load limits that bind; every solver against a brute-force grid search that
// knows nothing of derivatives or multipliers. Also the infeasible problems.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "rover/core/Error.hpp"
#include "rover/optimize/loads/IpoptLoadSolver.hpp"
#include "rover/optimize/loads/MultipassCurves.hpp"
#include "rover/optimize/loads/NloptLoadSolver.hpp"
#include "rover/optimize/loads/QuadraticKkt.hpp"

using namespace rover;
using namespace rover::opt;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The thesis's soil-B quadratics (Section 4.12.2), passes 1-3.
LoadProblem soilB(double total, double max_load = kInf) {
  const std::vector<std::vector<double>> c = {
      {1.73338, 0.21549, -0.00025}, {2.28688, 0.25236, -0.00025}, {2.42841, 0.25884, -0.00025}};
  std::vector<std::shared_ptr<const DrawbarPullCurve>> curves;
  for (const auto& k : c) curves.push_back(std::make_shared<PolynomialCurve>(k));
  return trainProblem(curves, 2, total, max_load);
}

/// Brute force over the plane m (x1 + x2 + x3) = w_t with all m_i = 2: a grid
/// in (x1, x2) with x3 from the balance, every constraint checked pointwise;
/// the grid is then re-centred on the best point and refined tenfold.
std::vector<double> bruteForce(const LoadProblem& p) {
  const double side = p.total_load / 2.0;
  auto value = [&](double x1, double x2) {
    const double x[3] = {x1, x2, side - x1 - x2};
    double total = 0.0;
    for (int i = 0; i < 3; ++i) {
      const auto& g = p.wheels[i];
      if (x[i] < g.min_load || x[i] > g.max_load) return -kInf;
      const double fd = g.curve->evaluate(x[i]).drawbar_pull;
      if (fd < 0.0) return -kInf;  // Eq. (4.11)
      total += g.multiplicity * fd;
    }
    return total;
  };
  double c1 = side / 2.0, c2 = side / 2.0, half = side / 2.0;
  for (int level = 0; level < 7; ++level) {
    const double h = half / 100.0;
    double best = -kInf, b1 = c1, b2 = c2;
    for (int i = -100; i <= 100; ++i)
      for (int j = -100; j <= 100; ++j) {
        const double v = value(c1 + i * h, c2 + j * h);
        if (v > best) best = v, b1 = c1 + i * h, b2 = c2 + j * h;
      }
    c1 = b1;
    c2 = b2;
    half = 10.0 * h;
  }
  return {c1, c2, side - c1 - c2};
}

void expectNear(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], tol) << "wheel " << i;
}

}  // namespace

// 5700 N on six wheels (950 N each, four times the RCP): the even load gives
// the front wheel F_D1 < 0, and the unconstrained optimum (mu < 0) would load
// it past the root of F_D1 (869.9 N), so F_D1 >= 0 is active at the optimum.
TEST(LoadBounds, HeavyRoverWithActiveDrawbarPullConstraintMatchesBruteForce) {
  const LoadProblem p = soilB(5700.0);
  const double even = 5700.0 / 6.0;
  ASSERT_LT(p.wheels[0].curve->evaluate(even).drawbar_pull, 0.0);  // the scenario
  const auto brute = bruteForce(p);
  const LoadSolution kkt = solveQuadraticKkt(p);
  const LoadSolution ipopt = maximizeWithIpopt(p);
  const LoadSolution slsqp = maximizeWithNlopt(p);
  expectNear(kkt.normal_loads, brute, 1e-4);  // the last grid spacing is ~1.4e-5 N
  expectNear(ipopt.normal_loads, kkt.normal_loads, 1e-5);
  expectNear(slsqp.normal_loads, kkt.normal_loads, 1e-5);
  // The front wheel sits on the root of its curve: F_D1 = 0.
  EXPECT_NEAR(kkt.drawbar_pulls[0], 0.0, 1e-9);
  EXPECT_NEAR(ipopt.drawbar_pulls[0], 0.0, 1e-6);
  EXPECT_NEAR(kkt.normal_loads[0], (0.21549 + std::sqrt(0.21549 * 0.21549 + 4 * 0.00025 * 1.73338)) / 0.0005, 1e-9);
  // Everything beats the even distribution, which has a negative front wheel.
  EXPECT_GT(ipopt.total_drawbar_pull, ipopt.uniform_total_drawbar_pull);
  EXPECT_GT(ipopt.drawbar_pulls[1], 0.0);
  EXPECT_GT(ipopt.drawbar_pulls[2], 0.0);
}

// The RCP's weight with at most 265 N per wheel: the rear wheel's optimum
// (270.7 N) is cut to the limit and its load goes to the other two.
TEST(LoadBounds, ActiveMaximumLoadMatchesBruteForce) {
  const LoadProblem p = soilB(1424.7, 265.0);
  const auto brute = bruteForce(p);
  const LoadSolution kkt = solveQuadraticKkt(p);
  expectNear(kkt.normal_loads, brute, 1e-4);
  EXPECT_DOUBLE_EQ(kkt.normal_loads[2], 265.0);
  expectNear(maximizeWithIpopt(p).normal_loads, kkt.normal_loads, 1e-5);
  expectNear(maximizeWithNlopt(p).normal_loads, kkt.normal_loads, 1e-5);
}

// A minimum load on the front wheel above its optimum (184 N) binds.
TEST(LoadBounds, ActiveMinimumLoadMatchesBruteForce) {
  LoadProblem p = soilB(1424.7);
  p.wheels[0].min_load = 200.0;
  const auto brute = bruteForce(p);
  const LoadSolution kkt = solveQuadraticKkt(p);
  expectNear(kkt.normal_loads, brute, 1e-4);
  EXPECT_DOUBLE_EQ(kkt.normal_loads[0], 200.0);
  expectNear(maximizeWithIpopt(p).normal_loads, kkt.normal_loads, 1e-5);
}

// Infeasible problems are bad input (InputError, exit 2 in the tool), found
// before any solver runs.
TEST(LoadBounds, InfeasibleProblemsAreInputErrors) {
  // Above the sum of the maxima: 6 x 200 N < 1424.7 N.
  EXPECT_THROW(maximizeWithIpopt(soilB(1424.7, 200.0)), InputError);
  EXPECT_THROW(maximizeWithNlopt(soilB(1424.7, 200.0)), InputError);
  EXPECT_THROW(solveQuadraticKkt(soilB(1424.7, 200.0)), InputError);
  // Beyond the loads at which all F_Di >= 0: 2 (869.9 + 1018.4 + 1044.7) N.
  EXPECT_THROW(maximizeWithIpopt(soilB(6000.0)), InputError);
  EXPECT_THROW(solveQuadraticKkt(soilB(6000.0)), InputError);
  // Below the sum of the minima.
  LoadProblem low = soilB(100.0);
  for (auto& g : low.wheels) g.min_load = 20.0;
  EXPECT_THROW(maximizeWithIpopt(low), InputError);
  // Not a problem at all.
  EXPECT_THROW(maximizeWithIpopt(soilB(0.0)), InputError);
  EXPECT_THROW(maximizeWithIpopt(soilB(-5.0)), InputError);
  LoadProblem crossed = soilB(1424.7);
  crossed.wheels[1].min_load = 300.0;
  crossed.wheels[1].max_load = 250.0;
  EXPECT_THROW(maximizeWithIpopt(crossed), InputError);
  LoadProblem zero = soilB(1424.7);
  zero.wheels[2].multiplicity = 0;
  EXPECT_THROW(maximizeWithIpopt(zero), InputError);
  // A curve negative everywhere cannot satisfy F_D >= 0.
  LoadProblem negative = soilB(1424.7);
  negative.wheels[0].curve = std::make_shared<PolynomialCurve>(std::vector<double>{-1.0, 0.0, -1e-4});
  EXPECT_THROW(maximizeWithIpopt(negative), InputError);
}

// Right at the edge of feasibility (every wheel at its F_D root) the solution
// is that single point.
TEST(LoadBounds, TheLargestFeasibleLoadPutsEveryWheelOnItsRoot) {
  std::vector<double> roots;
  double side = 0.0;
  const LoadProblem probe = soilB(1.0);
  for (const auto& g : probe.wheels) {
    const auto hull = g.curve->nonNegativeHull(0.0, kInf);
    ASSERT_TRUE(hull.has_value());
    roots.push_back(hull->second);
    side += hull->second;
  }
  const LoadSolution s = solveQuadraticKkt(soilB(2.0 * side));
  expectNear(s.normal_loads, roots, 1e-9);
  const LoadSolution ip = maximizeWithIpopt(soilB(2.0 * side * (1.0 - 1e-9)));
  expectNear(ip.normal_loads, roots, 1e-3);
}

// One group: the balance alone fixes the load.
TEST(LoadBounds, OneGroupIsFixedByTheLoadBalance) {
  LoadProblem p = soilB(600.0);
  p.wheels.resize(1);
  p.wheels[0].multiplicity = 4;
  EXPECT_NEAR(solveQuadraticKkt(p).normal_loads[0], 150.0, 1e-12);
  EXPECT_NEAR(maximizeWithNlopt(p).normal_loads[0], 150.0, 1e-6);
}
