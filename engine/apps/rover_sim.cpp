// rover_sim: simulates a rover description in the multibody engine (issue 14,
// deliverable 2; README section "rover_sim").
//
//   rover_sim --rover FILE [--soil NAME|FILE] [--terrain flat|slope:DEG|step:H|heightfield:FILE]
//             [--ground soft|rigid] [--duration S] [--at-rest] [--set NAME=VALUE ...]
//             [--configuration NAME] [--body-velocity V] [--out DIR] [--describe] [--list-params]
//             [--step H] [--start settle|quasi-static] [--settle S] [--settle-step H]
//             [--max-iterations N] [--damping C_Z] [--quasi-static]
//
// Writes DIR/history.csv, DIR/summary.json and the plots normal_forces.* and
// slip.* (Figs. 4.28-4.29); --quasi-static solves the steady state without
// time stepping (QuasiStaticRover.hpp) and writes DIR/summary.json only, with
// the same keys (steady_state.criterion "quasi-static", realtime_factor null;
// one summary.json writer for both);
// --describe prints the assembled model as JSON on
// stdout and runs nothing; --list-params prints the design parameters.
// Exit status: 0; 1 when the computation fails (state not finite); 2 for a
// bad flag, file or parameter (one line on stderr, nothing written).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sys/resource.h>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/CommandLine.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Main.hpp"
#include "rover/core/Plot.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"

#ifndef ROVER_DATA_DIR
#error "ROVER_DATA_DIR must name the data directory (set by cmake/RoverModule.cmake)"
#endif

using namespace rover;
using namespace rover::description;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr double kDefaultDamping = 600.0;  // [N s/m] when the soil file gives none

/// --soil: a path as given, or the shipped soil of that name (as single_wheel).
fs::path soilPath(const std::string& soil) {
  if (soil.empty()) throw InputError("--soil: empty");
  const bool is_path = soil.find('/') != std::string::npos || fs::path(soil).extension() == ".toml";
  fs::path path = soil;
  std::error_code ec;
  if (!is_path) {
    const char* env = std::getenv("ROVER_DATA_DIR");
    path = fs::path(env && *env ? env : ROVER_DATA_DIR) / "soils" / (soil + ".toml");
    if (!fs::exists(path, ec))
      throw InputError("--soil " + soil + ": no shipped soil of that name (" + path.string() +
                       "); give a name of data/soils/ or a path to a soil file");
  }
  if (fs::is_directory(path, ec)) throw InputError("--soil " + soil + ": is a directory, not a soil file");
  return path;
}

