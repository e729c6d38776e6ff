#include "rover/studies/chapter4/ActuatorDesign.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "rover/core/Error.hpp"
#include "rover/core/Csv.hpp"
#include "rover/multibody/Constraints.hpp"
#include "rover/multibody/Forces.hpp"
#include "rover/multibody/Kinematics.hpp"
#include "rover/multibody/MultibodySystem.hpp"

namespace rover::study::chapter4 {

namespace {

mbd::Vec3 in3(const Vec2& v) { return {v.x(), v.y(), 0.0}; }

const description::Joint* pivotBetween(const description::RoverDescription& d, int body_1, int body_2) {
  for (const auto& j : d.joints)
    if (j.type == description::JointType::Revolute &&
        ((j.parent == body_1 && j.child == body_2) || (j.parent == body_2 && j.child == body_1)))
      return &j;
  return nullptr;
}

}  // namespace

ActuatorGeometry actuatorFromDescription(const description::RoverDescription& d, const std::string& name) {
  const auto it = std::find_if(d.actuators.begin(), d.actuators.end(), [&](const auto& a) { return a.name == name; });
  if (it == d.actuators.end()) throw InputError(d.file, 0, "actuators", "no actuator named '" + name + "'");
  const description::Actuator& a = *it;
  const description::Joint* j = pivotBetween(d, a.p1.body, a.p2.body);
  if (!j)
    throw InputError(d.file, a.line, "actuators." + name,
                     "its two bodies are not joined by a revolute joint (the bogie pivot A of Fig. 4.21a)");
  if (std::abs(std::abs(j->axis_W.z()) - 1.0) > 1e-9)
    throw InputError(d.file, a.line, "actuators." + name,
                     "the pivot '" + j->name + "' is not about the lateral axis z: not the planar sub-mechanism");
  // C is the end on the joint's child (the bogie), B the end on its parent (the body).
  const description::BodyPoint& on_child = a.p1.body == j->child ? a.p1 : a.p2;
  const description::BodyPoint& on_parent = a.p1.body == j->child ? a.p2 : a.p1;
  ActuatorGeometry g;
  g.C = (on_child.point_W - j->point_W).head<2>();
  g.B = (on_parent.point_W - j->point_W).head<2>();
  g.min_length = a.min_length;
  g.max_length = a.max_length;
  return g;
}

ActuatorGeometry withColumnOffset(const ActuatorGeometry& g, double d) {
  ActuatorGeometry out = g;
  out.B.x() = (g.C.x() < 0.0 ? -1.0 : 1.0) * d;
  return out;
}

double closedFormLength(const ActuatorGeometry& g, double theta) { return (rotate(g.C, theta) - g.B).norm(); }

double closedFormTransmission(const ActuatorGeometry& g, double theta) {
  // dL/dtheta = e . dC/dtheta with dC/dtheta = z x C: the z moment of e about A.
  const Vec2 c = rotate(g.C, theta);
  const Vec2 e = (c - g.B).normalized();
  return cross2(c, e);
}

std::pair<double, double> closedFormSingularAngles(const ActuatorGeometry& g) {
  // Collinear A, B, C: C(theta) along +AB (shortest) or -AB (longest).
  const double toward = std::atan2(g.B.y(), g.B.x()) - std::atan2(g.C.y(), g.C.x());
  auto wrap = [](double a) { return std::remainder(a, 2.0 * std::numbers::pi); };
  return {wrap(toward), wrap(toward + std::numbers::pi)};
}

MechanismPose solveMechanism(const ActuatorGeometry& g, double theta, double force, double max_step) {
  using namespace mbd;
  if (!(max_step > 0.0)) throw InputError("continuation step must be > 0");
  const Vec3 A = Vec3::Zero(), B = in3(g.B), C = in3(g.C), ez = Vec3::UnitZ();
  if ((C - B).norm() < 1e-9) throw ComputationError("actuator ends coincide at the design pose");
  MultibodySystem sys;
  Body small;
  small.mass = 1.0;  // inertial data play no part in the kinematic problems
  small.inertia_B = 0.01 * Mat3::Identity();
  small.name = "bogie";
  const BodyIndex bogie = sys.addBody(small, 0.5 * (A + C));
  small.name = "cylinder";
  const BodyIndex cylinder = sys.addBody(small, B + 0.25 * (C - B));
  small.name = "rod";
  const BodyIndex rod = sys.addBody(small, B + 0.75 * (C - B));
  const JointIndex pivot = sys.addRevolute("A", kGround, bogie, A, ez);
  sys.addRevolute("B", kGround, cylinder, B, ez);
  sys.addRevolute("C", bogie, rod, C, ez);
  const Vec3 axis = (C - B).normalized();
  const JointIndex slide = sys.addPrismatic("stroke", cylinder, rod, B, axis);
  // The degree of freedom specified by a holonomic lock (Eq. B.39): the
  // pseudo-time of the problem is the bogie angle, theta(t) = t.
  MotionProfile angle;
  angle.position = [](double t) { return t; };
  angle.rate = [](double) { return 1.0; };
  angle.acceleration = [](double) { return 0.0; };
  sys.addRevoluteLock("bogie angle", pivot, angle);
  auto act = LinearActuator::atWorldPoints(sys, "actuator", cylinder, B, rod, C);
  act->setCommand(force);
  sys.addForce(std::move(act));
  sys.finalize();

  State s = sys.initialState();
  const auto data = sys.makeMultibodyData();
  MechanismPose out;
  out.theta = theta;
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(theta) / max_step)));
  KinematicReport rep;
  for (int k = 1; k <= steps; ++k) {
    s.t = theta * k / steps;
    rep = solvePositionProblem(sys, *data, s, KinematicOptions{});
  }
  out.continuation_steps = steps;
  out.residual = rep.residual;
  out.equations = rep.equations;
  out.rank = rep.rank;
  out.unknowns = rep.unknowns;
  s.v.setZero();
  const KinematicReport vrep = solveVelocityProblem(sys, *data, s, KinematicOptions{});
  out.velocity_residual = vrep.residual;

  sys.computeKinematics(s, *data);
  const BodyKinematics& kc = data->kinematics(cylinder);
  const BodyKinematics& kr = data->kinematics(rod);
  const auto& prismatic = dynamic_cast<const PrismaticJoint&>(sys.constraint(slide));
  out.length = (C - B).norm() + prismatic.displacement(kc, kr);
  // With B on C the actuator has no line of action and the cylinder's angle
  // is undetermined (the loop's Jacobian loses rank): no trustworthy answer.
  if (!(out.length > 1e-6))
    throw ComputationError("actuator sub-mechanism: the actuator ends coincide at bogie angle " +
                           formatNumber(theta) + " rad (L = " + formatNumber(out.length) + " m)");
  const Vec3 e = kc.toWorld(axis);  // the cylinder frame is W at the design pose
  out.cylinder_angle = std::atan2(e.y(), e.x());
  // Slide rate of the rod in the cylinder along the cylinder's axis: the rod
  // point at C relative to the cylinder point at B (both pinned elsewhere).
  const Vec3 rodC = C - (B + 0.75 * (C - B)), cylB = B - (B + 0.25 * (C - B));
  out.transmission = e.dot(kr.pointVelocity(rodC) - kc.pointVelocity(cylB));

  Terms terms;
  terms.resize(sys.layout());
  sys.evaluate(s.t, s.q, s.v, eval::kForces, terms, *data);
  out.torque = terms.f.dot(s.v);  // theta_dot = 1 rad/s: power = torque
  // Moment about D = (0, B.y) (the column top over A) of the force the
  // actuator puts on the body at B, -F e: (B - D) x (-F e).
  const Vec3 Bw = kc.pointPosition(cylB), D(0.0, g.B.y(), 0.0);
  out.moment_about_D = (Bw - D).cross(-force * e).z();
  return out;
}

