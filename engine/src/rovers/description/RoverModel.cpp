#include "rover/rovers/description/RoverModel.hpp"

#include <cmath>
#include <limits>

#include "rover/core/Error.hpp"
#include "rover/multibody/Motors.hpp"
#include "rover/multibody/RevoluteStop.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

namespace rover::description {

using mbd::BodyIndex;
using mbd::ConstraintIndex;
using mbd::MotionProfile;

TerrainSpec parseTerrain(const std::string& text) {
  TerrainSpec t;
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const std::string arg = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  auto number = [&](const char* what) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(arg, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != arg.size() || !std::isfinite(x))
      throw InputError("--terrain " + text + ": " + what + " must be a finite number");
    return x;
  };
  if (kind == "flat" && colon == std::string::npos) {
    t.kind = TerrainSpec::Kind::Flat;
  } else if (kind == "slope") {
    t.kind = TerrainSpec::Kind::Slope;
    t.slope_deg = number("the slope angle [deg]");
    if (!(std::abs(t.slope_deg) < 60.0)) throw InputError("--terrain " + text + ": |slope| must be below 60 deg");
  } else if (kind == "step") {
    t.kind = TerrainSpec::Kind::Step;
    t.step_height = number("the step height [m]");
    if (!(std::abs(t.step_height) <= 1.0)) throw InputError("--terrain " + text + ": |step height| must be at most 1 m");
  } else if (kind == "heightfield" && !arg.empty()) {
    t.kind = TerrainSpec::Kind::HeightField;
    t.height_field = arg;
  } else {
    throw InputError("--terrain " + text + ": expected flat, slope:DEG, step:H or heightfield:FILE");
  }
  return t;
}

ShapedTorquePair::ShapedTorquePair(std::string name, BodyIndex body_1, BodyIndex body_2, const mbd::Vec3& axis_B1,
                                   double torque, TimeShape shape)
    : ForceElement(std::move(name)), b1_(body_1), b2_(body_2), u_(axis_B1), T_(torque), shape_(std::move(shape)) {}

void ShapedTorquePair::apply(const mbd::ForceInput& in, mbd::ForceElementData*, mbd::WrenchSink& out) const {
  const mbd::Vec3 n = (T_ * shape_.value(in.t)) * in.body(b1_).toWorld(u_);
  out.addTorque(b2_, n);
  out.addTorque(b1_, -n);
}

WheelNormalContact::WheelNormalContact(std::string name, BodyIndex wheel, const mbd::Vec3& axis_B, double radius,
                                       const mbd::Vec3& plane_point_W, const mbd::Vec3& plane_normal_W)
    : Constraint(std::move(name), {wheel}), u_B_(axis_B.normalized()), r_(radius), p0_(plane_point_W),
      n_(plane_normal_W.normalized()) {}

void WheelNormalContact::evaluate(const mbd::ConstraintInput& in, mbd::ConstraintOutput& out) const {
  // Row 0 of WheelGroundContact (same geometry: the contact point moves with
  // the axis, not with the spin).
  const mbd::BodyKinematics& k = in.body(0);
  const mbd::Vec3& w = k.omega_W;
  const mbd::Vec3 u = k.R_WB * u_B_;
  const double nu = n_.dot(u);
  const mbd::Vec3 n_perp = n_ - nu * u;
  const double s = std::max(n_perp.norm(), 1e-12);
  const mbd::Vec3 d = -n_perp / s;
  const mbd::Vec3 rho = r_ * d;
  const mbd::Vec3 udot = w.cross(u);
  const mbd::Vec3 nperp_dot = -n_.dot(udot) * u - nu * udot;
  const mbd::Vec3 rhodot = -r_ * (nperp_dot - d * d.dot(nperp_dot)) / s;
  out.setRow(0, 0, n_, rho.cross(n_));
  out.phi[0] = n_.dot(k.p_WG + rho - p0_);
  out.b[0] = 0.0;
  out.gamma[0] = n_.dot(w.cross(rhodot));
}

double motorTorque(const RoverModel& m, const mbd::Simulator& sim, std::size_t motor) {
  if (const auto& c = m.motor.at(motor)) return sim.lambda()[m.system->constraintRow(*c)];
  const mbd::ForceIndex f = *m.motor_force.at(motor);
  return sim.multibodyData().forceData<mbd::VelocityMotor::Data>(f).torque;
}

int RoverModel::equations() const {
  int m = 0;
  for (int c = 0; c < system->numConstraints(); ++c) m += system->constraint(ConstraintIndex(c)).size();
  return m;
}

