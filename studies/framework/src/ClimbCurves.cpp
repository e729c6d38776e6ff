#include "rover/studies/chapter4/ClimbCurves.hpp"

#include <algorithm>
#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"

namespace rover::study::chapter4 {

using namespace rover::description;

ClimbModel parseClimbModel(const std::string& text, const std::string& parameter) {
  if (text == "dynamic") return ClimbModel::Dynamic;
  if (text == "quasi_static") return ClimbModel::QuasiStatic;
  throw InputError("parameter '" + parameter + "': '" + text + "' is not one of dynamic, quasi_static");
}

std::string climbModelName(ClimbModel m) { return m == ClimbModel::Dynamic ? "dynamic" : "quasi_static"; }

AxleLoads axleMeans(const std::vector<std::string>& names, const std::vector<double>& values) {
  double sum[3] = {0, 0, 0};
  int count[3] = {0, 0, 0};
  const char* axle[3] = {"front", "middle", "rear"};
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
    for (int a = 0; a < 3; ++a)
      if (names[k].find(axle[a]) != std::string::npos) {
        sum[a] += values[k];
        ++count[a];
      }
  AxleLoads out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.front = count[0] ? sum[0] / count[0] : nan;
  out.middle = count[1] ? sum[1] / count[1] : nan;
  out.rear = count[2] ? sum[2] / count[2] : nan;
  return out;
}

double slipOscillation(const SimulationResult& r) {
  const std::size_t n = r.wheel_names.size();
  double mean_load = 0.0;
  for (const auto& w : r.steady.wheels) mean_load += w.normal / static_cast<double>(std::max<std::size_t>(n, 1));
  std::vector<double> lo(n, 1e300), hi(n, -1e300);
  for (const Sample& h : r.history)
    if (h.t >= r.steady.from_s)
      for (std::size_t k = 0; k < h.wheels.size() && k < n; ++k)
        lo[k] = std::min(lo[k], h.wheels[k].slip), hi[k] = std::max(hi[k], h.wheels[k].slip);
  double out = 0.0;
  for (std::size_t k = 0; k < n && k < r.steady.wheels.size(); ++k)
    if (r.steady.wheels[k].normal >= 0.05 * mean_load && hi[k] >= lo[k]) out = std::max(out, hi[k] - lo[k]);
  return out;
}

Climb climbDynamic(const RoverDescription& desc, const terra::Soil& soil, double slope_deg,
                   const RoverRunOptions& options, double oscillation_limit) {
  TerrainSpec t;
  t.kind = TerrainSpec::Kind::Slope;
  t.slope_deg = slope_deg;
  Climb c;
  SimulationResult r;
  try {
    r = runRover(desc, soil, t, false, options);
  } catch (const ComputationError&) {
    c.run_failed = true;  // the state stopped being finite: no climb
    return c;
  }
  c.slip = r.steady.rover_slip;
  c.nfd_sample_N = r.steady.nfd_sample;
  c.slip_oscillation = slipOscillation(r);
  c.climbed = r.steady.reached && c.slip >= 0.0 && c.slip < 1.0 && c.slip_oscillation < oscillation_limit;
  c.slid_back = c.slip >= 1.0;
  std::vector<double> n;
  for (const auto& w : r.steady.wheels) n.push_back(w.normal);
  c.normal = axleMeans(r.wheel_names, n);
  return c;
}

Climb climbQuasiStatic(const RoverDescription& desc, const terra::Soil& soil, double slope_deg) {
  quasistatic::QuasiStaticScenario s;
  s.slope_deg = slope_deg;
  s.soil = soil;
  s.gravity = desc.scenario.gravity;
  s.wheel_options.speed_regularization = 1e-3;  // as the dynamic runs (RoverRuns.cpp)
  Climb c;
  try {
    const quasistatic::QuasiStaticResult r = quasistatic::solveQuasiStatic(desc, s);
    c.slip = r.rover_slip;
    c.nfd_sample_N = r.nfd_sample_N;
    c.climbed = c.slip >= 0.0 && c.slip < 1.0;
    std::vector<std::string> names;
    std::vector<double> n;
    for (const auto& w : r.wheels) {
      names.push_back(w.name);
      n.push_back(w.normal_N);
    }
    c.normal = axleMeans(names, n);
  } catch (const ComputationError& e) {
    // No steady state because the traction cannot hold the rover on the
    // slope: the failed climb of the dynamic model (slip >= 1). Any other
    // failure (a wheel lifting off, Newton) is not a climb result.
    const std::string what = e.what();
    if (what.find("cannot climb") == std::string::npos && what.find("slides back") == std::string::npos) throw;
    c.slid_back = true;
    c.slip = 1.0;
  }
  return c;
}

double firstCrossing(std::vector<double> nfd, std::vector<double> slip, double level) {
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < nfd.size() && k < slip.size(); ++k)
    if (std::isfinite(nfd[k]) && std::isfinite(slip[k])) idx.push_back(k);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return nfd[a] < nfd[b]; });
  // A slip beyond 1 (sliding back) is a failed climb: 100 % for the crossing.
  auto s = [&](std::size_t k) { return std::min(slip[k], 1.0); };
  for (std::size_t j = 0; j < idx.size(); ++j) {
    if (s(idx[j]) < level) continue;
    if (j == 0) return std::numeric_limits<double>::quiet_NaN();
    const std::size_t a = idx[j - 1], b = idx[j];
    const double f = (level - s(a)) / (s(b) - s(a));
    return nfd[a] + f * (nfd[b] - nfd[a]);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rover::study::chapter4
