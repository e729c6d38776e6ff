#include "rover/rovers/description/RoverSimulation.hpp"

#include <cmath>
#include <optional>
#include <sstream>

#include "rover/core/Error.hpp"
#include "rover/multibody/RevoluteStop.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

namespace rover::description {

namespace {

// Below this wheel rim speed the wheels stand still and the rover slip is 0 [m/s].
constexpr double kStillSpeed = 1e-4;
// Quasi-static start: one-iteration Newton steps before the return to the
// fixed point (two force-Jacobian intervals of the default options).
constexpr int kAutoReturnSteps = 40;

double sampleStd(const std::vector<double>& x, bool sample) {
  const auto p = static_cast<double>(x.size());
  if (x.size() < 2) return 0.0;
  double mean = 0.0;
  for (double v : x) mean += v / p;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / (sample ? p - 1.0 : p));
}

std::vector<double> normals(const std::vector<Sample::Wheel>& w) {
  std::vector<double> n;
  for (const auto& x : w) n.push_back(x.normal);
  return n;
}

// Means of the samples with t in [a, b).
SteadyState meanOver(const std::vector<Sample>& h, double a, double b) {
  SteadyState s;
  s.from_s = a;
  s.to_s = b;
  int n = 0;
  for (const Sample& x : h) {
    if (x.t < a || x.t >= b) continue;
    if (s.wheels.empty()) s.wheels.resize(x.wheels.size());
    for (std::size_t k = 0; k < x.wheels.size(); ++k) {
      auto& m = s.wheels[k];
      const auto& w = x.wheels[k];
      m.normal += w.normal;
      m.traction += w.traction;
      m.resistance += w.resistance;
      m.torque += w.torque;
      m.slip += w.slip;
      m.sinkage += w.sinkage;
      m.drawbar += w.drawbar;
      m.motor_torque += w.motor_torque;
      m.pass = w.pass;
    }
    s.rover_slip += x.rover_slip;
    s.drawbar_pull += x.drawbar_pull;
    ++n;
  }
  if (n == 0) return s;
  for (auto& m : s.wheels) {
    m.normal /= n;
    m.traction /= n;
    m.resistance /= n;
    m.torque /= n;
    m.slip /= n;
    m.sinkage /= n;
    m.drawbar /= n;
    m.motor_torque /= n;
  }
  s.rover_slip /= n;
  s.drawbar_pull /= n;
  s.nfd_sample = sampleStd(normals(s.wheels), true);
  s.nfd_population = sampleStd(normals(s.wheels), false);
  return s;
}

}  // namespace

SteadyState steadyState(const std::vector<Sample>& h, double weight_N, const SimulationOptions& o) {
  std::ostringstream c;
  c << "consecutive " << o.window_s << " s windows after the " << o.settle_s
    << " s settling phase: every wheel's mean normal force changes by < " << o.tolerance
    << " x the mean wheel load and the mean rover slip by < " << o.tolerance
    << " from each window to the next until the end; means from the first such window to the end";
  if (h.empty()) return SteadyState{};
  const double t_end = h.back().t + 1e-12;
  const double W = o.window_s;
  std::vector<SteadyState> win;
  for (double a = o.settle_s; a + W <= t_end + 1e-9; a += W) win.push_back(meanOver(h, a, a + W));
  const double load = h.front().wheels.empty() ? 1.0 : weight_N / static_cast<double>(h.front().wheels.size());
  auto close = [&](const SteadyState& x, const SteadyState& y) {
    if (x.wheels.size() != y.wheels.size() || x.wheels.empty()) return false;
    for (std::size_t k = 0; k < x.wheels.size(); ++k)
      if (!(std::abs(x.wheels[k].normal - y.wheels[k].normal) < o.tolerance * load)) return false;
    return std::abs(x.rover_slip - y.rover_slip) < o.tolerance;
  };
  // The earliest k such that every pair (j-1, j), j >= k, is close.
  std::size_t first = win.size();
  for (std::size_t j = win.size(); j-- > 1;) {
    if (!close(win[j - 1], win[j])) break;
    first = j;
  }
  SteadyState s;
  if (first < win.size()) {
    s = meanOver(h, win[first].from_s, t_end);
    s.reached = true;
  } else {
    s = meanOver(h, std::max(h.front().t, t_end - W), t_end);
    s.reached = false;
  }
  s.to_s = h.back().t;
  s.criterion = c.str();
  return s;
}

