#include "rover/studies/chapter4/RoverRuns.hpp"

#include <algorithm>
#include <cmath>
#include <future>

#include "rover/core/Error.hpp"
#include "rover/rovers/description/RimSpeed.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace rover::study::chapter4 {

using namespace rover::description;

namespace {
constexpr double kDefaultDamping = 600.0;  // [N s/m] rover_sim's default (README "rover_sim")
}

terra::Soil loadRoverSoil(const std::filesystem::path& file, const RoverDescription& desc) {
  std::vector<double> widths;
  for (const Wheel& w : desc.wheels) widths.push_back(w.width);
  return withRoverDamping(terra::loadSoil(file, widths));
}

terra::Soil withRoverDamping(terra::Soil soil) {
  // Azimi damping (Eq. 3.9) settles the sinking rover (as rover_sim).
  if (!(soil.c_z > 0.0)) soil.c_z = kDefaultDamping;
  return soil;
}

SimulationResult runRover(const RoverDescription& desc, const terra::Soil& soil, const TerrainSpec& terrain,
                          bool at_rest, const RoverRunOptions& o) {
  BuildOptions bo;
  bo.gravity = desc.scenario.gravity;
  bo.ground = ContactModel::Soil;
  bo.soil = soil;
  bo.terrain = terrain;
  bo.at_rest = at_rest;
  bo.body_velocity = o.body_velocity;
  bo.wheel_options.speed_regularization = at_rest ? kAtRestSpeedRegularization : kDrivingSpeedRegularization;
  const RoverModel model = buildRoverModel(desc, bo);
  SimulationOptions so;
  so.duration = o.duration_s;
  so.integrator.step = o.step_s;
  so.integrator.absolute_tolerance = 1e-12;  // as rover_sim: a rover at rest barely moves in a step
  so.start = o.start;
  so.settle_s = o.settle_s;
  so.settle_step = o.settle_step_s;
  so.window_s = o.window_s;
  return simulateRover(desc, model, so);
}

bool isStall(double slip, double rim_speed, double v_eps) {
  return slip < 1.0 && (1.0 - slip) * std::abs(rim_speed) < kStallSpeedFactor * v_eps;
}

bool isStall(double slip, const RoverDescription& desc) {
  return isStall(slip, description::meanRimSpeed(desc), kDrivingSpeedRegularization);
}

double RunCheck::violation(const RunValidity& v) const {
  double x = (steady ? 0.0 : 1.0) + (stalled ? 1.0 : 0.0);
  const double need = v.min_load_fraction * mean_normal_N;
  if (need > 0.0) x += std::max(0.0, 1.0 - min_normal_N / need);
  if (v.max_pitch_deg > 0.0) x += std::max(0.0, std::abs(pitch_deg) / v.max_pitch_deg - 1.0);
  return x;
}

RunCheck checkRun(const SimulationResult& r) {
  RunCheck c;
  c.steady = r.steady.reached;
  if (!r.steady.wheels.empty()) {
    c.min_normal_N = INFINITY;
    for (const Sample::Wheel& w : r.steady.wheels) {
      c.min_normal_N = std::min(c.min_normal_N, w.normal);
      c.mean_normal_N += w.normal / static_cast<double>(r.steady.wheels.size());
    }
  }
  const double pitch = meanPitchDeg(r.history, r.steady.from_s, r.steady.to_s);  // over the steady span
  c.pitch_deg = std::isnan(pitch) ? 0.0 : pitch;
  return c;
}

double pitchDeg(const mbd::Quat& orientation) {
  const mbd::Mat3 R = orientation.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI;
}

double meanPitchDeg(const std::vector<Sample>& history, double from_s, double to_s) {
  double pitch = 0.0;
  int n = 0;
  for (const Sample& s : history)
    if (s.t >= from_s - 1e-9 && s.t <= to_s + 1e-9) {
      pitch += pitchDeg(s.orientation);
      ++n;
    }
  return n ? pitch / n : std::numeric_limits<double>::quiet_NaN();
}

