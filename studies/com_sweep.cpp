// com_sweep: the centre-of-mass study of thesis Sections 3.4.3 and 3.5
// (Fig. 3.7). The Juno-like rover with both wheels of a side coupled (same
// omega), its main body's CoM moved along the body axis; per soil and CoM
// offset:
//   predictive  the drawbar-pull run (simulateCoupledDrawbarPull): both axles
//               roll at omega with slip i, the load the rover carries at
//               constant speed is the net tangential force F_u1 + F_u2;
//   observative the normal reactions of Eqs. (3.19)/(3.25)-(3.26) at the
//               given acceleration (0: constant speed).
// Report: Fig. 3.7 (a) normal forces of both models, (b) net tangential force
// per soil, with the offsets where the normal forces are equal; the rank
// correlation per soil of the normal-force balance -|lambda_v1 - lambda_v2|
// with the predictive net tangential force (trend_agreement.csv); key numbers.
//
// Choices where the thesis is silent: the rover (data/rovers/juno.toml), the
// soil (Table 3.1 and the variants of alpha_sweep; Juno's soil is not given),
// slip 0.2 at omega = 0.5 rad/s (the experiment's wheel speed), offsets
// -0.6..0.8 m (both axles stay loaded), the drawbar load acting at G.
#include <algorithm>
#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/ModelComparison.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter3/Chapter3Study.hpp"

