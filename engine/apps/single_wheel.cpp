// single_wheel: the quasi-static single-wheel test bed (Section 4.3.1).
//
//   single_wheel --soil SOIL --radius R --width B --slip LIST --load LIST
//                [--passes N] [--model wong-reece|literal] [--grouser H] [--out FILE]
//
// SOIL is a soil name (A, B, table3_1: data/soils/<name>.toml, as in the
// studies) or a path (anything with a '/' or ending in .toml). Every number
// must be finite and in the README's "Input ranges"; --out must be a writable
// file path (not a directory). All of it is checked before anything is
// computed.
//
// One CSV row per (pass, slip, load), columns (first nine fixed, scripts rely on them):
//   pass,slip,load_N,sinkage_m,theta1_rad,drawbar_pull_N,traction_N,resistance_N,
//   resisting_torque_Nm,theta_m_rad,shear_displacement_exit_m,model,soil
// Pass p uses the multipass soil with n_p = p - 1 previous passes at the row's slip.
// Exit status: 0 all rows solved; 1 some load could not be carried (error on
// stderr, the other rows written); 2 bad flag or soil file (nothing written).

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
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

#ifndef ROVER_DATA_DIR
#error "ROVER_DATA_DIR must name the data directory (set by cmake/RoverModule.cmake)"
#endif

namespace {
/// The soil file of --soil: a path as given, or the shipped soil of that
/// name ($ROVER_DATA_DIR, else the source tree's data/, as the studies).
std::filesystem::path soilPath(const std::string& soil) {
  namespace fs = std::filesystem;
  if (soil.empty()) throw InputError("--soil: empty");
  const bool is_path = soil.find('/') != std::string::npos || fs::path(soil).extension() == ".toml";
  fs::path path = soil;
  if (!is_path) {
    const char* env = std::getenv("ROVER_DATA_DIR");
    path = fs::path(env && *env ? env : ROVER_DATA_DIR) / "soils" / (soil + ".toml");
    std::error_code ec;
    if (!fs::exists(path, ec))
      throw InputError("--soil " + soil + ": no shipped soil of that name (" + path.string() +
                       "); give a name of data/soils/ or a path to a soil file");
  }
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError("--soil " + soil + ": is a directory, not a soil file");
  return path;
}
}  // namespace

int main(int argc, char** argv) {
  return runMain("single_wheel", [&]() -> int {
    CLI::App app{"Quasi-static single-wheel test bed (thesis Section 4.3.1): drawbar pull, sinkage and "
                 "torque of a rigidly guided wheel for lists of slips and loads."};
    std::string soil_file, slip_list, load_list, model_name = "wong-reece", out_file;
    double radius = 0.0, width = 0.0, grouser = 0.0;
    int passes = 1;
    app.add_option("--soil", soil_file, "soil: a name in data/soils/ (A, B, ...) or a path to a soil TOML file")
        ->required();
    app.add_option("--radius", radius, "wheel radius [m], 0.01-2")->required();
    app.add_option("--width", width, "wheel width [m], 0.01-2")->required();
    app.add_option("--slip", slip_list, "comma-separated slips in [-1, 1]")->required();
    app.add_option("--load", load_list, "comma-separated vertical loads [N], 0.1-1e5")->required();
    app.add_option("--passes", passes, "number of passes in the same rut, 1-100 (default 1)");
    app.add_option("--model", model_name, "normal stress: wong-reece (rear region, default) or literal (Eq. 3.11)");
    app.add_option("--grouser", grouser, "grouser height added to the radius [m], 0-0.2 (default 0)");
    app.add_option("--out", out_file, "output CSV (default stdout)");
    if (auto status = parseCommandLine(app, argc, argv)) return *status;

    // Plausible ranges (README "Input ranges"): beyond them the solver fails
    // late with a meaningless residual instead of naming the flag.
    checkRange("--radius", radius, 0.01, 2.0, "m");
    checkRange("--width", width, 0.01, 2.0, "m");
    checkRange("--grouser", grouser, 0.0, 0.2, "m");
    if (passes < 1 || passes > 100) throw InputError("--passes: " + std::to_string(passes) + " is out of range [1, 100]");
    StressModel model;
    if (model_name == "wong-reece") model = StressModel::WongReece;
    else if (model_name == "literal") model = StressModel::Literal;
    else throw InputError("--model: expected wong-reece or literal, got '" + model_name + "'");
    const auto slips = parseNumberList(slip_list, "--slip");
    const auto loads = parseNumberList(load_list, "--load");
    for (double s : slips)
      if (s < -1.0 || s > 1.0) throw InputError("--slip: " + formatNumber(s) + " is outside [-1, 1]");
    for (double w : loads) checkRange("--load", w, 0.1, 1e5, "N");
    if (!out_file.empty()) checkOutputFile("--out", out_file);
    // The width is known here: k_c/b + k_phi > 0 (Eq. 3.11) is checked at
    // the line of k_c, as identify_soil does (a negative k_c is admissible).
    const double widths[] = {width};
    const Soil untouched = loadSoil(soilPath(soil_file), widths);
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
