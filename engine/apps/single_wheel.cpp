// single_wheel: the quasi-static single-wheel test bed (Section 4.3.1).
//
//   single_wheel --soil FILE --radius R --width B --slip LIST --load LIST
//                [--passes N] [--model wong-reece|literal] [--grouser H] [--out FILE]
//
// One CSV row per (pass, slip, load), columns (first nine fixed, scripts rely on them):
//   pass,slip,load_N,sinkage_m,theta1_rad,drawbar_pull_N,traction_N,resistance_N,
//   resisting_torque_Nm,theta_m_rad,shear_displacement_exit_m,model,soil
// Pass p uses the multipass soil with n_p = p - 1 previous passes at the row's slip.
// Exit status: 0 all rows solved; 1 some load could not be carried (error on
// stderr, the other rows written); 2 bad flag or soil file (nothing written).

#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "rover/core/CommandLine.hpp"
#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Main.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::terra;

int main(int argc, char** argv) {
  return runMain("single_wheel", [&]() -> int {
    CLI::App app{"Quasi-static single-wheel test bed (thesis Section 4.3.1): drawbar pull, sinkage and "
                 "torque of a rigidly guided wheel for lists of slips and loads."};
    std::string soil_file, slip_list, load_list, model_name = "wong-reece", out_file;
    double radius = 0.0, width = 0.0, grouser = 0.0;
    int passes = 1;
    app.add_option("--soil", soil_file, "soil file (data/soils/*.toml)")->required();
    app.add_option("--radius", radius, "wheel radius [m]")->required();
    app.add_option("--width", width, "wheel width [m]")->required();
    app.add_option("--slip", slip_list, "comma-separated slips in [-1, 1]")->required();
    app.add_option("--load", load_list, "comma-separated vertical loads [N]")->required();
    app.add_option("--passes", passes, "number of passes in the same rut (default 1)");
    app.add_option("--model", model_name, "normal stress: wong-reece (rear region, default) or literal (Eq. 3.11)");
    app.add_option("--grouser", grouser, "grouser height added to the radius [m] (default 0)");
    app.add_option("--out", out_file, "output CSV (default stdout)");
    if (auto status = parseCommandLine(app, argc, argv)) return *status;

    if (!(radius > 0.0)) throw InputError("--radius: must be positive");
    if (!(width > 0.0)) throw InputError("--width: must be positive");
    if (!(grouser >= 0.0)) throw InputError("--grouser: must be non-negative");
    if (passes < 1) throw InputError("--passes: must be at least 1");
    StressModel model;
    if (model_name == "wong-reece") model = StressModel::WongReece;
    else if (model_name == "literal") model = StressModel::Literal;
    else throw InputError("--model: expected wong-reece or literal, got '" + model_name + "'");
    const auto slips = parseNumberList(slip_list, "--slip");
    const auto loads = parseNumberList(load_list, "--load");
    for (double s : slips)
      if (s < -1.0 || s > 1.0) throw InputError("--slip: " + formatNumber(s) + " is outside [-1, 1]");
    for (double w : loads)
      if (!(w > 0.0)) throw InputError("--load: " + formatNumber(w) + " is not a positive load");
    const Soil untouched = loadSoil(soil_file);
    // Validate every pass's soil before writing anything (K must stay positive).
    for (int p = 1; p <= passes; ++p)
      for (double s : slips) multipassSoil(untouched, p - 1, s);

    const Wheel wheel{radius, width, grouser};
    WheelModelOptions options;
    options.stress = model;
    std::ostringstream csv;
    writeCsvRow(csv, {"pass", "slip", "load_N", "sinkage_m", "theta1_rad", "drawbar_pull_N", "traction_N",
                      "resistance_N", "resisting_torque_Nm", "theta_m_rad", "shear_displacement_exit_m", "model",
                      "soil"});
    int failures = 0;
    for (int p = 1; p <= passes; ++p) {
      for (double s : slips) {
        const WongReeceWheel w(wheel, multipassSoil(untouched, p - 1, s), options);
        for (double load : loads) {
          try {
            const auto res = solveQuasiStatic(w, load, s);
            const auto& f = res.forces;
            writeCsvRow(csv, {std::to_string(p), formatNumber(s), formatNumber(load), formatNumber(res.sinkage),
                              formatNumber(f.theta1), formatNumber(f.drawbar_pull), formatNumber(f.traction),
                              formatNumber(f.resistance), formatNumber(f.resisting_torque), formatNumber(f.theta_m),
                              formatNumber(f.shear_displacement_exit), model_name, csvField(untouched.name)});
          } catch (const ComputationError& e) {
            ++failures;
            std::cerr << "single_wheel: pass " << p << ", slip " << formatNumber(s) << ", load " << formatNumber(load)
                      << " N: " << e.what() << '\n';
          }
        }
      }
    }
    if (out_file.empty()) {
      std::cout << csv.str() << std::flush;
    } else {
      writeFileAtomic(out_file, csv.str());
    }
    return failures > 0 ? 1 : 0;
  });
}
