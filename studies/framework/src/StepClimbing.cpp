#include "rover/studies/chapter4/StepClimbing.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::study::chapter4 {

namespace {


// Is body b in the subtree of `root` (b itself included)? parent[b] = -1 at the tree's root.
bool inSubtree(const std::vector<int>& parent, int b, int root) {
  for (int k = b, guard = 0; k >= 0 && guard <= static_cast<int>(parent.size()); k = parent[k], ++guard)
    if (k == root) return true;
  return false;
}

}  // namespace

ClimbMasses climbMassesFromDescription(const description::RoverDescription& d) {
  std::vector<int> parent(d.bodies.size(), -1);
  for (const auto& j : d.joints)
    if (j.child >= 0 && j.parent >= 0) parent[static_cast<std::size_t>(j.child)] = j.parent;
  auto bogieOf = [&](const char* joint) {
    const int j = d.joint(joint);
    if (j < 0) throw InputError(d.file, 0, "joints", std::string("no joint named '") + joint + "' (the step climb uses the RCP's names)");
    return d.joints[static_cast<std::size_t>(j)].child;
  };
  const int starboard = bogieOf("bogie_joint_starboard"), port = bogieOf("bogie_joint_port");
  double m_main = 0.0, m_bogie = 0.0;
  Vec2 s_main = Vec2::Zero(), s_bogie = Vec2::Zero();
  auto add = [&](int body, double mass, const Vec2& at) {
    if (inSubtree(parent, body, starboard)) {
      m_bogie += mass;
      s_bogie += mass * at;
    } else if (!inSubtree(parent, body, port)) {  // the port bogie mirrors the starboard one
      m_main += mass;
      s_main += mass * at;
    }
  };
  for (std::size_t b = 0; b < d.bodies.size(); ++b)
    add(static_cast<int>(b), d.bodies[b].mass, d.bodies[b].com_W.head<2>());
  for (const auto& p : d.payloads)
    if (p.mass > 0.0) add(p.at.body, p.mass, p.at.point_W.head<2>());
  if (!(m_main > 0.0) || !(m_bogie > 0.0)) throw InputError(d.file, 0, "bodies", "the step climb needs mass on both parts");
  ClimbMasses m;
  m.main_kg = 0.5 * m_main;  // one side
  m.main_com = s_main / m_main;
  m.bogie_kg = m_bogie;
  m.bogie_com = s_bogie / m_bogie;
  m.gravity = d.scenario.gravity;
  return m;
}

double frontUpBogieTorque(const description::RoverDescription& d) {
  const int main = d.body("main_body"), bogie = d.body("bogie_starboard");
  double T = 0.0;
  for (const auto& t : d.internal_torques) {
    // +torque axis on body_2, the opposite on body_1 (RoverDescription.hpp).
    if (t.body_1 == main && t.body_2 == bogie) T += t.torque * t.axis_W.z();
    if (t.body_1 == bogie && t.body_2 == main) T -= t.torque * t.axis_W.z();
  }
  return T;
}

const char* toString(WheelPhase phase) {
  switch (phase) {
    case WheelPhase::Ground: return "ground";
    case WheelPhase::Wall: return "wall";
    case WheelPhase::Corner: return "corner";
    case WheelPhase::Top: return "top";
  }
  return "?";
}

WheelPhase wheelPhase(const ClimbGeometry& g, const Vec2& centre) {
  const double path = profileContact(g, centre).path;
  const PathLayout layout = pathLayout(g);
  const double wall = layout.wall, arc = layout.top_start - layout.wall;
  const double eps = 1e-12;
  if (path < eps) return WheelPhase::Ground;
  if (path < wall - eps) return WheelPhase::Wall;
  if (path < wall + arc - eps) return WheelPhase::Corner;
  return WheelPhase::Top;
}

ProfilePoint profilePoint(const ClimbGeometry& g, const Vec2& c) {
  const Vec2 K(g.step_x, g.step_height);
  switch (wheelPhase(g, c)) {
    case WheelPhase::Ground: return {Vec2(c.x(), 0.0), Vec2::UnitY()};
    case WheelPhase::Wall: return {Vec2(g.step_x, c.y()), Vec2(-1.0, 0.0)};
    case WheelPhase::Corner: return {K, (c - K).normalized()};
    case WheelPhase::Top: break;
  }
  return {Vec2(c.x(), g.step_height), Vec2::UnitY()};
}

Vec2 mainCom(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& p) {
  return p.pivot + rotate(m.main_com - g.pivot, p.body_pitch);
}

Vec2 bogieCom(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& p) {
  return p.pivot + rotate(m.bogie_com - g.pivot, p.body_pitch + p.bogie_angle);
}

