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
#include <map>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/ModelComparison.hpp"
#include "rover/optimize/design/TrendAgreement.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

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
    p.addText("soil", "table3_1", "-", "base soil: name in data/soils/ or path");
    p.addNumbers("kc_factors", {1, 20, 1, 1, 20}, "-", "k_c factors of the soil variants (paired with kphi_factors)")
        .above(0);
    p.addNumbers("kphi_factors", {1, 1, 0.5, 2, 0.5}, "-", "k_phi factors of the soil variants").above(0);
    p.addNumbers("offsets", range(-0.6, 0.1, 15), "m",
                 "CoM offset of the main body forward of the axles' midpoint (b1 = L/2 - d, b2 = L/2 + d)");
    p.addNumber("slip", 0.2, "-", "slip i of both coupled axles").atLeast(0).below(1);
    p.addNumber("omega", 0.5, "rad/s", "wheel rolling rate (Juno experiment: 0.5 rad/s)").above(0);
    p.addNumber("acceleration", 0.0, "m/s^2", "x_G'' of the observative model (0: constant speed)");
    p.addNumber("t_end", 5.0, "s", "length of each drawbar-pull run").above(0);
    p.addNumber("window", 1.0, "s", "averaging window at the end of the run").above(0);
    p.addNumber("step", 1e-3, "s", "time step").above(0).atMost(0.01);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const auto rover_path = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_path = study::dataFile("soils", p.text("soil"), ".toml");
    const rovers::RoverDescription rover = rovers::loadRover(rover_path);
    const auto variants = opt::soilVariants(terra::loadSoil(soil_path), std::filesystem::path(p.text("soil")).stem().string(),
                                            p.numbers("kc_factors"), p.numbers("kphi_factors"));
    const rovers::PlanarRoverParameters params = rover.rover();
    for (double d : p.numbers("offsets"))
      if (std::abs(d) >= 0.5 * params.wheelbase())
        throw InputError("parameter 'offsets': " + formatNumber(d) + " m puts the CoM outside the wheelbase (L = " +
                         formatNumber(params.wheelbase()) + " m)");
    rovers::DrawbarRunOptions o;
    o.slip = p.number("slip");
    o.omega = p.number("omega");
    o.t_end = p.number("t_end");
    o.window = p.number("window");
    o.step = p.number("step");
    if (o.t_end < o.ramp_time + o.window)
      throw InputError("parameter 't_end': must be >= 1 s (the ramp) + window");
    const double a = p.number("acceleration");
    std::map<std::string, rovers::SoilContact> contacts;
    std::vector<std::string> labels;
    for (const auto& v : variants) {
      contacts.emplace(v.label, rover.contact(v.soil));
      labels.push_back(v.label);
    }
    study::Plan plan;
    plan.inputs = {rover_path, soil_path};
    plan.sweep = opt::Sweep::grid({opt::texts("soil", labels), opt::numbers("com_offset_m", p.numbers("offsets"))});
    plan.outputs = opt::coupledComparisonColumns();
    plan.evaluate = [contacts, o, a, params](const opt::Point& x) {
      const rovers::PlanarRoverParameters q = rovers::withCentreOfMassOffset(params, x.number("com_offset_m"));
      return opt::coupledComparisonOutputs(opt::compareCoupled(q, contacts.at(x.text("soil")), o, a));
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::vector<std::string> soils = opt::groupsOf(t, "soil");
    if (soils.empty()) return;
    const std::string& base = soils.front();
    auto series = [&](const std::string& soil, const std::string& y, std::string title, int dash) {
      const opt::XY xy = opt::seriesOf(t, "soil", soil, "com_offset_m", y);
      PlotSeries s{std::move(title), xy.x, xy.y};
      s.dash = dash;
      return s;
    };
    auto crossing = [&](const std::string& soil, const std::string& col) {
      return opt::zeroCrossing(opt::seriesOf(t, "soil", soil, "com_offset_m", col));
    };
    // Offset of the largest net tangential force: the best grid point refined
    // by the parabola through it and its neighbours.
    auto argmax = [&](const std::string& soil) {
      const opt::XY xy = opt::seriesOf(t, "soil", soil, "com_offset_m", "net_tangential_N");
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
    const auto trend = opt::trendAgreement(
        t, "soil",
        {{"normal balance vs net tangential", "normal_balance_obs_N", "net_tangential_N"},
         {"predictive normal balance vs net tangential", "normal_balance_pred_N", "net_tangential_N"},
         {"front normal", "lambda_v1_N", "F_v1_N"},
         {"rear normal", "lambda_v2_N", "F_v2_N"}});
    writeFileAtomic(r.dir() / "trend_agreement.csv", opt::trendAgreementCsv(trend, "soil"));
    std::ostringstream k;
    writeCsvRow(k, {"soil", "quantity", "value"});
    for (const auto& soil : soils) {
      auto row = [&](const std::string& q, double v) { writeCsvRow(k, {csvField(soil), csvField(q), formatNumber(v)}); };
      const auto [xmax, ymax] = argmax(soil);
      const opt::XY f = opt::seriesOf(t, "soil", soil, "com_offset_m", "net_tangential_N");
      row("offset of the largest net tangential force (parabola through the best grid points) [m]", xmax);
      row("largest net tangential force on the grid [N]", ymax);
      row("net tangential force, smallest offset [N]", f.y.empty() ? std::nan("") : f.y.front());
      row("net tangential force, largest offset [N]", f.y.empty() ? std::nan("") : f.y.back());
      row("offset where the predictive normal forces are equal [m]", crossing(soil, "normal_difference_pred_N"));
      row("offset where the observative normal forces are equal [m]", crossing(soil, "normal_difference_obs_N"));
    }
    writeFileAtomic(r.dir() / "key_numbers.csv", k.str());
  }
};

}  // namespace

ROVER_STUDY(ComSweep);
