// The thesis's three steps (Section 4.12.2) with our own terramechanics:
// per-pass F_D-vs-F_n curves from the quasi-static test bed, quadratic fits,
// maximization; and, beyond the thesis, the maximization on the wheel model
// itself. Qualitative result of the thesis (soil B at 50 % slip, soil A at
// 60 %): the optimum shifts load rearward and beats the even distribution;
// the verification of Fig. 4.49 on the three-axle abstraction.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "rover/optimize/loads/IpoptLoadSolver.hpp"
#include "rover/optimize/loads/MultipassAnalysis.hpp"
#include "rover/optimize/loads/MultipassCurves.hpp"
#include "rover/optimize/loads/NfdFamily.hpp"
#include "rover/optimize/loads/NloptLoadSolver.hpp"
#include "rover/optimize/loads/QuadraticKkt.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/terramechanics/SoilFile.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace multipass_optimum_test {

using namespace rover;
using namespace rover::opt;

namespace {

const terra::Wheel kRcpWheel{0.175, 0.15, 0.0};
constexpr double kRcpWeight = 1424.7;  // Eq. (4.12)

struct Case {
  const char* soil;
  double slip;
  std::vector<double> table;  // Table 4.12 / 4.13
  std::vector<std::vector<double>> printed;  // the thesis's polynomials
};
const std::vector<Case> kCases = {
    {"B", 0.5, {181.5, 259.1, 271.8},
     {{1.73338, 0.21549, -0.00025}, {2.28688, 0.25236, -0.00025}, {2.42841, 0.25884, -0.00025}}},
    {"A", 0.6, {152.2, 270.5, 289.7},
     {{0.21912, 0.25183, -0.00016}, {0.56284, 0.29135, -0.00016}, {0.66572, 0.29848, -0.00016}}}};

terra::Soil soil(const std::string& name) {
  return terra::loadSoil(std::string(ROVER_SOURCE_DIR) + "/data/soils/" + name + ".toml");
}

/// The study's default sample loads: 50..600 N in steps of 50 N.
std::vector<double> sampleLoads(double step = 50.0) {
  std::vector<double> l;
  for (double x = step; x <= 600.0 + 1e-9; x += step) l.push_back(x);
  return l;
}

LoadProblem fittedProblem(const Case& c, double step = 50.0) {
  const auto fits = fitPassCurves(samplePassCurves(kRcpWheel, soil(c.soil), c.slip, 3, sampleLoads(step)), 2);
  std::vector<std::shared_ptr<const DrawbarPullCurve>> curves;
  for (const auto& f : fits) curves.push_back(std::make_shared<PolynomialCurve>(f.coefficients));
  return trainProblem(curves, 2, kRcpWeight, 600.0);
}

LoadProblem modelProblem(const Case& c) {
  std::vector<std::shared_ptr<const DrawbarPullCurve>> curves;
  for (int k = 1; k <= 3; ++k)
    curves.push_back(std::make_shared<QuasiStaticCurve>(passWheel(kRcpWheel, soil(c.soil), k, c.slip), c.slip));
  return trainProblem(curves, 2, kRcpWeight, 600.0);
}

}  // namespace

// Our own per-pass curves sampled every 50 N up to 600 N (the study's
// default), fitted by quadratics: the optimum reproduces Tables 4.12 and 4.13
// within 0.6 N and the thesis's NFDs (43.7 and 66.6 N, sample form) within
// 0.5 N; the coefficients are within 1.5 % (c1), 3 % (c2) and 0.7 N (c0, an
// extrapolation to F_n = 0) of the printed ones.
TEST(MultipassOptimum, OwnFitsReproduceTheThesisTablesAndNfds) {
  const double nfd[] = {43.7, 66.6};
  for (std::size_t n = 0; n < kCases.size(); ++n) {
    const auto& c = kCases[n];
    const LoadProblem p = fittedProblem(c);
    for (int k = 0; k < 3; ++k) {
      const auto& own = static_cast<const PolynomialCurve&>(*p.wheels[k].curve).coefficients();
      EXPECT_NEAR(own[0], c.printed[k][0], 0.7) << c.soil << " pass " << k + 1;
      EXPECT_NEAR(own[1], c.printed[k][1], 0.015 * c.printed[k][1]) << c.soil << " pass " << k + 1;
      EXPECT_NEAR(own[2], c.printed[k][2], 0.03 * std::abs(c.printed[k][2])) << c.soil << " pass " << k + 1;
    }
    const LoadSolution s = maximizeWithIpopt(p);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.normal_loads[k], c.table[k], 0.6) << c.soil << " wheel " << k + 1;
    EXPECT_NEAR(s.nfd_sample, nfd[n], 0.5) << c.soil;
  }
}

