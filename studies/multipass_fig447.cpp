// multipass_fig447: drawbar pull and sinkage of a wheel on its first pass, and
// on a second pass after a towed first pass or after a 50 %-slip first pass
// (thesis Section 4.12.1, Fig. 4.47 b and d; soil of Table 4.10 with the
// multipass constants of Table 4.9).
//
// Each point is the steady state of the dynamic single-wheel test bed
// (rover::wheelsoil::DynamicTestBed: the guided wheel integrated by the
// multibody engine with the wheel-soil force element), next to the
// quasi-static solution for the same case (rover::terra::solveQuasiStatic) as
// an independent check.
//
// Choices where the thesis is silent (it says so itself: the wheel dimensions
// and the load of [3] are not given): the RCP wheel (r = 0.175 m, b = 0.15 m,
// the width the thesis assumes), 500 N, and the towed first pass as a pass at
// slip 0 (our multipass function treats a negative previous slip as 0).
#include <cmath>

#include "rover/core/Error.hpp"

#include "rover/studies/Study.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"
#include "rover/wheelsoil/DynamicTestBed.hpp"

using namespace rover;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace multipass_fig447_study {
namespace {

struct Case {
  const char* name;
  int previous_passes;
  double previous_slip;
};
// The three scenarios of Fig. 4.47.
constexpr Case kCases[] = {{"first_pass", 0, 0.0}, {"second_after_towed", 1, 0.0}, {"second_after_50pct", 1, 0.5}};

const Case& findCase(const std::string& name) {
  for (const auto& c : kCases)
    if (name == c.name) return c;
  throw InputError("multipass_fig447: unknown case '" + name + "'");
}

struct MultipassFig447 : study::Study {
  study::StudyInfo info() const override {
    return {"multipass_fig447",
            "Multipass: first pass vs second pass after a towed or a 50 %-slip first pass (dynamic test bed)",
            "Fig. 4.47"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("soil", "table4_10_senatore_sandu", "-", "soil name in data/soils/ or path (Table 4.10, Table 4.9 constants)");
    p.addNumbers("slips", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9}, "-", "slip ratios of the pass studied")
        .atLeast(0)
        .atMost(0.95);
    p.addTexts("cases", {"first_pass", "second_after_towed", "second_after_50pct"}, "-", "scenarios of Fig. 4.47")
        .oneOf({"first_pass", "second_after_towed", "second_after_50pct"});
    p.addNumber("load", 500.0, "N", "vertical load on the wheel").atLeast(0.1).atMost(1e5);
    p.addNumber("wheel_radius", 0.175, "m", "wheel radius (RCP)").atLeast(0.01).atMost(2);
    p.addNumber("wheel_width", 0.15, "m", "wheel width (the thesis's assumption)").atLeast(0.01).atMost(2);
    p.addNumber("wheel_mass", 2.55, "kg", "wheel mass (RCP)").atLeast(0.01).atMost(1000);
    p.addNumber("omega", 1.0, "rad/s", "prescribed spin rate").atLeast(0.01).atMost(20);
    p.addNumber("damping", 800.0, "N s/m", "Azimi damping c_z used to reach the steady state (no effect on it)")
        .atLeast(0)
        .atMost(1e6);
    p.addNumber("duration", 2.0, "s", "simulated time to the steady state").atLeast(0.1).atMost(60);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto soil_path = study::dataFile("soils", p.text("soil"), ".toml");
    terra::Soil soil = terra::loadSoil(soil_path);
    soil.c_z = p.number("damping");
    plan.inputs.push_back(soil_path);
    wheelsoil::TestBedSpec base;
    base.wheel = terra::Wheel{p.number("wheel_radius"), p.number("wheel_width"), 0.0};
    base.mass = p.number("wheel_mass");
    base.soil = soil;
    base.load = p.number("load");
    base.omega = p.number("omega");
    const double duration = p.number("duration");
    for (const auto& c : p.texts("cases")) terra::multipassSoil(soil, findCase(c).previous_passes, 1.0);  // K > 0
    plan.sweep = opt::Sweep::grid({opt::texts("case", p.texts("cases")), opt::numbers("slip", p.numbers("slips"))});
    plan.outputs = {"drawbar_pull_N", "sinkage_m", "normal_force_N", "quasi_static_drawbar_pull_N",
                    "quasi_static_sinkage_m"};
    plan.evaluate = [base, duration](const opt::Point& x) -> opt::Outputs {
      const Case& c = findCase(x.text("case"));
      wheelsoil::TestBedSpec spec = base;
      spec.slip = x.number("slip");
      spec.previous_passes = c.previous_passes;
      spec.previous_slip = c.previous_slip;
      wheelsoil::DynamicTestBed bed(spec);
      mbd::Simulator sim(bed.system());
      sim.advance(bed.state(), duration);
      const auto& rd = bed.reading(sim.data());
      const terra::WongReeceWheel qs_wheel(
          spec.wheel, terra::multipassSoil(spec.soil, c.previous_passes, c.previous_slip), spec.model);
      const auto qs = terra::solveQuasiStatic(qs_wheel, spec.load, spec.slip);
      return {{"drawbar_pull_N", rd.forces.drawbar_pull},
              {"sinkage_m", rd.state.z},
              {"normal_force_N", rd.forces.normal},
              {"quasi_static_drawbar_pull_N", qs.forces.drawbar_pull},
              {"quasi_static_sinkage_m", qs.sinkage}};
    };
    return plan;
  }

  void report(study::Report& r) const override {
    auto label = [](const std::string& v) -> std::string {
      if (v == "first_pass") return "first pass";
      if (v == "second_after_towed") return "second pass, towed first pass";
      return "second pass, 50 % slip first pass";
    };
    const std::string load = formatNumber(r.params().number("load"));
    r.plotCurves("fig4_47b_drawbar_pull", {"slip", "drawbar_pull_N", "case", {}, label},
                 "Multipass effect, " + load + " N (Fig. 4.47 b)", "Slip i [-]", "Drawbar pull F_D [N]");
    r.plotCurves("fig4_47d_sinkage", {"slip", "sinkage_m", "case", {}, label},
                 "Multipass effect, " + load + " N (Fig. 4.47 d)", "Slip i [-]", "Sinkage z [m]");
  }
};

}  // namespace

ROVER_STUDY(MultipassFig447);

}  // namespace multipass_fig447_study
