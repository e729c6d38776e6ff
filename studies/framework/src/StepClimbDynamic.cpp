#include "rover/studies/chapter4/StepClimbDynamic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rover/core/Error.hpp"
#include "rover/multibody/Motors.hpp"
#include "rover/multibody/PostProcessing.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/RoverModel.hpp"

namespace rover::study::chapter4 {

using mbd::BodyIndex;
using mbd::ConstraintIndex;
using mbd::Vec3;

RigidStepContacts::RigidStepContacts(mbd::MultibodySystem& system, const RigidStep& step,
                                     std::vector<StepWheel> wheels)
    : system_(&system), step_(step), wheels_(std::move(wheels)) {
  if (!(step_.height > 0.0)) throw std::invalid_argument("RigidStepContacts: the step height must be > 0");
  step_.travel.normalize();
  step_.up.normalize();
  for (std::size_t k = 0; k < wheels_.size(); ++k) {
    const StepWheel& w = wheels_[k];
    const std::string name = system.body(w.body).name;
    wall_.push_back(system.addWheelContact(name + " wall", w.body, w.axis_W, w.radius, step_.edge * step_.travel,
                                           -step_.travel, true));
    top_.push_back(system.addWheelContact(name + " top", w.body, w.axis_W, w.radius, step_.height * step_.up,
                                          step_.up, true));
    // The pin fixes the rim point at the corner (3 rows): the wheel's tilt
    // is set by its suspension, an axis row would only repeat it.
    pin_.push_back(system.addPin(name + " corner pin", w.body));
  }
  phase_.assign(wheels_.size(), WheelPhase::Ground);
}

void RigidStepContacts::start(mbd::MultibodyData& data) {
  for (std::size_t k = 0; k < wheels_.size(); ++k) {
    data.activate(wheels_[k].ground);
    data.release(wall_[k]);
    data.release(top_[k]);
    if (!data.released(pin_[k])) data.release(pin_[k]);
  }
  phase_.assign(wheels_.size(), WheelPhase::Ground);
}

ConstraintIndex RigidStepContacts::active(std::size_t k) const {
  switch (phase_.at(k)) {
    case WheelPhase::Ground: return wheels_[k].ground;
    case WheelPhase::Wall: return wall_[k];
    case WheelPhase::Corner: return pin_[k];
    case WheelPhase::Top: return top_[k];
  }
  return wheels_[k].ground;
}

Vec3 RigidStepContacts::centre(const mbd::State& s, std::size_t k) const {
  return s.q.segment<3>(7 * static_cast<Eigen::Index>(wheels_.at(k).body.value()));
}

Vec3 RigidStepContacts::corner(const Vec3& c) const {
  const Vec3 lateral = c - step_.travel.dot(c) * step_.travel - step_.up.dot(c) * step_.up;
  return lateral + step_.edge * step_.travel + step_.height * step_.up;
}

double RigidStepContacts::event(const mbd::State& s, std::size_t k) const {
  const Vec3 c = centre(s, k);
  const double x = step_.travel.dot(c), y = step_.up.dot(c), r = wheels_[k].radius;
  switch (phase_[k]) {
    case WheelPhase::Ground:
      // h < r: the rim reaches the corner first (Fig. 4.39); else the wall.
      return step_.height < r ? r - (c - corner(c)).norm() : x + r - step_.edge;
    case WheelPhase::Wall: return y - step_.height;  // the wall contact point reaches the corner
    case WheelPhase::Corner: return x - step_.edge;  // the centre above the corner
    case WheelPhase::Top: break;
  }
  return -std::numeric_limits<double>::infinity();
}

int RigidStepContacts::update(const mbd::State& s, mbd::MultibodyData& data, double slack) {
  int switches = 0;
  for (std::size_t k = 0; k < wheels_.size(); ++k) {
    if (event(s, k) < -slack) {
      // Rolling back (a stalled climb): the reverse switches, so that no
      // wheel runs down the wall into the ground or back through the wall.
      // Not located (they end a failed climb).
      const Vec3 c = centre(s, k);
      const double x = step_.travel.dot(c), y = step_.up.dot(c), r = wheels_[k].radius;
      const bool low = step_.height < r;
      WheelPhase back = phase_[k];
      // A small hysteresis on the heights, so that a wheel the wall cannot
      // lift does not chatter between ground and wall every step.
      const double hysteresis = 1e-6;
      if (phase_[k] == WheelPhase::Wall && y < r - hysteresis) back = WheelPhase::Ground;
      if (phase_[k] == WheelPhase::Corner && low && y < r - hysteresis) back = WheelPhase::Ground;
      // Pinned, the centre stays r from the corner, so its x never falls below
      // edge - r: a high-step wheel swinging back below the corner is told by
      // its height (the rim would pass through the wall).
      if (phase_[k] == WheelPhase::Corner && !low && y < step_.height - hysteresis) back = WheelPhase::Wall;
      if (phase_[k] == WheelPhase::Top && x < step_.edge) back = WheelPhase::Corner;
      if (back == phase_[k]) continue;
      data.release(active(k));
      if (back == WheelPhase::Corner)
        data.activatePin(pin_[k], s, corner(c));
      else
        data.activate(back == WheelPhase::Ground ? wheels_[k].ground : wall_[k]);
      phase_[k] = back;
      ++switches;
      continue;
    }
    const Vec3 K = corner(centre(s, k));
    switch (phase_[k]) {
      case WheelPhase::Ground:
        data.release(wheels_[k].ground);
        if (step_.height < wheels_[k].radius) {
          data.activatePin(pin_[k], s, K);
          phase_[k] = WheelPhase::Corner;
        } else {
          data.activate(wall_[k]);
          phase_[k] = WheelPhase::Wall;
        }
        break;
      case WheelPhase::Wall:
        data.release(wall_[k]);
        data.activatePin(pin_[k], s, K);
        phase_[k] = WheelPhase::Corner;
        break;
      case WheelPhase::Corner:
        data.release(pin_[k]);
        data.activate(top_[k]);
        phase_[k] = WheelPhase::Top;
        break;
      case WheelPhase::Top:
        continue;
    }
    ++switches;
  }
  return switches;
}

RigidStepContacts::Advance RigidStepContacts::advance(mbd::Simulator& sim, mbd::State& s) {
  Advance out;
  saved_ = s;
  g0_.resize(wheels_.size());
  for (std::size_t k = 0; k < wheels_.size(); ++k) g0_[k] = event(s, k);
  sim.step(s);
  double tau = 1.0;
  bool crossed = false;
  for (std::size_t k = 0; k < wheels_.size(); ++k) {
    const double g1 = event(s, k);
    if (g1 < 0.0) continue;
    crossed = true;
    if (g0_[k] < 0.0) tau = std::min(tau, g0_[k] / (g0_[k] - g1));
  }
  double slack = 0.0;
  if (crossed && tau < 1.0 - 1e-9) {
    // Redo the step up to the event (linear interpolation of its function).
    const double h = sim.integratorOptions().step;
    s = saved_;
    sim.initialize(s);  // back to the saved state's accelerations (a consistent state: no projection change)
    if (tau * h > 1e-9 * h) {
      sim.integratorOptions().step = tau * h;
      sim.step(s);
      sim.integratorOptions().step = h;
    }
    slack = 1e-6;  // the interpolation's error is second order in the step
  }
  out.dt = s.t - saved_.t;
  const double T_before = kineticEnergy(*system_, s);
  out.switches = update(s, sim.multibodyData(), slack);
  if (out.switches > 0) {
    sim.initialize(s);  // the plastic impact: velocities projected onto the new constraint set
    out.kinetic_loss = T_before - kineticEnergy(*system_, s);
  }
  return out;
}

// Kinetic energy 1/2 v^T M v from the bodies' masses and world inertias.
double kineticEnergy(const mbd::MultibodySystem& sys, const mbd::State& s) {
  double T = 0.0;
  for (int b = 0; b < sys.numBodies(); ++b) {
    const mbd::Body& body = sys.body(BodyIndex(b));
    mbd::Quat q;
    q.coeffs() = s.q.segment<4>(7 * b + 3);
    const mbd::Mat3 R = q.normalized().toRotationMatrix();
    const Vec3 v = s.v.segment<3>(6 * b), w = s.v.segment<3>(6 * b + 3);
    T += 0.5 * body.mass * v.squaredNorm() + 0.5 * w.dot(R * body.inertia_B * R.transpose() * w);
  }
  return T;
}

namespace {

namespace desc = rover::description;

enum Group { kFront = 0, kMiddle = 1, kRear = 2 };

}  // namespace

DynamicClimbResult dynamicStepClimb(const desc::RoverDescription& rover, double height, const MotorLaw& law,
                                    const DynamicClimbOptions& o) {
  if (rover.wheels.size() < 3) throw InputError(rover.file, 0, "wheels", "the step climb needs front, middle and rear wheels");
  // ---- wheel groups by their centre's coordinate along the travel (+x in
  // the description: its motors drive towards +x).
  const Vec3 travel = Vec3::UnitX();
  auto centreOf = [&](const desc::Wheel& w) { return rover.bodies[static_cast<std::size_t>(w.body)].com_W; };
  double x_max = -std::numeric_limits<double>::infinity(), x_min = std::numeric_limits<double>::infinity();
  for (const desc::Wheel& w : rover.wheels) {
    x_max = std::max(x_max, travel.dot(centreOf(w)));
    x_min = std::min(x_min, travel.dot(centreOf(w)));
  }
  std::vector<Group> group;
  for (const desc::Wheel& w : rover.wheels) {
    const double x = travel.dot(centreOf(w));
    group.push_back(x > x_max - 1e-6 ? kFront : x < x_min + 1e-6 ? kRear : kMiddle);
  }
  // The reported (starboard, +z in the RCP file) wheel of each group.
  std::array<int, 3> shown{-1, -1, -1};
  for (std::size_t k = 0; k < rover.wheels.size(); ++k) {
    int& s = shown[group[k]];
    if (s < 0 || centreOf(rover.wheels[k]).z() > centreOf(rover.wheels[static_cast<std::size_t>(s)]).z())
      s = static_cast<int>(k);
  }
  if (shown[kMiddle] < 0 || shown[kRear] < 0)
    throw InputError(rover.file, 0, "wheels", "the step climb needs front, middle and rear wheels (by their x)");

  // ---- motors: Eq. (4.4) on the front and middle wheels, rear unpowered (L1383).
  desc::RoverDescription d = rover;
  d.motors.clear();
  std::vector<int> motor_wheel;  // per motor of d, its wheel
  for (const desc::Motor& m : rover.motors) {
    int wheel = -1;
    for (std::size_t k = 0; k < rover.wheels.size(); ++k)
      if (rover.wheels[k].joint == m.joint) wheel = static_cast<int>(k);
    if (wheel < 0) {
      d.motors.push_back(m);  // not a wheel motor: kept as it is
      motor_wheel.push_back(-1);
      continue;
    }
    if (group[static_cast<std::size_t>(wheel)] == kRear) continue;
    desc::Motor v = m;
    v.kind = desc::Motor::Kind::Velocity;
    v.omega = law.omega_ref;
    v.k = law.k;
    v.T_lim = law.T_lim;
    v.shape = desc::TimeShape{};
    d.motors.push_back(v);
    motor_wheel.push_back(wheel);
  }

  desc::BuildOptions bo;
  bo.ground = desc::ContactModel::Rigid;
  bo.gravity = 9.81;
  bo.terrain.kind = desc::TerrainSpec::Kind::Flat;
  desc::RoverModel model = desc::buildRoverModel(d, bo);
  mbd::MultibodySystem& sys = *model.system;

  RigidStep step;
  step.height = height;
  step.travel = model.travel_W;
  double front = -std::numeric_limits<double>::infinity();
  std::vector<StepWheel> wheels;
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    const desc::Wheel& w = d.wheels[k];
    front = std::max(front, step.travel.dot(centreOf(w)) + w.radius);
    wheels.push_back({model.body[static_cast<std::size_t>(w.body)], w.axis_W, w.radius, model.contact[k]});
  }
  step.edge = front + o.approach;
  RigidStepContacts contacts(sys, step, wheels);
  sys.finalize();