// Sampled every 20 N instead, the fits match the printed polynomials more
// closely (c0 within 0.05 N, c1 within 0.4 %, c2 within 5 %) and the optimum
// stays within 1.5 N of the tables: the sampling grid of the thesis is not
// printed, and the optimum is this sensitive to it.
TEST(MultipassOptimum, FinerSamplingMatchesThePrintedPolynomialsMoreClosely) {
  for (const auto& c : kCases) {
    const LoadProblem p = fittedProblem(c, 20.0);
    for (int k = 0; k < 3; ++k) {
      const auto& own = static_cast<const PolynomialCurve&>(*p.wheels[k].curve).coefficients();
      EXPECT_NEAR(own[0], c.printed[k][0], 0.05) << c.soil << " pass " << k + 1;
      EXPECT_NEAR(own[1], c.printed[k][1], 0.004 * c.printed[k][1]) << c.soil << " pass " << k + 1;
      EXPECT_NEAR(own[2], c.printed[k][2], 0.05 * std::abs(c.printed[k][2])) << c.soil << " pass " << k + 1;
    }
    const LoadSolution s = maximizeWithIpopt(p);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.normal_loads[k], c.table[k], 1.5) << c.soil << " wheel " << k + 1;
  }
}

// Done-when criterion: with curves from our own terramechanics the optimum
// shifts load rearward (F_n1 < F_n2 < F_n3) and beats the even distribution,
// with either objective source; Ipopt, NLopt (and KKT for the fits) agree.
TEST(MultipassOptimum, OptimumShiftsLoadRearwardAndBeatsTheEvenDistribution) {
  for (const auto& c : kCases) {
    const LoadProblem fitted = fittedProblem(c);
    const LoadProblem model = modelProblem(c);
    const LoadSolution fit_opt = maximizeWithIpopt(fitted);
    const LoadSolution model_opt = maximizeWithIpopt(model);
    for (const auto* s : {&fit_opt, &model_opt}) {
      EXPECT_LT(s->normal_loads[0], s->normal_loads[1]) << c.soil;
      EXPECT_LT(s->normal_loads[1], s->normal_loads[2]) << c.soil;
      EXPECT_GT(s->gain, 0.5) << c.soil;  // N, whole rover
      EXPECT_NEAR(2.0 * (s->normal_loads[0] + s->normal_loads[1] + s->normal_loads[2]), kRcpWeight, 1e-8);
    }
    const LoadSolution kkt = solveQuadraticKkt(fitted);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(fit_opt.normal_loads[k], kkt.normal_loads[k], 1e-6);
    // The model source with NLopt's SLSQP and with Ipopt's quasi-Newton Hessian.
    const LoadSolution model_slsqp = maximizeWithNlopt(model);
    IpoptLoadOptions lbfgs;
    lbfgs.exact_hessian = false;
    const LoadSolution model_lbfgs = maximizeWithIpopt(model, lbfgs);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(model_slsqp.normal_loads[k], model_opt.normal_loads[k], 1e-4);
      EXPECT_NEAR(model_lbfgs.normal_loads[k], model_opt.normal_loads[k], 1e-4);
    }
    // Stationarity on the model: every wheel's dF_D/dW equals the multiplier.
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(model.wheels[k].curve->evaluate(model_opt.normal_loads[k]).slope, model_opt.marginal_drawbar_pull,
                  1e-8);
    // The fit-based optimum, judged by the model, is no better than the
    // model-based one (and close to it: the fits are good).
    const double model_at_fit = evaluateDistribution(model, fit_opt.normal_loads).total_drawbar_pull;
    EXPECT_LE(model_at_fit, model_opt.total_drawbar_pull + 1e-9);
    EXPECT_GT(model_at_fit, model_opt.total_drawbar_pull - 0.5);
  }
}

