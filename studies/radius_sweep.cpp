// radius_sweep: the wheel-radius study of thesis Section 3.4.3 (Fig. 3.5):
// the same torque profile (11 N m, alpha = 1) on rovers that differ only in
// the wheel radius r, on several soils. Per point the predictive averages
// over 2.5-12 s and the observative reactions, both at the predictive steady
// acceleration (Eq. 3.19, the thesis's procedure) and at the applied torque
// (Eq. 3.14, no soil information). Report: Fig. 3.5 (net tangential force per
// wheel vs r per soil, observative dashed), the slip, the rank correlation per
// soil of the observative indicator with F_u and with the slip
// (trend_agreement.csv), key numbers (key_numbers.csv).
//
// Choices where the thesis is silent: only r changes (masses, inertias, b_i,
// h kept: "the same value of the input torque"), r from 0.12 m to 0.32 m,
// soils as in alpha_sweep. At alpha = 1 the observative model splits the
// traction equally, lambda_u1 = lambda_u2 = (m_b + 2 m_w) a / 2 (Eqs.
// 3.23-3.24), so at the predictive acceleration it only restates
// F_u1 + F_u2 = m a; the Eq. (3.14) indicator (the torque alone) is the one
// that does not borrow anything from the soil model.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/ModelComparison.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/optimize/design/TrendAgreement.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

