// Published numbers: the thesis's fitted F_D-vs-F_n polynomials (Section 4.12.2,
// below Table 4.12 for soil B at 50 % slip, and for soil A at 60 % slip, passes
// 1-3 with the multipass soil of Table 4.11), and the shape of Figs. 4.3 / 4.4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover::terra;

namespace {
struct ThesisCurve {
  const char* soil;
  double slip;
  int pass;
  double c2, c1, c0;  // F_D = c2 F_n^2 + c1 F_n + c0
};
// Section 4.12.2 (the printed coefficients).
const ThesisCurve kCurves[] = {
    {"B.toml", 0.5, 1, -0.00025, 0.21549, 1.73338}, {"B.toml", 0.5, 2, -0.00025, 0.25236, 2.28688},
    {"B.toml", 0.5, 3, -0.00025, 0.25884, 2.42841}, {"A.toml", 0.6, 1, -0.00016, 0.25183, 0.21912},
    {"A.toml", 0.6, 2, -0.00016, 0.29135, 0.56284}, {"A.toml", 0.6, 3, -0.00016, 0.29848, 0.66572},
};
const Wheel kRcpWheel{0.175, 0.15, 0.0};

Soil soil(const char* file) { return loadSoil(std::string(ROVER_SOURCE_DIR "/data/soils/") + file); }

double drawbarPull(const Soil& untouched, double slip, int pass, double load, StressModel model) {
  WheelModelOptions opt;
  opt.stress = model;
  const WongReeceWheel w(kRcpWheel, multipassSoil(untouched, pass - 1, slip), opt);
  return solveQuasiStatic(w, load, slip).forces.drawbar_pull;
}
}  // namespace

// Default model (Wong-Reece rear region, a0 = 0.4, a1 = 0.3, moduli follow the
// density): within 3 % of the thesis polynomials, or 2 N where F_D is small.
TEST(ThesisCurves, DefaultModelReproducesSection4122Polynomials) {
  for (const auto& c : kCurves) {
    const Soil s = soil(c.soil);
    for (double fn : {100.0, 200.0, 300.0, 400.0, 500.0}) {
      const double thesis = c.c2 * fn * fn + c.c1 * fn + c.c0;
      const double ours = drawbarPull(s, c.slip, c.pass, fn, StressModel::WongReece);
      EXPECT_NEAR(ours, thesis, std::max(0.03 * std::abs(thesis), 2.0))
          << c.soil << " slip " << c.slip << " pass " << c.pass << " F_n " << fn;
    }
  }
}

// The literal Eq. (3.11) (peak at the bottom) is far from the thesis's curves:
// this is why the rear-region form is the default (see README).
TEST(ThesisCurves, LiteralModelDoesNotReproduceThem) {
  for (const auto& c : kCurves) {
    if (c.pass != 1) continue;
    const Soil s = soil(c.soil);
    const double fn = 300.0;
    const double thesis = c.c2 * fn * fn + c.c1 * fn + c.c0;
    EXPECT_GT(drawbarPull(s, c.slip, 1, fn, StressModel::Literal), 1.3 * thesis) << c.soil;
  }
}

// With c and K alone following the compaction, passes 2-3 fall visibly below the thesis.
TEST(ThesisCurves, MultipassCurvesNeedModuliFollowingTheDensity) {
  Soil s = soil("B.toml");
  s.multipass.moduli_follow_density = false;
  const auto& c = kCurves[2];  // soil B, 50 %, pass 3
  const double fn = 500.0;
  const double thesis = c.c2 * fn * fn + c.c1 * fn + c.c0;
  EXPECT_LT(drawbarPull(s, c.slip, c.pass, fn, StressModel::WongReece), thesis - 5.0);
}

// Figs. 4.3 and 4.4: practically linear at low load, increasingly sublinear at
// high load and high slip, more so for soil B (lower k_phi).
TEST(ThesisCurves, ShapeOfFigures43And44) {
  const Soil a = soil("A.toml"), b = soil("B.toml");
  std::vector<double> loads;
  for (double w = 50.0; w <= 600.0; w += 50.0) loads.push_back(w);
  auto curve = [&](const Soil& s, double slip) {
    std::vector<double> fd;
    for (double w : loads) fd.push_back(drawbarPull(s, slip, 1, w, StressModel::WongReece));
    return fd;
  };
  auto meanSecondDifference = [](const std::vector<double>& y) {
    double sum = 0.0;
    for (std::size_t i = 1; i + 1 < y.size(); ++i) sum += y[i + 1] - 2 * y[i] + y[i - 1];
    return sum / static_cast<double>(y.size() - 2);
  };
  for (double slip : {0.4, 0.5, 0.6, 0.7, 0.8, 0.9}) {
    const auto fa = curve(a, slip), fb = curve(b, slip);
    for (std::size_t i = 1; i + 1 < loads.size(); ++i) {
      EXPECT_LT(fa[i + 1] - 2 * fa[i] + fa[i - 1], 0.0) << "soil A slip " << slip << " load " << loads[i];
      EXPECT_LT(fb[i + 1] - 2 * fb[i] + fb[i - 1], 0.0) << "soil B slip " << slip << " load " << loads[i];
    }
    EXPECT_LT(meanSecondDifference(fb), meanSecondDifference(fa)) << "slip " << slip;
    // Practically linear at low load: the slope over the first three points varies by < 15 %.
    const double s1 = fa[1] - fa[0], s2 = fa[2] - fa[1];
    EXPECT_LT(std::abs(s2 - s1), 0.15 * std::abs(s1)) << "slip " << slip;
  }
  // Higher slip bends more (soil B at 300-600 N).
  const auto low = curve(b, 0.3), high = curve(b, 0.9);
  EXPECT_LT(meanSecondDifference(high), meanSecondDifference(low));
}
