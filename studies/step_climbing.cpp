// step_climbing: the RCP climbing a step with velocity-controlled wheel
// motors and a constant bogie torque T_g (thesis Section 4.11, Figs.
// 4.37-4.43, Eq. 4.4). QUASI-STATIC, not the thesis's dynamic simulation:
// the rigid climb geometry of actuator_design (both sides at once, no slip,
// the wheel pinned at the step corner while it turns round it, Fig. 4.39)
// and, at every pose, the motor speed at which Eq. (4.4)'s torques of the
// front and middle motors and T_g balance the rate of potential energy
// (inertia and the impacts of the contact switches neglected; model and
// phases in chapter4/StepClimbing.hpp).
//
// Points: step height x T_g (plan.sweep grid). T_g goes through the
// description's named parameter bogie_torque_Nm (its positive sense moves
// load from the middle to the front wheels, rcp.toml), set to -T_g: the
// sense that moves load from the front to the middle wheels (L1394).
// Outputs per point: required_torque_Nm (the smallest T_lim that completes
// the climb), T_max_Nm (largest front or middle torque of the history at
// torque_limit), the peaks and minima of each motor, where the peak is, the
// climb's duration, the work balance, the smallest contact normal force
// (the bilateral rigid contacts of L1381 may have to pull) and the largest
// residual of the Newton-Euler statics of the same poses (independent check
// of the virtual-work balance).
// Report: the front and middle torque histories per step height (Figs.
// 4.40-4.43), T_max vs T_g, thesis_comparison.csv, histories.csv.
//
// Two models (parameter `models`, both by default, reported side by side):
// `quasi_static` as above and `dynamic`, the thesis's own kind of run: the
// full 3-D RCP on rigid ground with the step, contacts switched at run time
// (ground -> wall -> corner PinJoint -> top, each switch a plastic impact)
// and integrated in time (chapter4/StepClimbDynamic.hpp). Its T_max
// readings: the peak of the torque history at torque_limit and (with
// dynamic_required) the smallest T_lim with which the front wheels' climb
// (1, 2) and the whole climb (2) completes, by bisection over dynamic runs.
//
// Choices where the thesis is silent (parameters): T_g values (A20: 0..30
// N m), T_lim (A10; default 120 N m = k omega_ref, never binding), the
// step's distance ahead of the front wheel (0.05 m) and the climb's end (the
// rear wheel 0.05 m past the corner arc), as in actuator_design.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/StepClimbDynamic.hpp"
#include "rover/studies/chapter4/StepClimbing.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace step_climbing_study {
namespace {

struct Settings {
  desc::RoverDescription base;
  ch4::MotorLaw law;
  double approach = 0.05, beyond = 0.05, resolution = 0.001;
  ch4::DynamicClimbOptions dyn;
  int dynamic_required = 2;  // 0 none, 1 the front wheels' climb, 2 and the whole climb
  double required_tolerance = 0.5;
};

const std::string kQuasiStatic = "quasi_static", kDynamic = "dynamic";

Settings settings(const study::Parameters& p) {
  Settings s;
  s.base = desc::readRoverDescription(study::dataFile("rovers", p.text("rover"), ".toml"));
  if (s.base.parameter("bogie_torque_Nm") < 0)
    throw InputError(s.base.file, 0, "parameters", "the step climb needs the design parameter 'bogie_torque_Nm'");
  s.law.omega_ref = p.number("omega_ref");
  s.law.k = p.number("gain");
  s.law.T_lim = p.number("torque_limit");
  s.approach = p.number("approach");
  s.beyond = p.number("beyond");
  s.resolution = p.number("resolution");
  s.dyn.approach = s.approach;
  s.dyn.beyond = s.beyond;
  s.dyn.step_s = p.number("dynamic_step");
  s.dyn.max_time_s = p.number("dynamic_max_time");
  s.dynamic_required = static_cast<int>(p.integer("dynamic_required"));
  s.required_tolerance = p.number("required_tolerance");
  return s;
}

struct Climb {
  ch4::ClimbGeometry geometry;
  ch4::ClimbMasses masses;
  double T_g = 0.0;  // front-up sense, read back from the description
  ch4::StepClimbResult result;
};

Climb climb(const Settings& s, double height, double T_g) {
  Climb c;
  // The named parameter's positive sense moves load middle -> front: -T_g.
  const desc::RoverDescription d = desc::applyDesignParameters(s.base, {{"bogie_torque_Nm", -T_g}});
  c.T_g = ch4::frontUpBogieTorque(d);
  c.geometry = ch4::climbFromDescription(d, height, s.approach);
  c.masses = ch4::climbMassesFromDescription(d);
  const double end = ch4::climbEndProgress(c.geometry, s.beyond);
  c.result = ch4::quasiStaticStepClimb(c.geometry, c.masses, s.law, c.T_g, end, s.resolution);
  return c;
}

desc::RoverDescription withBogieTorque(const Settings& s, double T_g) {
  // The named parameter's positive sense moves load middle -> front: -T_g.
  return desc::applyDesignParameters(s.base, {{"bogie_torque_Nm", -T_g}});
}

std::string heightLabel(double h) { return formatNumber(h) + " m"; }

// The front and middle wheel torque figures of one step height (Figs.
// 4.40-4.43 for the thesis's 0.1 m and 0.3 m steps), series added by the caller.
// The front and middle wheel motor torque histories at one step height
// (Figs. 4.40-4.43), one series per bogie torque T_g.
struct TorqueFigures {
  TorqueFigures(double height, const std::string& model, double T_lim) : h(height) {
    const bool low = std::abs(h - 0.1) < 1e-9, high = std::abs(h - 0.3) < 1e-9;
    const std::string fig_f = low ? "Fig. 4.40: " : high ? "Fig. 4.42: " : "";
    const std::string fig_m = low ? "Fig. 4.41: " : high ? "Fig. 4.43: " : "";
    const std::string tail = " step (" + model + ", T_lim " + formatNumber(T_lim) + " N m)";
    front.title = fig_f + "front wheel motor torque, " + heightLabel(h) + tail;
    middle.title = fig_m + "middle wheel motor torque, " + heightLabel(h) + tail;
    front.xlabel = middle.xlabel = "Time [s]";
    front.ylabel = middle.ylabel = "Motor torque [N m]";
    front.legend_position = middle.legend_position = "top right";
  }
  void beginSeries(double T_g) {
    front.series.push_back({"T_g = " + formatNumber(T_g) + " N m", {}, {}, "lines"});
    middle.series.push_back(front.series.back());
  }
  void add(double t, double torque_front, double torque_middle) {
    front.series.back().x.push_back(t);
    front.series.back().y.push_back(torque_front);
    middle.series.back().x.push_back(t);
    middle.series.back().y.push_back(torque_middle);
  }
  // front_torque_h<h><suffix>, middle_torque_h<h><suffix>
  void draw(study::Report& r, const std::string& suffix) const {
    r.plot("front_torque_h" + formatNumber(h) + suffix, front);
    r.plot("middle_torque_h" + formatNumber(h) + suffix, middle);
  }
  double h;
  PlotSpec front, middle;
};

// One dynamic climb (and the bisection for the smallest completing T_lim).
// Energies and the weight per side (half the rover's: both sides climb at
// once), as the quasi-static model's.
opt::Outputs dynamicPoint(const Settings& s, double h, double T_g) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const desc::RoverDescription d = withBogieTorque(s, T_g);
  const ch4::DynamicClimbResult r = ch4::dynamicStepClimb(d, h, s.law, s.dyn);
  double required = nan, required_front = nan;
  if (s.dynamic_required) {
    if (r.completed && s.dynamic_required >= 2)
      required = ch4::dynamicRequiredTorque(d, h, s.law, s.dyn, 0.0, s.law.T_lim, s.required_tolerance);
    ch4::DynamicClimbOptions front = s.dyn;
    front.goal = ch4::DynamicClimbOptions::Goal::FrontClimb;
    required_front = ch4::dynamicRequiredTorque(d, h, s.law, front, 0.0, s.law.T_lim, s.required_tolerance);
  }
  double min_speed = std::numeric_limits<double>::infinity();
  for (const ch4::DynamicClimbSample& q : r.samples)
    if (q.t > 0.5) min_speed = std::min(min_speed, q.speed);
  const double stall = r.completed || r.samples.empty() ? -1.0 : r.samples.back().progress;
  return {{"required_torque_Nm", required},
          {"required_progress_m", nan},
          {"required_front_phase", nan},
          {"T_max_Nm", std::max(r.peak_front, r.peak_middle)},
          {"required_front_climb_Nm", required_front},
          {"peak_front_climb_Nm", r.peak_front_climb},
          {"stall_progress_m", stall},
          {"peak_front_Nm", r.peak_front},
          {"peak_middle_Nm", r.peak_middle},
          {"min_front_Nm", r.min_front},
          {"min_middle_Nm", r.min_middle},
          {"peak_on_front", r.peak_on_front ? 1.0 : 0.0},
          {"peak_front_phase", static_cast<double>(r.peak_front_phase)},
          {"peak_progress_m", nan},
          {"completed", r.completed ? 1.0 : 0.0},
          {"duration_s", r.duration},
          {"min_speed_m_s", std::isfinite(min_speed) ? min_speed : nan},
          {"lift_energy_J", 0.5 * r.lift_energy},
          {"motor_work_J", 0.5 * r.motor_work},
          {"bogie_work_J", 0.5 * r.bogie_work},
          {"weight_side_N", 0.5 * r.weight},
          {"min_normal_N", nan},
          {"statics_residual_N", nan},
          {"T_g_applied_Nm", ch4::frontUpBogieTorque(d)},
          {"peak_front_climb_front_Nm", r.peak_front_climb_front},
          {"impacts", static_cast<double>(r.impacts)},
          {"impact_loss_J", 0.5 * r.impact_loss},
          {"energy_residual_J", 0.5 * r.energy_residual},
          {"max_violation_m", r.max_position_violation},
          {"pin_up_N", r.pin_up_N}};
}