namespace {

[[noreturn]] void fail(const RoverDescription& d, int line, const std::string& field, const std::string& problem) {
  throw InputError(d.file, line, field, problem);
}

// rate * shape(t): holonomic (angle = rate t) when the shape is constant, so a
// locked joint cannot drift; velocity level for a shaped rate.
MotionProfile profileOf(double rate, const TimeShape& shape) {
  if (shape.kind == TimeShape::Kind::Constant) return MotionProfile::constantRate(rate);
  MotionProfile p;
  p.rate = [rate, shape](double t) { return rate * shape.value(t); };
  p.acceleration = [rate, shape](double t) { return rate * shape.rate(t); };
  return p;
}

// omega_ref * shape(t) as the engine's RateProfile (the same function of t).
mbd::RateProfile rateProfileOf(double omega, const TimeShape& shape) {
  switch (shape.kind) {
    case TimeShape::Kind::Constant:
      return mbd::RateProfile::constant(omega);
    case TimeShape::Kind::Ramp:
      return mbd::RateProfile::ramp(0.0, omega, shape.t0, shape.t1);
    case TimeShape::Kind::Steps: {
      std::vector<std::pair<double, double>> sw;
      for (std::size_t k = 0; k < shape.times.size(); ++k) sw.emplace_back(shape.times[k], omega * shape.levels[k]);
      return mbd::RateProfile::steps(0.0, std::move(sw));
    }
    case TimeShape::Kind::PiecewiseLinear: {
      std::vector<std::pair<double, double>> pts;
      for (std::size_t k = 0; k < shape.times.size(); ++k) pts.emplace_back(shape.times[k], omega * shape.levels[k]);
      if (pts.empty()) return mbd::RateProfile::constant(0.0);
      return mbd::RateProfile::piecewiseLinear(std::move(pts));
    }
  }
  return mbd::RateProfile::constant(omega);
}

mbd::Mat3 parallelAxis(double m, const mbd::Vec3& d) {
  return m * (d.squaredNorm() * mbd::Mat3::Identity() - d * d.transpose());
}

bool isSteeringJoint(const Joint& j) {
  // Steering joints turn about the vertical (L938); the at-rest scenario
  // holds them at zero rate with the wheel motors.
  return j.type == JointType::Revolute && std::abs(std::abs(j.axis_W.y()) - 1.0) < 1e-9;
}

}  // namespace