std::pair<double, double> strokeLimitedAngles(const ActuatorGeometry& g, double tolerance) {
  const auto [shortest, longest] = closedFormSingularAngles(g);
  auto length = [&](double th) { return solveMechanism(g, th, 0.0).length; };
  // L runs monotonically from its minimum at `shortest` through 0 to its maximum at `longest`.
  auto solve = [&](double end, double target) {
    double a = 0.0, b = end;  // L(a) and L(b) on either side of the target
    if ((length(a) - target) * (length(b) - target) > 0) return std::nan("");
    while (std::abs(b - a) > tolerance) {
      const double m = 0.5 * (a + b);
      ((length(m) - target) * (length(a) - target) > 0 ? a : b) = m;
    }
    return 0.5 * (a + b);
  };
  return {solve(shortest, g.min_length), solve(longest, g.max_length)};
}

ClimbGeometry climbFromDescription(const description::RoverDescription& d, double step_height, double approach) {
  auto wheel = [&](const std::string& name) {
    for (const auto& w : d.wheels)
      if (w.name == name) return Vec2(d.bodies[w.body].com_W.head<2>());
    throw InputError(d.file, 0, "wheels", "no wheel named '" + name + "' (the step climb uses the RCP's names)");
  };
  ClimbGeometry g;
  g.front = wheel("wheel_front_starboard");
  g.middle = wheel("wheel_middle_starboard");
  g.rear = wheel("wheel_rear_starboard");
  const int j = d.joint("bogie_joint_starboard");
  if (j < 0) throw InputError(d.file, 0, "joints", "no joint named 'bogie_joint_starboard'");
  g.pivot = d.joints[j].point_W.head<2>();
  for (const auto& w : d.wheels)
    if (w.name == "wheel_front_starboard") g.radius = w.radius;
  g.step_height = step_height;
  g.step_x = g.front.x() + g.radius + approach;
  return g;
}

PathLayout pathLayout(const ClimbGeometry& g) {
  const double r = g.radius, h = g.step_height;
  PathLayout p;
  if (h >= r) {
    p.x_ground_end = g.step_x - r;
    p.wall = h - r;
    p.alpha_start = std::numbers::pi;
  } else {
    const double dx = std::sqrt(r * r - (r - h) * (r - h));
    p.x_ground_end = g.step_x - dx;
    p.wall = 0.0;
    p.alpha_start = std::atan2(r - h, -dx);
  }
  p.top_start = p.wall + r * (p.alpha_start - 0.5 * std::numbers::pi);
  return p;
}