  mbd::FormulationOptions fo;
  fo.projection_iterations = 20;  // the impact projections start far from the new constraint set
  mbd::IntegratorOptions io;
  io.step = o.step_s;
  mbd::Simulator sim(sys, fo, io);
  mbd::MultibodyData& data = sim.multibodyData();
  contacts.start(data);
  mbd::State s = sys.initialState();
  // Start rolling at the commanded speed (omega_ref on every wheel, the
  // rover at omega_ref r): on flat rigid ground Eq. (4.4) then asks for no
  // torque, so the histories show the climb, not a start-up from rest.
  const double v_start = law.omega_ref * d.wheels.front().radius;
  for (int b = 0; b < sys.numBodies(); ++b) s.v.segment<3>(6 * b) = v_start * step.travel;
  for (const desc::Wheel& w : d.wheels)
    s.v.segment<3>(6 * model.body[static_cast<std::size_t>(w.body)].value() + 3) =
        (v_start / w.radius) * w.axis_W.normalized();
  sim.initialize(s);

  // Internal (bogie) torques: +T s(t) u on body_2, -T s(t) u on body_1, u
  // fixed in body_1 (RoverModel.hpp), so their power is T s u . (w_2 - w_1).
  struct Pair {
    BodyIndex b1, b2;
    Vec3 u_B;
    double torque;
    desc::TimeShape shape;
  };
  std::vector<Pair> pairs;
  for (const desc::InternalTorque& t : d.internal_torques)
    pairs.push_back({model.body[static_cast<std::size_t>(t.body_1)], model.body[static_cast<std::size_t>(t.body_2)],
                     t.axis_W, t.torque, t.shape});
  const BodyIndex main = model.body[static_cast<std::size_t>(model.main_body)];
  auto vOf = [&](BodyIndex b) { return Vec3(s.v.segment<3>(6 * b.value())); };
  auto wOf = [&](BodyIndex b) { return Vec3(s.v.segment<3>(6 * b.value() + 3)); };
  auto rotationOf = [&](BodyIndex b) {
    mbd::Quat q;
    q.coeffs() = s.q.segment<4>(7 * b.value() + 3);
    return q.normalized().toRotationMatrix();
  };

