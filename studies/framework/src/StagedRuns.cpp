#include "rover/studies/chapter4/StagedRuns.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>

#include "rover/core/Error.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"

namespace rover::study::chapter4 {

using namespace rover::description;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A wheel whose mean normal force is below this fraction of the mean wheel
// load is off the ground (it reads exactly 0 in the air).
constexpr double kLoadedFraction = 0.02;
// A body pitched more than this has tipped over [deg].
constexpr double kMaxPitchDeg = 30.0;

std::vector<double> field(const std::vector<Sample::Wheel>& w, double Sample::Wheel::*member) {
  std::vector<double> out;
  for (const auto& x : w) out.push_back(x.*member);
  return out;
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

double TorqueProgram::torqueAt(double t) const {
  double T = torque_Nm.empty() ? 0.0 : torque_Nm[0];
  for (std::size_t k = 1; k < start_s.size(); ++k) {
    if (t <= start_s[k]) break;
    const double f = ramp_s > 0.0 ? std::clamp((t - start_s[k]) / ramp_s, 0.0, 1.0) : 1.0;
    T = torque_Nm[k - 1] + f * (torque_Nm[k] - torque_Nm[k - 1]);
  }
  return T;
}

void checkTorqueProgram(const TorqueProgram& p, double duration_s, double min_hold_s, const std::string& field_name) {
  if (p.start_s.empty() || p.start_s.size() != p.torque_Nm.size())
    throw InputError(field_name + ": as many stage start times as torques are needed (" +
                     std::to_string(p.start_s.size()) + " starts, " + std::to_string(p.torque_Nm.size()) +
                     " torques)");
  if (p.start_s[0] != 0.0) throw InputError(field_name + ": the first stage starts at t = 0");
  if (!(p.ramp_s >= 0.0)) throw InputError(field_name + ": the ramp must be >= 0");
  for (std::size_t k = 1; k < p.start_s.size(); ++k)
    if (!(p.start_s[k - 1] + (k > 1 ? p.ramp_s : 0.0) + min_hold_s <= p.start_s[k]))
      throw InputError(field_name + ": stage " + std::to_string(k) + " starts before stage " + std::to_string(k - 1) +
                       " has held its torque for " + formatNumber(min_hold_s) + " s after its ramp");
  if (!(p.start_s.back() + (p.start_s.size() > 1 ? p.ramp_s : 0.0) + min_hold_s <= duration_s))
    throw InputError(field_name + ": the last stage holds its torque for less than " + formatNumber(min_hold_s) +
                     " s before the end of the run (duration " + formatNumber(duration_s) + " s)");
}

RoverDescription withTorqueProgram(const RoverDescription& desc, const TorqueProgram& p) {
  RoverDescription d = desc;
  double peak = 0.0;
  for (double T : p.torque_Nm) peak = std::max(peak, std::abs(T));
  // Piecewise-linear shape on the peak magnitude: the level of stage k-1
  // until start_k, then linear to the level of stage k at start_k + ramp.
  TimeShape s;
  s.kind = TimeShape::Kind::PiecewiseLinear;
  auto level = [&](std::size_t k) { return peak > 0.0 ? p.torque_Nm[k] / peak : 0.0; };
  s.times.push_back(0.0);
  s.levels.push_back(level(0));
  for (std::size_t k = 1; k < p.start_s.size(); ++k) {
    s.times.push_back(p.start_s[k]);
    s.levels.push_back(level(k - 1));
    s.times.push_back(p.start_s[k] + std::max(p.ramp_s, 1e-9));
    s.levels.push_back(level(k));
  }
  for (InternalTorque& t : d.internal_torques) {
    t.torque = peak;
    t.shape = s;
  }
  return d;
}

StagedRun runStaged(const StagedScenario& sc) {
  StagedRun out;
  out.sim = runRover(sc.desc, sc.soil, sc.terrain, false, sc.run);
  out.weight_N = sc.desc.totalMass() * sc.desc.scenario.gravity;
  const std::size_t n = sc.program.stages();
  const double load = out.weight_N / static_cast<double>(std::max<std::size_t>(1, sc.desc.wheels.size()));
  for (std::size_t k = 0; k < n; ++k) {
    StageState st;
    st.hold_from_s = k == 0 ? sc.run.settle_s : sc.program.start_s[k] + sc.program.ramp_s;
    st.hold_to_s = k + 1 < n ? sc.program.start_s[k + 1] : sc.run.duration_s;
    std::vector<Sample> part;
    for (const Sample& x : out.sim.history)
      if (x.t >= st.hold_from_s - 1e-9 && x.t < st.hold_to_s - 1e-9) part.push_back(x);
    SimulationOptions so;
    so.settle_s = st.hold_from_s;
    so.window_s = sc.run.window_s;
    st.mean = steadyState(part, out.weight_N, so);
    st.wheels_loaded = !st.mean.wheels.empty();
    for (const auto& w : st.mean.wheels) st.wheels_loaded = st.wheels_loaded && w.normal >= kLoadedFraction * load;
    if (sc.quasi_static) {
      quasistatic::QuasiStaticScenario q;
      q.slope_deg = sc.terrain.kind == TerrainSpec::Kind::Slope ? sc.terrain.slope_deg : 0.0;
      q.soil = sc.soil;
      q.gravity = sc.desc.scenario.gravity;
      q.body_velocity = sc.run.body_velocity;
      q.time_s = st.hold_to_s - 1e-6;  // the torque held in this stage
      try {
        const quasistatic::QuasiStaticResult r = quasistatic::solveQuasiStatic(sc.desc, q);
        st.qs_ok = true;
        for (const auto& w : r.wheels) st.qs_normal_N.push_back(w.normal_N);
        st.qs_nfd_N = r.nfd_sample_N;
        st.qs_slip = r.rover_slip;
        st.qs_drawbar_pull_N = std::isfinite(r.drawbar_pull_N) ? r.drawbar_pull_N : kNaN;
      } catch (const ComputationError& e) {
        st.qs_error = e.what();
      }
    }
    out.stages.push_back(std::move(st));
  }
  return out;
}

std::vector<std::string> stagedOutputs() {
  return {"torque_Nm",     "from_s",        "to_s",         "steady",          "wheels_loaded",   "nfd_N",
          "slip",          "slip_front",    "slip_middle",  "slip_rear",       "front_N",         "middle_N",
          "rear_N",        "min_normal_N",  "front_sinkage_m", "pitch_deg",    "valid",           "drawbar_pull_N",  "wheel_dbp_sum_N",
          "qs_ok",         "qs_nfd_N",      "qs_slip",      "qs_front_N",      "qs_middle_N",     "qs_rear_N",
          "qs_drawbar_pull_N", "stops_engaged", "stop_torque_Nm", "stalled"};
}

opt::Sweep stagedSweep(const std::vector<StagedScenario>& scenarios, double history_interval_s) {
  std::vector<std::vector<opt::Value>> points;
  std::size_t most = 0;
  for (const auto& s : scenarios) most = std::max(most, s.program.stages());
  for (std::size_t k = 0; k < most; ++k)
    for (const auto& s : scenarios)
      if (k < s.program.stages()) {
        const double end = k + 1 < s.program.stages() ? s.program.start_s[k + 1] : s.run.duration_s;
        points.push_back({std::string("stage"), s.name, static_cast<double>(k), end});
      }
  double longest = 0.0;
  for (const auto& s : scenarios) longest = std::max(longest, s.run.duration_s);
  const auto count = static_cast<std::size_t>(std::floor(longest / history_interval_s + 1e-9));
  for (std::size_t i = 1; i <= count; ++i) {
    const double t = std::round(static_cast<double>(i) * history_interval_s * 1e9) / 1e9;
    for (const auto& s : scenarios) {
      if (t > s.run.duration_s + 1e-9) continue;
      std::size_t stage = 0;
      while (stage + 1 < s.program.stages() && t > s.program.start_s[stage + 1]) ++stage;
      points.push_back({std::string("history"), s.name, static_cast<double>(stage), t});
    }
  }
  return opt::Sweep::list({"row", "scenario", "stage", "t_s"}, std::move(points));
}

opt::Evaluator stagedEvaluator(std::shared_ptr<const std::vector<StagedScenario>> scenarios) {
  // One deferred run per scenario: the first point that needs it runs it,
  // the others wait for it (a deferred shared state runs once).
  auto runs = std::make_shared<std::vector<std::shared_future<std::shared_ptr<const StagedRun>>>>();
  for (std::size_t i = 0; i < scenarios->size(); ++i)
    runs->push_back(std::async(std::launch::deferred, [scenarios, i] {
                      return std::make_shared<const StagedRun>(runStaged((*scenarios)[i]));
                    }).share());
  return [scenarios, runs](const opt::Point& x) -> opt::Outputs {
    std::size_t i = 0;
    while (i < scenarios->size() && (*scenarios)[i].name != x.text("scenario")) ++i;
    if (i == scenarios->size()) throw InputError("no scenario '" + x.text("scenario") + "'");
    const StagedScenario& sc = (*scenarios)[i];
    const std::shared_future<std::shared_ptr<const StagedRun>> f = (*runs)[i];
    const StagedRun& run = *f.get();
    const auto& names = run.sim.wheel_names;
    const std::vector<std::string> cols = stagedOutputs();
    std::vector<double> v(cols.size(), kNaN);
    auto set = [&](const char* c, double value) {
      v[static_cast<std::size_t>(std::find(cols.begin(), cols.end(), c) - cols.begin())] = value;
    };
    auto wheelColumns = [&](const std::vector<Sample::Wheel>& w) {
      const auto normal = field(w, &Sample::Wheel::normal), slip = field(w, &Sample::Wheel::slip);
      const auto sink = field(w, &Sample::Wheel::sinkage);
      set("slip_front", axleMean(names, slip, "front"));
      set("slip_middle", axleMean(names, slip, "middle"));
      set("slip_rear", axleMean(names, slip, "rear"));
      set("front_N", axleMean(names, normal, "front"));
      set("middle_N", axleMean(names, normal, "middle"));
      set("rear_N", axleMean(names, normal, "rear"));
      set("min_normal_N", normal.empty() ? kNaN : *std::min_element(normal.begin(), normal.end()));
      set("front_sinkage_m", axleMean(names, sink, "front"));
      set("wheel_dbp_sum_N", sum(field(w, &Sample::Wheel::drawbar)));
    };
    const bool drawbar = std::isfinite(sc.run.body_velocity);
    if (x.text("row") == "stage") {
      const auto k = static_cast<std::size_t>(x.number("stage"));
      const StageState& st = run.stages.at(k);
      set("torque_Nm", sc.program.torque_Nm[k]);
      set("from_s", st.mean.from_s);
      set("to_s", st.mean.to_s);
      set("steady", st.mean.reached ? 1.0 : 0.0);
      set("wheels_loaded", st.wheels_loaded ? 1.0 : 0.0);
      set("nfd_N", st.mean.nfd_sample);
      set("slip", st.mean.rover_slip);
      wheelColumns(st.mean.wheels);
      if (drawbar) set("drawbar_pull_N", st.mean.drawbar_pull);
      const double pitch = meanPitchDeg(run.sim.history, st.mean.from_s, st.mean.to_s);  // NaN: no sample
      set("pitch_deg", pitch);
      // A steady state of the rover driving on its six wheels: the window
      // criterion met, every wheel on the ground, the body not tipped over
      // (the model has no body-ground contact), and (free body) moving: a
      // stall, wheels spinning while the rover stands, is no driving state
      // (RoverRuns.hpp isStall, docs/dig_in.md).
      const bool stalled = !drawbar && st.mean.reached && isStall(st.mean.rover_slip, sc.desc);
      set("stalled", stalled ? 1.0 : 0.0);
      set("valid", st.mean.reached && st.wheels_loaded && !stalled && std::abs(pitch) < kMaxPitchDeg ? 1.0 : 0.0);
      // Joint stops (rcp.toml's bogie limits): how many sit on a stop over
      // the averaging span (mean penetration > 0) and the largest |mean stop
      // torque|. A valid stage with a bogie on its stop is a state of the
      // rover with that bogie rigid against the body, not the free bogie the
      // thesis's runs assume.
      {
        std::vector<double> pen, torque;
        int m = 0;
        for (const Sample& s : run.sim.history)
          if (s.t >= st.mean.from_s - 1e-9 && s.t <= st.mean.to_s + 1e-9) {
            pen.resize(s.stops.size(), 0.0);
            torque.resize(s.stops.size(), 0.0);
            for (std::size_t j = 0; j < s.stops.size(); ++j) {
              pen[j] += s.stops[j].penetration;
              torque[j] += s.stops[j].torque;
            }
            ++m;
          }
        double engaged = 0.0, largest = 0.0;
        for (std::size_t j = 0; j < pen.size(); ++j) {
          if (pen[j] > 0.0) engaged += 1.0;
          largest = std::max(largest, std::abs(torque[j]) / m);
        }
        set("stops_engaged", engaged);
        set("stop_torque_Nm", largest);
      }
      if (sc.quasi_static) {
        set("qs_ok", st.qs_ok ? 1.0 : 0.0);
        if (st.qs_ok) {
          set("qs_nfd_N", st.qs_nfd_N);
          set("qs_slip", st.qs_slip);
          set("qs_front_N", axleMean(names, st.qs_normal_N, "front"));
          set("qs_middle_N", axleMean(names, st.qs_normal_N, "middle"));
          set("qs_rear_N", axleMean(names, st.qs_normal_N, "rear"));
          if (drawbar) set("qs_drawbar_pull_N", st.qs_drawbar_pull_N);
        }
      }
    } else {
      const double t = x.number("t_s");
      const auto& h = run.sim.history;
      if (h.empty()) throw ComputationError("scenario " + sc.name + ": empty history");
      const Sample* best = &h.front();
      for (const Sample& s : h)
        if (std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
      set("torque_Nm", sc.program.torqueAt(best->t));
      set("from_s", best->t);
      set("to_s", best->t);
      set("nfd_N", best->nfd_sample);
      set("slip", best->rover_slip);
      wheelColumns(best->wheels);
      set("pitch_deg", pitchDeg(best->orientation));
      if (drawbar) set("drawbar_pull_N", best->drawbar_pull);
      double engaged = 0.0, largest = 0.0;
      for (const auto& sp : best->stops) {
        if (sp.penetration > 0.0) engaged += 1.0;
        largest = std::max(largest, std::abs(sp.torque));
      }
      set("stops_engaged", engaged);
      set("stop_torque_Nm", largest);
    }
    opt::Outputs o;
    for (std::size_t c = 0; c < cols.size(); ++c) o.emplace_back(cols[c], v[c]);
    return o;
  };
}

double axleMean(const std::vector<std::string>& names, const std::vector<double>& values, const std::string& axle) {
  double s = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
    if (names[k].find(axle) != std::string::npos) {
      s += values[k];
      ++n;
    }
  return n ? s / n : kNaN;
}

PlotSeries historySeries(const CsvTable& t, const std::string& scenario, const std::string& column, std::string title,
                         int dash) {
  PlotSeries s{std::move(title), {}, {}, "lines", dash};
  const std::size_t st = t.column("status"), row = t.column("row"), sc = t.column("scenario");
  std::vector<std::pair<double, double>> xy;
  for (const CsvRow& r : t.rows()) {
    if (r.fields[st] != "ok" || r.fields[row] != "history" || r.fields[sc] != scenario) continue;
    const double y = cellNumber(t, r, column);
    if (std::isfinite(y)) xy.emplace_back(cellNumber(t, r, "t_s"), y);
  }
  std::sort(xy.begin(), xy.end());
  for (const auto& [x, y] : xy) {
    s.x.push_back(x);
    s.y.push_back(y);
  }
  return s;
}

std::vector<const CsvRow*> stageRows(const CsvTable& t, const std::string& scenario) {
  const std::size_t st = t.column("status"), row = t.column("row"), sc = t.column("scenario");
  std::vector<std::pair<double, const CsvRow*>> rows;
  for (const CsvRow& r : t.rows())
    if (r.fields[st] == "ok" && r.fields[row] == "stage" && r.fields[sc] == scenario)
      rows.emplace_back(cellNumber(t, r, "stage"), &r);
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<const CsvRow*> out;
  for (const auto& [k, r] : rows) out.push_back(r);
  return out;
}

double cellNumber(const CsvTable& t, const CsvRow& row, const std::string& column) {
  return t.numberOrNaN(row, t.column(column));
}

void setStagedPlan(study::Plan& plan, std::shared_ptr<const std::vector<StagedScenario>> scenarios,
                   double history_interval_s) {
  plan.sweep = stagedSweep(*scenarios, history_interval_s);
  plan.outputs = stagedOutputs();
  plan.evaluate = stagedEvaluator(std::move(scenarios));
}

}  // namespace rover::study::chapter4