double potentialEnergy(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& p) {
  return m.gravity * (m.main_kg * mainCom(g, m, p).y() + m.bogie_kg * bogieCom(g, m, p).y());
}

double MotorLaw::torque(double omega) const { return std::min(T_lim, k * (omega_ref - omega)); }

StepClimbResult quasiStaticStepClimb(const ClimbGeometry& g, const ClimbMasses& m, const MotorLaw& law, double T_g,
                                     double end_progress, double ds) {
  if (!(ds > 0.0) || !(end_progress > 0.0)) throw InputError("step climb: progress and its step must be > 0");
  const int n = std::max(1, static_cast<int>(std::ceil(end_progress / ds)));
  // Interval ends are the even poses, their middles the odd ones.
  const std::vector<ClimbPose> path = climbPath(g, end_progress, 2 * n);
  const double h = end_progress / n, r = g.radius;
  auto wheelPath = [&](const Vec2& c) { return profileContact(g, c).path; };

  StepClimbResult out;
  out.samples.reserve(static_cast<std::size_t>(n));
  out.required_torque = -std::numeric_limits<double>::infinity();
  out.min_speed = std::numeric_limits<double>::infinity();
  out.peak_front = out.peak_middle = -std::numeric_limits<double>::infinity();
  out.min_front = out.min_middle = std::numeric_limits<double>::infinity();
  out.stall_progress = std::nan("");
  out.required_front_climb = -std::numeric_limits<double>::infinity();
  out.peak_front_climb = std::nan("");
  out.lift_energy = potentialEnergy(g, m, path.back()) - potentialEnergy(g, m, path.front());
  std::vector<ClimbSample> all(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const ClimbPose &a = path[2 * k], &mid = path[2 * k + 1], &b = path[2 * k + 2];
    ClimbSample& c = all[static_cast<std::size_t>(k)];
    c.pose = mid;
    c.progress = mid.progress;
    const double dpsi_bogie = (b.body_pitch + b.bogie_angle) - (a.body_pitch + a.bogie_angle);
    const double dpsi_main = b.body_pitch - a.body_pitch;
    // Forward spin is about -z; the suspension turns about +z: relative
    // forward rotation = path / r + suspension rotation.
    c.rho_front = ((wheelPath(b.front) - wheelPath(a.front)) / r + dpsi_bogie) / h;
    c.rho_middle = ((wheelPath(b.middle) - wheelPath(a.middle)) / r + dpsi_bogie) / h;
    c.rho_rear = ((wheelPath(b.rear) - wheelPath(a.rear)) / r + dpsi_main) / h;
    c.rho_bogie = (b.bogie_angle - a.bogie_angle) / h;
    c.lift = (potentialEnergy(g, m, b) - potentialEnergy(g, m, a)) / h;
    c.front = wheelPhase(g, mid.front);
    c.middle = wheelPhase(g, mid.middle);
    c.rear = wheelPhase(g, mid.rear);
    c.phase_change = wheelPhase(g, a.front) != wheelPhase(g, b.front) ||
                     wheelPhase(g, a.middle) != wheelPhase(g, b.middle) || wheelPhase(g, a.rear) != wheelPhase(g, b.rear);
    const double load = c.lift - T_g * c.rho_bogie, rho = c.rho_front + c.rho_middle;
    c.stall_torque = rho > 0.0 ? load / rho : (load > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    if ((c.front == WheelPhase::Wall || c.front == WheelPhase::Corner) && c.stall_torque > out.required_front_climb)
      out.required_front_climb = c.stall_torque;
    if (c.stall_torque > out.required_torque) {
      out.required_torque = c.stall_torque;
      out.required_progress = c.progress;
      out.required_front_phase = c.front;
    }
  }

  double t = 0.0;
  out.completed = true;
  for (ClimbSample c : all) {
    const double load = c.lift - T_g * c.rho_bogie;
    // Power balance, nonincreasing in the speed v (each term T(rho v) rho is).
    auto excess = [&](double v) {
      return law.torque(c.rho_front * v) * c.rho_front + law.torque(c.rho_middle * v) * c.rho_middle - load;
    };
    double v = 0.0;
    if (excess(0.0) > 0.0) {
      double lo = 0.0, hi = law.omega_ref * r;
      for (int it = 0; excess(hi) > 0.0; ++it) {
        if (it > 60) throw ComputationError("step climb: no speed balances the motors at progress " +
                                            formatNumber(c.progress) + " m");
        lo = hi;
        hi *= 2.0;
      }
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (excess(mid) > 0.0 ? lo : hi) = mid;
      }
      v = 0.5 * (lo + hi);
    }
    c.speed = v;
    c.omega_front = c.rho_front * v;
    c.omega_middle = c.rho_middle * v;
    c.omega_rear = c.rho_rear * v;
    c.torque_front = law.torque(c.omega_front);
    c.torque_middle = law.torque(c.omega_middle);
    out.min_speed = std::min(out.min_speed, v);
    if (c.front == WheelPhase::Wall || c.front == WheelPhase::Corner) {
      const double peak = std::max(c.torque_front, c.torque_middle);
      if (std::isnan(out.peak_front_climb) || peak > out.peak_front_climb) out.peak_front_climb = peak;
    }
    if (c.torque_front > out.peak_front && c.torque_front >= out.peak_middle) {
      out.peak_progress = c.progress;
      out.peak_on_front = true;
      out.peak_front_phase = c.front;
    } else if (c.torque_middle > out.peak_middle && c.torque_middle > out.peak_front) {
      out.peak_progress = c.progress;
      out.peak_on_front = false;
      out.peak_front_phase = c.front;
    }
    out.peak_front = std::max(out.peak_front, c.torque_front);
    out.peak_middle = std::max(out.peak_middle, c.torque_middle);
    out.min_front = std::min(out.min_front, c.torque_front);
    out.min_middle = std::min(out.min_middle, c.torque_middle);
    if (v <= 0.0) {  // stalled: the motors cannot lift this pose
      c.t = t;
      out.samples.push_back(c);
      out.completed = false;
      out.stall_progress = c.progress;
      break;
    }
    c.t = t + 0.5 * h / v;
    t += h / v;
    out.motor_work += (c.torque_front * c.rho_front + c.torque_middle * c.rho_middle) * h;
    out.bogie_work += T_g * c.rho_bogie * h;
    out.samples.push_back(c);
  }
  out.duration = t;
  return out;
}