namespace {

// The quasi-static at-rest pose (RoverSimulation.hpp, Start::QuasiStatic)
// written into s, or the reason it is not available.
std::optional<std::string> quasiStaticStart(const RoverDescription& d, const RoverModel& m, mbd::State& s) {
  const BuildOptions& bo = m.options;
  if (bo.terrain.kind != TerrainSpec::Kind::Flat && bo.terrain.kind != TerrainSpec::Kind::Slope)
    return std::string("the terrain is not a plane");
  quasistatic::QuasiStaticScenario qs;
  qs.slope_deg = bo.terrain.kind == TerrainSpec::Kind::Slope ? bo.terrain.slope_deg : 0.0;
  qs.ground = ContactModel::Soil;
  qs.soil = bo.soil;
  qs.wheel_options = bo.wheel_options;
  qs.gravity = bo.gravity;
  qs.drive = quasistatic::QuasiStaticScenario::Drive::Rates;  // at rest: every wheel held, the body still
  qs.wheel_rates.assign(d.wheels.size(), 0.0);
  qs.body_velocity = 0.0;
  qs.time_s = 0.0;  // internal torques and actuator forces as at the start of the run
  quasistatic::QuasiStaticResult r;
  try {
    r = quasistatic::solveQuasiStatic(d, qs);
  } catch (const Error& e) {
    return std::string(e.what());
  }
  if (r.body_com_W.size() != d.bodies.size()) return std::string("no body placement in the quasi-static result");
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const int e = m.body[b].value();
    const mbd::Quat R0(s.q.segment<4>(7 * e + 3));  // design-pose orientation (identity: frames parallel to W)
    const mbd::Quat R = (r.body_rotation[b] * R0).normalized();
    s.q.segment<3>(7 * e) = r.body_com_W[b];
    s.q.segment<4>(7 * e + 3) = R.coeffs();
    // The design-pose twist turned with the body (a wheel's prescribed spin
    // stays about its axis); the simulator's initial projection makes it
    // consistent with the constraints at the new pose.
    s.v.segment<3>(6 * e) = r.body_rotation[b] * mbd::Vec3(s.v.segment<3>(6 * e));
    s.v.segment<3>(6 * e + 3) = r.body_rotation[b] * mbd::Vec3(s.v.segment<3>(6 * e + 3));
  }
  return std::nullopt;
}

}  // namespace

