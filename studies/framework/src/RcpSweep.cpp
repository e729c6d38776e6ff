#include "rover/studies/chapter4/RcpSweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <map>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/optimize/design/TrendAgreement.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/studies/chapter4/RcpModels.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace rover::study::chapter4 {

using namespace rover::description;
namespace qs = rover::quasistatic;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kTorqueRatio = "torque_ratio";

struct Setup {
  RoverDescription base;
  std::filesystem::path rover_file, soil_file;
  terra::Soil soil;       // quasi-static: as the file (no damping needed)
  terra::Soil dyn_soil;   // dynamic: rover_sim's default damping
  double slope_deg = 0.0, speed = 0.05;
  bool torque_split = false;
  std::vector<double> dynamic_values;
  RoverRunOptions run;
};

Setup loadSetup(const Parameters& p, const RcpSweepSpec& spec) {
  Setup s;
  s.rover_file = dataFile("rovers", p.text("rover"), ".toml");
  s.base = readRoverDescription(s.rover_file);
  s.base = applyDesignParameters(s.base, parseAssignments(p.texts("design")));
  s.soil_file = dataFile("soils", p.text("soil"), ".toml");
  s.soil = terra::loadSoil(s.soil_file);
  s.dyn_soil = loadRoverSoil(s.soil_file, s.base);
  s.slope_deg = p.number("slope_deg");
  s.speed = p.number("torque_speed_m_s");
  s.torque_split = spec.variable == kTorqueRatio;
  if (!s.torque_split && s.base.parameter(spec.variable) < 0)
    throw InputError("rcp sweep: the rover has no design parameter '" + spec.variable + "'");
  const std::vector<double>& v = p.numbers("values");
  const auto n = static_cast<std::size_t>(std::min<long long>(p.integer("dynamic_points"), static_cast<long long>(v.size())));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = n == 1 ? 0 : static_cast<std::size_t>(std::lround(static_cast<double>(i) * (v.size() - 1) / (n - 1)));
    s.dynamic_values.push_back(v[k]);
  }
  s.run.duration_s = p.number("dynamic_duration_s");
  return s;
}

const std::vector<std::string> kColumns = {
    "obs_nfd_N", "obs_min_normal_N", "obs_max_friction", "obs_torque_Nm", "obs_front_N", "obs_middle_N", "obs_rear_N",
    "qs_steady", "qs_slip", "qs_nfd_N", "qs_min_normal_N", "qs_energy_J_per_m", "qs_torque_Nm", "qs_front_N",
    "qs_middle_N", "qs_rear_N", "qs_max_wheel_slip", "qs_front_slip", "qs_rear_slip", "dyn_run", "dyn_steady",
    "dyn_slip", "dyn_nfd_N", "dyn_energy_J_per_m", "dyn_front_N", "dyn_middle_N", "dyn_rear_N", "dyn_drawbar_N"};

// Mean of a per-wheel quantity over the wheels of the front (0), middle (1)
// and rear (last) axle; the middle is nan without a third axle.
std::array<double, 3> perAxle(const std::vector<int>& axle, const std::vector<double>& v) {
  const int last = *std::max_element(axle.begin(), axle.end());
  std::array<double, 3> out{kNaN, kNaN, kNaN};
  const std::array<int, 3> which = {0, last >= 2 ? 1 : -1, last};
  for (int i = 0; i < 3; ++i) {
    if (which[i] < 0) continue;
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (axle[k] == which[i]) {
        sum += v[k];
        ++n;
      }
    out[i] = n ? sum / n : kNaN;
  }
  return out;
}

