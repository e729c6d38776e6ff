// The load-distribution maximization (Eq. 4.11) on the thesis's own printed
// quadratics (Section 4.12.2, under Table 4.12 and before Table 4.13): the
// Ipopt driver against the exact KKT solution, the NLopt cross-checks, and the
// consistency of Tables 4.12 and 4.13 with those polynomials and Eq. (4.12).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "rover/core/Error.hpp"
#include "rover/optimize/loads/IpoptLoadSolver.hpp"
#include "rover/optimize/loads/MultipassCurves.hpp"
#include "rover/optimize/loads/NloptLoadSolver.hpp"
#include "rover/optimize/loads/QuadraticKkt.hpp"

using namespace rover;
using namespace rover::opt;

namespace {

using Coefficients = std::vector<std::vector<double>>;

// Soil "B", 50 % slip (printed under Table 4.12) and soil "A", 60 % slip
// (printed before Table 4.13); c0, c1, c2 of passes 1-3.
const Coefficients kSoilB = {{1.73338, 0.21549, -0.00025}, {2.28688, 0.25236, -0.00025}, {2.42841, 0.25884, -0.00025}};
const Coefficients kSoilA = {{0.21912, 0.25183, -0.00016}, {0.56284, 0.29135, -0.00016}, {0.66572, 0.29848, -0.00016}};
// Tables 4.12 and 4.13: F_n1, F_n2, F_n3 [N].
const std::vector<double> kTable412 = {181.5, 259.1, 271.8};
const std::vector<double> kTable413 = {152.2, 270.5, 289.7};
constexpr double kRcpWeight = 1424.7;  // Eq. (4.12) [N]

LoadProblem rcp(const Coefficients& c, double total = kRcpWeight, double max_load = 600.0) {
  std::vector<std::shared_ptr<const DrawbarPullCurve>> curves;
  for (const auto& k : c) curves.push_back(std::make_shared<PolynomialCurve>(k));
  return trainProblem(curves, 2, total, max_load);
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

// Done-when criterion: the driver's optimum matches the analytic KKT solution
// of the thesis's printed quadratics to 1e-6 N.
TEST(LoadThesisPolynomials, IpoptMatchesTheExactKktSolutionTo1e6N) {
  for (const auto* c : {&kSoilB, &kSoilA}) {
    const LoadProblem p = rcp(*c);
    const LoadSolution kkt = solveQuadraticKkt(p);
    const LoadSolution ipopt = maximizeWithIpopt(p);
    EXPECT_EQ(ipopt.status, "Solve_Succeeded");
    EXPECT_LT(maxDifference(ipopt.normal_loads, kkt.normal_loads), 1e-6);
    EXPECT_NEAR(ipopt.total_drawbar_pull, kkt.total_drawbar_pull, 1e-9);
    // Ipopt's multiplier of the load balance is the KKT mu.
    EXPECT_NEAR(ipopt.marginal_drawbar_pull, kkt.marginal_drawbar_pull, 1e-9);
  }
}

// The KKT solution itself, checked against its defining conditions with no
// solver involved: stationarity c1_i + 2 c2 F_ni = mu on every (free) wheel and
// the load balance of Eq. (4.12), plus closed form with a common c2:
// F_ni = (c1_i - mu) / (2 |c2|), mu = (sum c1 - |c2| w_t) / 3 (two wheels per group).
TEST(LoadThesisPolynomials, KktSolutionSatisfiesStationarityAndTheLoadBalance) {
  for (const auto* c : {&kSoilB, &kSoilA}) {
    const LoadSolution s = solveQuadraticKkt(rcp(*c));
    const double mu = s.marginal_drawbar_pull;
    double sum = 0.0, sum_c1 = 0.0;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR((*c)[i][1] + 2.0 * (*c)[i][2] * s.normal_loads[i], mu, 1e-14);
      sum += 2.0 * s.normal_loads[i];
      sum_c1 += (*c)[i][1];
    }
    EXPECT_NEAR(sum, kRcpWeight, 1e-10);
    const double a = -(*c)[0][2];
    const double mu_closed = (sum_c1 - a * kRcpWeight) / 3.0;
    EXPECT_NEAR(mu, mu_closed, 1e-14);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.normal_loads[i], ((*c)[i][1] - mu_closed) / (2.0 * a), 1e-9);
    EXPECT_EQ(s.status, "exact");
  }
}