  DynamicClimbResult r;
  double mass = 0.0;
  for (const mbd::Body& b : sys.bodies()) mass += b.mass;
  r.weight = mass * model.gravity_W.norm();
  const double V0 = sys.potentialEnergy(s.t, s.q, data);
  r.kinetic_start = kineticEnergy(sys, s);
  const double x0 = step.travel.dot(Vec3(s.q.segment<3>(7 * main.value())));
  r.peak_front = r.peak_middle = -std::numeric_limits<double>::infinity();
  r.min_front = r.min_middle = std::numeric_limits<double>::infinity();
  r.peak_front_climb = r.peak_front_climb_front = -std::numeric_limits<double>::infinity();

  auto motorOf = [&](int wheel) -> std::size_t {
    for (std::size_t m = 0; m < motor_wheel.size(); ++m)
      if (motor_wheel[m] == wheel) return m;
    throw InputError(rover.file, 0, "motors", "the step climb needs a motor on every front and middle wheel");
  };
  const std::size_t m_front = motorOf(shown[kFront]), m_middle = motorOf(shown[kMiddle]);
  auto motorPower = [&]() {
    double P = 0.0;
    for (std::size_t m = 0; m < motor_wheel.size(); ++m) {
      if (!model.motor_force[m]) continue;
      const auto& md = data.forceData<mbd::VelocityMotor::Data>(*model.motor_force[m]);
      P += md.torque * md.rate;
    }
    return P;
  };
  auto bogiePower = [&]() {
    double P = 0.0;
    for (const Pair& p : pairs)
      P += p.torque * p.shape.value(s.t) * (rotationOf(p.b1) * p.u_B).dot(wOf(p.b2) - wOf(p.b1));
    return P;
  };
  auto contactForce = [&](int wheel) {
    const ConstraintIndex c = contacts.active(static_cast<std::size_t>(wheel));
    const int row = sys.constraintRow(c);
    return Vec3(sim.lambda().segment<3>(row)).norm();
  };
  const std::size_t front_shown = static_cast<std::size_t>(shown[kFront]);
  const std::size_t middle_shown = static_cast<std::size_t>(shown[kMiddle]);
  const std::size_t rear_shown = static_cast<std::size_t>(shown[kRear]);
  auto sample = [&]() {
    DynamicClimbSample q;
    q.t = s.t;
    q.progress = step.travel.dot(Vec3(s.q.segment<3>(7 * main.value()))) - x0;
    q.speed = step.travel.dot(vOf(main));
    const auto& f = data.forceData<mbd::VelocityMotor::Data>(*model.motor_force[m_front]);
    const auto& m = data.forceData<mbd::VelocityMotor::Data>(*model.motor_force[m_middle]);
    q.torque_front = f.torque;
    q.torque_middle = m.torque;
    q.omega_front = f.rate;
    q.omega_middle = m.rate;
    q.front = contacts.phase(front_shown);
    q.middle = contacts.phase(middle_shown);
    q.rear = contacts.phase(rear_shown);
    q.force_front = contactForce(shown[kFront]);
    q.force_middle = contactForce(shown[kMiddle]);
    return q;
  };

