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
  c.stalled = r.steady.reached && isStall(c.slip, desc);
  c.climbed = r.steady.reached && c.slip >= 0.0 && c.slip < 1.0 && !c.stalled &&
              c.slip_oscillation < oscillation_limit;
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
  s.wheel_options.speed_regularization = kDrivingSpeedRegularization;  // as the dynamic runs
  Climb c;
  try {
    const quasistatic::QuasiStaticResult r = quasistatic::solveQuasiStatic(desc, s);
    c.slip = r.rover_slip;
    c.nfd_sample_N = r.nfd_sample_N;
    // The quasi-static equations have the stall as a root too (docs/dig_in.md).
    c.stalled = isStall(c.slip, desc);
    c.climbed = c.slip >= 0.0 && c.slip < 1.0 && !c.stalled;
    std::vector<std::string> names;
    std::vector<double> n;
    for (const auto& w : r.wheels) {
      names.push_back(w.name);
      n.push_back(w.normal_N);
    }
    c.normal = axleMeans(names, n);
  } catch (const quasistatic::NoSteadyStateError& e) {
    // No steady state because the traction cannot hold the rover on the
    // slope: the failed climb of the dynamic model (slip >= 1). Any other
    // failure (a wheel lifting off, Newton) is not a climb result.
    if (e.reason() != quasistatic::NoSteadyState::SlidesBack) throw;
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

double leastSquaresSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k] / n, my += y[k] / n;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k) sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
  return sxx > 0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

void declareClimbCurveParameters(Parameters& p, const std::string& bogie_torque_why) {
  p.addNumber("omega", 0.4, "rad/s", "wheel rate (not stated for Section 4.10: the Chapter 4 slope runs' L976)")
      .atLeast(0.01)
      .atMost(20);
  p.addNumbers("payload_x", {-0.525, -0.3, -0.1, 0.1, 0.3, 0.55}, "m",
               "x of the element: how the NFD is varied (not stated, THESIS_CH4 3.11/A16: as Fig. 4.11, between "
               "the rear and front attachments of L1057)")
      .atLeast(-5)
      .atMost(5);
  p.addNumbers("bogie_torques", {0.0, 20.0, 40.0, 60.0}, "N*m",
               "side-bogie torque (Section 4.7; > 0 moves load middle -> front), a second way to vary the NFD (" +
                   bogie_torque_why + ")")
      .atLeast(-100)
      .atMost(100);
  p.addText("model", "dynamic", "-",
            "primary model: dynamic (time-stepped, as the thesis) | quasi_static (steady state, ~350x faster); "
            "the quasi-static columns qs_* are always written");
  p.addNumber("duration", 4.0, "s", "simulated time of each dynamic climb").atLeast(1).atMost(60);
  p.addNumber("oscillation_limit", 0.1, "-",
              "a dynamic climb whose loaded wheels' slip swings by this much or more over the steady window (a "
              "bogie limit cycle or a tumble; column slip_oscillation) is no steady climb")
      .above(0)
      .atMost(10);
}

ClimbCurveSettings climbCurveSettings(const Parameters& p) {
  ClimbCurveSettings s;
  s.model = parseClimbModel(p.text("model"), "model");
  s.options.duration_s = p.number("duration");
  s.oscillation_limit = p.number("oscillation_limit");
  return s;
}

std::vector<std::string> climbOutputColumns() {
  return {"nfd_N",  "slip",   "climbed",          "slid_back",  "front_N",  "middle_N",   "rear_N",
          "slip_oscillation", "run_failed", "qs_nfd_N", "qs_slip", "qs_climbed", "qs_slid_back",
          "stalled",  "qs_stalled"};
}

opt::Outputs climbOutputs(const RoverDescription& desc, const terra::Soil& soil, double slope_deg,
                          const ClimbCurveSettings& settings) {
  Climb qs;
  try {
    qs = climbQuasiStatic(desc, soil, slope_deg);
  } catch (const ComputationError&) {
  }
  const Climb c = settings.model == ClimbModel::Dynamic
                      ? climbDynamic(desc, soil, slope_deg, settings.options, settings.oscillation_limit)
                      : qs;
  return {{"nfd_N", c.nfd_sample_N},
          {"slip", c.slip},
          {"climbed", c.climbed ? 1.0 : 0.0},
          {"slid_back", c.slid_back ? 1.0 : 0.0},
          {"front_N", c.normal.front},
          {"middle_N", c.normal.middle},
          {"rear_N", c.normal.rear},
          {"slip_oscillation", c.slip_oscillation},
          {"run_failed", c.run_failed ? 1.0 : 0.0},
          {"qs_nfd_N", qs.nfd_sample_N},
          {"qs_slip", qs.slip},
          {"qs_climbed", qs.climbed ? 1.0 : 0.0},
          {"qs_slid_back", qs.slid_back ? 1.0 : 0.0},
          {"stalled", c.stalled ? 1.0 : 0.0},
          {"qs_stalled", qs.stalled ? 1.0 : 0.0}};
}

bool ClimbCurve::add(const CsvTable& t, const CsvRow& row) {
  const double n = t.numberOrNaN(row, t.column("nfd_N")), s = t.numberOrNaN(row, t.column("slip"));
  const bool steady = t.numberOrNaN(row, t.column("climbed")) == 1.0 && std::isfinite(n) && std::isfinite(s);
  if (steady) {
    nfd.push_back(n);
    slip.push_back(s);
  } else {
    ++failed;
    if (std::isfinite(n)) fail_nfd.push_back(n);
  }
  const double qn = t.numberOrNaN(row, t.column("qs_nfd_N")), qsl = t.numberOrNaN(row, t.column("qs_slip"));
  if (t.numberOrNaN(row, t.column("qs_climbed")) == 1.0 && std::isfinite(qn) && std::isfinite(qsl)) {
    qs_nfd.push_back(qn);
    qs_slip.push_back(qsl);
  }
  return steady;
}

void ClimbCurve::appendSeries(std::vector<PlotSeries>& series, const std::string& name,
                              const std::string& model) const {
  series.push_back({name + ", " + model, nfd, slip, "points"});
  if (!fail_nfd.empty())
    series.push_back({name + ", no steady climb", fail_nfd, std::vector<double>(fail_nfd.size(), 1.0), "points"});
  std::vector<std::size_t> idx(qs_nfd.size());
  for (std::size_t j = 0; j < idx.size(); ++j) idx[j] = j;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return qs_nfd[a] < qs_nfd[b]; });
  PlotSeries q{name + ", quasi-static", {}, {}, "lines", 2};
  for (std::size_t j : idx) q.x.push_back(qs_nfd[j]), q.y.push_back(qs_slip[j]);
  series.push_back(q);
}

}  // namespace rover::study::chapter4