// The exact optimum of the printed soil-B quadratics (worked by hand:
// mu = 0.123505, F_n = 183.970, 257.710, 270.670 N) and of soil A
// (mu = 0.2045687, F_n = 147.690, 271.190, 293.471 N).
TEST(LoadThesisPolynomials, ExactOptimaOfThePrintedQuadratics) {
  const LoadSolution b = solveQuadraticKkt(rcp(kSoilB));
  EXPECT_NEAR(b.marginal_drawbar_pull, 0.123505, 1e-6);
  EXPECT_NEAR(b.normal_loads[0], 183.970, 1e-3);
  EXPECT_NEAR(b.normal_loads[1], 257.710, 1e-3);
  EXPECT_NEAR(b.normal_loads[2], 270.670, 1e-3);
  const LoadSolution a = solveQuadraticKkt(rcp(kSoilA));
  EXPECT_NEAR(a.normal_loads[0], 147.690, 1e-3);
  EXPECT_NEAR(a.normal_loads[1], 271.190, 1e-3);
  EXPECT_NEAR(a.normal_loads[2], 293.471, 1e-3);
  // The optimum shifts load rearward and beats the even distribution.
  for (const auto* s : {&b, &a}) {
    EXPECT_LT(s->normal_loads[0], s->normal_loads[1]);
    EXPECT_LT(s->normal_loads[1], s->normal_loads[2]);
    EXPECT_GT(s->gain, 0.0);
  }
}

// The NLopt cross-checks find the same optimum: SLSQP with the exact
// gradients to 1e-6 N, derivative-free COBYLA to 1e-3 N.
TEST(LoadThesisPolynomials, NloptSlsqpAndCobylaAgreeWithKkt) {
  for (const auto* c : {&kSoilB, &kSoilA}) {
    const LoadProblem p = rcp(*c);
    const LoadSolution kkt = solveQuadraticKkt(p);
    const LoadSolution slsqp = maximizeWithNlopt(p);
    EXPECT_LT(maxDifference(slsqp.normal_loads, kkt.normal_loads), 1e-6);
    NloptLoadOptions o;
    o.algorithm = NloptAlgorithm::Cobyla;
    const LoadSolution cobyla = maximizeWithNlopt(p, o);
    EXPECT_LT(maxDifference(cobyla.normal_loads, kkt.normal_loads), 1e-3);
    EXPECT_EQ(cobyla.solver, "nlopt-cobyla");
  }
}

// Ipopt with the quasi-Newton Hessian reaches the same point (the exact
// Hessian is not what makes the answer right, only faster).
TEST(LoadThesisPolynomials, LimitedMemoryHessianGivesTheSameOptimum) {
  const LoadProblem p = rcp(kSoilB);
  IpoptLoadOptions o;
  o.exact_hessian = false;
  EXPECT_LT(maxDifference(maximizeWithIpopt(p, o).normal_loads, solveQuadraticKkt(p).normal_loads), 1e-6);
}

// Tables 4.12 and 4.13 against Eq. (4.12): both tables sum to 712.4 N per
// side, 2 x 712.4 = 1424.8 N, i.e. 1424.7 N within the table's rounding to
// 0.1 N (three rounded entries: at most 0.15 N off per side).
TEST(LoadThesisPolynomials, TablesSatisfyTheLoadBalanceWithinTheirRounding) {
  for (const auto* t : {&kTable412, &kTable413}) {
    const double side = (*t)[0] + (*t)[1] + (*t)[2];
    EXPECT_NEAR(2.0 * side, kRcpWeight, 2.0 * 0.15);
  }
}

// The thesis's NFDs are the sample form of Eq. (4.2) over the six wheels:
// 43.7 N (Table 4.12) and 66.6 N (Table 4.13); the population form gives 39.9
// and 60.8 N. Computed here through the multiplicity of the load problem.
TEST(LoadThesisPolynomials, ThesisNfdsAreTheSampleFormOverSixWheels) {
  const LoadSolution b = evaluateDistribution(rcp(kSoilB), kTable412);
  EXPECT_NEAR(b.nfd_sample, 43.7, 0.05);
  EXPECT_NEAR(b.nfd_population, 39.9, 0.05);
  const LoadSolution a = evaluateDistribution(rcp(kSoilA), kTable413);
  EXPECT_NEAR(a.nfd_sample, 66.6, 0.05);
  EXPECT_NEAR(a.nfd_population, 60.8, 0.05);
  // sample = sqrt(M / (M - 1)) population, M = 6.
  EXPECT_NEAR(b.nfd_sample, std::sqrt(6.0 / 5.0) * b.nfd_population, 1e-12);
}

