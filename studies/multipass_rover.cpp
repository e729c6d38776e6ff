// multipass_rover: Section 4.12.2 on the full RCP (Figs. 4.48-4.49a,
// Table 4.12): the rover driving straight on flat soil B, its wheels at the
// motor rate omega and its main body at the prescribed speed (1 - slip)
// omega r (the drawbar-pull test of L1571: a rheonomic "specify translational
// velocity" constraint whose force is the drawbar pull), every wheel rolling
// in the rut of the wheels ahead on its side (front = pass 1, middle = pass 2,
// rear = pass 3; Senatore-Sandu Eqs. 4.8-4.10 with the constants of Table
// 4.11, the engine's multipass ruts). Per configuration: each wheel's normal
// force and drawbar pull F_t - R_c (Eq. 4.1), the total, and the force of the
// prescribed-velocity constraint; beside it the single-wheel analysis of
// multipass_optimum (the quasi-static test bed per pass, Section 4.12.1.1)
// at the same loads, and its optimum (Table 4.12: 181.5 / 259.1 / 271.8 N,
// NFD 43.7 N on soil B at 50 % slip).
//
// Models: the dynamic run (chapter4 settings of rover_sim, the reference: the
// thesis simulated) and the quasi-static steady state with the same prescribed
// body velocity (qs_* columns; QuasiStaticRover.hpp: the same wheel-soil
// element, ruts and motors).
//
// Where the thesis is silent (--list-params, README): the family of load
// distributions of Fig. 4.49a ("mass elements along the longitudinal axis ...
// and redundant actuation", L1593, amounts not given): the 22.5 kg element at
// `payload_x` (the rover then weighs w_t = 1424.7 N, L1584) times the side-
// bogie torque `bogie_torques`; soil B (Table 4.11 = soil B with the Table 4.9
// multipass constants, the engine's defaults); the single-wheel analysis with
// multipass_optimum's defaults (loads 50..600 N by 50 N, quadratic fits, Ipopt).
//
// thesis_comparison.csv: for the default configuration (payload_x_m and
// bogie torque of the description), each pass's drawbar pull beside the
// thesis's fitted polynomial of that pass (L1580) at our wheel's load, and
// the total (soil B, 50 % slip only: the polynomials are for that case);
// the NFD of the family member with the largest drawbar pull beside 43.7 N
// (L1586, L1593); trends: at the same load the second and third wheels in
// the rut develop more drawbar pull than a first-pass wheel (L1549); the most
// uniform member of the family develops less drawbar pull than the best one
// ("more uniform normal force distributions developed smaller drawbar pulls",
// L1593).
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/loads/MultipassAnalysis.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RimSpeed.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/ClimbCurves.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;
namespace desc = rover::description;
namespace qs = rover::quasistatic;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace multipass_rover_study {
namespace {

const char* kAxles[3] = {"front", "middle", "rear"};

// Thesis L1580: the fitted F_D(F_n) of passes 1-3, soil B, 50 % slip (one wheel).
double thesisPolynomial(int pass, double Fn) {
  static const double c1[3] = {0.21549, 0.25236, 0.25884}, c0[3] = {1.73338, 2.28688, 2.42841};
  return -0.00025 * Fn * Fn + c1[pass - 1] * Fn + c0[pass - 1];
}

// One dynamic drawbar-pull run: rover_sim's settings (chapter4::runRover)
// with the body velocity prescribed on flat ground.
desc::SimulationResult runDrawbar(const desc::RoverDescription& d, const terra::Soil& soil, double V,
                                  ch4::RoverRunOptions o) {
  o.body_velocity = V;
  return ch4::runRover(d, soil, desc::TerrainSpec{}, false, o);
}

// Index of the axle (0 front, 1 middle, 2 rear) a wheel name belongs to, -1 if none.
int axleOf(const std::string& name) {
  for (int a = 0; a < 3; ++a)
    if (name.find(kAxles[a]) != std::string::npos) return a;
  return -1;
}

struct Settings {
  terra::Wheel wheel;
  terra::Soil soil;
  double slip = 0.5;
  /// The single wheel of passes 1-3 (multipass_optimum's test bed), built once:
  /// each construction solves for the load capacity.
  std::vector<opt::QuasiStaticCurve> passes;
  Settings(const terra::Wheel& w, const terra::Soil& s, double i) : wheel(w), soil(s), slip(i) {
    for (int pass = 1; pass <= 3; ++pass) passes.emplace_back(opt::passWheel(wheel, soil, pass, slip), slip);
  }
};

// Single wheel of pass p (1-3) at load Fn on the multipass soil (multipass_optimum's test bed).
double singleWheel(const Settings& s, int pass, double Fn) {
  const opt::QuasiStaticCurve& c = s.passes.at(static_cast<std::size_t>(pass - 1));
  if (Fn >= 0.0 && Fn < c.minLoad()) return 0.0;  // a wheel lifted off (or nearly): no drawbar pull
  if (!(Fn >= c.minLoad() && Fn <= c.maxLoad())) return std::nan("");
  return c.evaluate(Fn).drawbar_pull;
}

// Appends (x, y) when both are finite (a failed model's NaN columns are not plotted).
void add(PlotSeries& s, double x, double y) {
  if (std::isfinite(x) && std::isfinite(y)) s.x.push_back(x), s.y.push_back(y);
}

struct MultipassRover : study::Study {
  study::StudyInfo info() const override {
    return {"multipass_rover",
            "RCP drawbar pull with multipass on soil B at 50 % slip, per wheel and pass, vs the single-wheel analysis",
            "Figs. 4.48-4.49a, Table 4.12"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addText("soil", "B", "-",
              "untouched soil with its multipass constants (L1547: soil B; Table 4.11 = B with the Table 4.9 "
              "constants, the defaults of every soil file)");
    p.addNumber("slip", 0.5, "-", "slip of the drawbar-pull test: body speed (1 - slip) omega r (L1547)")
        .atLeast(0)
        .below(1);
    p.addNumber("omega", 0.4, "rad/s", "wheel rate (the drawbar-pull tests, L1236, L1571)").atLeast(0.01).atMost(20);
    p.addNumbers("payload_x", {-0.525, -0.25, 0.0, 0.25, 0.55}, "m",
                 "x of the 22.5 kg element: the Fig. 4.49a family of load distributions (amounts not given, L1593)")
        .atLeast(-5)
        .atMost(5);
    p.addNumbers("bogie_torques", {0.0, 20.0, 40.0, 60.0, 80.0}, "N*m",
                 "side-bogie torque (redundant actuation, L1593; > 0 moves load middle -> front), with every "
                 "payload_x")
        .atLeast(-100)
        .atMost(100);
    p.addNumber("duration", 4.0, "s", "simulated time of each dynamic run").atLeast(1).atMost(60);
    p.addNumber("oscillation_limit", 0.1, "-",
                "a dynamic run whose loaded wheels' slip swings by this much or more over the steady window (a bogie limit "
                "cycle) is left out of the family comparison (column slip_oscillation)")
        .above(0)
        .atMost(2);
    p.addInteger("dynamic", 1, "-", "1: dynamic runs (the reference) and the quasi-static model beside; 0: "
                                    "quasi-static only (the fast main-job variant; dynamic columns NaN)")
        .atLeast(0)
        .atMost(1);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    plan.inputs = {rover_file, soil_file};
    const desc::RoverDescription d = desc::applyDesignParameters(desc::readRoverDescription(rover_file),
                                                                 {{"wheel_omega_rad_s", p.number("omega")}});
    const terra::Soil soil = ch4::loadRoverSoil(soil_file, d);
    const double V = (1.0 - p.number("slip")) * desc::meanRimSpeed(d);
    const bool dynamic = p.integer("dynamic") == 1;
    ch4::RoverRunOptions o;
    o.duration_s = p.number("duration");
    const Settings s({d.wheels.front().radius, d.wheels.front().width, 0.0}, soil, p.number("slip"));
    plan.sweep = opt::Sweep::grid({opt::numbers("bogie_torque_Nm", p.numbers("bogie_torques")),
                                   opt::numbers("payload_x_m", p.numbers("payload_x"))});
    std::vector<std::string> out{"body_velocity_m_s"};
    for (const std::string pre : {"", "qs_"}) {
      for (const char* a : kAxles) out.push_back(pre + a + "_N");
      for (const char* a : kAxles) out.push_back(pre + a + "_dbp_N");
      out.insert(out.end(), {pre + "wheels_dbp_N", pre + "drawbar_pull_N", pre + "nfd_N", pre + "rover_slip"});
    }
    out.insert(out.end(), {"steady", "slip_oscillation", "front_pass", "middle_pass", "rear_pass"});
    for (const char* a : kAxles) out.push_back(std::string("sw_") + a + "_dbp_N");
    out.insert(out.end(), {"sw_total_dbp_N", "sw_first_pass_at_middle_dbp_N", "sw_first_pass_at_rear_dbp_N"});
    plan.outputs = out;
    plan.evaluate = [d, soil, V, o, s, dynamic](const opt::Point& x) -> opt::Outputs {
      const desc::RoverDescription dx = desc::applyDesignParameters(
          d, {{"payload_x_m", x.number("payload_x_m")}, {"bogie_torque_Nm", x.number("bogie_torque_Nm")}});
      const double nan = std::nan("");
      opt::Outputs r{{"body_velocity_m_s", V}};
      double normal[3] = {nan, nan, nan};
      // Dynamic run.
      {
        double n[3] = {0, 0, 0}, f[3] = {0, 0, 0}, pass[3] = {0, 0, 0}, cnt[3] = {0, 0, 0}, total = 0;
        double pull = nan, nfd = nan, slip = nan, steady = nan, oscillation = dynamic ? 0.0 : nan;
        if (dynamic) {
          const desc::SimulationResult sim = runDrawbar(dx, soil, V, o);
          for (std::size_t k = 0; k < sim.wheel_names.size(); ++k) {
            const auto& w = sim.steady.wheels[k];
            total += w.drawbar;
            const int a = axleOf(sim.wheel_names[k]);
            if (a < 0) continue;
            n[a] += w.normal, f[a] += w.drawbar, pass[a] += w.pass, cnt[a] += 1;
          }
          // The means can pass the window criterion while a bogie swings (a
          // limit cycle): the time-mean drawbar pull of an oscillating wheel is
          // not the steady one (ClimbCurves.hpp).
          oscillation = ch4::slipOscillation(sim);
          pull = sim.steady.drawbar_pull;
          nfd = sim.steady.nfd_sample;
          slip = sim.steady.rover_slip;
          steady = sim.steady.reached ? 1.0 : 0.0;
        }
        for (int a = 0; a < 3; ++a) r.push_back({std::string(kAxles[a]) + "_N", cnt[a] ? n[a] / cnt[a] : nan});
        for (int a = 0; a < 3; ++a) r.push_back({std::string(kAxles[a]) + "_dbp_N", cnt[a] ? f[a] / cnt[a] : nan});
        r.insert(r.end(), {{"wheels_dbp_N", dynamic ? total : nan}, {"drawbar_pull_N", pull}, {"nfd_N", nfd},
                           {"rover_slip", slip}, {"steady", steady}, {"slip_oscillation", oscillation}});
        for (int a = 0; a < 3; ++a) {
          r.push_back({std::string(kAxles[a]) + "_pass", cnt[a] ? pass[a] / cnt[a] : nan});
          normal[a] = cnt[a] ? n[a] / cnt[a] : nan;
        }
      }
      // Quasi-static steady state with the same prescribed body velocity.
      {
        qs::QuasiStaticScenario sc;
        sc.soil = soil;
        sc.gravity = dx.scenario.gravity;
        sc.body_velocity = V;
        sc.wheel_options.speed_regularization = 1e-3;
        // A front wheel lifting off under the pull (no steady state with every
        // wheel on the ground) leaves the quasi-static columns NaN.
        qs::QuasiStaticResult q;
        q.drawbar_pull_N = q.nfd_sample_N = q.rover_slip = nan;
        bool solved = false;
        try {
          q = qs::solveQuasiStatic(dx, sc);
          solved = true;
        } catch (const ComputationError&) {
        }
        double n[3] = {0, 0, 0}, f[3] = {0, 0, 0}, cnt[3] = {0, 0, 0}, total = solved ? 0.0 : nan;
        for (const auto& w : q.wheels) {
          total += w.drawbar_pull_N;
          const int a = axleOf(w.name);
          if (a < 0) continue;
          n[a] += w.normal_N, f[a] += w.drawbar_pull_N, cnt[a] += 1;
        }
        for (int a = 0; a < 3; ++a) r.push_back({std::string("qs_") + kAxles[a] + "_N", cnt[a] ? n[a] / cnt[a] : nan});
        for (int a = 0; a < 3; ++a)
          r.push_back({std::string("qs_") + kAxles[a] + "_dbp_N", cnt[a] ? f[a] / cnt[a] : nan});
        r.insert(r.end(), {{"qs_wheels_dbp_N", total},
                           {"qs_drawbar_pull_N", q.drawbar_pull_N},
                           {"qs_nfd_N", q.nfd_sample_N},
                           {"qs_rover_slip", q.rover_slip}});
        if (!dynamic)
          for (int a = 0; a < 3; ++a) normal[a] = cnt[a] ? n[a] / cnt[a] : nan;
      }
      // The single-wheel analysis at the rover's loads (dynamic, else quasi-static).
      double sw_total = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double fd = singleWheel(s, a + 1, normal[a]);
        r.push_back({std::string("sw_") + kAxles[a] + "_dbp_N", fd});
        sw_total += 2.0 * fd;
      }
      r.push_back({"sw_total_dbp_N", sw_total});
      // What a wheel on untouched soil would develop at the middle and rear
      // wheels' loads (Fig. 4.48a: at a given load the following wheels develop more).
      r.push_back({"sw_first_pass_at_middle_dbp_N", singleWheel(s, 1, normal[1])});
      r.push_back({"sw_first_pass_at_rear_dbp_N", singleWheel(s, 1, normal[2])});
      return r;
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const bool dynamic = r.params().integer("dynamic") == 1;
    const std::string pre = dynamic ? "" : "qs_", model = dynamic ? "dynamic" : "quasi-static";
    auto col = [&](const std::string& c) { return t.column(c); };
    const std::size_t st = col("status"), xc = col("payload_x_m"), tc = col("bogie_torque_Nm");
    auto num = [&](const CsvRow& row, const std::string& c) { return t.numberOrNaN(row, col(c)); };

    const auto rover_file = study::dataFile("rovers", r.params().text("rover"), ".toml");
    const desc::RoverDescription d = desc::readRoverDescription(rover_file);
    double default_x = 0.0, default_T = 0.0;
    for (const auto& q : d.parameters) {
      if (q.name == "payload_x_m") default_x = q.value;
      if (q.name == "bogie_torque_Nm") default_T = q.value;
    }
    const Settings s({d.wheels.front().radius, d.wheels.front().width, 0.0},
                     ch4::loadRoverSoil(study::dataFile("soils", r.params().text("soil"), ".toml"), d),
                     r.params().number("slip"));

    // A dynamic run in steady state without a swinging bogie (the others are
    // left out of the comparisons, oscillation_limit).
    const double osc_limit = r.params().number("oscillation_limit");
    auto settled = [&](const CsvRow& row) {
      return !dynamic || (num(row, "steady") == 1.0 && num(row, "slip_oscillation") < osc_limit);
    };
    // Fig. 4.48a on the rover: each wheel's (F_n, F_D) by pass (settled runs), with the single-wheel curves.
    std::vector<PlotSeries> passes;
    for (int a = 0; a < 3; ++a) {
      PlotSeries pts{"pass " + std::to_string(a + 1) + " (" + kAxles[a] + " wheels), rover " + model, {}, {}, "points"};
      PlotSeries qsl{"pass " + std::to_string(a + 1) + ", rover quasi-static", {}, {}, "points"};
      PlotSeries curve{"pass " + std::to_string(a + 1) + ", single wheel (multipass_optimum test bed)", {}, {},
                       "lines", 2};
      for (const CsvRow& row : t.rows())
        if (row.fields[st] == "ok" && settled(row)) {
          add(pts, num(row, pre + kAxles[a] + "_N"), num(row, pre + kAxles[a] + "_dbp_N"));
          if (dynamic) add(qsl, num(row, std::string("qs_") + kAxles[a] + "_N"), num(row, std::string("qs_") + kAxles[a] + "_dbp_N"));
        }
      for (double Fn = 20.0; Fn <= 600.0; Fn += 10.0) {
        const double fd = singleWheel(s, a + 1, Fn);
        if (std::isfinite(fd)) curve.x.push_back(Fn), curve.y.push_back(fd);
      }
      passes.push_back(pts);
      if (dynamic) passes.push_back(qsl);
      passes.push_back(curve);
    }
    r.plot("fd_vs_fn_per_pass", {"RCP on soil " + r.params().text("soil") + " at " +
                                     formatNumber(100 * s.slip) + " % slip: drawbar pull per wheel by pass (Fig. 4.48a)",
                                 "Normal force F_n [N]", "Drawbar pull F_D [N]", passes, "bottom right",
                                 {"set yrange [0:*]"}});

    // The single-wheel optimum (multipass_optimum's analysis for this case).
    double weight = 0.0;
    for (const CsvRow& row : t.rows())
      if (row.fields[st] == "ok" && num(row, pre + "front_N") > -1.0) {
        weight = 2.0 * (num(row, pre + "front_N") + num(row, pre + "middle_N") + num(row, pre + "rear_N"));
        break;
      }
    opt::MultipassCase mc;
    mc.wheel = s.wheel;
    mc.soil = s.soil;
    mc.slip = s.slip;
    mc.total_load = weight > 0.0 ? weight : 1424.7;
    for (double w = 50.0; w <= 600.0; w += 50.0) mc.sample_loads.push_back(w);
    nlohmann::ordered_json sw;
    double opt_nfd = NAN, opt_total = NAN;
    try {
      const opt::MultipassAnalysis a = opt::analyzeMultipass(mc);
      const auto& f = a.fit.ipopt;
      opt_nfd = f.nfd_sample;
      opt_total = f.total_drawbar_pull;
      sw = {{"source", "multipass_optimum's analysis: quasi-static single wheel per pass, quadratic fits, Ipopt"},
            {"total_load_N", mc.total_load},
            {"optimum_normal_loads_N", f.normal_loads},
            {"optimum_drawbar_pulls_N", f.drawbar_pulls},
            {"optimum_total_drawbar_pull_N", f.total_drawbar_pull},
            {"optimum_nfd_sample_N", f.nfd_sample},
            {"uniform_total_drawbar_pull_N", f.uniform_total_drawbar_pull},
            {"thesis_table_4_12_N", {181.5, 259.1, 271.8}}};
    } catch (const Error& e) {
      sw = {{"error", e.what()}};
    }

    // Fig. 4.49a on the rover: total drawbar pull vs NFD over the family.
    PlotSeries dyn{"rover, " + model + " (constraint force)", {}, {}, "points"},
        qsp{"rover, quasi-static", {}, {}, "points"},
        unsettled{"rover, dynamic, no steady state or swinging bogie (left out)", {}, {}, "points"}, swp{"single-wheel analysis at the rover's loads", {}, {}, "points"},
        best{"single-wheel optimum (multipass_optimum)", {opt_nfd}, {opt_total}, "points"};
    struct Member {
      double nfd, pull, x, T;
    };
    std::vector<Member> family;
    int unsteady = 0;
    const CsvRow* def = nullptr;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[st] != "ok") continue;
      const double n = num(row, pre + "nfd_N"), pull = num(row, pre + "drawbar_pull_N");
      if (t.numberOrNaN(row, xc) == default_x && t.numberOrNaN(row, tc) == default_T) def = &row;
      if (dynamic) add(qsp, num(row, "qs_nfd_N"), num(row, "qs_drawbar_pull_N"));
      add(swp, n, num(row, "sw_total_dbp_N"));
      // Only steady runs make the family (a run where a wheel keeps lifting
      // off and landing, or a bogie swings, never settles: plotted apart, not compared).
      if (!settled(row)) {
        ++unsteady;
        add(unsettled, n, pull);
        continue;
      }
      add(dyn, n, pull);
      if (std::isfinite(n) && std::isfinite(pull)) family.push_back({n, pull, num(row, "payload_x_m"), num(row, "bogie_torque_Nm")});
    }
    std::vector<PlotSeries> fam{dyn};
    if (dynamic) fam.push_back(unsettled), fam.push_back(qsp);
    fam.push_back(swp);
    fam.push_back(best);
    r.plot("dbp_vs_nfd", {"RCP drawbar pull at " + formatNumber(100 * s.slip) + " % slip with multipass, soil " +
                              r.params().text("soil") + " (Fig. 4.49a)",
                          "NFD [N]", "Drawbar pull [N]", fam, "bottom left", {"set yrange [0:*]"}});
    writeFileAtomic(r.dir() / "single_wheel_analysis.json", sw.dump(2) + "\n");