opt::Outputs evaluatePoint(const Setup& su, const RcpSweepSpec& spec, double value) {
  std::map<std::string, double> o;
  for (const auto& c : kColumns) o[c] = kNaN;
  const RoverDescription d = su.torque_split ? su.base : applyDesignParameters(su.base, {{spec.variable, value}});
  const std::vector<int> axle = axleOf(d);
  const double g = d.scenario.gravity;
  // Observative.
  std::vector<double> shares;
  if (su.torque_split) shares = torqueShares(d, value);
  const ObservativeLoads ob = observativeLoads(d, su.slope_deg, g, shares);
  o["obs_nfd_N"] = ob.nfd_sample_N;
  o["obs_min_normal_N"] = ob.min_normal_N;
  o["obs_max_friction"] = ob.max_friction;
  double T_obs = 0.0;
  for (std::size_t k = 0; k < d.wheels.size(); ++k) T_obs += ob.tangential_N[k] * d.wheels[k].radius;
  o["obs_torque_Nm"] = T_obs;
  const auto on = perAxle(axle, ob.normal_N);
  o["obs_front_N"] = on[0];
  o["obs_middle_N"] = on[1];
  o["obs_rear_N"] = on[2];
  // Quasi-static.
  qs::QuasiStaticScenario s;
  s.slope_deg = su.slope_deg;
  s.gravity = g;
  s.soil = su.soil;
  qs::QuasiStaticResult r;
  std::vector<double> torques;
  bool steady = true;
  try {
    if (su.torque_split) {
      const TorqueSplitState st = solveTorqueSplit(d, s, value, su.speed);
      r = st.state;
      torques = st.wheel_torques_Nm;
    } else {
      r = qs::solveQuasiStatic(d, s);
    }
  } catch (const ComputationError&) {
    steady = false;
  }
  o["qs_steady"] = steady ? 1.0 : 0.0;
  if (steady) {
    std::vector<double> N, slip;
    double T = 0.0, max_slip = -1e300;
    for (const auto& w : r.wheels) {
      N.push_back(w.normal_N);
      slip.push_back(w.slip);
      T += w.motor_torque_Nm;
      max_slip = std::max(max_slip, w.slip);
    }
    o["qs_slip"] = r.rover_slip;
    o["qs_nfd_N"] = r.nfd_sample_N;
    o["qs_min_normal_N"] = *std::min_element(N.begin(), N.end());
    o["qs_energy_J_per_m"] = energyPerMetre(r);
    o["qs_torque_Nm"] = T;
    o["qs_max_wheel_slip"] = max_slip;
    const auto qn = perAxle(axle, N), qsl = perAxle(axle, slip);
    o["qs_front_N"] = qn[0];
    o["qs_middle_N"] = qn[1];
    o["qs_rear_N"] = qn[2];
    o["qs_front_slip"] = qsl[0];
    o["qs_rear_slip"] = qsl[2];
  }
  // Dynamic, at the chosen values (torque split: only with a quasi-static
  // state, whose torques it applies).
  const bool dyn = std::any_of(su.dynamic_values.begin(), su.dynamic_values.end(),
                               [&](double v) { return std::abs(v - value) <= 1e-12 * std::max(1.0, std::abs(v)); });
  o["dyn_run"] = 0.0;
  if (dyn && (!su.torque_split || steady)) {
    o["dyn_run"] = 1.0;
    TerrainSpec terrain;
    terrain.kind = TerrainSpec::Kind::Slope;
    terrain.slope_deg = su.slope_deg;
    try {
      SimulationResult sim;
      RoverDescription dd = d;
      RoverRunOptions ro = su.run;
      if (su.torque_split) {
        dd = torqueDrivenDescription(d, torques);
        ro.body_velocity = su.speed;  // runRover's settings with the body speed prescribed
      }
      sim = runRover(dd, su.dyn_soil, terrain, false, ro);
      const SteadyState& st = sim.steady;
      std::vector<double> N;
      for (const auto& w : st.wheels) N.push_back(w.normal);
      o["dyn_steady"] = st.reached ? 1.0 : 0.0;
      o["dyn_slip"] = st.rover_slip;
      o["dyn_nfd_N"] = st.nfd_sample;
      o["dyn_drawbar_N"] = su.torque_split ? st.drawbar_pull : kNaN;
      if (su.torque_split) {
        // Constant torques: omega_k r_k = V / (1 - i_k) with the wheel slips.
        double P = 0.0;
        for (std::size_t k = 0; k < torques.size(); ++k)
          P += torques[k] * su.speed / ((1.0 - st.wheels[k].slip) * d.wheels[k].radius);
        o["dyn_energy_J_per_m"] = P / su.speed;
      } else {
        o["dyn_energy_J_per_m"] = dynamicEnergyPerMetre(d, st);
      }
      const auto dn = perAxle(axle, N);
      o["dyn_front_N"] = dn[0];
      o["dyn_middle_N"] = dn[1];
      o["dyn_rear_N"] = dn[2];
    } catch (const ComputationError&) {
      o["dyn_steady"] = 0.0;  // the state stopped being finite: no steady state
    }
  }
  opt::Outputs out;
  for (const auto& c : kColumns) out.emplace_back(c, o[c]);
  return out;
}

