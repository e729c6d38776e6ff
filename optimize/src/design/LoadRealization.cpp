#include "rover/optimize/design/LoadRealization.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/design/BoundedSearch.hpp"
#include "rover/optimize/sweep/Sweep.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RimSpeed.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"

namespace rover::opt {

namespace desc = rover::description;
namespace qs = rover::quasistatic;

namespace {

desc::Assignments assign(const std::vector<std::string>& names, const std::vector<double>& x) {
  desc::Assignments a;
  for (std::size_t k = 0; k < names.size(); ++k) a.emplace_back(names[k], x[k]);
  return a;
}

}  // namespace

std::vector<std::vector<int>> axlesOf(const desc::RoverDescription& d) {
  std::vector<std::pair<double, int>> xs;
  for (std::size_t k = 0; k < d.wheels.size(); ++k)
    xs.emplace_back(d.bodies[static_cast<std::size_t>(d.wheels[k].body)].com_W.x(), static_cast<int>(k));
  std::stable_sort(xs.begin(), xs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::vector<int>> axles;
  double last = std::numeric_limits<double>::infinity();
  for (const auto& [x, k] : xs) {
    if (axles.empty() || last - x > 1e-3) axles.emplace_back();
    axles.back().push_back(k);
    last = x;
  }
  return axles;
}

std::vector<double> targetPerWheel(const desc::RoverDescription& d, const std::vector<double>& target) {
  for (double t : target)
    if (!(std::isfinite(t) && t > 0.0)) throw InputError("target: every load must be finite and > 0, got " + formatNumber(t));
  const auto axles = axlesOf(d);
  if (target.size() == d.wheels.size()) return target;
  if (target.size() != axles.size())
    throw InputError("target: " + std::to_string(target.size()) + " values; the rover has " +
                     std::to_string(axles.size()) + " axles and " + std::to_string(d.wheels.size()) +
                     " wheels (give one per axle, front first, or one per wheel)");
  std::vector<double> out(d.wheels.size());
  for (std::size_t a = 0; a < axles.size(); ++a)
    for (int k : axles[a]) out[static_cast<std::size_t>(k)] = target[a];
  return out;
}

RealizedState realizedState(const desc::RoverDescription& d, const terra::Soil& soil,
                            const std::vector<double>& target, const RealizationOptions& o) {
  RealizedState s;
  qs::QuasiStaticScenario sc;
  sc.soil = soil;
  sc.gravity = o.gravity;
  sc.body_velocity = (1.0 - o.slip) * desc::meanRimSpeed(d);
  try {
    const qs::QuasiStaticResult r = qs::solveQuasiStatic(d, sc);
    s.steady = true;
    for (const auto& w : r.wheels) s.normal_N.push_back(w.normal_N);
    s.drawbar_pull_N = r.drawbar_pull_N;
  } catch (const ComputationError& e) {
    s.error = e.what();
    return s;
  }
  for (const auto& axle : axlesOf(d)) {
    double m = 0.0;
    for (int k : axle) m += s.normal_N[static_cast<std::size_t>(k)] / static_cast<double>(axle.size());
    s.axle_normal_N.push_back(m);
  }
  if (!target.empty()) {
    double ss = 0.0;
    for (std::size_t k = 0; k < target.size(); ++k) ss += std::pow(s.normal_N[k] - target[k], 2);
    s.residual_rms_N = std::sqrt(ss / static_cast<double>(target.size()));
  }
  return s;
}

std::vector<RealizationVariable> parseRealizationVariables(const desc::RoverDescription& d,
                                                           const std::vector<std::string>& texts) {
  std::vector<RealizationVariable> out;
  for (const std::string& v : texts) {
    RealizationVariable rv;
    rv.name = v;
    double lo = NAN, hi = NAN;
    if (const auto c = v.find(':'); c != std::string::npos) {
      rv.name = v.substr(0, c);
      const std::string rest = v.substr(c + 1);
      const auto c2 = rest.find(':');
      if (c2 == std::string::npos) throw InputError("variables: '" + v + "' is not name or name:min:max");
      char* end = nullptr;
      lo = std::strtod(rest.substr(0, c2).c_str(), &end);
      if (*end) throw InputError("variables: bad min in '" + v + "'");
      hi = std::strtod(rest.substr(c2 + 1).c_str(), &end);
      if (*end) throw InputError("variables: bad max in '" + v + "'");
    }
    const int k = d.parameter(rv.name);
    if (k < 0) {
      std::string known;
      for (const auto& p : d.parameters) known += (known.empty() ? "" : ", ") + p.name;
      throw InputError("variables: the rover has no design parameter '" + rv.name + "'; known: " + known);
    }
    for (const auto& o : out)
      if (o.name == rv.name) throw InputError("variables: '" + rv.name + "' given twice");
    const auto& p = d.parameters[static_cast<std::size_t>(k)];
    if (std::isnan(lo)) lo = p.min, hi = p.max;
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi && lo >= p.min && hi <= p.max))
      throw InputError("variables: bounds of '" + rv.name + "' must satisfy " + formatNumber(p.min) +
                       " <= min < max <= " + formatNumber(p.max));
    rv.lo = lo;
    rv.hi = hi;
    out.push_back(rv);
  }
  if (out.empty()) throw InputError("variables: at least one design parameter");
  return out;
}