// The printed quadratics' exact optimum differs from the tables by up to
// 2.5 N (soil B) and 4.5 N (soil A). The difference is the rounding of the
// printed c2 to one significant digit (-0.00025, -0.00016): on the free
// wheels F_ni = (c1_i - mu) / (2 |c2_i|), so a 2-3 % change of c2 moves the
// loads by a few newtons. There are c2_i that round to the printed values
// (|c2_i - c2| <= 0.5e-5) whose exact optimum is the table: from the table's
// F_ni, each mu gives c2_i = (mu - c1_i) / (2 F_ni); the admissible mu form an
// interval, and any mu in it reproduces the table exactly.
TEST(LoadThesisPolynomials, TablesAreExactOptimaOfQuadraticsThatRoundToThePrintedOnes) {
  struct Case {
    const Coefficients* c;
    const std::vector<double>* table;
    double max_printed_gap;
  };
  for (const Case& k : {Case{&kSoilB, &kTable412, 2.5}, Case{&kSoilA, &kTable413, 4.6}}) {
    const auto& c = *k.c;
    const auto& t = *k.table;
    const LoadSolution printed = solveQuadraticKkt(rcp(c));
    EXPECT_LT(maxDifference(printed.normal_loads, t), k.max_printed_gap);
    EXPECT_GT(maxDifference(printed.normal_loads, t), 1.0);  // the gap is real, not print noise
    // Admissible mu: c2_i = (mu - c1_i) / (2 F_ni) within the rounding interval.
    double mu_lo = -1e9, mu_hi = 1e9;
    for (int i = 0; i < 3; ++i) {
      const double c2 = c[i][2];
      mu_lo = std::max(mu_lo, c[i][1] + 2.0 * t[i] * (c2 - 0.5e-5));
      mu_hi = std::min(mu_hi, c[i][1] + 2.0 * t[i] * (c2 + 0.5e-5));
    }
    ASSERT_LT(mu_lo, mu_hi) << "no quadratics within the rounding reproduce the table";
    const double mu = 0.5 * (mu_lo + mu_hi);
    Coefficients adjusted = c;
    for (int i = 0; i < 3; ++i) {
      adjusted[i][2] = (mu - c[i][1]) / (2.0 * t[i]);
      EXPECT_NEAR(adjusted[i][2], c[i][2], 0.5e-5);
    }
    // The table's own sum (712.4 N per side) is the load balance of these
    // quadratics' optimum.
    const double side = t[0] + t[1] + t[2];
    const LoadSolution s = solveQuadraticKkt(rcp(adjusted, 2.0 * side));
    EXPECT_LT(maxDifference(s.normal_loads, t), 1e-9);
  }
}

TEST(LoadThesisPolynomials, KktRefusesNonQuadraticOrConvexCurves) {
  Coefficients cubic = kSoilB;
  cubic[0].push_back(1e-9);
  EXPECT_THROW(solveQuadraticKkt(rcp(cubic)), InputError);
  Coefficients convex = kSoilB;
  convex[1][2] = 1e-4;
  EXPECT_THROW(solveQuadraticKkt(rcp(convex)), InputError);
  // Trailing zero coefficients are not a higher degree.
  Coefficients padded = kSoilB;
  for (auto& c : padded) c.push_back(0.0);
  EXPECT_LT(maxDifference(solveQuadraticKkt(rcp(padded)).normal_loads, solveQuadraticKkt(rcp(kSoilB)).normal_loads),
            1e-12);
}

// Ipopt reads ./ipopt.opt by default; the driver must not: a stray options
// file in the working directory (here one that allows a single iteration)
// would otherwise change or break every answer.
TEST(LoadThesisPolynomials, IgnoresAnIpoptOptionsFileInTheWorkingDirectory) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rover_ipopt_opt_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "ipopt.opt") << "max_iter 1\nprint_level 5\n";
  const fs::path here = fs::current_path();
  fs::current_path(dir);
  LoadSolution s;
  EXPECT_NO_THROW(s = maximizeWithIpopt(rcp(kSoilB)));
  fs::current_path(here);
  fs::remove_all(dir);
  EXPECT_LT(maxDifference(s.normal_loads, solveQuadraticKkt(rcp(kSoilB)).normal_loads), 1e-6);
}