struct StepClimbing : study::Study {
  study::StudyInfo info() const override {
    return {"step_climbing",
            "RCP climbing a 0.1 m and a 0.3 m step (rigid, corner pin) with Eq. (4.4) velocity motors and a constant "
            "bogie torque: wheel torque histories and T_max vs T_g (quasi-static)",
            "Section 4.11, Figs. 4.37-4.43, Eq. 4.4"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description (name in data/rovers/ or path) with the RCP's body, joint and "
                                   "wheel names and the design parameter bogie_torque_Nm");
    p.addNumbers("step_heights", {0.1, 0.3}, "m", "step heights (L1369: 0.1 m and 0.3 m)").atLeast(0.01).atMost(1);
    p.addNumbers("bogie_torques", {0, 5, 10, 15, 20, 25, 30}, "N*m",
                 "constant bogie torque T_g on each side bogie, front-to-middle sense (L1394: 0 < T_g < 30 N m; "
                 "values not given, THESIS_CH4 A20)")
        .atLeast(-100)
        .atMost(100);
    p.addNumber("omega_ref", 1.2, "rad/s", "wheel rate command of Eq. (4.4) (L1392)").above(0).atMost(20);
    p.addNumber("gain", 100.0, "N*m*s", "proportional gain k of Eq. (4.4) (L1392)").above(0).atMost(1e6);
    p.addNumber("torque_limit", 120.0, "N*m",
                "T_lim of Eq. (4.4) (not given, THESIS_CH4 A10); default k omega_ref: never binding, the histories "
                "show the torque the controller asks for")
        .above(0)
        .atMost(1e6);
    p.addNumber("approach", 0.05, "m", "distance of the step's wall ahead of the front wheel at the start (thesis silent)")
        .atLeast(0)
        .atMost(5);
    p.addNumber("beyond", 0.05, "m", "the climb ends with the rear wheel this far past the corner arc (thesis silent)")
        .atLeast(0)
        .atMost(5);
    p.addNumber("resolution", 0.00025, "m",
                "progress step of the quasi-static climb (the peaks right after a contact switch converge linearly: "
                "1 mm gives them about 1 % low)")
        .atLeast(1e-5)
        .atMost(0.05);
    p.addTexts("models", {kQuasiStatic, kDynamic}, "-",
               "models run: quasi_static (planar climb geometry, inertia left out) and dynamic (3-D RCP on rigid "
               "ground, contacts switched at run time with the corner PinJoint, integrated in time)")
        .oneOf({kQuasiStatic, kDynamic});
    p.addNumber("dynamic_step", 1e-3, "s", "time step of the dynamic model (trapezoidal, augmented Lagrangian)")
        .atLeast(1e-5)
        .atMost(0.01);
    p.addNumber("dynamic_max_time", 30.0, "s", "the dynamic climb is given up (not completed) after this")
        .above(1)
        .atMost(600);
    p.addInteger("dynamic_required", 2, "-",
                 "dynamic model's smallest completing T_lim by bisection (about 8 runs each): 2 for the front "
                 "wheels' climb and the whole climb, 1 for the front wheels' climb only, 0 none (only the run at "
                 "torque_limit)")
        .atLeast(0)
        .atMost(2);
    p.addNumber("required_tolerance", 0.5, "N*m", "bisection tolerance of the dynamic smallest completing T_lim")
        .above(0.01)
        .atMost(50);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const Settings s = settings(p);
    study::Plan plan;
    plan.inputs = {study::dataFile("rovers", p.text("rover"), ".toml")};
    plan.sweep = opt::Sweep::grid({opt::texts("model", p.texts("models")),
                                   opt::numbers("step_height_m", p.numbers("step_heights")),
                                   opt::numbers("T_g_Nm", p.numbers("bogie_torques"))});
    plan.outputs = {"required_torque_Nm", "required_progress_m", "required_front_phase", "T_max_Nm",
                    "required_front_climb_Nm", "peak_front_climb_Nm", "stall_progress_m",
                    "peak_front_Nm",      "peak_middle_Nm",      "min_front_Nm",         "min_middle_Nm",
                    "peak_on_front",      "peak_front_phase",    "peak_progress_m",      "completed",
                    "duration_s",         "min_speed_m_s",       "lift_energy_J",        "motor_work_J",
                    "bogie_work_J",       "weight_side_N",       "min_normal_N",         "statics_residual_N",
                    "T_g_applied_Nm",     "peak_front_climb_front_Nm", "impacts",    "impact_loss_J",
                    "energy_residual_J",  "max_violation_m",     "pin_up_N"};
    plan.evaluate = [s](const opt::Point& x) -> opt::Outputs {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      if (x.text("model") == kDynamic) return dynamicPoint(s, x.number("step_height_m"), x.number("T_g_Nm"));
      const Climb c = climb(s, x.number("step_height_m"), x.number("T_g_Nm"));
      const ch4::StepClimbResult& r = c.result;
      // Statics of every pose away from a phase switch (the rates straddle a kink there).
      double min_normal = std::numeric_limits<double>::infinity(), residual = 0.0;
      for (const ch4::ClimbSample& q : r.samples) {
        if (q.phase_change || q.speed <= 0.0) continue;  // a kink inside the interval; the stalled pose
        const ch4::ClimbStatics st =
            ch4::climbStatics(c.geometry, c.masses, q.pose, q.torque_front, q.torque_middle, c.T_g);
        min_normal = std::min({min_normal, st.normal_front, st.normal_middle, st.normal_rear});
        residual = std::max({residual, st.residual_force, st.residual_moment / c.geometry.radius});
      }
      return {{"required_torque_Nm", r.required_torque},
              {"required_progress_m", r.required_progress},
              {"required_front_phase", static_cast<double>(r.required_front_phase)},
              {"T_max_Nm", std::max(r.peak_front, r.peak_middle)},
              {"required_front_climb_Nm", r.required_front_climb},
              {"peak_front_climb_Nm", r.peak_front_climb},
              {"stall_progress_m", r.completed ? -1.0 : r.stall_progress},
              {"peak_front_Nm", r.peak_front},
              {"peak_middle_Nm", r.peak_middle},
              {"min_front_Nm", r.min_front},
              {"min_middle_Nm", r.min_middle},
              {"peak_on_front", r.peak_on_front ? 1.0 : 0.0},
              {"peak_front_phase", static_cast<double>(r.peak_front_phase)},
              {"peak_progress_m", r.peak_progress},
              {"completed", r.completed ? 1.0 : 0.0},
              {"duration_s", r.duration},
              {"min_speed_m_s", r.min_speed},
              {"lift_energy_J", r.lift_energy},
              {"motor_work_J", r.motor_work},
              {"bogie_work_J", r.bogie_work},
              {"weight_side_N", c.masses.weight()},
              {"min_normal_N", min_normal},
              {"statics_residual_N", residual},
              {"T_g_applied_Nm", c.T_g},
              {"peak_front_climb_front_Nm", nan},
              {"impacts", nan},
              {"impact_loss_J", nan},
              {"energy_residual_J", nan},
              {"max_violation_m", nan},
              {"pin_up_N", nan}};
    };
    return plan;
  }