Realization realizeLoads(const desc::RoverDescription& base, const terra::Soil& soil,
                         const std::vector<double>& target, const std::vector<RealizationVariable>& vars,
                         const RealizationOptions& o) {
  if (!(o.slip >= 0.0 && o.slip < 1.0)) throw InputError("slip: must be in [0, 1), got " + formatNumber(o.slip));
  if (o.starts < 1 || o.evaluations_per_start < 1) throw InputError("starts and evaluations must be at least 1");
  if (!(o.tolerance_N > 0.0)) throw InputError("tolerance_N: must be > 0");
  const auto t0 = std::chrono::steady_clock::now();
  Realization r;
  r.target_per_wheel = targetPerWheel(base, target);
  std::vector<double> lo, hi;
  for (const auto& v : vars) {
    r.names.push_back(v.name);
    lo.push_back(v.lo);
    hi.push_back(v.hi);
    const auto& p = base.parameters[static_cast<std::size_t>(base.parameter(v.name))];
    r.default_design.push_back(std::clamp(p.value, v.lo, v.hi));
  }
  const std::size_t n = vars.size();
  auto stateAt = [&](const std::vector<double>& x) {
    return realizedState(desc::applyDesignParameters(base, assign(r.names, x)), soil, r.target_per_wheel, o);
  };
  // Sum of squares [N^2]; a design without a steady state is a penalty that
  // grows away from the box centre, so BOBYQA has a slope back.
  auto f = [&](const std::vector<double>& x) {
    ++r.evaluations;
    const RealizedState s = stateAt(x);
    if (!s.steady) {
      double d = 0.0;
      for (std::size_t k = 0; k < n; ++k) d += std::pow((x[k] - 0.5 * (lo[k] + hi[k])) / (hi[k] - lo[k]), 2);
      return 1e12 + d;
    }
    return std::pow(s.residual_rms_N, 2) * static_cast<double>(r.target_per_wheel.size());
  };
  std::vector<std::vector<double>> starts{r.default_design};
  if (o.starts > 1) {
    std::vector<Interval> box;
    for (const auto& v : vars) box.push_back({v.name, v.lo, v.hi});
    const Sweep lhs = Sweep::latinHypercube(box, static_cast<std::size_t>(o.starts - 1), o.seed);
    for (std::size_t k = 0; k < lhs.size(); ++k) {
      std::vector<double> x;
      for (std::size_t j = 0; j < n; ++j) x.push_back(std::get<double>(lhs.value(k, j)));
      starts.push_back(x);
    }
  }
  LocalSearchOptions lo_opt;
  lo_opt.max_evaluations = o.evaluations_per_start;
  lo_opt.x_rel_tolerance = 1e-6;
  std::vector<double> best_x = r.default_design;
  double best_f = std::numeric_limits<double>::infinity();
  for (const auto& x0 : starts) {
    const LocalSearchResult s = localBoundedSearch(f, x0, lo, hi, lo_opt);
    if (s.f < best_f) best_f = s.f, best_x = s.x;
  }
  r.design = best_x;
  r.reached = stateAt(best_x);
  r.at_default = stateAt(r.default_design);
  if (!r.reached.steady)
    throw ComputationError("realize_loads: no design of the box has a steady state at slip " + formatNumber(o.slip));
  r.reachable = r.reached.residual_rms_N < o.tolerance_N;
  if (!r.reachable) {
    // KKT sign test at the bounds: moving back inside must not lower the objective.
    for (std::size_t k = 0; k < n; ++k) {
      const double step = 1e-3 * (hi[k] - lo[k]);
      const bool at_lo = best_x[k] - lo[k] <= step, at_hi = hi[k] - best_x[k] <= step;
      if (!at_lo && !at_hi) continue;
      std::vector<double> inside = best_x;
      inside[k] = at_hi ? hi[k] - 10 * step : lo[k] + 10 * step;
      // What the bound is, for the RCP's parameters (README: rcp.toml's ranges).
      const std::string what = r.names[k] == "bogie_torque_Nm"   ? " (the bogie actuator's torque limit)"
                               : r.names[k] == "payload_x_m"     ? " (the payload's range on the body)"
                               : r.names[k] == "payload_mass_kg" ? " (the payload mass limit)"
                                                                 : "";
      if (f(inside) > best_f)
        r.binding.push_back(r.names[k] + " at " + (at_hi ? "upper" : "lower") + " bound " +
                            formatNumber(at_hi ? hi[k] : lo[k]) + what);
    }
    const desc::RoverDescription d = desc::applyDesignParameters(base, assign(r.names, best_x));
    for (std::size_t k = 0; k < r.reached.normal_N.size(); ++k)
      if (r.reached.normal_N[k] < o.liftoff_margin_N) r.binding.push_back("lift-off of " + d.wheels[k].name);
    // Nothing at a bound: either the search stopped short (evaluation budget)
    // or the parameters cannot span the split; the caller tells them apart
    // with more evaluations. Not a constraint: `binding` stays empty.
  }
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

DynamicDrawbarPull dynamicDrawbarPull(const desc::RoverDescription& d, const terra::Soil& soil, double slip,
                                      double duration_s) {
  DynamicDrawbarPull out;
  desc::BuildOptions bo;
  bo.gravity = d.scenario.gravity;
  bo.ground = desc::ContactModel::Soil;
  bo.soil = soil;
  if (!(bo.soil.c_z > 0.0)) bo.soil.c_z = 600.0;  // rover_sim's start-up damping; it vanishes at steady state
  bo.body_velocity = (1.0 - slip) * desc::meanRimSpeed(d);
  bo.wheel_options.speed_regularization = 1e-3;  // rover_sim's driving value
  desc::SimulationOptions so;
  so.duration = duration_s;
  so.integrator.absolute_tolerance = 1e-12;
  try {
    const desc::SimulationResult sim = desc::simulateRover(d, desc::buildRoverModel(d, bo), so);
    out.steady = sim.steady.reached;
    out.drawbar_pull_N = sim.steady.drawbar_pull;
    for (const auto& axle : axlesOf(d)) {
      double m = 0.0;
      for (int k : axle) m += sim.steady.wheels.empty() ? NAN : sim.steady.wheels[static_cast<std::size_t>(k)].normal / axle.size();
      out.axle_normal_N.push_back(m);
    }
  } catch (const ComputationError& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace rover::opt