// Fig. 4.49 on the three-axle abstraction, judged by the wheel model: along
// the line from the even distribution (NFD = 0) through the optimum the total
// drawbar pull peaks at the optimum (t = 1), and over all distributions of a
// given NFD the best total peaks at the optimum's NFD, with the optimum's
// distribution -- not at NFD = 0.
TEST(MultipassOptimum, TotalDrawbarPullOverNfdFamiliesPeaksAtTheOptimum) {
  for (const auto& c : kCases) {
    const LoadProblem model = modelProblem(c);
    const LoadSolution opt = maximizeWithIpopt(model);
    std::vector<double> ts;
    for (int k = -40; k <= 100; ++k) ts.push_back(k / 40.0);  // t in [-1, 2.5], exact at 0 and 1
    const auto line = lineFamily(model, opt.normal_loads, ts);
    ASSERT_GT(line.size(), 100u);
    const auto best = std::max_element(line.begin(), line.end(), [](const auto& a, const auto& b) {
      return a.total_drawbar_pull < b.total_drawbar_pull;
    });
    EXPECT_DOUBLE_EQ(best->t, 1.0) << c.soil;
    EXPECT_NEAR(best->nfd_sample, opt.nfd_sample, 1e-9);
    // NFD = 0 (t = 0) is worse; so is moving the load forward (t < 0).
    for (const auto& f : line) {
      if (f.t == 0.0) {
        EXPECT_NEAR(f.total_drawbar_pull, opt.uniform_total_drawbar_pull, 1e-9);
      } else if (f.t < 0.0) {
        EXPECT_LT(f.total_drawbar_pull, opt.uniform_total_drawbar_pull);
      }
    }

    // Envelope: NFD 0..80 N (population) in 1 N steps, plus the optimum's own.
    std::vector<double> etas;
    for (int k = 0; k <= 80; ++k) etas.push_back(k);
    etas.push_back(opt.nfd_population);
    const auto env = nfdEnvelope(model, etas, 360);
    const EnvelopePoint& at_opt = env.back();
    for (const auto& e : env) EXPECT_LE(e.best_total, at_opt.best_total + 1e-7) << c.soil << " NFD " << e.nfd_population;
    EXPECT_NEAR(at_opt.best_total, opt.total_drawbar_pull, 1e-7);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(at_opt.best_loads[k], opt.normal_loads[k], 1e-3);
    EXPECT_LT(env.front().best_total, at_opt.best_total - 0.5);  // NFD = 0 is clearly worse
    EXPECT_NEAR(env.front().best_total, opt.uniform_total_drawbar_pull, 1e-9);
    // Every distribution of an NFD has the same total load (the circle lies in the balance plane).
    for (const auto& e : env) {
      double sum = 0.0;
      for (double x : e.best_loads) sum += 2.0 * x;
      EXPECT_NEAR(sum, kRcpWeight, 1e-9);
    }
  }
}

// The study's pipeline in one call (MultipassAnalysis.hpp): every cross-check
// it reports holds, and it agrees with the steps run one by one above.
TEST(MultipassOptimum, AnalysisPipelineReportsConsistentChecks) {
  for (const auto& c : kCases) {
    MultipassCase mc;
    mc.wheel = kRcpWheel;
    mc.soil = soil(c.soil);
    mc.slip = c.slip;
    mc.sample_loads = sampleLoads();
    for (int k = -4; k <= 10; ++k) mc.family_t.push_back(k / 4.0);
    for (int k = 0; k <= 20; ++k) mc.envelope_nfds.push_back(5.0 * k);  // sample form
    mc.envelope_samples = 180;
    const MultipassAnalysis a = analyzeMultipass(mc);
    ASSERT_EQ(a.samples.size(), 3u);
    ASSERT_EQ(a.samples[0].normal_loads.size(), 12u);
    EXPECT_LT(a.fit.kkt_max_difference, 1e-6);
    EXPECT_LT(a.fit.nlopt_max_difference, 1e-5);
    EXPECT_LT(a.model.nlopt_max_difference, 1e-4);
    EXPECT_TRUE(a.fit.rearward);
    EXPECT_TRUE(a.model.rearward);
    const LoadSolution direct = maximizeWithIpopt(modelProblem(c));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.model.ipopt.normal_loads[k], direct.normal_loads[k], 1e-9);
    EXPECT_NEAR(a.model_line_peak_t, 1.0, 1e-4);
    EXPECT_NEAR(a.envelope_peak_nfd_sample, a.model.ipopt.nfd_sample, 1e-2);
    EXPECT_NEAR(a.envelope_peak_total, a.model.ipopt.total_drawbar_pull, 1e-7);
    EXPECT_LT(a.envelope_peak_distance, 0.05);
    EXPECT_GT(a.optimum_distance, 1.0);  // the fit moves the optimum by newtons...
    EXPECT_LT(a.model.ipopt.total_drawbar_pull - a.model_total_at_fit_optimum, 0.2);  // ...but costs little
    EXPECT_EQ(a.envelope.size(), 21u);
    EXPECT_EQ(a.model_line.size(), 15u);
  }
}

}  // namespace multipass_optimum_test