ProfileContact profileContact(const ClimbGeometry& g, const Vec2& c) {
  const PathLayout p = pathLayout(g);
  const double r = g.radius, h = g.step_height, xs = g.step_x;
  const Vec2 K(xs, h);
  if (c.x() >= xs) return {p.top_start + (c.x() - xs), c.y() - h - r};
  // Left of the wall: nearest of the ground, the wall (below the corner) and the corner.
  double best = c.y(), path = c.x() - p.x_ground_end;
  if (c.y() <= h && xs - c.x() < best) {
    best = xs - c.x();
    path = c.y() - r;
  }
  const double dk = (c - K).norm();
  if (c.y() > h && dk < best) {
    best = dk;
    path = p.wall + r * (p.alpha_start - std::atan2(c.y() - h, c.x() - xs));
  }
  return {path, best - r};
}

namespace {

// Pose from the unknowns u = (pivot x, pivot y, body pitch, bogie angle).
ClimbPose poseOf(const ClimbGeometry& g, const Eigen::Vector4d& u) {
  ClimbPose p;
  p.pivot = u.head<2>();
  p.body_pitch = u[2];
  p.bogie_angle = u[3];
  p.rear = p.pivot + rotate(g.rear - g.pivot, u[2]);
  p.front = p.pivot + rotate(g.front - g.pivot, u[2] + u[3]);
  p.middle = p.pivot + rotate(g.middle - g.pivot, u[2] + u[3]);
  return p;
}

double meanPath(const ClimbGeometry& g, const ClimbPose& p) {
  return (profileContact(g, p.front).path + profileContact(g, p.middle).path + profileContact(g, p.rear).path) / 3.0;
}

Eigen::Vector4d residual(const ClimbGeometry& g, const Eigen::Vector4d& u, double target) {
  const ClimbPose p = poseOf(g, u);
  return {profileContact(g, p.front).gap, profileContact(g, p.middle).gap, profileContact(g, p.rear).gap,
          meanPath(g, p) - target};
}

// Newton on the four residuals with a central-difference Jacobian (the
// profile distance is piecewise smooth: semismooth at the concave corner).
int newton(const ClimbGeometry& g, Eigen::Vector4d& u, double target) {
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector4d f = residual(g, u, target);
    if (f.cwiseAbs().maxCoeff() < 1e-12) return it;
    Eigen::Matrix4d J;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d up = u, um = u;
      const double e = 1e-7;
      up[k] += e;
      um[k] -= e;
      J.col(k) = (residual(g, up, target) - residual(g, um, target)) / (2 * e);
    }
    const Eigen::Vector4d du = J.fullPivLu().solve(-f);
    if (!du.allFinite()) break;
    u += du;
  }
  throw ComputationError("step climb: the pose at progress " + formatNumber(target) + " m did not converge");
}

// Marches from the design pose until `stop(pose)` or `progress` is reached.
ClimbPose march(const ClimbGeometry& g, double progress, double max_step,
                const std::function<bool(const ClimbPose&)>& stop) {
  if (!(max_step > 0.0)) throw InputError("climb step must be > 0");
  Eigen::Vector4d u(g.pivot.x(), g.pivot.y(), 0.0, 0.0);
  const double start = meanPath(g, poseOf(g, u));
  const int steps = std::max(1, static_cast<int>(std::ceil(progress / max_step)));
  ClimbPose p = poseOf(g, u);
  for (int k = 1; k <= steps; ++k) {
    const double s = progress * k / steps;
    const int it = newton(g, u, start + s);
    p = poseOf(g, u);
    p.progress = s;
    p.iterations = it;
    if (stop && stop(p)) break;
  }
  return p;
}

}  // namespace

double climbEndProgress(const ClimbGeometry& g, double beyond) {
  const PathLayout l = pathLayout(g);
  const double target = l.top_start + beyond;
  // Upper bound: every wheel travels at most the rear's whole path.
  const double bound = target - profileContact(g, g.rear).path + 0.5;
  const ClimbPose p =
      march(g, bound, 0.002, [&](const ClimbPose& q) { return profileContact(g, q.rear).path >= target; });
  if (profileContact(g, p.rear).path < target) throw ComputationError("step climb: the rear wheel never got on top");
  return p.progress;
}

ClimbPose climbAt(const ClimbGeometry& g, double progress, double max_step) {
  if (!(progress >= 0.0)) throw InputError("climb progress must be >= 0");
  return march(g, progress, max_step, nullptr);
}

std::vector<ClimbPose> climbPath(const ClimbGeometry& g, double progress, int steps) {
  if (!(progress > 0.0) || steps < 1) throw InputError("climb path: progress must be > 0 and steps >= 1");
  std::vector<ClimbPose> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  out.push_back(climbAt(g, 0.0));
  march(g, progress, progress / steps * (1.0 + 1e-9), [&](const ClimbPose& p) {
    out.push_back(p);
    return false;
  });
  return out;
}

}  // namespace rover::study::chapter4
