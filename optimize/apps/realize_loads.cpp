// realize_loads: the design of a described rover whose quasi-static normal
// forces come closest to a target split (issue 17, item 1; problem and
// choices: optimize/include/rover/optimize/design/LoadRealization.hpp), then
// the dynamic run of that design and of the default one.
//
//   realize_loads --rover data/rovers/rcp.toml --soil data/soils/B.toml --slip 0.5
//                 --target 181.5,259.1,271.8 | --target-file LOADS.csv [--variables payload_x_m,payload_mass_kg,bogie_torque_Nm]
//                 [--starts 4] [--seed 1] [--tolerance 1] [--dynamic-duration 4]
//
// --target: one load per axle (front first, per wheel of the axle: the rows
// of optimize_loads / multipass_optimum) or one per wheel (description
// order). Prints the target, the reached split, the residual, the design (as
// --set lines for rover_sim), which constraint binds when the split is not
// reached, and the quasi-static and dynamic drawbar pull of the design and of
// the default one. Exit 0 solved (reached or not), 2 bad input, 1 no design
// with a steady state or a failed simulation.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <sstream>

#include "rover/core/CommandLine.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/Main.hpp"
#include "rover/optimize/design/LoadRealization.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

namespace {
std::string loads(const std::vector<double>& v) {
  std::ostringstream o;
  for (std::size_t k = 0; k < v.size(); ++k) o << (k ? " / " : "") << formatNumber(std::round(v[k] * 10) / 10);
  return o.str() + " N";
}
}  // namespace

int main(int argc, char** argv) {
  return runMain("realize_loads", [&]() -> int {
    CLI::App app{"Design (payload, bogie torque, ...) whose quasi-static normal forces come closest to a target split "
                 "(least squares, NLopt BOBYQA), with the dynamic check of its drawbar pull",
                 "realize_loads"};
    std::string rover_file, soil_file, target_text, variables_text = "payload_x_m,payload_mass_kg,bogie_torque_Nm";
    opt::RealizationOptions o;
    double duration = 4.0;
    app.add_option("--rover", rover_file, "rover description (data/rovers/*.toml)")->required();
    app.add_option("--soil", soil_file, "soil file (data/soils/*.toml)")->required();
    app.add_option("--slip", o.slip, "operating slip of the target [-], in [0, 1)")->required();
    std::string target_file;
    auto* target_opt =
        app.add_option("--target", target_text, "loads per axle (front first) or per wheel [N], comma-separated");
    app.add_option("--target-file", target_file,
                   "optimize_loads output (wheel,normal_load_N,... rows in axle order, front first) as the target")
        ->excludes(target_opt);
    app.add_option("--variables", variables_text, "design parameters, comma-separated, each name or name:min:max");
    app.add_option("--starts", o.starts, "least-squares starts (default design + Latin hypercube), 1-100 (default 4)");
    app.add_option("--seed", o.seed, "seed of the starts (default 1)");
    app.add_option("--tolerance", o.tolerance_N, "RMS residual counting as reached [N] (default 1)");
    app.add_option("--dynamic-duration", duration, "simulated time of each dynamic run [s], 0: none (default 4)");
    if (auto status = parseCommandLine(app, argc, argv)) return *status;
    checkRange("--slip", o.slip, 0.0, 0.99, "");
    checkRange("--tolerance", o.tolerance_N, 1e-6, 1e3, "N");
    checkRange("--dynamic-duration", duration, 0.0, 60.0, "s");
    if (o.starts < 1 || o.starts > 100) throw InputError("--starts: must be in [1, 100]");
    std::vector<double> target;
    if (!target_file.empty()) {
      const CsvTable t = CsvTable::read(target_file);
      const std::size_t c = t.column("normal_load_N");
      for (const CsvRow& row : t.rows()) target.push_back(t.number(row, c));
      if (target.empty()) throw InputError(target_file + ": no rows");
      for (double v : target) checkRange("--target-file", v, 0.1, 1e5, "N");
    } else if (target_text.empty()) {
      throw InputError("--target or --target-file: one of them is required");
    } else {
      std::stringstream s(target_text);
      for (std::string item; std::getline(s, item, ',');) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end) throw InputError("--target: '" + item + "' is not a number");
        checkRange("--target", v, 0.1, 1e5, "N");
        target.push_back(v);
      }
    }
    std::vector<std::string> vars;
    {
      std::stringstream s(variables_text);
      for (std::string item; std::getline(s, item, ',');) vars.push_back(item);
    }
    const description::RoverDescription base = description::readRoverDescription(rover_file);
    const terra::Soil soil = terra::loadSoil(soil_file);
    o.gravity = base.scenario.gravity;
    const auto variables = opt::parseRealizationVariables(base, vars);
    opt::targetPerWheel(base, target);  // bad counts are input errors before anything is computed

    const opt::Realization r = opt::realizeLoads(base, soil, target, variables, o);
    std::ostringstream out;
    out << "target:           " << loads(target)
        << "\nreached per axle: " << loads(r.reached.axle_normal_N) << "  (default design: "
        << (r.at_default.steady ? loads(r.at_default.axle_normal_N) : "no quasi-static steady state: " + r.at_default.error)
        << ")\n";
    out << "residual rms " << formatNumber(r.reached.residual_rms_N) << " N (default "
        << (r.at_default.steady ? formatNumber(r.at_default.residual_rms_N) + " N" : "-") << "): " << (r.reachable ? "reached" : "NOT reached") << "\n";
    for (const auto& b : r.binding) out << "binding: " << b << "\n";
    if (!r.reachable && r.binding.empty())
      out << "binding: none at a bound (the search stopped short: more --starts, or the variables cannot span the split)\n";
    for (std::size_t k = 0; k < r.names.size(); ++k) out << "--set " << r.names[k] << "=" << formatNumber(r.design[k]) << "\n";
    out << "quasi-static drawbar pull: design " << formatNumber(r.reached.drawbar_pull_N) << " N";
    if (r.at_default.steady)
      out << ", default " << formatNumber(r.at_default.drawbar_pull_N) << " N, gain "
          << formatNumber(r.reached.drawbar_pull_N - r.at_default.drawbar_pull_N) << " N";
    out << "\n";
    if (duration > 0.0) {
      description::Assignments ad, ar;
      for (std::size_t k = 0; k < r.names.size(); ++k) {
        ad.emplace_back(r.names[k], r.default_design[k]);
        ar.emplace_back(r.names[k], r.design[k]);
      }
      const auto dd = opt::dynamicDrawbarPull(description::applyDesignParameters(base, ad), soil, o.slip, duration);
      const auto dr = opt::dynamicDrawbarPull(description::applyDesignParameters(base, ar), soil, o.slip, duration);
      if (!dd.error.empty() || !dr.error.empty())
        throw ComputationError("realize_loads: dynamic run failed: " + (dd.error.empty() ? dr.error : dd.error));
      out << "dynamic drawbar pull (" << formatNumber(duration) << " s" << (dd.steady && dr.steady ? "" : ", NO steady state")
          << "): design " << formatNumber(dr.drawbar_pull_N) << " N, default " << formatNumber(dd.drawbar_pull_N)
          << " N, gain " << formatNumber(dr.drawbar_pull_N - dd.drawbar_pull_N) << " N; per axle " << loads(dr.axle_normal_N)
          << "\n";
    }
    out << "# evaluations=" << r.evaluations << " time_s=" << formatNumber(r.time_s) << "\n";
    std::cout << out.str();
    return 0;
  });
}