// --quasi-static: the steady state of QuasiStaticRover.hpp in summary.json's keys.
json quasiStaticSummary(const RoverDescription& d, const BuildOptions& bo, const RoverModel& model, bool at_rest) {
  quasistatic::QuasiStaticScenario qs;
  if (bo.terrain.kind != TerrainSpec::Kind::Flat && bo.terrain.kind != TerrainSpec::Kind::Slope)
    throw InputError("--quasi-static: --terrain flat or slope:DEG only (a steady state needs a plane)");
  qs.slope_deg = bo.terrain.kind == TerrainSpec::Kind::Slope ? bo.terrain.slope_deg : 0.0;
  qs.ground = bo.ground;
  qs.soil = bo.soil;
  qs.wheel_options = bo.wheel_options;
  qs.gravity = bo.gravity;
  qs.body_velocity = bo.body_velocity;
  if (at_rest) {  // as the dynamic --at-rest: every wheel held, the body still
    qs.drive = quasistatic::QuasiStaticScenario::Drive::Rates;
    qs.wheel_rates.assign(d.wheels.size(), 0.0);
    qs.body_velocity = 0.0;
  }
  const auto r = quasistatic::solveQuasiStatic(d, qs);
  json sum;
  for (const auto& w : r.wheels)
    sum["wheels"].push_back({{"name", w.name},
                             {"normal_force_N", w.normal_N},
                             {"slip", w.slip},
                             {"sinkage_m", w.sinkage_m},
                             {"drawbar_pull_N", w.drawbar_pull_N},
                             {"motor_torque_Nm", w.motor_torque_Nm},
                             {"pass", w.pass}});
  sum["nfd_sample_N"] = r.nfd_sample_N;
  sum["nfd_population_N"] = r.nfd_population_N;
  sum["slip"] = r.rover_slip;
  sum["drawbar_pull_N"] = std::isfinite(r.drawbar_pull_N) ? json(r.drawbar_pull_N) : json(nullptr);
  sum["steady_state"] = {{"reached", true}, {"from_s", nullptr}, {"to_s", nullptr}, {"criterion", "quasi-static"}};
  sum["equations"] = model.equations();
  sum["duration_s"] = nullptr;
  sum["step_s"] = nullptr;
  sum["start"] = nullptr;
  sum["settle"] = nullptr;
  sum["solver"] = {{"newton_iterations", r.iterations}, {"residual", r.residual}};
  json unknowns = json::object();
  for (const auto& [name, value] : r.unknowns) unknowns[name] = value;
  sum["quasi_static"] = {{"method", r.method},       {"iterations", r.iterations},
                         {"residual", r.residual},   {"body_speed_m_s", r.body_speed_m_s},
                         {"lateral_force_N", r.lateral_force_N}, {"yaw_moment_Nm", r.yaw_moment_Nm},
                         {"unknowns", unknowns}};
  return sum;
}

/// CPU time of this process and of its waited-for children (gnuplot) [s].
double processCpuSeconds() {
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  return seconds(self.ru_utime) + seconds(self.ru_stime) + seconds(children.ru_utime) + seconds(children.ru_stime);
}

void makeOutputDirectory(const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError("--out " + out_dir + ": cannot be created (" + ec.message() + ")");
}

/// DIR/history.csv (README rover_sim, Outputs).
void writeHistory(const fs::path& file, const RoverDescription& d, const SimulationResult& r) {
  AtomicFile f(file);
  std::vector<std::string> head{"time_s"};
  for (const std::string& w : r.wheel_names)
    for (const char* q : {"normal_N", "traction_N", "resistance_N", "resisting_torque_Nm", "slip", "sinkage_m",
                          "pass", "motor_torque_Nm"})
      head.push_back(w + "." + q);
  for (const char* q : {"body_x_m", "body_y_m", "body_z_m", "body_e1", "body_e2", "body_e3", "body_e0",
                        "rover_slip", "drawbar_pull_N", "nfd_N"})
    head.emplace_back(q);
  // Joint stops (limits_deg), in joint order: angle, penetration, torque.
  for (const Joint& j : d.joints)
    if (j.stop)
      for (const char* q : {"angle_rad", "penetration_rad", "stop_torque_Nm"}) head.push_back(j.name + "." + q);
  writeCsvRow(f.stream(), head);
  std::vector<std::string> row;
  for (const Sample& x : r.history) {
    row.clear();
    row.push_back(formatNumber(x.t));
    for (const auto& w : x.wheels)
      for (double v : {w.normal, w.traction, w.resistance, w.torque, w.slip, w.sinkage,
                       static_cast<double>(w.pass), w.motor_torque})
        row.push_back(formatNumber(v));
    for (double v : {x.position.x(), x.position.y(), x.position.z(), x.orientation.x(), x.orientation.y(),
                     x.orientation.z(), x.orientation.w(), x.rover_slip, x.drawbar_pull, x.nfd_sample})
      row.push_back(formatNumber(v));
    for (const auto& sp : x.stops)
      for (double v : {sp.angle, sp.penetration, sp.torque}) row.push_back(formatNumber(v));
    writeCsvRow(f.stream(), row);
  }
  f.commit();
}