using namespace rover;
namespace ch3 = rover::study::chapter3;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace com_sweep_study {
namespace {

std::vector<double> range(double first, double step, int count) {
  std::vector<double> v;
  for (int k = 0; k < count; ++k) v.push_back(std::round((first + k * step) * 1e9) / 1e9);
  return v;
}

struct ComSweep : study::Study {
  study::StudyInfo info() const override {
    return {"com_sweep",
            "CoM position of the coupled-wheel (Juno-like) rover: normal forces of both models, predictive net "
            "tangential force",
            "Fig. 3.7"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "juno", "-", "rover file: name in data/rovers/ or path");
    ch3::declareSoilVariants(p, "base soil: name in data/soils/ or path");
    p.addNumbers("offsets", range(-0.6, 0.1, 15), "m",
                 "CoM offset of the main body forward of the axles' midpoint (b1 = L/2 - d, b2 = L/2 + d)")
        .atLeast(-5)
        .atMost(5);
    p.addNumber("slip", 0.2, "-", "slip i of both coupled axles").atLeast(0).below(1);
    p.addNumber("omega", 0.5, "rad/s", "wheel rolling rate (Juno experiment: 0.5 rad/s)").atLeast(0.01).atMost(20);
    p.addNumber("acceleration", 0.0, "m/s^2", "x_G'' of the observative model (0: constant speed)")
        .atLeast(-20)
        .atMost(20);
    ch3::declareDrawbarRun(p);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const ch3::RoverOnSoils setup = ch3::loadRoverOnSoils(p);
    const rovers::PlanarRoverParameters params = setup.rover.rover();
    for (double d : p.numbers("offsets"))
      if (std::abs(d) >= 0.5 * params.wheelbase())
        throw InputError("parameter 'offsets': " + formatNumber(d) + " m puts the CoM outside the wheelbase (L = " +
                         formatNumber(params.wheelbase()) + " m)");
    rovers::DrawbarRunOptions o = ch3::drawbarRunOptions(p);
    o.slip = p.number("slip");
    const double a = p.number("acceleration");
    study::Plan plan;
    plan.inputs = setup.inputs();
    plan.sweep = opt::Sweep::grid({setup.soilDimension(), opt::numbers("com_offset_m", p.numbers("offsets"))});
    plan.outputs = opt::coupledComparisonColumns();
    plan.evaluate = [setup, o, a, params](const opt::Point& x) {
      const rovers::PlanarRoverParameters q = rovers::withCentreOfMassOffset(params, x.number("com_offset_m"));
      return opt::coupledComparisonOutputs(opt::compareCoupled(q, setup.contact(x), o, a));
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const ch3::SoilCurves series(r.results(), "com_offset_m");
    const std::vector<std::string>& soils = series.soils();
    if (soils.empty()) return;
    const std::string& base = soils.front();
    auto crossing = [&](const std::string& soil, const std::string& col) {
      return opt::zeroCrossing(series.xy(soil, col));
    };
    // Offset of the largest net tangential force: the best grid point refined
    // by the parabola through it and its neighbours.
    auto argmax = [&](const std::string& soil) {
      const opt::XY xy = series.xy(soil, "net_tangential_N");
      if (xy.x.empty()) return std::make_pair(std::nan(""), std::nan(""));
      const std::size_t k = std::max_element(xy.y.begin(), xy.y.end()) - xy.y.begin();
      if (k == 0 || k + 1 == xy.x.size()) return std::make_pair(xy.x[k], xy.y[k]);
      const double x0 = xy.x[k - 1], x1 = xy.x[k], x2 = xy.x[k + 1];
      const double y0 = xy.y[k - 1], y1 = xy.y[k], y2 = xy.y[k + 1];
      const double den = (x0 - x1) * (x0 - x2) * (x1 - x2);
      const double A = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
      const double B = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
      if (!(A < 0.0)) return std::make_pair(x1, y1);
      const double xv = -B / (2 * A);
      return std::make_pair(xv, y1);
    };
    const std::string slip = formatNumber(r.params().number("slip"));
    {
      PlotSpec s;
      s.title = "Fig. 3.7a: normal forces vs CoM offset, soil " + base + ", slip " + slip +
                " (vertical lines: equal normal forces, observative dashed, predictive solid)";
      s.xlabel = "CoM offset forward of the axles' midpoint [m]";
      s.ylabel = "Normal force per axle [N]";
      s.series = {series(base, "F_v1_N", "front F_v1 (predictive)", 1), series(base, "F_v2_N", "rear F_v2 (predictive)", 1),
                  series(base, "lambda_v1_N", "front lambda_v1 (observative)", 2),
                  series(base, "lambda_v2_N", "rear lambda_v2 (observative)", 2)};
      const double xo = crossing(base, "normal_difference_obs_N"), xp = crossing(base, "normal_difference_pred_N");
      if (std::isfinite(xo))
        s.extra.push_back("set arrow from " + formatNumber(xo) + ", graph 0 to " + formatNumber(xo) +
                          ", graph 1 nohead dt 2");
      if (std::isfinite(xp))
        s.extra.push_back("set arrow from " + formatNumber(xp) + ", graph 0 to " + formatNumber(xp) +
                          ", graph 1 nohead dt 1");
      r.plot("fig3_7a_normal", s);
    }
    {
      PlotSpec s;
      s.title = "Fig. 3.7b: net tangential force (predictive) vs CoM offset, slip " + slip;
      s.xlabel = "CoM offset forward of the axles' midpoint [m]";
      s.ylabel = "F_u1 + F_u2 [N]";
      for (const auto& soil : soils) s.series.push_back(series(soil, "net_tangential_N", soil, 1));
      s.legend_position = "outside right";
      r.plot("fig3_7b_net_tangential", s);
    }
    ch3::writeTrendAgreement(r, {{"normal balance vs net tangential", "normal_balance_obs_N", "net_tangential_N"},
                                 {"predictive normal balance vs net tangential", "normal_balance_pred_N",
                                  "net_tangential_N"},
                                 {"front normal", "lambda_v1_N", "F_v1_N"},
                                 {"rear normal", "lambda_v2_N", "F_v2_N"}});
    ch3::KeyNumbers k;
    for (const auto& soil : soils) {
      auto row = [&](const std::string& q, double v) { k.add(soil, q, v); };
      const auto [xmax, ymax] = argmax(soil);
      const opt::XY f = series.xy(soil, "net_tangential_N");
      row("offset of the largest net tangential force (parabola through the best grid points) [m]", xmax);
      row("largest net tangential force on the grid [N]", ymax);
      row("net tangential force, smallest offset [N]", f.y.empty() ? std::nan("") : f.y.front());
      row("net tangential force, largest offset [N]", f.y.empty() ? std::nan("") : f.y.back());
      row("offset where the predictive normal forces are equal [m]", crossing(soil, "normal_difference_pred_N"));
      row("offset where the observative normal forces are equal [m]", crossing(soil, "normal_difference_obs_N"));
    }
    k.write(r);
  }
};

}  // namespace

ROVER_STUDY(ComSweep);

}  // namespace com_sweep_study