SlopeRun runSlope(const RoverDescription& desc, const terra::Soil& soil, double slope_deg, const RoverRunOptions& o) {
  TerrainSpec t;
  t.kind = TerrainSpec::Kind::Slope;
  t.slope_deg = slope_deg;
  const SimulationResult r = runRover(desc, soil, t, false, o);
  SlopeRun out{slope_deg, r.steady.rover_slip, r.steady.nfd_sample, r.steady.reached, checkRun(r), {}};
  out.check.stalled = r.steady.reached && isStall(out.slip, desc);
  for (const Sample::Wheel& w : r.steady.wheels) out.normal_N.push_back(w.normal);
  return out;
}

SlopeLimit maxClimbableSlope(const RoverDescription& desc, const terra::Soil& soil, const SlopeSearch& s,
                             const RoverRunOptions& o) {
  if (!(s.lo_deg < s.hi_deg) || !(s.tolerance_deg > 0.0) || s.parallel < 1)
    throw InputError("maxClimbableSlope: need lo < hi, tolerance > 0, parallel >= 1");
  SlopeLimit out;
  // Runs a batch of slopes at once (each run builds its own model: no shared state).
  auto batch = [&](const std::vector<double>& slopes) {
    std::vector<std::future<SlopeRun>> jobs;
    const auto policy = s.parallel > 1 ? std::launch::async : std::launch::deferred;
    for (double a : slopes) jobs.push_back(std::async(policy, [&, a] { return runSlope(desc, soil, a, o); }));
    std::vector<SlopeRun> runs;
    for (auto& j : jobs) runs.push_back(j.get());
    out.runs.insert(out.runs.end(), runs.begin(), runs.end());
    return runs;
  };
  // Climbed: steady slip below the limit. A slip below -1 (the body moving
  // forward at more than twice the rims' speed) is no climb either: the rover
  // tipped over or tumbled.
  // With require_valid a climb also needs the rover on all its wheels (steady,
  // every wheel loaded, body level): a run on five wheels is not the thesis's
  // climb.
  auto fails = [&](const SlopeRun& r) {
    if (s.require_valid && !r.check.valid(*s.require_valid)) return true;
    return !(r.slip < s.slip_limit && r.slip > -1.0);
  };
  const auto ends = batch({s.lo_deg, s.hi_deg});
  SlopeRun lo = ends[0], hi = ends[1];
  if (fails(lo)) {
    out.max_slope_deg = s.lo_deg;
    out.lo_deg = out.hi_deg = s.lo_deg;
    out.slip_lo = out.slip_hi = lo.slip;
    return out;
  }
  if (!fails(hi)) {
    out.max_slope_deg = s.hi_deg;
    out.lo_deg = out.hi_deg = s.hi_deg;
    out.slip_lo = out.slip_hi = hi.slip;
    return out;
  }
  while (hi.slope_deg - lo.slope_deg > s.tolerance_deg) {
    std::vector<double> probes;
    for (int k = 1; k <= s.parallel; ++k)
      probes.push_back(lo.slope_deg + (hi.slope_deg - lo.slope_deg) * k / (s.parallel + 1));
    const auto runs = batch(probes);
    // New bracket: the lowest failing probe (or hi) and the highest passing
    // slope below it.
    SlopeRun new_hi = hi;
    for (const SlopeRun& r : runs)
      if (fails(r)) {
        new_hi = r;
        break;
      }
    SlopeRun new_lo = lo;
    for (const SlopeRun& r : runs)
      if (r.slope_deg < new_hi.slope_deg && !fails(r)) new_lo = r;
    lo = new_lo;
    hi = new_hi;
  }
  out.bracketed = true;
  out.lo_deg = lo.slope_deg;
  out.hi_deg = hi.slope_deg;
  out.slip_lo = lo.slip;
  out.slip_hi = hi.slip;
  // hi failed by its slip (>= limit > lo.slip) or by tipping or invalidity
  // (then the bracket's low end).
  const double f = hi.slip >= s.slip_limit ? (s.slip_limit - lo.slip) / (hi.slip - lo.slip) : 0.0;
  out.max_slope_deg = lo.slope_deg + std::clamp(f, 0.0, 1.0) * (hi.slope_deg - lo.slope_deg);
  return out;
}

}  // namespace rover::study::chapter4