ClimbStatics climbStatics(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& pose, double T_front,
                          double T_middle, double T_g) {
  const ProfilePoint f = profilePoint(g, pose.front), md = profilePoint(g, pose.middle), rr = profilePoint(g, pose.rear);
  auto tangent = [](const Vec2& n) { return Vec2(n.y(), -n.x()); };  // direction of rolling along the profile
  const Vec2 tf = tangent(f.normal), tm = tangent(md.normal);
  const double Ff = T_front / g.radius, Fm = T_middle / g.radius;  // wheel moment balance about its centre
  const Vec2 pv = pose.pivot;
  const Vec2 Wb(0.0, -m.bogie_kg * m.gravity), Wm(0.0, -m.main_kg * m.gravity);
  const Vec2 cb = bogieCom(g, m, pose) - pv, cm = mainCom(g, m, pose) - pv;
  // Unknowns x = (N_front, N_middle, N_rear, P_x, P_y), P the main part's force on the bogie at the pivot.
  Eigen::Matrix<double, 6, 5> A = Eigen::Matrix<double, 6, 5>::Zero();
  Eigen::Matrix<double, 6, 1> rhs;
  // Bogie part (bogie, legs, front and middle wheels; motor torques internal).
  A(0, 0) = f.normal.x(), A(0, 1) = md.normal.x(), A(0, 3) = 1.0;
  A(1, 0) = f.normal.y(), A(1, 1) = md.normal.y(), A(1, 4) = 1.0;
  A(2, 0) = cross2(f.point - pv, f.normal), A(2, 1) = cross2(md.point - pv, md.normal);
  rhs(0) = -(Ff * tf.x() + Fm * tm.x()) - Wb.x();
  rhs(1) = -(Ff * tf.y() + Fm * tm.y()) - Wb.y();
  rhs(2) = -Ff * cross2(f.point - pv, tf) - Fm * cross2(md.point - pv, tm) - cross2(cb, Wb) - T_g;
  // Main part (main body, payloads, rear bogie, rear legs and wheels; half of them).
  A(3, 2) = rr.normal.x(), A(3, 3) = -1.0;
  A(4, 2) = rr.normal.y(), A(4, 4) = -1.0;
  A(5, 2) = cross2(rr.point - pv, rr.normal);
  rhs(3) = -Wm.x();
  rhs(4) = -Wm.y();
  rhs(5) = -cross2(cm, Wm) + T_g;
  const Eigen::Matrix<double, 5, 1> x = A.colPivHouseholderQr().solve(rhs);
  const Eigen::Matrix<double, 6, 1> res = A * x - rhs;
  ClimbStatics s;
  s.normal_front = x(0);
  s.normal_middle = x(1);
  s.normal_rear = x(2);
  s.pivot_force = Vec2(x(3), x(4));
  s.traction_front = Ff;
  s.traction_middle = Fm;
  s.residual_force = std::max({std::abs(res(0)), std::abs(res(1)), std::abs(res(3)), std::abs(res(4))});
  s.residual_moment = std::max(std::abs(res(2)), std::abs(res(5)));
  return s;
}

}  // namespace rover::study::chapter4
