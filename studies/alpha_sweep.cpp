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

#include "rover/optimize/design/ModelComparison.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter3/Chapter3Study.hpp"

using namespace rover;
namespace ch3 = rover::study::chapter3;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace alpha_sweep_study {
namespace {

struct AlphaSweep : study::Study {
  study::StudyInfo info() const override {
    return {"alpha_sweep",
            "Torque ratio alpha: tangential reactions of the predictive and observative planar rover, and slip",
            "Figs. 3.3 and 3.4"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "small_rover", "-", "rover file: name in data/rovers/ or path");
    ch3::declareSoilVariants(p, "base soil: name in data/soils/ or path (Table 3.1)");
    p.addNumbers("alphas", {0.25, 0.315, 0.397, 0.5, 0.63, 0.794, 1, 1.26, 1.587, 2, 2.52, 3.175, 4}, "-",
                 "torque ratios alpha = T_2/T_1, Eq. (3.43)")
        .atLeast(0.01)
        .atMost(100);
    ch3::declareTorqueRun(p);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const ch3::RoverOnSoils setup = ch3::loadRoverOnSoils(p);
    const rovers::TorqueRunOptions base = ch3::torqueRunOptions(p);
    study::Plan plan;
    plan.inputs = setup.inputs();
    plan.sweep = opt::Sweep::grid({setup.soilDimension(), opt::numbers("alpha", p.numbers("alphas"))});
    plan.outputs = opt::torqueComparisonColumns();
    const rovers::PlanarRoverParameters params = setup.rover.rover();
    plan.evaluate = [setup, base, params](const opt::Point& x) {
      rovers::TorqueRunOptions o = base;
      o.alpha = x.number("alpha");
      return opt::torqueComparisonOutputs(opt::compareTorqueDriven(params, setup.contact(x), o));
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const ch3::SoilCurves series(r.results(), "alpha");
    const std::vector<std::string>& soils = series.soils();
    if (soils.empty()) return;
    const std::string& base = soils.front();
    const std::vector<std::string> logx = {"set logscale x 2", "set xzeroaxis lt -1"};
    const std::string xlabel = "Torque ratio alpha = T_2/T_1 [-]";
    {
      PlotSpec s;
      s.title = "Fig. 3.3a: net tangential force vs alpha, soil " + base;
      s.xlabel = xlabel;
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
      s.xlabel = xlabel;
      s.ylabel = "Slip i [-]";
      s.series = {series(base, "slip1", "front wheel", 1), series(base, "slip2", "rear wheel", 1)};
      s.extra = logx;
      r.plot("fig3_3b_slip", s);
    }
    for (int wheel = 1; wheel <= 2; ++wheel) {
      const std::string name = ch3::wheelName(wheel);
      PlotSpec s = ch3::tangentialForcePlot(series, wheel, "Fig. 3.4: " + name + " tangential force vs alpha, all soils",
                                            xlabel);
      s.extra = logx;
      r.plot("fig3_4_" + name, s);
    }
    {
      PlotSpec s;
      s.title = "Normal forces vs alpha (Section 3.4.3), all soils";
      s.xlabel = xlabel;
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
    ch3::writeTrendAgreement(r, ch3::torqueTrendPairs());
    // Key numbers per soil.
    auto spread = [&](const std::string& soil, const std::string& col) {
      const opt::XY xy = series.xy(soil, col);
      const auto [lo, hi] = std::minmax_element(xy.y.begin(), xy.y.end());
      return (*hi - *lo) / (0.5 * (*hi + *lo));
    };
    auto diffCrossing = [&](const std::string& soil, const std::string& a, const std::string& b) {
      opt::XY xa = series.xy(soil, a), xb = series.xy(soil, b);
      for (std::size_t i = 0; i < xa.y.size(); ++i) xa.y[i] -= xb.y[i];
      return opt::zeroCrossing(xa, true);
    };
    ch3::KeyNumbers k;
    for (const auto& soil : soils) {
      auto row = [&](const std::string& q, double v) { k.add(soil, q, v); };
      row("relative spread of F_v1 over alpha (predictive)", spread(soil, "F_v1_N"));
      row("relative spread of F_v2 over alpha (predictive)", spread(soil, "F_v2_N"));
      row("relative spread of lambda_v1 over alpha (observative at the predictive acceleration)",
          spread(soil, "lambda_v1_N"));
      row("relative spread of the acceleration over alpha", spread(soil, "acceleration_m_s2"));
      row("alpha where F_u1 = F_u2 (predictive)", diffCrossing(soil, "F_u1_N", "F_u2_N"));
      row("alpha where lambda_u1 = lambda_u2 (observative)", diffCrossing(soil, "lambda_u1_N", "lambda_u2_N"));
      row("alpha where slip1 = slip2 (predictive)", diffCrossing(soil, "slip1", "slip2"));
      const opt::XY e = series.xy(soil, "closed_form_error_N");
      row("largest |Eq. 3.19 - closed form| [N]", e.y.empty() ? 0.0 : *std::max_element(e.y.begin(), e.y.end()));
      const opt::XY sa = series.xy(soil, "acceleration_std_m_s2");
      const opt::XY ac = series.xy(soil, "acceleration_m_s2");
      double worst = 0.0;
      for (std::size_t i = 0; i < sa.y.size(); ++i) worst = std::max(worst, sa.y[i] / ac.y[i]);
      row("largest std/mean of the acceleration over the window", worst);
    }
    k.write(r);
  }
};

}  // namespace

ROVER_STUDY(AlphaSweep);

}  // namespace alpha_sweep_study