namespace {

struct RadiusSweep : study::Study {
  study::StudyInfo info() const override {
    return {"radius_sweep", "Wheel radius at alpha = 1: net tangential force of the predictive and observative models",
            "Fig. 3.5"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "small_rover", "-", "rover file: name in data/rovers/ or path");
    p.addText("soil", "table3_1", "-", "base soil: name in data/soils/ or path (Table 3.1)");
    p.addNumbers("kc_factors", {1, 20, 1, 1, 20}, "-", "k_c factors of the soil variants (paired with kphi_factors)")
        .above(0);
    p.addNumbers("kphi_factors", {1, 1, 0.5, 2, 0.5}, "-", "k_phi factors of the soil variants").above(0);
    p.addNumbers("radii", {0.12, 0.14, 0.16, 0.18, 0.2, 0.22, 0.24, 0.26, 0.28, 0.3, 0.32}, "m", "wheel radii r")
        .above(0);
    p.addNumber("alpha", 1.0, "-", "torque ratio T_2/T_1, Eq. (3.43)").above(0);
    p.addNumber("torque_peak", 11.0, "N m", "total torque T of the trapezoid (Section 3.4.3)").above(0);
    p.addNumbers("torque_times", {1, 2, 12, 13}, "s", "trapezoid: start, end of rise, end of hold, end of fall")
        .atLeast(0);
    p.addNumbers("window", {2.5, 12}, "s", "averaging window (Section 3.4.3)").atLeast(0);
    p.addNumber("step", 1e-3, "s", "nominal time step").above(0).atMost(0.01);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const auto rover_path = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_path = study::dataFile("soils", p.text("soil"), ".toml");
    const rovers::RoverDescription rover = rovers::loadRover(rover_path);
    const auto variants = opt::soilVariants(terra::loadSoil(soil_path), std::filesystem::path(p.text("soil")).stem().string(),
                                            p.numbers("kc_factors"), p.numbers("kphi_factors"));
    const auto& tt = p.numbers("torque_times");
    const auto& w = p.numbers("window");
    if (tt.size() != 4 || !(tt[0] < tt[1] && tt[1] <= tt[2] && tt[2] < tt[3]))
      throw InputError("parameter 'torque_times': need 4 increasing times (start, rise end, hold end, fall end)");
    if (w.size() != 2 || !(w[0] < w[1]) || w[1] > tt[3])
      throw InputError("parameter 'window': need [start, end] with start < end <= the end of the torque");
    rovers::TorqueRunOptions base;
    base.torque = {p.number("torque_peak"), tt[0], tt[1], tt[2], tt[3]};
    base.alpha = p.number("alpha");
    base.window_start = w[0];
    base.window_end = w[1];
    base.t_end = w[1];
    base.step = p.number("step");
    base.min_step = std::min(base.min_step, base.step);
    std::map<std::string, rovers::SoilContact> contacts;
    std::vector<std::string> labels;
    for (const auto& v : variants) {
      contacts.emplace(v.label, rover.contact(v.soil));
      labels.push_back(v.label);
    }
    study::Plan plan;
    plan.inputs = {rover_path, soil_path};
    plan.sweep = opt::Sweep::grid({opt::texts("soil", labels), opt::numbers("radius_m", p.numbers("radii"))});
    plan.outputs = opt::torqueComparisonColumns();
    const rovers::PlanarRoverParameters params = rover.rover();
    plan.evaluate = [contacts, base, params](const opt::Point& x) {
      const rovers::PlanarRoverParameters q = rovers::withWheelRadius(params, x.number("radius_m"));
      return opt::torqueComparisonOutputs(opt::compareTorqueDriven(q, contacts.at(x.text("soil")), base));
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::vector<std::string> soils = opt::groupsOf(t, "soil");
    if (soils.empty()) return;
    const std::string& base = soils.front();
    auto series = [&](const std::string& soil, const std::string& y, std::string title, int dash) {
      const opt::XY xy = opt::seriesOf(t, "soil", soil, "radius_m", y);
      PlotSeries s{std::move(title), xy.x, xy.y};
      s.dash = dash;
      return s;
    };
    const std::string a = formatNumber(r.params().number("alpha"));
    for (int wheel = 1; wheel <= 2; ++wheel) {
      const std::string w = std::to_string(wheel);
      PlotSpec s;
      s.title = std::string("Fig. 3.5: ") + (wheel == 1 ? "front" : "rear") + " net tangential force vs wheel radius, alpha = " + a;
      s.xlabel = "Wheel radius r [m]";
      s.ylabel = "Tangential force [N]";
      for (const auto& soil : soils) s.series.push_back(series(soil, "F_u" + w + "_N", "F_u" + w + " " + soil, 1));
      for (const auto& soil : soils)
        s.series.push_back(series(soil, "lambda_u" + w + "_N", "lambda_u" + w + " " + soil, 2));
      s.series.push_back(series(base, "lambda_u" + w + "_torque_N", "lambda_u" + w + " at the applied torque (Eq. 3.14)", 3));
      s.extra = {"set xzeroaxis lt -1"};
      s.legend_position = "outside right";
      r.plot("fig3_5_" + std::string(wheel == 1 ? "front" : "rear"), s);
    }
    {
      PlotSpec s;
      s.title = "Slip vs wheel radius (predictive), alpha = " + a;
      s.xlabel = "Wheel radius r [m]";
      s.ylabel = "Slip i [-]";
      for (const auto& soil : soils) {
        s.series.push_back(series(soil, "slip1", "front " + soil, 1));
        s.series.push_back(series(soil, "slip2", "rear " + soil, 2));
      }
      s.legend_position = "outside right";
      r.plot("slip", s);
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
    std::ostringstream k;
    writeCsvRow(k, {"soil", "quantity", "value"});
    for (const auto& soil : soils) {
      auto row = [&](const std::string& q, double v) { writeCsvRow(k, {csvField(soil), csvField(q), formatNumber(v)}); };
      // "larger wheels result in smaller values of the net tangential force and ... lower slip"
      for (const char* col : {"F_u1_N", "F_u2_N", "slip1", "slip2", "lambda_u1_torque_N", "acceleration_m_s2"}) {
        const opt::XY xy = opt::seriesOf(t, "soil", soil, "radius_m", col);
        row(std::string("Spearman(r, ") + col + ")", opt::spearman(xy.x, xy.y));
      }
      const opt::XY f = opt::seriesOf(t, "soil", soil, "radius_m", "F_u1_N");
      if (!f.x.empty()) {
        row("F_u1 at the smallest radius [N]", f.y.front());
        row("F_u1 at the largest radius [N]", f.y.back());
      }
    }
    writeFileAtomic(r.dir() / "key_numbers.csv", k.str());
  }
};

}  // namespace

ROVER_STUDY(RadiusSweep);