    std::vector<study::ThesisComparisonRow> rows;
    const std::string from = "ours: rover, " + model + " model";
    const bool thesis_case = r.params().text("soil") == "B" && s.slip == 0.5;
    const std::string def_note =
        def && dynamic && !(num(*def, "steady") == 1.0 && num(*def, "slip_oscillation") < osc_limit)
            ? "; this run reached no steady state"
            : "";
    auto finiteLoads = [&](const CsvRow& row) {
      for (const char* a : kAxles)
        if (!std::isfinite(num(row, pre + a + "_N")) || !std::isfinite(num(row, pre + a + "_dbp_N"))) return false;
      return true;
    };
    if (def && !finiteLoads(*def)) def = nullptr;  // no steady state of that model there
    if (def && thesis_case) {
      double th_total = 0.0, our_total = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double Fn = num(*def, pre + kAxles[a] + "_N"), fd = num(*def, pre + kAxles[a] + "_dbp_N");
        const double th = thesisPolynomial(a + 1, Fn);
        th_total += 2.0 * th;
        our_total += 2.0 * fd;
        rows.push_back({"default configuration: drawbar pull of a " + std::string(kAxles[a]) + " wheel (pass " +
                            std::to_string(a + 1) + ")",
                        th, fd, "N",
                        "thesis: its fitted polynomial of pass " + std::to_string(a + 1) +
                            " (L1580, soil B, 50 % slip) at our wheel's load " + formatNumber(Fn) + " N; " + from + def_note});
      }
      rows.push_back({"default configuration: drawbar pull of the six wheels", th_total, our_total, "N",
                      "thesis: the L1580 polynomials at our six loads, summed; " + from + def_note});
    }
    if (!family.empty()) {
      const auto bestm = std::max_element(family.begin(), family.end(),
                                          [](const Member& a, const Member& b) { return a.pull < b.pull; });
      const auto uniform = std::min_element(family.begin(), family.end(),
                                            [](const Member& a, const Member& b) { return a.nfd < b.nfd; });
      rows.push_back({"NFD of the load distribution with the largest rover drawbar pull (Fig. 4.49a)", 43.7,
                      bestm->nfd, "N",
                      "thesis L1586, L1593 (its optimum, Table 4.12); ours: the best of " +
                          std::to_string(family.size()) + " steady family members (" + std::to_string(unsteady) +
                          " runs without a steady state or with a wheel slip swinging by " + formatNumber(osc_limit) +
                          " or more left out; payload_x " + formatNumber(bestm->x) +
                          " m, bogie torque " + formatNumber(bestm->T) + " N m: " + formatNumber(bestm->pull) +
                          " N), " + from + "; single-wheel optimum NFD " + formatNumber(opt_nfd) + " N"});
      // Testable only when the family reaches distributions more uniform than
      // the single-wheel optimum (the claim is that those are worse).
      if (uniform->nfd < opt_nfd)
      rows.push_back(study::trendRow(
          "the most uniform distribution develops less drawbar pull than the best one (Fig. 4.49a)",
          uniform->pull < bestm->pull,
          "lowest NFD of the family " + formatNumber(uniform->nfd) + " N: " + formatNumber(uniform->pull) +
              " N; largest drawbar pull " + formatNumber(bestm->pull) + " N at NFD " + formatNumber(bestm->nfd) +
              " N (" + from + "); L1593"));
    }
    if (def) {
      // At its own load, each following wheel vs a first-pass wheel at that load.
      bool holds = true;
      std::string what;
      for (int a = 1; a < 3; ++a) {
        const double Fn = num(*def, pre + kAxles[a] + "_N"), fd = num(*def, pre + kAxles[a] + "_dbp_N");
        const double first = singleWheel(s, 1, Fn);
        holds = holds && fd > first;
        what += std::string(a == 1 ? "" : "; ") + kAxles[a] + " (pass " + std::to_string(a + 1) + ") " +
                formatNumber(fd) + " N at " + formatNumber(Fn) + " N vs a first-pass wheel " + formatNumber(first) + " N";
      }
      rows.push_back(study::trendRow("at a given normal force the following wheels develop more drawbar pull (Fig. 4.48a)",
                                     holds, what + " (default configuration, " + from + def_note + "); L1549"));
    }
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
  }
};

}  // namespace

ROVER_STUDY(MultipassRover);

}  // namespace multipass_rover_study