// A results cell; nan (no steady state, no dynamic run) stays nan.
double cell(const CsvRow& row, std::size_t c) {
  const std::string& f = row.fields[c];
  if (f.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  return end && *end == '\0' ? v : kNaN;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace

std::vector<RcpTrendPair> rcpTrendPairs() {
  // Expected signs: a more uneven load (NFD) means lightly loaded wheels that
  // slip more and heavily loaded ones that sink more (Section 4.5's premise);
  // a larger friction demand on the worst wheel means more slip; the models
  // should rank the per-axle loads, torque, slip, NFD and energy alike.
  return {{"NFD: observative vs quasi-static", "obs_nfd_N", "qs_nfd_N", +1},
          {"NFD: observative vs dynamic", "obs_nfd_N", "dyn_nfd_N", +1},
          {"NFD: quasi-static vs dynamic", "qs_nfd_N", "dyn_nfd_N", +1},
          {"front load: observative vs quasi-static", "obs_front_N", "qs_front_N", +1},
          {"rear load: observative vs quasi-static", "obs_rear_N", "qs_rear_N", +1},
          {"front load: quasi-static vs dynamic", "qs_front_N", "dyn_front_N", +1},
          {"observative NFD vs quasi-static slip", "obs_nfd_N", "qs_slip", +1},
          {"observative NFD vs dynamic slip", "obs_nfd_N", "dyn_slip", +1},
          {"observative max friction vs quasi-static max wheel slip", "obs_max_friction", "qs_max_wheel_slip", +1},
          {"observative torque vs quasi-static torque", "obs_torque_Nm", "qs_torque_Nm", +1},
          {"observative NFD vs quasi-static energy", "obs_nfd_N", "qs_energy_J_per_m", +1},
          {"slip: quasi-static vs dynamic", "qs_slip", "dyn_slip", +1},
          {"energy: quasi-static vs dynamic", "qs_energy_J_per_m", "dyn_energy_J_per_m", +1}};
}

void declareRcpSweep(Parameters& p, const RcpSweepSpec& spec) {
  p.addText("rover", "rcp", "-", "rover description (name in data/rovers/ or path)");
  p.addText("soil", "A", "-", "soil (name in data/soils/ or path)");
  p.addTexts("design", spec.design, "-", "fixed design-parameter assignments name=value applied first");
  p.addNumbers("values", spec.values, "-", "values of " + spec.variable).atLeast(spec.value_min).atMost(spec.value_max);
  p.addNumber("slope_deg", spec.slope_deg, "deg", "slope the rover climbs (all three models)").atLeast(0).atMost(40);
  p.addNumber("torque_speed_m_s", 0.05, "m/s", "torque split: prescribed body speed").above(0).atMost(1);
  p.addInteger("dynamic_points", 5, "-", "values (spread over the list) also run dynamically; 0: none")
      .atLeast(0)
      .atMost(1000);
  p.addNumber("dynamic_duration_s", 4.0, "s", "simulated time of a dynamic run").above(0.5).atMost(60);
}

Plan planRcpSweep(const Parameters& p, const RcpSweepSpec& spec) {
  const Setup su = loadSetup(p, spec);
  Plan plan;
  plan.inputs = {su.rover_file, su.soil_file};
  plan.sweep = opt::Sweep::grid({opt::numbers(spec.variable, p.numbers("values"))});
  plan.outputs = kColumns;
  plan.evaluate = [su, spec](const opt::Point& x) { return evaluatePoint(su, spec, x.number(spec.variable)); };
  return plan;
}

void reportRcpSweep(Report& r, const RcpSweepSpec& spec) {
  const CsvTable& t = r.results();
  const std::size_t status = t.column("status"), xc = t.column(spec.variable);
  auto col = [&](const std::string& name) {
    opt::XY xy;
    const std::size_t c = t.column(name);
    std::vector<std::pair<double, double>> v;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[status] != "ok") continue;
      const double x = cell(row, xc), y = cell(row, c);
      if (std::isfinite(x) && std::isfinite(y)) v.emplace_back(x, y);
    }
    std::sort(v.begin(), v.end());
    for (auto& [x, y] : v) {
      xy.x.push_back(x);
      xy.y.push_back(y);
    }
    return xy;
  };
  // Trend agreement.
  std::ostringstream csv;
  csv << "pair,indicator,quantity,points,spearman,expected_sign,sign_agrees,note\n";
  for (const RcpTrendPair& tp : rcpTrendPairs()) {
    std::vector<double> a, b;
    const std::size_t ca = t.column(tp.indicator), cb = t.column(tp.quantity), cds = t.column("dyn_steady");
    // A dynamic value counts only where the run reached its steady state (the
    // last window of a rover sliding back is no steady value).
    const bool uses_dyn = tp.indicator.rfind("dyn_", 0) == 0 || tp.quantity.rfind("dyn_", 0) == 0;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[status] != "ok") continue;
      if (uses_dyn && !(cell(row, cds) == 1.0)) continue;
      const double va = cell(row, ca), vb = cell(row, cb);
      if (std::isfinite(va) && std::isfinite(vb)) {
        a.push_back(va);
        b.push_back(vb);
      }
    }
    // A column constant up to round-off (the equal-friction torque W sin(a) r
    // over a CoM sweep, the friction demand tan(a)) has no trend: ranking its
    // round-off would give a meaningless correlation. Fewer than 3 points
    // give +-1 by construction: no number either.
    auto varies = [](const std::vector<double>& v) {
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      return *hi - *lo > 1e-9 * std::max({1.0, std::abs(*lo), std::abs(*hi)});
    };
    std::string note;
    double rho = kNaN;
    if (a.size() < 3) note = "fewer than 3 points";
    else if (!varies(a)) note = "indicator constant over the sweep";
    else if (!varies(b)) note = "quantity constant over the sweep";
    else rho = opt::spearman(a, b);
    csv << '"' << tp.name << "\"," << tp.indicator << ',' << tp.quantity << ',' << a.size() << ','
        << (std::isfinite(rho) ? fmt(rho) : "") << ',' << tp.expected_sign << ','
        << (std::isfinite(rho) ? (rho * tp.expected_sign > 0 ? "1" : "0") : "") << ',' << note << '\n';
  }
  writeFileAtomic(r.dir() / "trend_agreement.csv", csv.str());
  auto series = [&](const std::string& c, const std::string& title, const std::string& style, int dash) {
    const opt::XY xy = col(c);
    return PlotSeries{title, xy.x, xy.y, style, dash};
  };
  std::vector<std::string> extra;
  if (spec.log_x) extra.push_back("set logscale x 2");
  {
    PlotSpec s;
    s.title = "Normal force per axle vs " + spec.variable + " (observative dashed, dynamic points)";
    s.xlabel = spec.variable_label;
    s.ylabel = "Mean normal force per wheel [N]";
    for (const char* axle : {"front", "middle", "rear"}) {
      const std::string a = axle;
      s.series.push_back(series("qs_" + a + "_N", a + " quasi-static", "linespoints", 1));
      s.series.push_back(series("obs_" + a + "_N", a + " observative", "lines", 2));
      s.series.push_back(series("dyn_" + a + "_N", a + " dynamic", "points", 1));
    }
    s.legend_position = "outside right";
    s.extra = extra;
    r.plot("normal_forces", s);
  }
  {
    PlotSpec s;
    s.title = "Rover slip vs " + spec.variable;
    s.xlabel = spec.variable_label;
    s.ylabel = "Slip [-]";
    s.series = {series("qs_slip", "rover, quasi-static", "linespoints", 1),
                series("qs_front_slip", "front wheels, quasi-static", "lines", 2),
                series("qs_rear_slip", "rear wheels, quasi-static", "lines", 3),
                series("dyn_slip", "rover, dynamic", "points", 1)};
    s.extra = extra;
    r.plot("slip", s);
  }
  {
    PlotSpec s;
    s.title = "NFD vs " + spec.variable;
    s.xlabel = spec.variable_label;
    s.ylabel = "NFD (sample) [N]";
    s.series = {series("qs_nfd_N", "quasi-static", "linespoints", 1), series("obs_nfd_N", "observative", "lines", 2),
                series("dyn_nfd_N", "dynamic", "points", 1)};
    s.extra = extra;
    r.plot("nfd", s);
  }
  {
    PlotSpec s;
    s.title = "Energy per metre (shaft, no motor losses) vs " + spec.variable;
    s.xlabel = spec.variable_label;
    s.ylabel = "Energy per metre [J/m]";
    s.series = {series("qs_energy_J_per_m", "quasi-static", "linespoints", 1),
                series("dyn_energy_J_per_m", "dynamic", "points", 1)};
    s.extra = extra;
    r.plot("energy", s);
  }
}

}  // namespace rover::study::chapter4