  // Readings at the initial solve (the motors' data are filled by it).
  double P_prev = motorPower(), B_prev = bogiePower();
  double next_sample = 0.0;
  bool pin_seen = false;
  // Stop test: the driven wheels' mean rate at or below 0.05 rad/s (4 % of
  // the default 1.2 rad/s command) for 0.3 s on end (stalled, or rolling back).
  double slow_since = -1.0;
  auto drivenRate = [&]() {
    double sum = 0.0;
    int n = 0;
    for (std::size_t m = 0; m < motor_wheel.size(); ++m)
      if (model.motor_force[m]) sum += data.forceData<mbd::VelocityMotor::Data>(*model.motor_force[m]).rate, ++n;
    return sum / std::max(n, 1);
  };
  mbd::Terms scratch;
  scratch.resize(sys.layout());
  while (true) {
    DynamicClimbSample q = sample();
    // Peaks over every step.
    r.peak_front = std::max(r.peak_front, q.torque_front);
    r.peak_middle = std::max(r.peak_middle, q.torque_middle);
    r.min_front = std::min(r.min_front, q.torque_front);
    r.min_middle = std::min(r.min_middle, q.torque_middle);
    if (q.front == WheelPhase::Wall || q.front == WheelPhase::Corner) {
      r.peak_front_climb = std::max({r.peak_front_climb, q.torque_front, q.torque_middle});
      r.peak_front_climb_front = std::max(r.peak_front_climb_front, q.torque_front);
    }
    const double larger = std::max(q.torque_front, q.torque_middle);
    if (larger >= std::max(r.peak_front, r.peak_middle)) {
      r.peak_on_front = q.torque_front >= q.torque_middle;
      r.peak_front_phase = q.front;
    }
    if (!pin_seen && q.front == WheelPhase::Corner) {
      pin_seen = true;
      const int row = sys.constraintRow(contacts.active(front_shown));
      const Vec3 F = sim.lambda().segment<3>(row);
      r.pin_up_N = step.up.dot(F);
      r.pin_travel_N = step.travel.dot(F);
    }
    if (s.t >= next_sample - 1e-12) {
      r.samples.push_back(q);
      next_sample += o.sample_s;
    }
    // End tests.
    bool done = true;
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (o.goal == DynamicClimbOptions::Goal::FrontClimb && group[k] == kFront)
        done = done && contacts.phase(k) == WheelPhase::Top;
      else if (o.goal == DynamicClimbOptions::Goal::WholeClimb && group[k] == kRear)
        done = done && contacts.phase(k) == WheelPhase::Top &&
               step.travel.dot(contacts.centre(s, k)) >= step.edge + o.beyond;
    if (done) {
      r.completed = true;
      break;
    }
    if (drivenRate() > 0.05)
      slow_since = -1.0;
    else if (slow_since < 0.0)
      slow_since = s.t;
    if ((slow_since >= 0.0 && s.t - slow_since >= 0.3) || s.t >= o.max_time_s) break;

    const RigidStepContacts::Advance a = contacts.advance(sim, s);
    const double P = motorPower(), B = bogiePower();
    r.motor_work += 0.5 * (P + P_prev) * a.dt;
    r.bogie_work += 0.5 * (B + B_prev) * a.dt;
    P_prev = P;
    B_prev = B;
    if (a.switches > 0) {
      r.impacts += a.switches;
      r.impact_loss += a.kinetic_loss;
    } else {
      const mbd::Violation viol = mbd::constraintViolation(sys, data, s, scratch);
      r.max_position_violation = std::max(r.max_position_violation, viol.position);
      r.max_velocity_violation = std::max(r.max_velocity_violation, viol.velocity);
    }
  }
  r.duration = s.t;
  r.kinetic_end = kineticEnergy(sys, s);
  r.lift_energy = sys.potentialEnergy(s.t, s.q, data) - V0;
  r.energy_residual = r.motor_work + r.bogie_work - r.lift_energy - (r.kinetic_end - r.kinetic_start) - r.impact_loss;
  if (!std::isfinite(r.peak_front_climb)) r.peak_front_climb = r.peak_front_climb_front = std::nan("");
  return r;
}

double dynamicRequiredTorque(const desc::RoverDescription& rover, double height, MotorLaw law,
                             const DynamicClimbOptions& options, double lo, double hi, double tolerance, int* runs) {
  int n = 0;
  auto completes = [&](double T_lim) {
    law.T_lim = T_lim;
    ++n;
    // A probe below the needed torque stalls on the wall or at the corner,
    // where the constraint forces of a stalled wheel grow until the solver
    // can break down (a lead matrix that is no longer positive definite): a
    // climb that did not complete, not a failure of the search.
    try {
      return dynamicStepClimb(rover, height, law, options).completed;
    } catch (const ComputationError&) {
      return false;
    }
  };
  double result = std::nan("");
  if (completes(hi)) {
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      (completes(mid) ? hi : lo) = mid;
    }
    result = hi;
  }
  if (runs) *runs = n;
  return result;
}

}  // namespace rover::study::chapter4