RoverModel buildRoverModel(const RoverDescription& d, const BuildOptions& o) {
  RoverModel out;
  out.options = o;
  out.system = std::make_unique<mbd::MultibodySystem>();
  mbd::MultibodySystem& sys = *out.system;
  out.ground = o.ground;

  // ---- direction of travel (from the first driven wheel motor)
  for (const Motor& m : d.motors) {
    if (m.omega == 0.0) continue;
    for (const Wheel& w : d.wheels)
      if (w.joint == m.joint) {
        const mbd::Vec3 t = w.axis_W.cross(mbd::Vec3::UnitY());
        if (t.norm() > 1e-9) out.travel_W = (m.omega > 0.0 ? 1.0 : -1.0) * t.normalized();
      }
    if (out.travel_W != mbd::Vec3::UnitX()) break;
  }
  const mbd::Vec3 up = mbd::Vec3::UnitY();
  const double slope =
      o.terrain.kind == TerrainSpec::Kind::Slope ? o.terrain.slope_deg * 3.14159265358979323846 / 180.0 : 0.0;
  out.gravity_W = o.gravity * (-std::sin(slope) * out.travel_W - std::cos(slope) * up);

  // ---- bodies, with payloads merged (parallel-axis theorem)
  std::vector<double> mass(d.bodies.size());
  std::vector<mbd::Vec3> com(d.bodies.size());
  std::vector<mbd::Mat3> inertia(d.bodies.size());
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    mass[b] = d.bodies[b].mass;
    com[b] = d.bodies[b].com_W;
    inertia[b] = d.bodies[b].inertia_W;
  }
  for (const Payload& p : d.payloads) {
    if (p.mass <= 0.0) continue;
    const auto b = static_cast<std::size_t>(p.at.body);
    const double m = mass[b] + p.mass;
    const mbd::Vec3 c = (mass[b] * com[b] + p.mass * p.at.point_W) / m;
    inertia[b] = inertia[b] + parallelAxis(mass[b], com[b] - c) + p.inertia_W + parallelAxis(p.mass, p.at.point_W - c);
    mass[b] = m;
    com[b] = c;
  }
  for (std::size_t b = 0; b < d.bodies.size(); ++b)
    out.body.push_back(sys.addBody(mbd::Body{d.bodies[b].name, mass[b], inertia[b]}, com[b]));
  auto bodyOf = [&](int b) { return b == kGround ? BodyIndex::ground() : out.body[static_cast<std::size_t>(b)]; };

  // ---- joints
  std::vector<int> zero_lock_joints;  // fixed joints: revolute + zero-rate lock
  for (std::size_t k = 0; k < d.joints.size(); ++k) {
    const Joint& j = d.joints[k];
    const BodyIndex child = bodyOf(j.child), parent = bodyOf(j.parent);
    switch (j.type) {
      case JointType::Free:
        out.joint.emplace_back();
        break;
      case JointType::Revolute:
        out.joint.emplace_back(sys.addRevolute(j.name, child, parent, j.point_W, -j.axis_W));
        break;
      case JointType::Fixed: {
        const mbd::Vec3 axis = mbd::Vec3::UnitZ();
        out.joint.emplace_back(sys.addRevolute(j.name, child, parent, j.point_W, axis));
        zero_lock_joints.push_back(static_cast<int>(k));
        break;
      }
      case JointType::Prismatic:
        out.joint.emplace_back(sys.addPrismatic(j.name, child, parent, j.point_W, -j.axis_W));
        break;
      case JointType::Spherical:
        out.joint.emplace_back(sys.addSpherical(j.name, child, parent, j.point_W));
        break;
      case JointType::Planar:
        fail(d, j.line, "type", "planar joints are not yet supported by the engine builder (joint '" + j.name + "')");
    }
  }
  for (int k : zero_lock_joints)
    sys.addRevoluteLock(d.joints[static_cast<std::size_t>(k)].name + " weld", *out.joint[static_cast<std::size_t>(k)],
                        MotionProfile::constantRate(0.0));

  // ---- locks and motors
  auto lockOn = [&](int joint, const std::string& name, double rate, const TimeShape& shape, int line,
                    const char* field) {
    const Joint& j = d.joints[static_cast<std::size_t>(joint)];
    if (j.type != JointType::Revolute)
      fail(d, line, field, "a lock on a " + std::string(toString(j.type)) + " joint ('" + j.name +
                               "') is not yet supported by the engine builder");
    return sys.addRevoluteLock(name, *out.joint[static_cast<std::size_t>(joint)], profileOf(rate, shape));
  };
  for (const Lock& l : d.locks) {
    const bool hold = o.at_rest && isSteeringJoint(d.joints[static_cast<std::size_t>(l.joint)]);
    out.lock.push_back(lockOn(l.joint, l.name, hold ? 0.0 : l.rate, l.shape, l.line, "joint"));
  }
  for (const Motor& m : d.motors) {
    if (m.kind == Motor::Kind::Lock) {
      out.motor.emplace_back(lockOn(m.joint, m.name, o.at_rest ? 0.0 : m.omega, m.shape, m.line, "joint"));
      out.motor_force.emplace_back();
    } else {
      // Eq. (4.4) as the format reads it: an upper bound only (THESIS_CH4 A10).
      // The joint is built with the child as body i and the axis reversed,
      // so VelocityMotor's rate is the child's about the file's axis and its
      // +T u on body j (the parent) is +T about that axis on the child.
      const mbd::RateProfile ref = o.at_rest ? mbd::RateProfile::constant(0.0) : rateProfileOf(m.omega, m.shape);
      out.motor.emplace_back();
      out.motor_force.emplace_back(mbd::addVelocityMotor(sys, m.name, *out.joint[static_cast<std::size_t>(m.joint)],
                                                         m.k, m.T_lim, ref,
                                                         -std::numeric_limits<double>::infinity()));
    }
  }

  // ---- differentials
  for (const Differential& df : d.differentials)
    sys.addDifferential(df.name, bodyOf(df.body), bodyOf(df.left), bodyOf(df.right), df.axis_W);

  // ---- wheels
  for (const Wheel& w : d.wheels) {
    out.wheel_axis_B.push_back(w.axis_W);
    out.wheel_centre_B.push_back(d.bodies[static_cast<std::size_t>(w.body)].com_W - com[static_cast<std::size_t>(w.body)]);
  }
  if (o.ground == ContactModel::Rigid) {
    if (o.terrain.kind == TerrainSpec::Kind::Step || o.terrain.kind == TerrainSpec::Kind::HeightField)
      throw InputError("--ground rigid: supports --terrain flat and slope only (the rigid contact is a plane)");
    for (std::size_t k = 0; k < d.wheels.size(); ++k) {
      const Wheel& w = d.wheels[k];
      if ((out.wheel_centre_B[k]).norm() > 1e-12)
        fail(d, w.line, "name", "a rigid contact needs the wheel's CoM at its centre (a payload on wheel '" + w.name +
                                    "' moved it)");
      if (o.rigid_contact == BuildOptions::RigidContact::NoSlip)
        out.contact.push_back(sys.addWheelContact(w.name + " contact", bodyOf(w.body), w.axis_W, w.radius,
                                                  mbd::Vec3::Zero(), up, true));
      else
        out.contact.push_back(sys.addConstraint(std::make_unique<WheelNormalContact>(
            w.name + " contact", bodyOf(w.body), w.axis_W, w.radius, mbd::Vec3::Zero(), up)));
    }
  } else if (!d.wheels.empty()) {
    const mbd::Mat3 R = terrain::yUpWorld();
    std::shared_ptr<const terrain::Terrain> ground;
    switch (o.terrain.kind) {
      case TerrainSpec::Kind::Flat:
      case TerrainSpec::Kind::Slope:
        ground = std::make_shared<terrain::FlatTerrain>(0.0, R);
        break;
      case TerrainSpec::Kind::Step: {
        double front = -std::numeric_limits<double>::infinity();
        for (const Wheel& w : d.wheels)
          front = std::max(front, out.travel_W.dot(d.bodies[static_cast<std::size_t>(w.body)].com_W));
        const mbd::Vec3 edge_W = (front + o.terrain.step_distance) * out.travel_W;
        const mbd::Vec3 e_T = R.transpose() * edge_W, d_T = R.transpose() * out.travel_W;
        ground = std::make_shared<terrain::StepTerrain>(o.terrain.step_height, e_T.head<2>(), d_T.head<2>(), R);
        break;
      }
      case TerrainSpec::Kind::HeightField:
        ground = terrain::loadHeightField(o.terrain.height_field, R);
        break;
    }
    out.terrain = ground;
    auto element = std::make_unique<wheelsoil::WheelSoilForce>("wheel_soil", ground, o.wheel_options);
    for (std::size_t k = 0; k < d.wheels.size(); ++k) {
      const Wheel& w = d.wheels[k];
      wheelsoil::WheelSpec s;
      s.name = w.name;
      s.body = bodyOf(w.body);
      s.axis_B = w.axis_W;
      s.center_B = out.wheel_centre_B[k];
      s.wheel = terra::Wheel{w.radius, w.width, 0.0};
      s.soil = o.soil;
      element->addWheel(s);
    }
    // Ruts: wheels within a third of the narrowest wheel width of each other
    // across the direction of travel share one (multipass, Section 4.12).
    double width = std::numeric_limits<double>::infinity();
    for (const Wheel& w : d.wheels) width = std::min(width, w.width);
    element->assignRutsByPosition(sys.initialKinematics(), out.travel_W, width / 3.0);
    out.soil = sys.addForce(std::move(element));
  }

  // ---- prescribed body velocity
  for (const Joint& j : d.joints)
    if (j.type == JointType::Free && j.parent == kGround) {
      out.main_body = j.child;
      break;
    }
  if (std::isfinite(o.body_velocity))
    out.drive = sys.addConstraint(std::make_unique<mbd::PrescribedVelocity>(
        "body velocity", bodyOf(out.main_body), out.travel_W, MotionProfile::velocityOnly(o.body_velocity)));

  // ---- applied forces
  sys.addForce(std::make_unique<mbd::Gravity>(out.gravity_W));
  for (const InternalTorque& t : d.internal_torques)
    sys.addForce(std::make_unique<ShapedTorquePair>(t.name, bodyOf(t.body_1), bodyOf(t.body_2), t.axis_W, t.torque,
                                                    t.shape));
  for (const Actuator& a : d.actuators) {
    const BodyIndex b1 = bodyOf(a.p1.body), b2 = bodyOf(a.p2.body);
    auto act = std::make_unique<mbd::LinearActuator>(a.name, b1, a.p1.point_W - com[static_cast<std::size_t>(a.p1.body)],
                                                     b2, a.p2.point_W - com[static_cast<std::size_t>(a.p2.body)]);
    const double F = a.force, Fmax = a.force_max;
    const TimeShape shape = a.shape;
    act->setLaw([F, Fmax, shape](double t, double, double) {
      const double f = F * shape.value(t);
      return Fmax > 0.0 ? std::clamp(f, -Fmax, Fmax) : f;
    });
    sys.addForce(std::move(act));
  }
  // Joint limits. The joint was built with the child as body i and the axis
  // reversed, so RevoluteStop's angle is the child's relative to the parent
  // about the file's axis, zero at the design pose: the file's limits apply
  // as written.
  for (std::size_t k = 0; k < d.joints.size(); ++k) {
    const Joint& j = d.joints[k];
    if (!j.stop) {
      out.joint_stop.emplace_back();
      continue;
    }
    out.joint_stop.emplace_back(mbd::addRevoluteStop(sys, j.name + " stop", *out.joint[k], j.stop->lower,
                                                     j.stop->upper, j.stop->stiffness, j.stop->damping));
  }
  sys.finalize();
  return out;
}

}  // namespace rover::description
