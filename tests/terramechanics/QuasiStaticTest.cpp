// The quasi-static single-wheel test bed (Section 4.3.1).
#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover::terra;

namespace {
WongReeceWheel wheelOn(const char* soil, StressModel model = StressModel::WongReece) {
  WheelModelOptions opt;
  opt.stress = model;
  return WongReeceWheel(Wheel{0.175, 0.15, 0.0}, loadSoil(std::string(ROVER_SOURCE_DIR "/data/soils/") + soil), opt);
}
}  // namespace

TEST(QuasiStatic, SolvesTheLoadBalance) {
  for (auto model : {StressModel::WongReece, StressModel::Literal}) {
    const auto w = wheelOn("B.toml", model);
    for (double slip : {-0.5, 0.0, 0.3, 0.9, 1.0})
      for (double load : {1.0, 50.0, 300.0, 600.0}) {
        const auto res = solveQuasiStatic(w, load, slip);
        EXPECT_NEAR(res.forces.normal, load, 1e-9 * load);
        EXPECT_GT(res.sinkage, 0.0);
        EXPECT_LT(res.sinkage, 0.175);
        EXPECT_LE(res.iterations, 20);
        // The same state evaluated independently gives the same reactions.
        const auto f = w.evaluateAtSlip(res.sinkage, slip);
        EXPECT_DOUBLE_EQ(f.drawbar_pull, res.forces.drawbar_pull);
      }
  }
}

TEST(QuasiStatic, SinkageGrowsWithLoadAndIsSmallerOnStifferSoil) {
  const auto a = wheelOn("A.toml"), b = wheelOn("B.toml");
  double prev = 0.0;
  for (double load : {100.0, 200.0, 300.0, 400.0}) {
    const double z = solveQuasiStatic(b, load, 0.5).sinkage;
    EXPECT_GT(z, prev);
    prev = z;
    EXPECT_LT(solveQuasiStatic(a, load, 0.5).sinkage, z);  // k_phi(A) > k_phi(B)
  }
}

// The exact derivative of the discrete model (dual numbers) agrees with central differences.
TEST(QuasiStatic, NormalForceDerivativeMatchesFiniteDifferences) {
  const auto w = wheelOn("B.toml");
  for (double z : {0.005, 0.03, 0.08})
    for (double slip : {-0.4, 0.2, 0.8}) {
      double fn = 0, dfn = 0;
      normalForceAndDerivative(w, z, slip, fn, dfn);
      const double h = 1e-7;
      const double fd = (w.evaluateAtSlip(z + h, slip).normal - w.evaluateAtSlip(z - h, slip).normal) / (2 * h);
      EXPECT_NEAR(dfn, fd, 1e-5 * std::abs(fd));
      EXPECT_NEAR(fn, w.evaluateAtSlip(z, slip).normal, 1e-12 * fn);
    }
}

TEST(QuasiStatic, BadInputAndOverloadAreClearErrors) {
  const auto w = wheelOn("B.toml");
  EXPECT_THROW(solveQuasiStatic(w, 0.0, 0.5), rover::InputError);
  EXPECT_THROW(solveQuasiStatic(w, -5.0, 0.5), rover::InputError);
  EXPECT_THROW(solveQuasiStatic(w, NAN, 0.5), rover::InputError);
  EXPECT_THROW(solveQuasiStatic(w, 100.0, 1.5), rover::InputError);
  const double cap = loadCapacity(w, 0.5);
  EXPECT_NO_THROW(solveQuasiStatic(w, 0.99 * cap, 0.5));
  try {
    solveQuasiStatic(w, 1.01 * cap, 0.5);
    FAIL() << "expected ComputationError";
  } catch (const rover::ComputationError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot carry"), std::string::npos);
  }
}
