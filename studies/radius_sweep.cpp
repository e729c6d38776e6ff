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
#include "rover/optimize/design/ModelComparison.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter3/Chapter3Study.hpp"

using namespace rover;
namespace ch3 = rover::study::chapter3;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace radius_sweep_study {
namespace {

struct RadiusSweep : study::Study {
  study::StudyInfo info() const override {
    return {"radius_sweep", "Wheel radius at alpha = 1: net tangential force of the predictive and observative models",
            "Fig. 3.5"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "small_rover", "-", "rover file: name in data/rovers/ or path");
    ch3::declareSoilVariants(p, "base soil: name in data/soils/ or path (Table 3.1)");
    p.addNumbers("radii", {0.12, 0.14, 0.16, 0.18, 0.2, 0.22, 0.24, 0.26, 0.28, 0.3, 0.32}, "m", "wheel radii r")
        .atLeast(0.01)
        .atMost(2);
    p.addNumber("alpha", 1.0, "-", "torque ratio T_2/T_1, Eq. (3.43)").atLeast(0.01).atMost(100);
    ch3::declareTorqueRun(p);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const ch3::RoverOnSoils setup = ch3::loadRoverOnSoils(p);
    rovers::TorqueRunOptions base = ch3::torqueRunOptions(p);
    base.alpha = p.number("alpha");
    study::Plan plan;
    plan.inputs = setup.inputs();
    plan.sweep = opt::Sweep::grid({setup.soilDimension(), opt::numbers("radius_m", p.numbers("radii"))});
    plan.outputs = opt::torqueComparisonColumns();
    const rovers::PlanarRoverParameters params = setup.rover.rover();
    plan.evaluate = [setup, base, params](const opt::Point& x) {
      const rovers::PlanarRoverParameters q = rovers::withWheelRadius(params, x.number("radius_m"));
      return opt::torqueComparisonOutputs(opt::compareTorqueDriven(q, setup.contact(x), base));
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const ch3::SoilCurves series(r.results(), "radius_m");
    const std::vector<std::string>& soils = series.soils();
    if (soils.empty()) return;
    const std::string a = formatNumber(r.params().number("alpha"));
    for (int wheel = 1; wheel <= 2; ++wheel) {
      const std::string name = ch3::wheelName(wheel);
      PlotSpec s = ch3::tangentialForcePlot(
          series, wheel, "Fig. 3.5: " + name + " net tangential force vs wheel radius, alpha = " + a,
          "Wheel radius r [m]");
      s.extra = {"set xzeroaxis lt -1"};
      s.legend_position = "outside right";
      r.plot("fig3_5_" + name, s);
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
    ch3::writeTrendAgreement(r, ch3::torqueTrendPairs());
    ch3::KeyNumbers k;
    for (const auto& soil : soils) {
      // "larger wheels result in smaller values of the net tangential force and ... lower slip"
      for (const char* col : {"F_u1_N", "F_u2_N", "slip1", "slip2", "lambda_u1_torque_N", "acceleration_m_s2"}) {
        const opt::XY xy = series.xy(soil, col);
        k.add(soil, std::string("Spearman(r, ") + col + ")", opt::spearman(xy.x, xy.y));
      }
      const opt::XY f = series.xy(soil, "F_u1_N");
      if (!f.x.empty()) {
        k.add(soil, "F_u1 at the smallest radius [N]", f.y.front());
        k.add(soil, "F_u1 at the largest radius [N]", f.y.back());
      }
    }
    k.write(r);
  }
};

}  // namespace

ROVER_STUDY(RadiusSweep);

}  // namespace radius_sweep_study
