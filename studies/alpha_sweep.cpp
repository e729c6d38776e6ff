// alpha_sweep: the torque-distribution study of thesis Section 3.4.3 (Figs.
// 3.3 and 3.4). For each soil and torque ratio alpha = T_2/T_1 (Eq. 3.43):
//   predictive  the planar rover on soft soil under the 11 N m trapezoid,
//               averages over 2.5-12 s: net tangential forces F_u1, F_u2
//               (Eq. 3.21), normal forces, slips;
//   observative no slip / no penetration at the predictive steady
//               acceleration, Eq. (3.19) (checked against Eqs. 3.23-3.26),
//               and at the applied torque, Eq. (3.14).
// Report: Fig. 3.3 (a) F_u and lambda_u, (b) slip, for the base soil;
// Fig. 3.4 F_u per soil with lambda_u; the normal forces; the rank
// correlation per soil of lambda_u with F_u and with the slip
// (trend_agreement.csv); key numbers (key_numbers.csv).
//
// Choices where the thesis is silent: the rover (data/rovers/small_rover.toml),
// alpha from 0.25 to 4 on a log grid, the soil variants k_c x 20 and k_phi x
// 0.5 / x 2 (k_c/b is ~1 % of k_phi for Table 3.1, so k_c must change a lot
// to matter), the run ends at 12 s (the ramp-down does not enter the averages).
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

struct AlphaSweep : study::Study {
  study::StudyInfo info() const override {
    return {"alpha_sweep",
            "Torque ratio alpha: tangential reactions of the predictive and observative planar rover, and slip",
            "Figs. 3.3 and 3.4"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "small_rover", "-", "rover file: name in data/rovers/ or path");
    p.addText("soil", "table3_1", "-", "base soil: name in data/soils/ or path (Table 3.1)");
    p.addNumbers("kc_factors", {1, 20, 1, 1, 20}, "-", "k_c factors of the soil variants (paired with kphi_factors)")
        .above(0);
    p.addNumbers("kphi_factors", {1, 1, 0.5, 2, 0.5}, "-", "k_phi factors of the soil variants").above(0);
    p.addNumbers("alphas", {0.25, 0.315, 0.397, 0.5, 0.63, 0.794, 1, 1.26, 1.587, 2, 2.52, 3.175, 4}, "-",
                 "torque ratios alpha = T_2/T_1, Eq. (3.43)")
        .above(0);
    p.addNumber("torque_peak", 11.0, "N m", "total torque T of the trapezoid (Section 3.4.3)").above(0);
    p.addNumbers("torque_times", {1, 2, 12, 13}, "s", "trapezoid: start, end of rise, end of hold, end of fall")
        .atLeast(0);
    p.addNumbers("window", {2.5, 12}, "s", "averaging window (Section 3.4.3)").atLeast(0);
    p.addNumber("step", 1e-3, "s", "nominal time step").above(0).atMost(0.01);
  }

  static rovers::TorqueRunOptions runOptions(const study::Parameters& p) {
    const auto& tt = p.numbers("torque_times");
    const auto& w = p.numbers("window");
    if (tt.size() != 4 || !(tt[0] < tt[1] && tt[1] <= tt[2] && tt[2] < tt[3]))
      throw InputError("parameter 'torque_times': need 4 increasing times (start, rise end, hold end, fall end)");
    if (w.size() != 2 || !(w[0] < w[1]) || w[1] > tt[3])
      throw InputError("parameter 'window': need [start, end] with start < end <= the end of the torque");
    rovers::TorqueRunOptions o;
    o.torque = {p.number("torque_peak"), tt[0], tt[1], tt[2], tt[3]};
    o.window_start = w[0];
    o.window_end = w[1];
    o.t_end = w[1];
    o.step = p.number("step");
    o.min_step = std::min(o.min_step, o.step);
    return o;
  }