  void report(study::Report& r) const override;
};

void StepClimbing::report(study::Report& r) const {
  const CsvTable& t = r.results();
  const Settings s = settings(r.params());
  const std::size_t st = t.column("status"), hc = t.column("step_height_m"), gc = t.column("T_g_Nm"),
                    rc = t.column("required_torque_Nm"), mc = t.column("T_max_Nm"), modc = t.column("model");
  // Per height, sorted by T_g: the two T_max readings over the whole climb
  // and over the front wheels' climb, the smallest torque, where the peak is.
  struct Row {
    double T_g, required, T_max, required_front, peak_front_climb, min_torque, stall;
    bool front_wall;
  };
  std::map<double, std::vector<Row>> rows;
  auto num = [&](const CsvRow& row, const char* c) { return t.number(row, t.column(c)); };
  for (const CsvRow& row : t.rows()) {
    if (row.fields[st] != "ok" || row.fields[modc] != kQuasiStatic) continue;
    const double phase = num(row, "peak_front_phase");
    rows[t.number(row, hc)].push_back(
        {t.number(row, gc), t.number(row, rc), t.number(row, mc), num(row, "required_front_climb_Nm"),
         num(row, "peak_front_climb_Nm"), std::min(num(row, "min_front_Nm"), num(row, "min_middle_Nm")),
         num(row, "stall_progress_m"), num(row, "peak_on_front") == 1.0 && (phase == 1.0 || phase == 2.0)});
  }
  for (auto& [h, v] : rows) std::sort(v.begin(), v.end(), [](const Row& a, const Row& b) { return a.T_g < b.T_g; });

  // ---- Torque histories (Figs. 4.40-4.43), recomputed (a climb takes well under a second).
  std::ostringstream hist;
  writeCsvRow(hist, {"step_height_m", "T_g_Nm", "t_s", "progress_m", "speed_m_s", "torque_front_Nm", "torque_middle_Nm",
                     "omega_front_rad_s", "omega_middle_rad_s", "front_phase", "middle_phase", "rear_phase",
                     "normal_front_N", "normal_middle_N", "normal_rear_N", "traction_front_N", "traction_middle_N",
                     "statics_residual_N"});
  for (const auto& [h, v] : rows) {
    TorqueFigures fig(h, "quasi-static", s.law.T_lim);
    for (const Row& row : v) {
      const Climb c = climb(s, h, row.T_g);
      fig.beginSeries(row.T_g);
      for (const ch4::ClimbSample& q : c.result.samples) {
        // Contact forces of Fig. 4.39 (F_n, F_tau) from the statics of the same pose.
        const ch4::ClimbStatics f =
            ch4::climbStatics(c.geometry, c.masses, q.pose, q.torque_front, q.torque_middle, c.T_g);
        fig.add(q.t, q.torque_front, q.torque_middle);
        writeCsvRow(hist, {formatNumber(h), formatNumber(row.T_g), formatNumber(q.t), formatNumber(q.progress),
                           formatNumber(q.speed), formatNumber(q.torque_front), formatNumber(q.torque_middle),
                           formatNumber(q.omega_front), formatNumber(q.omega_middle), ch4::toString(q.front),
                           ch4::toString(q.middle), ch4::toString(q.rear), formatNumber(f.normal_front),
                           formatNumber(f.normal_middle), formatNumber(f.normal_rear), formatNumber(f.traction_front),
                           formatNumber(f.traction_middle),
                           formatNumber(std::max(f.residual_force, f.residual_moment / c.geometry.radius))});
      }
    }
    fig.draw(r, "");
  }
  writeFileAtomic(r.dir() / "histories.csv", hist.str());

  // ---- The dynamic model's points, per height sorted by T_g.
  struct DynRow {
    double T_g, required, T_max, front_climb, front_climb_front, min_torque, required_front;
    bool completed, front_peak;
  };
  std::map<double, std::vector<DynRow>> dyn;
  for (const CsvRow& row : t.rows()) {
    if (row.fields[st] != "ok" || row.fields[modc] != kDynamic) continue;
    auto nan_ok = [&](const char* c) { return t.numberOrNaN(row, t.column(c)); };
    const double phase = num(row, "peak_front_phase");
    dyn[t.number(row, hc)].push_back(
        {t.number(row, gc), t.numberOrNaN(row, rc), t.number(row, mc), nan_ok("peak_front_climb_Nm"),
         nan_ok("peak_front_climb_front_Nm"), std::min(num(row, "min_front_Nm"), num(row, "min_middle_Nm")),
         nan_ok("required_front_climb_Nm"), num(row, "completed") == 1.0, num(row, "peak_on_front") == 1.0 && (phase == 1.0 || phase == 2.0)});
  }
  for (auto& [h, v] : dyn) std::sort(v.begin(), v.end(), [](const DynRow& a, const DynRow& b) { return a.T_g < b.T_g; });
  if (!dyn.empty()) {
    // Torque histories of the dynamic runs at torque_limit (Figs. 4.40-4.43), re-run.
    std::ostringstream dh;
    writeCsvRow(dh, {"step_height_m", "T_g_Nm", "t_s", "progress_m", "speed_m_s", "torque_front_Nm", "torque_middle_Nm",
                     "omega_front_rad_s", "omega_middle_rad_s", "front_phase", "middle_phase", "rear_phase",
                     "contact_force_front_N", "contact_force_middle_N"});
    for (const auto& [h, v] : dyn) {
      TorqueFigures fig(h, "dynamic 3-D", s.law.T_lim);
      for (const DynRow& row : v) {
        const ch4::DynamicClimbResult c = ch4::dynamicStepClimb(withBogieTorque(s, row.T_g), h, s.law, s.dyn);
        fig.beginSeries(row.T_g);
        for (const ch4::DynamicClimbSample& q : c.samples) {
          fig.add(q.t, q.torque_front, q.torque_middle);
          writeCsvRow(dh, {formatNumber(h), formatNumber(row.T_g), formatNumber(q.t), formatNumber(q.progress),
                           formatNumber(q.speed), formatNumber(q.torque_front), formatNumber(q.torque_middle),
                           formatNumber(q.omega_front), formatNumber(q.omega_middle), ch4::toString(q.front),
                           ch4::toString(q.middle), ch4::toString(q.rear), formatNumber(q.force_front),
                           formatNumber(q.force_middle)});
        }
      }
      fig.draw(r, "_dynamic");
    }
    writeFileAtomic(r.dir() / "histories_dynamic.csv", dh.str());
  }

  // ---- T_max vs T_g: the smallest completing T_lim (whole climb, solid; front wheels' climb, dashed) and
  // the peaks of the histories at torque_limit.
  PlotSpec tm, pk;
  tm.title = "T_max: smallest wheel torque limit that completes the climb (quasi-static)";
  pk.title = "Peak wheel motor torque of the history (T_lim " + formatNumber(s.law.T_lim) + " N m)";
  tm.xlabel = pk.xlabel = "Bogie torque T_g, front-to-middle sense [N m]";
  tm.ylabel = pk.ylabel = "Wheel motor torque [N m]";
  tm.legend_position = pk.legend_position = "top left";
  for (const auto& [h, v] : rows) {
    PlotSeries req{"whole climb, " + heightLabel(h), {}, {}, "linespoints"},
        reqf{"front climb, " + heightLabel(h), {}, {}, "linespoints", 2}, peak = req, peakf = reqf;
    for (const Row& row : v) {
      req.x.push_back(row.T_g), req.y.push_back(row.required);
      reqf.x.push_back(row.T_g), reqf.y.push_back(row.required_front);
      peak.x.push_back(row.T_g), peak.y.push_back(row.T_max);
      if (std::isfinite(row.peak_front_climb)) peakf.x.push_back(row.T_g), peakf.y.push_back(row.peak_front_climb);
    }
    tm.series.push_back(std::move(req));
    tm.series.push_back(std::move(reqf));
    pk.series.push_back(std::move(peak));
    pk.series.push_back(std::move(peakf));
  }
  for (const auto& [h, v] : dyn) {
    PlotSeries reqf{"dynamic, front climb, " + heightLabel(h), {}, {}, "linespoints", 4};
    for (const DynRow& row : v)
      if (std::isfinite(row.required_front)) reqf.x.push_back(row.T_g), reqf.y.push_back(row.required_front);
    if (!reqf.x.empty()) tm.series.push_back(std::move(reqf));
    PlotSeries req{"dynamic, whole climb, " + heightLabel(h), {}, {}, "linespoints", 3},
        peak{"dynamic, whole climb, " + heightLabel(h), {}, {}, "linespoints", 3},
        peakf{"dynamic, front climb, " + heightLabel(h), {}, {}, "linespoints", 4};
    for (const DynRow& row : v) {
      if (std::isfinite(row.required)) req.x.push_back(row.T_g), req.y.push_back(row.required);
      peak.x.push_back(row.T_g), peak.y.push_back(row.T_max);
      if (std::isfinite(row.front_climb)) peakf.x.push_back(row.T_g), peakf.y.push_back(row.front_climb);
    }
    if (!req.x.empty()) tm.series.push_back(std::move(req));
    pk.series.push_back(std::move(peak));
    if (!peakf.x.empty()) pk.series.push_back(std::move(peakf));
  }
  tm.series.push_back({"thesis L1098: 0.3 m, T_g 30 N m, wheels 24 N m", {30.0}, {24.0}, "points"});
  r.plot("t_max_vs_tg", tm);
  r.plot("peak_torque_vs_tg", pk);

  // ---- thesis_comparison.csv.
  std::vector<study::ThesisComparisonRow> cmp;
  // Strictly falling along T_g (Row or DynRow).
  auto falls = [](const auto& v, auto field) {
    bool ok = v.size() >= 2;
    for (std::size_t k = 1; k < v.size(); ++k) ok = ok && v[k].*field < v[k - 1].*field;
    return ok;
  };
  auto listOf = [](const std::vector<Row>& v, double Row::*field) {
    std::string out;
    for (const Row& row : v) out += (out.empty() ? "" : ", ") + formatNumber(std::round(row.*field * 100) / 100);
    return out;
  };
  for (const auto& [h, v] : rows) {
    const std::string fig = std::abs(h - 0.1) < 1e-9 ? "Figs. 4.40-4.41" : std::abs(h - 0.3) < 1e-9 ? "Figs. 4.42-4.43" : "";
    const std::string label = heightLabel(h) + " step" + (fig.empty() ? "" : " (" + fig + ")");
    cmp.push_back(study::trendRow(
        "T_max falls as T_g rises, " + label + ", whole climb", falls(v, &Row::required),
        "smallest T_lim that completes the climb (quasi-static) over T_g = " + listOf(v, &Row::T_g) +
            " N m: " + listOf(v, &Row::required) + " N m, strictly decreasing required; thesis L1405, L1414"));
    cmp.push_back(study::trendRow(
        "T_max falls as T_g rises, " + label + ", front wheels' climb (wall and corner)", falls(v, &Row::required_front),
        "smallest T_lim that carries the front wheels over the wall and corner, over the same T_g: " +
            listOf(v, &Row::required_front) + " N m; the phase the thesis singles out, L1412"));
    bool front_wall = !v.empty();
    for (const Row& row : v) front_wall = front_wall && row.front_wall;
    cmp.push_back(study::trendRow(
        "peak wheel torque while the front wheel climbs the wall or corner, on the front motor, " + heightLabel(h),
        front_wall, "for every T_g the history's peak (T_lim " + formatNumber(s.law.T_lim) +
                        " N m) is the front motor's with the front wheel on the wall or pinned at the corner; thesis "
                        "L1405, L1412"));
    bool negative = false;
    for (const Row& row : v) negative = negative || row.min_torque < 0.0;
    cmp.push_back(study::trendRow("negative wheel torques during the climb, " + heightLabel(h), negative,
                                  "some front or middle torque < 0 in some run (velocity control on irregular "
                                  "ground); thesis L1405"));
  }
  // L1098: the 0.3 m step with 24 N m at the wheels needs about 30 N m of bogie torque.
  double tg_for_24 = std::nan(""), at_30 = std::nan(""), at_30_front = std::nan("");
  std::string range_03 = "no 0.3 m points";
  if (auto it = std::find_if(rows.begin(), rows.end(), [](const auto& e) { return std::abs(e.first - 0.3) < 1e-9; });
      it != rows.end()) {
    const std::vector<Row>& v = it->second;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::abs(v[k].T_g - 30.0) < 1e-9) at_30 = v[k].required, at_30_front = v[k].required_front;
      if (k > 0 && std::isnan(tg_for_24) && (v[k - 1].required - 24.0) * (v[k].required - 24.0) <= 0.0 &&
          v[k - 1].required != v[k].required)
        tg_for_24 = v[k - 1].T_g +
                    (24.0 - v[k - 1].required) * (v[k].T_g - v[k - 1].T_g) / (v[k].required - v[k - 1].required);
    }
    if (!v.empty()) {
      range_03 = formatNumber(std::round(v.front().required * 10) / 10) + " to " +
                 formatNumber(std::round(v.back().required * 10) / 10) + " N m over T_g = " +
                 formatNumber(v.front().T_g) + " to " + formatNumber(v.back().T_g) + " N m";
    }
  }
  cmp.push_back({"bogie torque that lets the RCP climb 0.3 m with 24 N m wheel torque", 30.0, tg_for_24, "N*m",
                 "thesis L1098 (dynamic simulation); ours: T_g where the smallest completing T_lim = 24 N m, linear "
                 "interpolation in the T_g sweep; n/a when 24 N m is not reached in it (ours: " + range_03 + ")"});
  cmp.push_back({"wheel torque needed to climb 0.3 m with T_g = 30 N m", 24.0, at_30, "N*m",
                 "thesis L1098; ours: smallest completing T_lim (quasi-static) at T_g = 30 N m"});
  cmp.push_back({"wheel torque needed for the front wheels' climb of 0.3 m with T_g = 30 N m", 24.0, at_30_front, "N*m",
                 "thesis L1098; ours: smallest T_lim that carries the front wheels over the wall and corner at T_g = "
                 "30 N m (the middle wheels' climb is not included)"});
  // The dynamic model's rows (the quasi-static rows above are kept as they were).
  auto listDyn = [](const std::vector<DynRow>& v, double DynRow::*field) {
    std::string out;
    for (const DynRow& row : v)
      out += (out.empty() ? "" : ", ") +
             (std::isfinite(row.*field) ? formatNumber(std::round(row.*field * 100) / 100) : std::string("n/a"));
    return out;
  };
  for (const auto& [h, v] : dyn) {
    const std::string fig = std::abs(h - 0.1) < 1e-9 ? "Figs. 4.40-4.41" : std::abs(h - 0.3) < 1e-9 ? "Figs. 4.42-4.43" : "";
    const std::string label = heightLabel(h) + " step" + (fig.empty() ? "" : " (" + fig + ")");
    if (s.dynamic_required >= 2)
      cmp.push_back(study::trendRow(
          "dynamic 3-D model: T_max falls as T_g rises, " + label + ", whole climb", falls(v, &DynRow::required),
          "smallest T_lim that completes the dynamic climb (bisection, " + formatNumber(s.required_tolerance) +
              " N m) over T_g = " + listDyn(v, &DynRow::T_g) + " N m: " + listDyn(v, &DynRow::required) +
              " N m (n/a: not completed even at T_lim " + formatNumber(s.law.T_lim) +
              " N m), strictly decreasing required; thesis L1405, L1414"));
    if (s.dynamic_required)
      cmp.push_back(study::trendRow(
          "dynamic 3-D model: T_max falls as T_g rises, " + label + ", front wheels' climb (wall and corner)",
          falls(v, &DynRow::required_front),
          "smallest T_lim that carries the front wheels onto the top in the dynamic run, over the same T_g: " +
              listDyn(v, &DynRow::required_front) + " N m; the phase the thesis singles out, L1412"));
    cmp.push_back(study::trendRow(
        "dynamic 3-D model: peak wheel torque falls as T_g rises, " + label + ", whole climb", falls(v, &DynRow::T_max),
        "peak front or middle torque of the dynamic history at T_lim " + formatNumber(s.law.T_lim) +
            " N m over the same T_g: " + listDyn(v, &DynRow::T_max) + " N m; thesis L1405, L1414"));
    cmp.push_back(study::trendRow(
        "dynamic 3-D model: front motor's peak torque of the front wheels' climb falls as T_g rises, " + label,
        falls(v, &DynRow::front_climb_front),
        "largest front torque while the front wheels are on the wall or pinned at the corner (dynamic, T_lim " +
            formatNumber(s.law.T_lim) + " N m) over the same T_g: " + listDyn(v, &DynRow::front_climb_front) +
            " N m; the phase the thesis singles out, L1412"));
    bool negative = false;
    for (const DynRow& row : v) negative = negative || row.min_torque < 0.0;
    cmp.push_back(study::trendRow("dynamic 3-D model: negative wheel torques during the climb, " + heightLabel(h),
                                  negative, "some front or middle torque < 0 in some dynamic run; thesis L1405"));
  }
  if (auto it = std::find_if(dyn.begin(), dyn.end(), [](const auto& e) { return std::abs(e.first - 0.3) < 1e-9; });
      it != dyn.end()) {
    const std::vector<DynRow>& v = it->second;
    double req30 = std::nan(""), front30 = std::nan(""), tg24 = std::nan(""), reqf30 = std::nan(""),
           tg24_front = std::nan("");
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::abs(v[k].T_g - 30.0) < 1e-9)
        req30 = v[k].required, front30 = v[k].front_climb_front, reqf30 = v[k].required_front;
      if (k > 0 && std::isnan(tg24) && std::isfinite(v[k - 1].required) && std::isfinite(v[k].required) &&
          (v[k - 1].required - 24.0) * (v[k].required - 24.0) <= 0.0 && v[k - 1].required != v[k].required)
        tg24 = v[k - 1].T_g + (24.0 - v[k - 1].required) * (v[k].T_g - v[k - 1].T_g) / (v[k].required - v[k - 1].required);
      if (k > 0 && std::isnan(tg24_front) && std::isfinite(v[k - 1].required_front) &&
          std::isfinite(v[k].required_front) && (v[k - 1].required_front - 24.0) * (v[k].required_front - 24.0) <= 0.0 &&
          v[k - 1].required_front != v[k].required_front)
        tg24_front = v[k - 1].T_g + (24.0 - v[k - 1].required_front) * (v[k].T_g - v[k - 1].T_g) /
                                        (v[k].required_front - v[k - 1].required_front);
    }
    if (s.dynamic_required >= 2) {
      cmp.push_back({"dynamic 3-D model: wheel torque needed to climb 0.3 m with T_g = 30 N m", 24.0, req30, "N*m",
                     "thesis L1098; ours: smallest T_lim that completes the dynamic climb at T_g = 30 N m (n/a: not "
                     "completed even at T_lim " + formatNumber(s.law.T_lim) + " N m)"});
      cmp.push_back({"dynamic 3-D model: bogie torque that lets the RCP climb 0.3 m with 24 N m wheel torque", 30.0, tg24,
                     "N*m", "thesis L1098; ours: T_g where the dynamic smallest completing T_lim = 24 N m, linear "
                     "interpolation in the T_g sweep (n/a when not reached: " + listDyn(v, &DynRow::required) + " N m)"});
    }
    if (s.dynamic_required >= 1) {
      cmp.push_back({"dynamic 3-D model: wheel torque needed for the front wheels' climb of 0.3 m with T_g = 30 N m",
                     24.0, reqf30, "N*m",
                     "thesis L1098; ours: smallest T_lim that carries the front wheels onto the top in the dynamic run "
                     "at T_g = 30 N m (the middle wheels' climb is not included)"});
      cmp.push_back({"dynamic 3-D model: bogie torque that lets the front wheels climb 0.3 m with 24 N m wheel torque",
                     30.0, tg24_front, "N*m",
                     "thesis L1098; ours: T_g where the dynamic smallest T_lim of the front wheels' climb = 24 N m, "
                     "linear interpolation in the T_g sweep (" + listDyn(v, &DynRow::required_front) + " N m)"});
    }
    cmp.push_back({"dynamic 3-D model: front motor's peak torque of the front wheels' climb of 0.3 m at T_g = 30 N m",
                   24.0, front30, "N*m",
                   "thesis L1098; ours: largest front torque while the front wheels are on the wall or pinned at the "
                   "corner (dynamic, T_lim " + formatNumber(s.law.T_lim) + " N m; the middle wheels' climb not included)"});
  }
  study::writeThesisComparison(r.dir() / "thesis_comparison.csv", cmp);

  if (!r.quiet()) {
    for (const auto& [h, v] : rows) {
      std::printf("step %s: T_g [N m] %s\n", heightLabel(h).c_str(), listOf(v, &Row::T_g).c_str());
      std::printf("  required T_lim, whole climb [N m] %s\n  required T_lim, front climb [N m] %s\n"
                  "  history peak [N m] %s\n",
                  listOf(v, &Row::required).c_str(), listOf(v, &Row::required_front).c_str(),
                  listOf(v, &Row::T_max).c_str());
    }
    std::printf("0.3 m: T_g for 24 N m wheels %s N m (thesis 30); at T_g = 30: %s N m (thesis 24)\n",
                formatNumber(tg_for_24).c_str(), formatNumber(at_30).c_str());
    for (const auto& [h, v] : dyn) {
      std::printf("dynamic, step %s: T_g [N m] %s\n", heightLabel(h).c_str(), listDyn(v, &DynRow::T_g).c_str());
      std::printf("  required T_lim, whole climb [N m] %s\n  required T_lim, front climb [N m] %s\n"
                  "  history peak [N m] %s\n  front motor peak, front climb [N m] %s\n",
                  listDyn(v, &DynRow::required).c_str(), listDyn(v, &DynRow::required_front).c_str(),
                  listDyn(v, &DynRow::T_max).c_str(),
                  listDyn(v, &DynRow::front_climb_front).c_str());
    }
  }
}

}  // namespace

ROVER_STUDY(StepClimbing);

}  // namespace step_climbing_study
