// fd_vs_fn: drawbar pull F_D against normal force F_n of a single rigid wheel
// on soft soil, one curve per slip ratio: the rigidly guided wheel of thesis
// Section 4.3.1 (Figs. 4.3 for soil B and 4.4 for soil A, Table 4.1).
//
// Each point is a quasi-static steady state: for the load W and slip i, find
// the sinkage z with F_n(z) = W (rover::terra::solveQuasiStatic) and report
// F_D = F_t - R_c (Eq. 4.1). A load the soil cannot carry before the sinkage
// reaches the wheel radius is a failed point, not a crash: its curve stops.
//
// Choices where the thesis is silent: the slips 0.1..0.9 in steps of 0.1 and
// the loads 20..600 N in steps of 20 N (the thesis: "within a range of up to
// 600 N"); the default stress model is the Wong-Reece rear region (the
// project's default); no grousers.
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "rover/core/Error.hpp"
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace fd_vs_fn_study {
namespace {


/// A file-name-safe name for a soil given by name or path.
std::string plotKey(const std::string& soil) {
  std::string s = std::filesystem::path(soil).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return s.empty() ? "soil" : s;
}

struct FdVsFn : study::Study {
  study::StudyInfo info() const override {
    return {"fd_vs_fn", "Drawbar pull F_D vs normal force F_n of a single rigid wheel, one curve per slip ratio",
            "Figs. 4.3 and 4.4"};
  }

  void declare(study::Parameters& p) const override {
    p.addTexts("soils", {"A", "B"}, "-", "soils: names in data/soils/ (Table 4.1: A, B) or paths to soil TOML files");
    p.addNumbers("slips", opt::decimalSteps(0.1, 0.1, 9), "-", "slip ratios i, Eq. (3.12); one curve each").atLeast(-1).atMost(1);
    p.addNumbers("loads", opt::decimalSteps(20, 20, 30), "N", "vertical loads W (= F_n at steady state)").atLeast(0.1).atMost(1e5);
    p.addText("model", "wong-reece", "-", "normal stress: wong-reece (rear region) or literal (Eq. 3.11 as printed)")
        .oneOf({"wong-reece", "literal"});
    p.addNumber("wheel_radius", 0.175, "m", "wheel radius r (RCP wheel)").atLeast(0.01).atMost(2);
    p.addNumber("wheel_width", 0.15, "m", "wheel width b (RCP wheel)").atLeast(0.01).atMost(2);
    p.addNumber("grouser_height", 0.0, "m", "grouser height added to the radius (Section 2.3)").atLeast(0).atMost(0.2);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const terra::Wheel wheel{p.number("wheel_radius"), p.number("wheel_width"), p.number("grouser_height")};
    terra::WheelModelOptions options;
    options.stress = p.text("model") == "literal" ? terra::StressModel::Literal : terra::StressModel::WongReece;
    std::map<std::string, terra::WongReeceWheel> wheels;
    study::Plan plan;
    for (const auto& name : p.texts("soils")) {
      const auto path = study::dataFile("soils", name, ".toml");
      if (wheels.count(name)) throw InputError("parameter 'soils': '" + name + "' is given twice");
      wheels.emplace(name, terra::WongReeceWheel(wheel, terra::loadSoil(path), options));
      plan.inputs.push_back(path);
    }
    plan.sweep = opt::Sweep::grid({opt::texts("soil", p.texts("soils")), opt::numbers("slip", p.numbers("slips")),
                                   opt::numbers("load_N", p.numbers("loads"))});
    plan.outputs = {"normal_force_N",      "drawbar_pull_N", "traction_N", "resistance_N",
                    "resisting_torque_Nm", "sinkage_m",      "theta1_rad", "theta_m_rad"};
    plan.evaluate = [wheels](const opt::Point& x) -> opt::Outputs {
      const auto r = terra::solveQuasiStatic(wheels.at(x.text("soil")), x.number("load_N"), x.number("slip"));
      const auto& f = r.forces;
      return {{"normal_force_N", f.normal},
              {"drawbar_pull_N", f.drawbar_pull},
              {"traction_N", f.traction},
              {"resistance_N", f.resistance},
              {"resisting_torque_Nm", f.resisting_torque},
              {"sinkage_m", r.sinkage},
              {"theta1_rad", f.theta1},
              {"theta_m_rad", f.theta_m}};
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const auto& p = r.params();
    std::set<std::string> used;
    for (const auto& soil : p.texts("soils")) {
      std::string key = plotKey(soil);
      while (!used.insert(key).second) key += "_";
      const terra::Soil s = terra::loadSoil(study::dataFile("soils", soil, ".toml"));
      PlotSpec spec;
      spec.title = "F_D vs F_n, soil \"" + s.name + "\"" + (s.source.empty() ? "" : " (" + s.source + ")") +
                   ", wheel r = " + formatNumber(p.number("wheel_radius")) +
                   " m, b = " + formatNumber(p.number("wheel_width")) + " m, " + p.text("model");
      spec.xlabel = "Normal force F_n [N]";
      spec.ylabel = "Drawbar pull F_D [N]";
      spec.series = study::curves(
          r.results(), {"normal_force_N", "drawbar_pull_N", "slip", {{"soil", soil}}, [](const std::string& i) {
                          return "i = " + i;
                        }});
      spec.legend_position = "top left";
      spec.extra = {"set xrange [0:*]", "set xzeroaxis lt -1"};
      r.plot("fd_vs_fn_" + key, spec);
    }
  }
};

}  // namespace

ROVER_STUDY(FdVsFn);

}  // namespace fd_vs_fn_study