  study::Plan plan(const study::Parameters& p) const override {
    const auto rover_path = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_path = study::dataFile("soils", p.text("soil"), ".toml");
    const rovers::RoverDescription rover = rovers::loadRover(rover_path);
    const auto variants = opt::soilVariants(terra::loadSoil(soil_path), std::filesystem::path(p.text("soil")).stem().string(),
                                            p.numbers("kc_factors"), p.numbers("kphi_factors"));
    const rovers::TorqueRunOptions base = runOptions(p);
    std::map<std::string, rovers::SoilContact> contacts;
    std::vector<std::string> labels;
    for (const auto& v : variants) {
      contacts.emplace(v.label, rover.contact(v.soil));
      labels.push_back(v.label);
    }
    study::Plan plan;
    plan.inputs = {rover_path, soil_path};
    plan.sweep = opt::Sweep::grid({opt::texts("soil", labels), opt::numbers("alpha", p.numbers("alphas"))});
    plan.outputs = opt::torqueComparisonColumns();
    const rovers::PlanarRoverParameters params = rover.rover();
    plan.evaluate = [contacts, base, params](const opt::Point& x) {
      rovers::TorqueRunOptions o = base;
      o.alpha = x.number("alpha");
      return opt::torqueComparisonOutputs(opt::compareTorqueDriven(params, contacts.at(x.text("soil")), o));
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::vector<std::string> soils = opt::groupsOf(t, "soil");
    if (soils.empty()) return;
    const std::string& base = soils.front();
    auto series = [&](const std::string& soil, const std::string& y, std::string title, int dash) {
      const opt::XY xy = opt::seriesOf(t, "soil", soil, "alpha", y);
      PlotSeries s{std::move(title), xy.x, xy.y};
      s.dash = dash;
      return s;
    };
    const std::vector<std::string> logx = {"set logscale x 2", "set xzeroaxis lt -1"};
    {
      PlotSpec s;
      s.title = "Fig. 3.3a: net tangential force vs alpha, soil " + base;
      s.xlabel = "Torque ratio alpha = T_2/T_1 [-]";
      s.ylabel = "Tangential force [N]";
      s.series = {series(base, "F_u1_N", "front F_u1 (predictive)", 1), series(base, "F_u2_N", "rear F_u2 (predictive)", 1),
                  series(base, "lambda_u1_N", "front lambda_u1 (observative)", 2),
                  series(base, "lambda_u2_N", "rear lambda_u2 (observative)", 2)};
      s.extra = logx;
      r.plot("fig3_3a_tangential", s);
    }
    {
      PlotSpec s;
      s.title = "Fig. 3.3b: slip vs alpha (predictive), soil " + base;
      s.xlabel = "Torque ratio alpha = T_2/T_1 [-]";
      s.ylabel = "Slip i [-]";
      s.series = {series(base, "slip1", "front wheel", 1), series(base, "slip2", "rear wheel", 1)};
      s.extra = logx;
      r.plot("fig3_3b_slip", s);
    }
    for (int wheel = 1; wheel <= 2; ++wheel) {
      const std::string w = std::to_string(wheel);
      PlotSpec s;
      s.title = std::string("Fig. 3.4: ") + (wheel == 1 ? "front" : "rear") + " tangential force vs alpha, all soils";
      s.xlabel = "Torque ratio alpha = T_2/T_1 [-]";
      s.ylabel = "Tangential force [N]";
      for (const auto& soil : soils) s.series.push_back(series(soil, "F_u" + w + "_N", "F_u" + w + " " + soil, 1));
      for (const auto& soil : soils)
        s.series.push_back(series(soil, "lambda_u" + w + "_N", "lambda_u" + w + " " + soil, 2));
      s.series.push_back(series(base, "lambda_u" + w + "_torque_N", "lambda_u" + w + " at the applied torque (Eq. 3.14)", 3));
      s.extra = logx;
      r.plot("fig3_4_" + std::string(wheel == 1 ? "front" : "rear"), s);
    }
    {
      PlotSpec s;
      s.title = "Normal forces vs alpha (Section 3.4.3), all soils";
      s.xlabel = "Torque ratio alpha = T_2/T_1 [-]";
      s.ylabel = "Normal force [N]";
      for (const auto& soil : soils) {
        s.series.push_back(series(soil, "F_v1_N", "F_v1 " + soil, 1));
        s.series.push_back(series(soil, "F_v2_N", "F_v2 " + soil, 1));
      }
      s.series.push_back(series(base, "lambda_v1_N", "lambda_v1 " + base, 2));
      s.series.push_back(series(base, "lambda_v2_N", "lambda_v2 " + base, 2));
      s.extra = logx;
      s.extra.push_back("set yrange [0:*]");
      s.legend_position = "outside right";
      r.plot("normal_forces", s);
    }
    const auto trend = opt::trendAgreement(
        t, "soil",
        {{"front tangential", "lambda_u1_N", "F_u1_N"},
         {"rear tangential", "lambda_u2_N", "F_u2_N"},
         {"front slip", "lambda_u1_N", "slip1"},
         {"rear slip", "lambda_u2_N", "slip2"},
         {"front tangential (Eq. 3.14)", "lambda_u1_torque_N", "F_u1_N"},
         {"rear tangential (Eq. 3.14)", "lambda_u2_torque_N", "F_u2_N"},
         {"front slip (Eq. 3.14)", "lambda_u1_torque_N", "slip1"},
         {"rear slip (Eq. 3.14)", "lambda_u2_torque_N", "slip2"}});
    writeFileAtomic(r.dir() / "trend_agreement.csv", opt::trendAgreementCsv(trend, "soil"));
    // Key numbers per soil.
    std::ostringstream k;
    writeCsvRow(k, {"soil", "quantity", "value"});
    auto spread = [&](const std::string& soil, const std::string& col) {
      const opt::XY xy = opt::seriesOf(t, "soil", soil, "alpha", col);
      const auto [lo, hi] = std::minmax_element(xy.y.begin(), xy.y.end());
      return (*hi - *lo) / (0.5 * (*hi + *lo));
    };
    auto diffCrossing = [&](const std::string& soil, const std::string& a, const std::string& b) {
      opt::XY xa = opt::seriesOf(t, "soil", soil, "alpha", a), xb = opt::seriesOf(t, "soil", soil, "alpha", b);
      for (std::size_t i = 0; i < xa.y.size(); ++i) xa.y[i] -= xb.y[i];
      return opt::zeroCrossing(xa, true);
    };
    for (const auto& soil : soils) {
      auto row = [&](const std::string& q, double v) { writeCsvRow(k, {csvField(soil), csvField(q), formatNumber(v)}); };
      row("relative spread of F_v1 over alpha (predictive)", spread(soil, "F_v1_N"));
      row("relative spread of F_v2 over alpha (predictive)", spread(soil, "F_v2_N"));
      row("relative spread of lambda_v1 over alpha (observative at the predictive acceleration)",
          spread(soil, "lambda_v1_N"));
      row("relative spread of the acceleration over alpha", spread(soil, "acceleration_m_s2"));
      row("alpha where F_u1 = F_u2 (predictive)", diffCrossing(soil, "F_u1_N", "F_u2_N"));
      row("alpha where lambda_u1 = lambda_u2 (observative)", diffCrossing(soil, "lambda_u1_N", "lambda_u2_N"));
      row("alpha where slip1 = slip2 (predictive)", diffCrossing(soil, "slip1", "slip2"));
      const opt::XY e = opt::seriesOf(t, "soil", soil, "alpha", "closed_form_error_N");
      row("largest |Eq. 3.19 - closed form| [N]", e.y.empty() ? 0.0 : *std::max_element(e.y.begin(), e.y.end()));
      opt::XY sa = opt::seriesOf(t, "soil", soil, "alpha", "acceleration_std_m_s2");
      const opt::XY ac = opt::seriesOf(t, "soil", soil, "alpha", "acceleration_m_s2");
      double worst = 0.0;
      for (std::size_t i = 0; i < sa.y.size(); ++i) worst = std::max(worst, sa.y[i] / ac.y[i]);
      row("largest std/mean of the acceleration over the window", worst);
    }
    writeFileAtomic(r.dir() / "key_numbers.csv", k.str());
  }
};

}  // namespace

ROVER_STUDY(AlphaSweep);