/// normal_forces.* and slip.* (Figs. 4.28-4.29).
void writeFigures(const std::string& out_dir, const std::string& rover, const SimulationResult& r) {
  PlotSpec pn{"Wheel normal forces (" + rover + ")", "Time t [s]", "Normal force F_n [N]", {}, "top right", {}};
  PlotSpec ps{"Wheel slip (" + rover + ")", "Time t [s]", "Slip s [-]", {}, "top right", {}};
  for (std::size_t k = 0; k < r.wheel_names.size(); ++k) {
    PlotSeries a{r.wheel_names[k], {}, {}, "lines", 1}, b = a;
    for (const Sample& x : r.history) {
      a.x.push_back(x.t);
      a.y.push_back(x.wheels[k].normal);
      b.x.push_back(x.t);
      b.y.push_back(x.wheels[k].slip);
    }
    pn.series.push_back(std::move(a));
    ps.series.push_back(std::move(b));
  }
  // One gnuplot process for both figures (its start-up is a fair part of the
  // tool's wall time on a 10 s run).
  writePlots(out_dir, {{"normal_forces", std::move(pn)}, {"slip", std::move(ps)}});
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json describe(const RoverDescription& d, const RoverModel& m) {
  json out;
  out["rover"] = d.name;
  const mbd::MultibodySystem& sys = *m.system;
  const auto kin = sys.initialKinematics();
  for (int b = 0; b < sys.numBodies(); ++b) {
    const mbd::Body& body = sys.body(mbd::BodyIndex(b));
    const mbd::Mat3 J = kin[static_cast<std::size_t>(b)].R_WB * body.inertia_B *
                        kin[static_cast<std::size_t>(b)].R_WB.transpose();
    json I = json::array();
    for (int i = 0; i < 3; ++i) I.push_back(vec(J.row(i).transpose()));
    out["bodies"].push_back(
        {{"name", body.name}, {"mass_kg", body.mass}, {"com_m", vec(kin[static_cast<std::size_t>(b)].p_WG)},
         {"inertia_kgm2", I}});
  }
  auto name = [&](int b) { return b == kGround ? std::string("ground") : d.bodies[static_cast<std::size_t>(b)].name; };
  out["joints"] = json::array();
  for (const Joint& j : d.joints) {
    json e{{"name", j.name}, {"type", toString(j.type)}, {"body_a", name(j.parent)}, {"body_b", name(j.child)}};
    e["point_m"] = j.type == JointType::Free ? json(nullptr) : vec(j.point_W);
    e["axis"] = (j.type == JointType::Free || j.type == JointType::Spherical) ? json(nullptr) : vec(j.axis_W);
    if (j.stop) {
      constexpr double deg = 180.0 / 3.14159265358979323846;
      // Back to the file's degrees (rounded off the radian round trip's last bit).
      auto inDeg = [&](double rad) { return std::round(rad * deg * 1e9) / 1e9; };
      e["limits_deg"] = json::array({inDeg(j.stop->lower), inDeg(j.stop->upper)});
      e["stop_stiffness_Nm_per_rad"] = j.stop->stiffness;
      e["stop_damping_Nms_per_rad2"] = j.stop->damping;
    }
    out["joints"].push_back(e);
  }
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    const Wheel& w = d.wheels[k];
    out["wheels"].push_back({{"name", w.name},
                             {"body", name(w.body)},
                             {"centre_m", vec(d.bodies[static_cast<std::size_t>(w.body)].com_W)},
                             {"radius_m", w.radius},
                             {"width_m", w.width}});
  }
  out["gravity_mps2"] = vec(m.gravity_W);
  out["ground"] = toString(m.ground);
  out["travel_direction"] = vec(m.travel_W);
  out["equations"] = m.equations();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  return runMain("rover_sim", [&]() -> int {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuSeconds();
    CLI::App app{"Simulates a rover description file in the multibody engine on soft soil or rigid ground."};
    std::string file, soil_arg, terrain_arg = "flat", ground_arg, configuration, out_dir, start_arg = "settle";
    std::vector<std::string> sets;
    double duration = 10.0, body_velocity = std::nan("");
    double damping = std::nan(""), v_eps = std::nan("");
    bool at_rest = false, want_describe = false, list = false, quasi_static = false;
    SimulationOptions so;
    app.add_option("--rover", file, "rover description (data/rovers/*.toml)")->required();
    app.add_option("--soil", soil_arg, "soil: a name in data/soils/ (A, B, ...) or a soil TOML file (default: the "
                                       "description's scenario soil)");
    app.add_option("--terrain", terrain_arg, "flat | slope:DEG | step:H | heightfield:FILE");
    app.add_option("--ground", ground_arg, "soft | rigid (default: the description's scenario ground)");
    app.add_option("--duration", duration, "simulated time [s]");
    app.add_flag("--at-rest", at_rest, "hold every wheel and steering motor at zero rate");
    app.add_option("--set", sets, "design parameter name=value (repeatable, applied in order)");
    app.add_option("--configuration", configuration, "a named configuration of the file, applied first");
    app.add_option("--body-velocity", body_velocity,
                   "prescribe the main body's speed along the travel [m/s]; its force is the drawbar pull");
    app.add_option("--out", out_dir, "output directory (history.csv, summary.json, plots)");
    app.add_flag("--describe", want_describe, "print the assembled model as JSON and run nothing");
    app.add_flag("--list-params", list, "print the design parameters (name unit default min max description)");
    app.add_option("--step", so.integrator.step, "integration step h [s]");
    app.add_option("--start", start_arg,
                   "soft soil: settle (default: the design pose, then --settle s at --settle-step) | quasi-static (the "
                   "quasi-static at-rest pose, no settling phase); README rover_sim, Soft-soil start-up");
    app.add_option("--settle", so.settle_s, "soft soil, --start settle: start-up phase at --settle-step [s]");
    app.add_option("--settle-step", so.settle_step, "step of the start-up phase [s]");
    app.add_option("--max-iterations", so.integrator.max_iterations, "corrector iteration cap");
    so.integrator.absolute_tolerance = 1e-12;
    app.add_option("--corrector-tolerance", so.integrator.absolute_tolerance,
                   "absolute corrector tolerance [m, rad], 1e-15 to 1e-3 (default 1e-12: a rover at rest barely "
                   "moves in a step, so the relative test alone cannot be met)");
    app.add_option("--damping", damping, "Azimi normal damping c_z of the soil [N s/m] (default: the soil file's, 600 if it gives none)");
    app.add_option("--speed-regularization", v_eps,
                   "v_eps of the wheel-soil model [m/s] (default 1e-3; --at-rest: 0.02, see README)");
    app.add_flag("--quasi-static", quasi_static,
                 "solve the steady state without time stepping (README: Quasi-static rover model); writes "
                 "summary.json only");
    app.add_option("--window", so.window_s, "steady-state window [s]");
    app.add_option("--sample", so.sample_interval, "history sampling interval [s]");
    if (auto status = parseCommandLine(app, argc, argv)) return *status;
    // NaN marks "not given" for these; a NaN given on the command line is bad input.
    for (const char* f : {"--damping", "--body-velocity", "--speed-regularization", "--corrector-tolerance"})
      if (app.count(f)) checkRange(f, app.get_option(f)->as<double>(), -HUGE_VAL, HUGE_VAL);

    RoverDescription d = readRoverDescription(file);
    if (list) {
      std::cout << listDesignParameters(d);
      return 0;
    }
    if (!configuration.empty()) d = applyConfiguration(d, configuration);
    d = applyDesignParameters(d, parseAssignments(sets));

    checkRange("--duration", duration, 1e-3, 1e4, "s");
    checkRange("--step", so.integrator.step, 1e-6, 0.01, "s");
    checkRange("--settle", so.settle_s, 0.0, 1e3, "s");
    checkRange("--settle-step", so.settle_step, 1e-6, 0.01, "s");
    checkRange("--window", so.window_s, 0.01, 1e3, "s");
    checkRange("--sample", so.sample_interval, 1e-4, 10.0, "s");
    // Below round-off of a position (~1e-16 m) the corrector cannot converge;
    // above a millimetre it stops before the step is solved.
    checkRange("--corrector-tolerance", so.integrator.absolute_tolerance, 1e-15, 1e-3, "m");
    if (so.integrator.max_iterations < 1 || so.integrator.max_iterations > 1000)
      throw InputError("--max-iterations: must be in [1, 1000]");
    if (!std::isnan(body_velocity)) checkRange("--body-velocity", body_velocity, -5.0, 5.0, "m/s");
    if (!std::isnan(damping)) checkRange("--damping", damping, 0.0, 1e7, "N s/m");
    if (start_arg == "settle")
      so.start = SimulationOptions::Start::Settle;
    else if (start_arg == "quasi-static")
      so.start = SimulationOptions::Start::QuasiStatic;
    else
      throw InputError("--start " + start_arg + ": expected settle or quasi-static");
    so.duration = duration;
    if (!std::isnan(v_eps)) checkRange("--speed-regularization", v_eps, 1e-6, 1.0, "m/s");

    BuildOptions bo;
    bo.gravity = d.scenario.gravity;
    bo.at_rest = at_rest;
    bo.body_velocity = body_velocity;
    bo.terrain = parseTerrain(terrain_arg);
    bo.wheel_options.speed_regularization = !std::isnan(v_eps) ? v_eps : at_rest ? 0.02 : 1e-3;
    if (ground_arg.empty())
      bo.ground = d.scenario.ground;
    else if (ground_arg == "soft" || ground_arg == "soil")
      bo.ground = ContactModel::Soil;
    else if (ground_arg == "rigid")
      bo.ground = ContactModel::Rigid;
    else
      throw InputError("--ground " + ground_arg + ": expected soft or rigid");
    if (bo.ground == ContactModel::Soil) {
      fs::path soil_file;
      if (!soil_arg.empty())
        soil_file = soilPath(soil_arg);
      else if (!d.scenario.soil.empty())
        soil_file = d.scenario.soil;
      else
        throw InputError(d.file + ": soft ground needs a soil: give --soil or scenario.soil");
      std::vector<double> widths;
      for (const Wheel& w : d.wheels) widths.push_back(w.width);
      bo.soil = terra::loadSoil(soil_file, widths);
      // Azimi damping (Eq. 3.9) settles the sinking rover; without it the
      // undamped vertical modes ring for seconds (README, rover_sim).
      if (!std::isnan(damping))
        bo.soil.c_z = damping;
      else if (bo.soil.c_z == 0.0)
        bo.soil.c_z = kDefaultDamping;
    }
    if (bo.terrain.kind == TerrainSpec::Kind::HeightField && !fs::exists(bo.terrain.height_field))
      throw InputError("--terrain heightfield:" + bo.terrain.height_field.string() + ": no such file");

    RoverModel model = buildRoverModel(d, bo);
    if (want_describe) {
      std::cout << describe(d, model).dump(2) << "\n";
      return 0;
    }
    if (out_dir.empty()) throw InputError("--out DIR is required to run a simulation");
    const std::vector<std::string> files = quasi_static ? std::vector<std::string>{"summary.json"}
                                                        : std::vector<std::string>{"history.csv", "summary.json"};
    checkOutputDirectory("--out", out_dir, files);

    // One summary.json for both branches: the common keys here, each branch
    // its own, written once at the end (after every other output).
    json sum;
    sum["rover"] = d.name;
    sum["file"] = d.file;
    sum["ground"] = toString(model.ground);
    sum["terrain"] = terrain_arg;
    sum["at_rest"] = at_rest;
    std::vector<std::string> notes = model.notes;
    std::optional<double> simulated_s;  // none: nothing is simulated (--quasi-static)
    if (quasi_static) {
      sum.update(quasiStaticSummary(d, bo, model, at_rest));
      makeOutputDirectory(out_dir);
    } else {
      for (const std::string& n : model.notes) std::cerr << "rover_sim: note: " << n << "\n";
      if (duration > 3.0)
        so.progress = [duration](double t) { std::fprintf(stderr, "rover_sim: t = %.0f / %.0f s\n", t, duration); };
      const SimulationResult r = simulateRover(d, model, so);
      for (const std::string& n : r.notes) std::cerr << "rover_sim: note: " << n << "\n";
      notes.insert(notes.end(), r.notes.begin(), r.notes.end());
      // ---- output (written only after the run succeeded)
      makeOutputDirectory(out_dir);
      {
        // history.csv is formatted and synced to disk while gnuplot draws the
        // figures: independent outputs, and most of each one's wall time is
        // waiting (fsync, the gnuplot child), so even on one core they
        // overlap. An error in either is thrown after both have finished.
        auto history = std::async(std::launch::async,
                                  [&] { writeHistory(fs::path(out_dir) / "history.csv", d, r); });
        std::exception_ptr figures_error;
        try {
          writeFigures(out_dir, d.name, r);
        } catch (...) {
          figures_error = std::current_exception();
        }
        history.get();
        if (figures_error) std::rethrow_exception(figures_error);
      }
      simulated_s = r.simulated_s;
      sum["duration_s"] = r.simulated_s;
      sum["step_s"] = so.integrator.step;
      sum["start"] = r.start;
      sum["settle"] = {{"duration_s", r.settle_s}, {"step_s", so.settle_step}};
      const SteadyState& st = r.steady;
      for (std::size_t k = 0; k < r.wheel_names.size(); ++k) {
        const auto& w = st.wheels.at(k);
        sum["wheels"].push_back({{"name", r.wheel_names[k]},
                                 {"normal_force_N", w.normal},
                                 {"slip", w.slip},
                                 {"sinkage_m", w.sinkage},
                                 {"drawbar_pull_N", w.drawbar},
                                 {"motor_torque_Nm", w.motor_torque},
                                 {"pass", w.pass}});
      }
      sum["nfd_sample_N"] = st.nfd_sample;
      sum["nfd_population_N"] = st.nfd_population;
      sum["slip"] = st.rover_slip;
      sum["drawbar_pull_N"] = model.drive ? json(st.drawbar_pull) : json(nullptr);
      sum["steady_state"] = {{"reached", st.reached}, {"from_s", st.from_s}, {"to_s", st.to_s},
                             {"criterion", st.criterion}};
      sum["equations"] = r.equations;
      sum["solver"] = {{"steps", r.stats.steps},
                       {"evaluations", r.stats.evaluations},
                       {"corrector_cap_hits", r.stats.corrector_cap_hits},
                       {"factorizations", r.stats.factorizations},
                       {"corrector_iterations", r.stats.corrector_iterations},
                       {"newton_iterations", r.stats.newton_iterations},
                       {"corrector_switches", r.stats.corrector_switches},
                       {"corrector_returns", r.stats.corrector_returns},
                       {"redone_steps", r.stats.redone_steps},
                       {"projection_corrections", r.stats.projection_corrections},
                       {"projections_skipped", r.stats.projections_skipped}};
    }
    // Wall and CPU time of the whole tool, output and gnuplot included (the
    // CPU time is the one to compare on a loaded machine).
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double cpu = processCpuSeconds() - cpu0;
    sum["wall_time_s"] = wall;
    sum["cpu_time_s"] = cpu;
    sum["realtime_factor"] = simulated_s ? json(*simulated_s / wall) : json(nullptr);
    sum["realtime_factor_cpu"] = simulated_s ? json(*simulated_s / cpu) : json(nullptr);
    sum["notes"] = notes;
    writeFileAtomic(fs::path(out_dir) / "summary.json", sum.dump(2) + "\n");
    return 0;
  });
}