SimulationResult simulateRover(const RoverDescription& d, const RoverModel& m, const SimulationOptions& o) {
  const mbd::MultibodySystem& sys = *m.system;
  SimulationResult r;
  for (const Wheel& w : d.wheels) r.wheel_names.push_back(w.name);
  r.equations = m.equations();

  mbd::IntegratorOptions iopt = o.integrator;
  const bool soft = m.soil.has_value();
  const double h = iopt.step;
  mbd::State s = sys.initialState();
  double settle_s = soft ? o.settle_s : 0.0;
  r.start = soft ? "settle" : "design pose";
  if (soft && o.start == SimulationOptions::Start::QuasiStatic) {
    if (const auto why = quasiStaticStart(d, m, s)) {
      s = sys.initialState();
      r.notes.push_back("quasi-static start not available (" + *why + "); settling phase of " +
                        std::to_string(o.settle_s) + " s at " + std::to_string(o.settle_step) + " s instead");
    } else {
      r.start = "quasi-static";
      settle_s = 0.0;
      // At the sunk-in pose Auto's rule (a) takes Newton from t = 0 (its
      // diagonal-block estimate ignores the constraints: 39 at t = 0, 2.6 in
      // the RCP's steady climb, where the fixed point converges in about one
      // iteration); once the start-up has passed, the fixed point is the
      // cheaper step (RoverSimulation.hpp, README rover_sim "Speed"). Held
      // at rest too: Newton converges there (it did not while the multipass
      // soil flipped with the sign of a creeping leader's slip; see
      // WheelForces::contact_slip) and returns to the fixed point after
      // kAutoReturnSteps one-iteration steps.
      if (iopt.corrector == mbd::Corrector::Auto && iopt.auto_return_steps == 0)
        iopt.auto_return_steps = kAutoReturnSteps;
    }
  }
  r.settle_s = settle_s;
  if (settle_s > 0.0) iopt.step = std::min(h, o.settle_step);
  mbd::Simulator sim(sys, o.formulation, iopt);
  const mbd::MultibodyData& data = sim.multibodyData();
  const wheelsoil::WheelSoilData* soil = soft ? &data.forceData<wheelsoil::WheelSoilData>(*m.soil) : nullptr;

  const std::size_t nw = d.wheels.size();
  std::vector<int> motor_of_wheel(nw, -1);
  for (std::size_t k = 0; k < nw; ++k)
    for (std::size_t i = 0; i < d.motors.size(); ++i)
      if (d.motors[i].joint == d.wheels[k].joint) motor_of_wheel[k] = static_cast<int>(i);
  const mbd::BodyIndex main = m.body[static_cast<std::size_t>(m.main_body)];

  auto record = [&](const mbd::State& st) {
    Sample x;
    x.t = st.t;
    x.wheels.resize(nw);
    double omega_r = 0.0;
    std::vector<double> N(nw);
    for (std::size_t k = 0; k < nw; ++k) {
      Sample::Wheel& w = x.wheels[k];
      const mbd::BodyIndex b = m.body[static_cast<std::size_t>(d.wheels[k].body)];
      const mbd::BodyKinematics& kin = data.kinematics(b);
      const double omega = kin.toWorld(m.wheel_axis_B[k]).dot(kin.omega_W);
      if (soil) {
        const auto& rd = soil->reading(static_cast<int>(k));
        w.normal = rd.forces.normal;
        w.traction = rd.forces.traction;
        w.resistance = rd.forces.resistance;
        w.torque = rd.forces.resisting_torque;
        w.slip = rd.forces.slip;
        w.sinkage = rd.state.z;
        w.drawbar = rd.forces.drawbar_pull;
        w.pass = rd.pass;
      } else {
        const int row = sys.constraintRow(m.contact[k]);
        w.normal = sim.lambda()[row];
        if (sys.constraint(m.contact[k]).size() > 1) {
          // Tangential multiplier along t1 = u x n, resolved along the travel.
          const mbd::Vec3 u = kin.toWorld(m.wheel_axis_B[k]);
          const mbd::Vec3 t1 = u.cross(mbd::Vec3::UnitY()).normalized();
          w.traction = sim.lambda()[row + 1] * t1.dot(m.travel_W);
          w.drawbar = w.traction;
        }
      }
      if (motor_of_wheel[k] >= 0)
        w.motor_torque = motorTorque(m, sim, static_cast<std::size_t>(motor_of_wheel[k]));
      // Spin that rolls the wheel along the travel (t = u x y, as WheelSoilForce).
      const mbd::Vec3 t = kin.toWorld(m.wheel_axis_B[k]).cross(mbd::Vec3::UnitY());
      omega_r += omega * (t.dot(m.travel_W) >= 0 ? 1.0 : -1.0) * d.wheels[k].radius / static_cast<double>(nw);
      N[k] = w.normal;
    }
    const mbd::BodyKinematics& kb = data.kinematics(main);
    x.position = kb.p_WG;
    x.orientation = kb.q_WB;
    const double v = kb.v_WG.dot(m.travel_W);
    x.rover_slip = std::abs(omega_r) > kStillSpeed ? 1.0 - v / omega_r : 0.0;
    if (m.drive) x.drawbar_pull = -sim.lambda()[sys.constraintRow(*m.drive)];
    x.nfd_sample = sampleStd(N, true);
    for (const auto& f : m.joint_stop)
      if (f) {
        const auto& sd = data.forceData<mbd::RevoluteStop::Data>(*f);
        x.stops.push_back({sd.angle, sd.penetration, sd.torque});
      }
    r.history.push_back(std::move(x));
  };

  double next_sample = 0.0, next_progress = 1.0;
  bool switched = iopt.step == h;
  const double t_end = o.duration;
  while (s.t < t_end - 0.5 * sim.integratorOptions().step) {
    if (!switched && s.t >= settle_s - 0.5 * sim.integratorOptions().step) {
      sim.integratorOptions().step = h;
      switched = true;
    }
    sim.step(s);
    if (!s.q.allFinite() || !s.v.allFinite())
      throw ComputationError("rover simulation: the state is not finite at t = " + std::to_string(s.t) +
                             " s (try a smaller --step or a longer --settle)");
    if (s.t >= next_sample - 1e-12) {
      record(s);
      next_sample += o.sample_interval;
    }
    if (o.progress && s.t >= next_progress - 1e-12) {
      o.progress(s.t);
      next_progress += 1.0;
    }
  }
  r.simulated_s = s.t;
  r.stats = sim.stats();
  SimulationOptions so = o;  // the windows start after the settling phase actually run
  so.settle_s = settle_s;
  so.progress = nullptr;
  r.steady = steadyState(r.history, d.totalMass() * m.gravity_W.norm(), so);
  return r;
}

}  // namespace rover::description
