#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/multibody/ForceJacobian.hpp"
#include "rover/multibody/Motors.hpp"
#include "rover/multibody/MultibodySystem.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"
#include "rover/terramechanics/NormalForceDispersion.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

namespace rover::quasistatic {

using namespace description;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Time at which "final" shape values are read (every shape is held after its
// last breakpoint).
constexpr double kLateTime = 1e12;
// Initial slip of the Newton start (velocity control) [-].
constexpr double kStartSlip = 0.2;

Mat3 rotation(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

// A twist at the world origin: angular velocity w, velocity v of the point at
// the origin (a point x moves at v + w x x).
struct Twist {
  Vec3 w = Vec3::Zero(), v = Vec3::Zero();
};

// A rigid placement of a description body: x_W = R x_design + o.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 o = Vec3::Zero();
  Vec3 apply(const Vec3& x) const { return R * x + o; }
};

// One part of a virtual motion: a twist applied to a set of bodies. A world
// piece has a fixed twist; an attached one rotates about a design axis
// through a design point of body `attach` and moves with it.
struct Piece {
  int attach = -1;
  Vec3 axis = Vec3::Zero(), point = Vec3::Zero();  // design frame (attached)
  Twist fixed;                                     // world pieces
  std::vector<char> moves;                         // per description body
};

struct Motion {
  std::string name;
  bool moment = false;  // a rotation (scaled by W r) or a translation (by W)
  std::vector<Piece> pieces;
};

// How a wheel's spin is set.
struct Spin {
  enum class Kind { Rate, Torque, VelocityMotor } kind = Kind::Rate;
  double rate = 0.0;    // Rate [rad/s]
  double torque = 0.0;  // Torque [N m]
  double omega_ref = 0.0;  // VelocityMotor: Eq. (4.4)'s reference rate (start value of omega)
  // A description velocity motor is the builder's mbd::VelocityMotor element
  // (RoverModel::motor_force): its torque (Eq. 4.4, THESIS_CH4 A10) is
  // already among the applied wrenches f_a, with its exact Jacobian in
  // mbd::ForceJacobian, so the spin balance adds no law of its own.
  std::optional<mbd::ForceIndex> element;
  // The torque the spin balance adds: a prescribed torque (constant in omega).
  double prescribedTorque() const { return kind == Kind::Torque ? torque : 0.0; }
};

// The unknowns (the Newton state).
struct State {
  Pose main;                  // main body placement
  std::vector<double> beta;   // passive coordinates [rad]
  double V = 0.0, v_y = 0.0;  // body velocity along d, l [m/s]
  std::vector<double> omega;  // per wheel [rad/s] about the joint axis
};

class Problem {
 public:
  Problem(const RoverDescription& d, const QuasiStaticScenario& s);
  QuasiStaticResult solve();

 private:
  const RoverDescription& d_;
  const QuasiStaticScenario& s_;
  RoverModel model_;
  std::unique_ptr<mbd::MultibodyData> data_;
  mbd::Terms terms_;
  mbd::ForceJacobian fjac_;
  double t_ = kLateTime;
  bool soft_ = true;
  Vec3 d_W_ = Vec3::UnitX(), l_W_ = Vec3::UnitZ(), y_W_ = Vec3::UnitY(), g_W_ = Vec3::Zero(), c_W_ = Vec3::Zero();
  double weight_ = 0.0, length_ = 1.0;
  std::size_t nb_ = 0, nw_ = 0;
  int root_ = 0;
  std::vector<int> parent_joint_;  // per body: the joint whose child it is
  std::vector<int> order_;         // bodies, parents first
  std::vector<Vec3> com_;          // design CoM of each body, payloads merged (the engine's)
  std::vector<double> mass_;
  std::vector<int> eng_;           // engine body slot of each description body
  // Passive joints: coordinate index and sign per joint (-1: rigid), rotation axis (design).
  std::vector<int> coord_of_joint_;
  std::vector<double> sign_of_joint_;
  std::vector<Vec3> axis_of_joint_;
  std::vector<std::string> coord_names_;
  std::vector<Motion> motions_;
  int m_x_ = 0, m_lat_ = 0, m_yaw_ = 0, m_spin0_ = 0;
  std::vector<Spin> spin_;
  bool V_free_ = true, lateral_ = false;
  // Unknown layout: [config motions 0..nc) | V | v_y | omega of the wheels with a law].
  int nc_ = 0;
  std::vector<int> spin_unknown_;  // per wheel: index of its omega unknown, or -1
  int n_unknowns_ = 0;
  std::vector<int> equations_;     // motion index per equation
  // Evaluation scratch.
  std::vector<Pose> pose_;
  std::vector<Vec3> G_;
  VectorXd q_, v_, F_;
  double drawbar_ = 0.0;  // net force along d before the prescribed-velocity constraint's [N]

  std::vector<char> subtree(int body) const;
  void place(const State& x);
  Twist twistOf(const Piece& p) const;
  Twist twistAt(int motion, int body) const;
  VectorXd column(int motion) const;
  double wheelRimSpeed(const State& x) const;  // mean omega r along d
  // Scaled residual, and (jac) its Jacobian.
  void evaluate(const State& x, VectorXd& R, MatrixXd* J);
  State step(const State& x, const VectorXd& dx, double alpha) const;
  State start();
  QuasiStaticResult rigidLoads();
  QuasiStaticResult report(const State& x, int iterations, double residual);
};

std::vector<char> Problem::subtree(int body) const {
  std::vector<char> in(nb_, 0);
  for (std::size_t b = 0; b < nb_; ++b)
    for (int cur = static_cast<int>(b); cur != kGround;) {
      if (cur == body) {
        in[b] = 1;
        break;
      }
      const int j = parent_joint_[static_cast<std::size_t>(cur)];
      cur = j < 0 ? kGround : d_.joints[static_cast<std::size_t>(j)].parent;
    }
  return in;
}

Problem::Problem(const RoverDescription& d, const QuasiStaticScenario& s) : d_(d), s_(s) {
  if (!std::isfinite(s.gravity) || s.gravity <= 0.0) throw InputError("quasi-static rover: gravity must be > 0");
  if (!std::isfinite(s.slope_deg) || std::abs(s.slope_deg) >= 60.0)
    throw InputError("quasi-static rover: |slope| must be below 60 deg");
  if (!std::isfinite(s.heading_deg) || std::abs(s.heading_deg) > 180.0)
    throw InputError("quasi-static rover: heading must be in [-180, 180] deg");
  if (!(s.tolerance > 0.0) || s.max_iterations < 1) throw InputError("quasi-static rover: bad solver options");
  soft_ = s.ground == ContactModel::Soil;
  lateral_ = soft_ && s.wheel_options.lateral != terra::LateralModel::None;
  if (std::isfinite(s.time_s)) t_ = s.time_s;
  nb_ = d.bodies.size();
  nw_ = d.wheels.size();
  if (nw_ == 0) throw InputError(d.file + ": the rover has no wheels");

  // ---- the engine model: forces only (gravity is added here, along the
  // slope-frame direction of the scenario; the builder's own is zero).
  BuildOptions bo;
  bo.ground = s.ground;
  bo.rigid_contact = BuildOptions::RigidContact::Frictionless;
  bo.gravity = 0.0;
  bo.wheel_options = s.wheel_options;
  if (soft_) bo.soil = s.soil;
  if (s.drive == QuasiStaticScenario::Drive::Description) {
    model_ = buildRoverModel(d, bo);
  } else {
    // Prescribed rates or torques replace the description's motors: a
    // velocity motor built as the engine's VelocityMotor element would add
    // its torque to the prescribed one, so it is built as a lock (whose
    // constraint force is never formed here).
    RoverDescription without = d;
    for (Motor& m : without.motors) m.kind = Motor::Kind::Lock;
    model_ = buildRoverModel(without, bo);
  }
  mbd::MultibodySystem& sys = *model_.system;

  // ---- tree
  parent_joint_.assign(nb_, -1);
  for (std::size_t j = 0; j < d.joints.size(); ++j) parent_joint_[static_cast<std::size_t>(d.joints[j].child)] = static_cast<int>(j);
  root_ = model_.main_body;
  if (parent_joint_[static_cast<std::size_t>(root_)] < 0 ||
      d.joints[static_cast<std::size_t>(parent_joint_[static_cast<std::size_t>(root_)])].type != JointType::Free)
    throw InputError(d.file + ": the quasi-static model needs a free root joint (the main body)");
  order_.push_back(root_);
  for (std::size_t i = 0; i < order_.size(); ++i)
    for (std::size_t j = 0; j < d.joints.size(); ++j)
      if (d.joints[j].parent == order_[i]) order_.push_back(d.joints[j].child);
  for (std::size_t b = 0; b < nb_; ++b) {
    const mbd::BodyIndex e = model_.body[b];
    eng_.push_back(e.value());
    com_.push_back(sys.initialKinematics()[e.slot()].p_WG);
    mass_.push_back(sys.body(e).mass);
    weight_ += mass_.back() * s.gravity;
  }
  length_ = 0.0;  // mean wheel radius: the moment scale
  for (std::size_t k = 0; k < nw_; ++k) {
    length_ += d.wheels[k].radius / static_cast<double>(nw_);
    if (model_.wheel_centre_B[k].norm() > 1e-12)
      throw InputError(d.file, d.wheels[k].line, "wheels." + d.wheels[k].name,
                       "a payload on a wheel moves its CoM off the axis: no steady spin");
  }

  // ---- which joints are rigid in the steady state, which are coordinates
  const double shape_t = t_;
  std::vector<char> rigid(d.joints.size(), 0), wheel_joint(d.joints.size(), 0);
  for (const Wheel& w : d.wheels) wheel_joint[static_cast<std::size_t>(w.joint)] = 1;
  for (const Lock& l : d.locks) {
    if (wheel_joint[static_cast<std::size_t>(l.joint)]) continue;
    if (l.rate * l.shape.value(shape_t) != 0.0)
      throw InputError(d.file, l.line, "locks." + l.name + ".rate",
                       "a lock turning at a non-zero rate has no steady geometry (quasi-static model)");
    rigid[static_cast<std::size_t>(l.joint)] = 1;
  }
  for (const Motor& m : d.motors) {
    if (wheel_joint[static_cast<std::size_t>(m.joint)]) continue;
    if (m.kind != Motor::Kind::Lock || m.omega * m.shape.value(shape_t) != 0.0)
      throw InputError(d.file, m.line, "motors." + m.name,
                       "a motor on a suspension joint has no steady geometry (quasi-static model)");
    rigid[static_cast<std::size_t>(m.joint)] = 1;
  }
  coord_of_joint_.assign(d.joints.size(), -1);
  sign_of_joint_.assign(d.joints.size(), 1.0);
  axis_of_joint_.assign(d.joints.size(), Vec3::UnitZ());
  std::vector<int> diff_of_joint(d.joints.size(), -1);
  for (std::size_t k = 0; k < d.differentials.size(); ++k) {
    diff_of_joint[static_cast<std::size_t>(d.differentials[k].left_joint)] = static_cast<int>(k);
    diff_of_joint[static_cast<std::size_t>(d.differentials[k].right_joint)] = static_cast<int>(k);
  }

  // ---- virtual motions: h, pitch, roll about the design CoM (world-fixed)
  const double a = s.slope_deg * kPi / 180.0, psi = s.heading_deg * kPi / 180.0;
  d_W_ = model_.travel_W;
  if (s.drive == QuasiStaticScenario::Drive::Torques) {
    // Travel towards where a positive net torque rolls the first driven wheel.
    for (std::size_t k = 0; k < nw_ && k < s.wheel_torques.size(); ++k)
      if (s.wheel_torques[k] != 0.0) {
        const Vec3 t = d.wheels[k].axis_W.cross(y_W_);
        const double sj = d.joints[static_cast<std::size_t>(d.wheels[k].joint)].axis_W.dot(d.wheels[k].axis_W);
        if (t.norm() > 1e-9) d_W_ = (s.wheel_torques[k] * sj > 0.0 ? 1.0 : -1.0) * t.normalized();
        break;
      }
  } else if (s.drive == QuasiStaticScenario::Drive::Rates) {
    for (std::size_t k = 0; k < nw_ && k < s.wheel_rates.size(); ++k)
      if (s.wheel_rates[k] != 0.0) {
        const Vec3 t = d.wheels[k].axis_W.cross(y_W_);
        const double sj = d.joints[static_cast<std::size_t>(d.wheels[k].joint)].axis_W.dot(d.wheels[k].axis_W);
        if (t.norm() > 1e-9) d_W_ = (s.wheel_rates[k] * sj > 0.0 ? 1.0 : -1.0) * t.normalized();
        break;
      }
  }
  l_W_ = d_W_.cross(y_W_);
  // Slope frame (as rover_sim): ground y = 0, gravity tilted; the uphill
  // direction is cos(psi) d + sin(psi) l.
  g_W_ = s.gravity * (-std::sin(a) * (std::cos(psi) * d_W_ + std::sin(psi) * l_W_) - std::cos(a) * y_W_);
  if (!soft_ && (a != 0.0))
    throw InputError("quasi-static rover: rigid ground is frictionless here: flat ground only");
  if (soft_ && !lateral_ && std::abs(std::sin(a) * std::sin(psi)) > 1e-12)
    throw InputError("quasi-static rover: a heading across the slope needs a lateral wheel model "
                     "(WheelModelOptions::lateral): nothing else balances the side component of gravity");
  {
    Vec3 c = Vec3::Zero();
    double m = 0.0;
    for (std::size_t b = 0; b < nb_; ++b) {
      c += mass_[b] * com_[b];
      m += mass_[b];
    }
    c_W_ = c / m;
  }
  const std::vector<char> all(nb_, 1);
  auto world = [&](const std::string& name, bool moment, const Vec3& w, const Vec3& v) {
    Piece p;
    p.fixed = Twist{w, v};
    p.moves = all;
    motions_.push_back(Motion{name, moment, {p}});
  };
  world("h_m", false, Vec3::Zero(), y_W_);
  world("pitch_rad", true, l_W_, c_W_.cross(l_W_));
  world("roll_rad", true, d_W_, c_W_.cross(d_W_));
  // passive revolute joints and differentials
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const Joint& jt = d.joints[j];
    if (rigid[j] || wheel_joint[j] || jt.type == JointType::Fixed || jt.type == JointType::Free) continue;
    if (jt.type != JointType::Revolute)
      throw InputError(d.file, jt.line, "joints." + jt.name + ".type",
                       "a passive " + std::string(toString(jt.type)) +
                           " joint is not handled by the quasi-static model (passive revolute joints only)");
    const int df = diff_of_joint[j];
    Piece p;
    p.attach = jt.parent;
    p.point = jt.point_W;
    p.moves = subtree(jt.child);
    if (df < 0) {
      coord_of_joint_[j] = static_cast<int>(motions_.size());
      axis_of_joint_[j] = jt.axis_W;
      p.axis = jt.axis_W;
      motions_.push_back(Motion{jt.name + "_rad", true, {p}});
      continue;
    }
    // A differential (beta_left + beta_right = 0): one coordinate, +beta on
    // the left side and -beta on the right, both about its axis.
    const Differential& D = d.differentials[static_cast<std::size_t>(df)];
    const bool left = static_cast<int>(j) == D.left_joint;
    std::string name = D.name + "_rad";
    int m = -1;
    for (std::size_t k = 0; k < motions_.size(); ++k)
      if (motions_[k].name == name) m = static_cast<int>(k);
    if (m < 0) {
      m = static_cast<int>(motions_.size());
      motions_.push_back(Motion{name, true, {}});
    }
    coord_of_joint_[j] = m;
    sign_of_joint_[j] = left ? 1.0 : -1.0;
    axis_of_joint_[j] = D.axis_W;
    p.axis = sign_of_joint_[j] * D.axis_W;
    motions_[static_cast<std::size_t>(m)].pieces.push_back(p);
  }
  nc_ = static_cast<int>(motions_.size());
  for (auto& name : motions_) coord_names_.push_back(name.name);
  m_x_ = static_cast<int>(motions_.size());
  world("x", false, Vec3::Zero(), d_W_);
  m_lat_ = static_cast<int>(motions_.size());
  world("lateral", false, Vec3::Zero(), l_W_);
  m_yaw_ = static_cast<int>(motions_.size());
  world("yaw", true, y_W_, c_W_.cross(y_W_));
  m_spin0_ = static_cast<int>(motions_.size());
  for (std::size_t k = 0; k < nw_; ++k) {
    const Joint& jt = d.joints[static_cast<std::size_t>(d.wheels[k].joint)];
    Piece p;
    p.attach = jt.parent;
    p.axis = jt.axis_W;
    p.point = jt.point_W;
    p.moves.assign(nb_, 0);
    p.moves[static_cast<std::size_t>(d.wheels[k].body)] = 1;
    motions_.push_back(Motion{d.wheels[k].name + ".spin", true, {p}});
  }

  // ---- wheel spins
  spin_.resize(nw_);
  for (std::size_t k = 0; k < nw_; ++k) {
    Spin& sp = spin_[k];
    switch (s.drive) {
      case QuasiStaticScenario::Drive::Rates:
        if (s.wheel_rates.size() != nw_)
          throw InputError("quasi-static rover: " + std::to_string(s.wheel_rates.size()) + " wheel rates for " +
                           std::to_string(nw_) + " wheels");
        sp.kind = Spin::Kind::Rate;
        sp.rate = s.wheel_rates[k];
        break;
      case QuasiStaticScenario::Drive::Torques:
        if (s.wheel_torques.size() != nw_)
          throw InputError("quasi-static rover: " + std::to_string(s.wheel_torques.size()) + " wheel torques for " +
                           std::to_string(nw_) + " wheels");
        sp.kind = Spin::Kind::Torque;
        sp.torque = s.wheel_torques[k];
        break;
      case QuasiStaticScenario::Drive::Description: {
        sp.kind = Spin::Kind::Torque;  // no motor: a free wheel (T = 0)
        for (std::size_t mi = 0; mi < d.motors.size(); ++mi) {
          const Motor& m = d.motors[mi];
          if (m.joint == d.wheels[k].joint) {
            if (m.kind == Motor::Kind::Lock) {
              sp.kind = Spin::Kind::Rate;
              sp.rate = m.omega * m.shape.value(shape_t);
            } else {
              sp.kind = Spin::Kind::VelocityMotor;
              sp.omega_ref = m.omega * m.shape.value(shape_t);
              sp.element = model_.motor_force[mi];
              if (!sp.element)
                throw std::logic_error("quasi-static rover: velocity motor '" + m.name + "' built without its element");
            }
          }
        }
        break;
      }
    }
    for (const Lock& l : d.locks)
      if (l.joint == d.wheels[k].joint) {
        sp.kind = Spin::Kind::Rate;
        sp.rate = l.rate * l.shape.value(shape_t);
      }
  }

  // Constant torques alone leave the speed undetermined: the steady wheel-soil
  // forces depend on the slips only, so the spin balances fix the slips and
  // the balance along d is then met only by exactly balanced torques (else the
  // rover accelerates for ever). A prescribed body velocity (its force is the
  // drawbar pull), a rate-controlled wheel or a velocity motor fixes it.
  if (!std::isfinite(s.body_velocity) &&
      std::all_of(spin_.begin(), spin_.end(), [](const Spin& sp) { return sp.kind == Spin::Kind::Torque; }))
    throw InputError("quasi-static rover: torque control needs a prescribed body velocity (or a rate-controlled "
                     "wheel): with constant torques the steady speed is undetermined");

  // ---- multipass ruts along d (the builder's rule), or none
  if (soft_) {
    auto& el = sys.editForce<wheelsoil::WheelSoilForce>(*model_.soil);
    if (s.multipass) {
      double width = std::numeric_limits<double>::infinity();
      for (const Wheel& w : d.wheels) width = std::min(width, w.width);
      el.assignRutsByPosition(sys.initialKinematics(), d_W_, width / 3.0);
    } else {
      for (int k = 0; k < el.numWheels(); ++k) el.followIn(k, -1);
    }
    sys.finalize();
  }
  data_ = sys.makeMultibodyData();
  terms_.resize(sys.layout());
  fjac_.prepare(sys);

  // ---- unknowns and equations
  V_free_ = !std::isfinite(s.body_velocity);
  n_unknowns_ = nc_ + (V_free_ ? 1 : 0) + (lateral_ ? 1 : 0);
  for (int m = 0; m < nc_; ++m) equations_.push_back(m);
  if (V_free_) equations_.push_back(m_x_);
  if (lateral_) equations_.push_back(m_lat_);
  spin_unknown_.assign(nw_, -1);
  for (std::size_t k = 0; k < nw_; ++k)
    if (spin_[k].kind != Spin::Kind::Rate) {
      spin_unknown_[k] = n_unknowns_++;
      equations_.push_back(m_spin0_ + static_cast<int>(k));
    }
  pose_.resize(nb_);
  G_.resize(nb_);
  q_.resize(sys.layout().nq);
  v_.resize(sys.layout().block_size * sys.layout().num_blocks);
  F_.resize(v_.size());
}

void Problem::place(const State& x) {
  pose_[static_cast<std::size_t>(root_)] = x.main;
  for (std::size_t i = 1; i < order_.size(); ++i) {
    const int b = order_[i];
    const int j = parent_joint_[static_cast<std::size_t>(b)];
    const Joint& jt = d_.joints[static_cast<std::size_t>(j)];
    const Pose& P = pose_[static_cast<std::size_t>(jt.parent)];
    Pose& C = pose_[static_cast<std::size_t>(b)];
    const int c = coord_of_joint_[static_cast<std::size_t>(j)];
    if (c < 0) {
      C = P;
      continue;
    }
    const double beta = sign_of_joint_[static_cast<std::size_t>(j)] * x.beta[static_cast<std::size_t>(c - 3)];
    const Mat3 Rj = rotation(axis_of_joint_[static_cast<std::size_t>(j)], beta);
    C.R = P.R * Rj;
    C.o = P.R * (jt.point_W - Rj * jt.point_W) + P.o;
  }
  for (std::size_t b = 0; b < nb_; ++b) G_[b] = pose_[b].apply(com_[b]);
  // Engine state: bodies parallel to W at the design pose, so R_WB = R.
  for (std::size_t b = 0; b < nb_; ++b) {
    const int e = eng_[b];
    const mbd::Quat qb(pose_[b].R);
    q_.segment<3>(7 * e) = G_[b];
    q_.segment<4>(7 * e + 3) << qb.x(), qb.y(), qb.z(), qb.w();
    v_.segment<3>(6 * e) = x.V * d_W_ + x.v_y * l_W_;
    v_.segment<3>(6 * e + 3).setZero();
  }
  for (std::size_t k = 0; k < nw_; ++k) {
    const Joint& jt = d_.joints[static_cast<std::size_t>(d_.wheels[k].joint)];
    const int e = eng_[static_cast<std::size_t>(d_.wheels[k].body)];
    v_.segment<3>(6 * e + 3) = x.omega[k] * (pose_[static_cast<std::size_t>(jt.parent)].R * jt.axis_W);
  }
}

Twist Problem::twistOf(const Piece& p) const {
  if (p.attach < 0) return p.fixed;
  const Pose& P = pose_[static_cast<std::size_t>(p.attach)];
  const Vec3 w = P.R * p.axis;
  return Twist{w, P.apply(p.point).cross(w)};
}

Twist Problem::twistAt(int m, int b) const {
  Twist t;
  for (const Piece& p : motions_[static_cast<std::size_t>(m)].pieces)
    if (p.moves[static_cast<std::size_t>(b)]) {
      const Twist x = twistOf(p);
      t.w += x.w;
      t.v += x.v;
    }
  return t;
}

// S_m: per engine body [v_G; omega] for a unit rate of motion m.
VectorXd Problem::column(int m) const {
  VectorXd S = VectorXd::Zero(F_.size());
  for (std::size_t b = 0; b < nb_; ++b) {
    const Twist t = twistAt(m, static_cast<int>(b));
    S.segment<3>(6 * eng_[b]) = t.v + t.w.cross(G_[b]);
    S.segment<3>(6 * eng_[b] + 3) = t.w;
  }
  return S;
}

double Problem::wheelRimSpeed(const State& x) const {
  // As rover_sim: spin u . omega_W signed by whether it rolls along d, times r.
  double s = 0.0;
  for (std::size_t k = 0; k < nw_; ++k) {
    const Wheel& w = d_.wheels[k];
    const Joint& jt = d_.joints[static_cast<std::size_t>(w.joint)];
    const double spin_u = x.omega[k] * jt.axis_W.dot(w.axis_W);
    const Vec3 t = w.axis_W.cross(y_W_);
    s += spin_u * (t.dot(d_W_) >= 0 ? 1.0 : -1.0) * w.radius / static_cast<double>(nw_);
  }
  return s;
}

void Problem::evaluate(const State& x, VectorXd& R, MatrixXd* J) {
  place(x);
  const mbd::MultibodySystem& sys = *model_.system;
  sys.evaluate(t_, q_, v_, mbd::eval::kForces | mbd::eval::kMass, terms_, *data_);
  // M vdot + c = f_a + A^T lambda with vdot = 0: the applied wrenches less
  // the gyroscopic terms, plus gravity m_b g at each CoM.
  F_ = terms_.f - terms_.c;
  for (std::size_t b = 0; b < nb_; ++b) F_.segment<3>(6 * eng_[b]) += mass_[b] * g_W_;
  // A prescribed body velocity is a constraint on the main body's CoM along d
  // (rover_sim's PrescribedVelocity): its force -Q_x d balances the net force
  // along d and enters every other balance through its point of application.
  const std::size_t main = static_cast<std::size_t>(eng_[static_cast<std::size_t>(root_)]);
  const VectorXd Sx = column(m_x_);
  drawbar_ = Sx.dot(F_);
  if (!V_free_) F_.segment<3>(6 * main) -= drawbar_ * d_W_;
  const int ne = static_cast<int>(equations_.size());
  R.resize(ne);
  std::vector<VectorXd> S(static_cast<std::size_t>(ne));
  VectorXd scale(ne);
  for (int i = 0; i < ne; ++i) {
    const int m = equations_[static_cast<std::size_t>(i)];
    S[static_cast<std::size_t>(i)] = column(m);
    double Q = S[static_cast<std::size_t>(i)].dot(F_);
    if (m >= m_spin0_) {
      const std::size_t k = static_cast<std::size_t>(m - m_spin0_);
      Q += spin_[k].prescribedTorque();
    }
    scale(i) = motions_[static_cast<std::size_t>(m)].moment ? 1.0 / (weight_ * length_) : 1.0 / weight_;
    R(i) = Q * scale(i);
  }
  if (!J) return;
  fjac_.evaluate(t_, q_, v_, *data_);
  const Eigen::Index n6 = F_.size();
  // Columns of the unknowns: configuration twists SX and velocity changes W.
  MatrixXd SX = MatrixXd::Zero(n6, n_unknowns_), W = MatrixXd::Zero(n6, n_unknowns_);
  std::vector<Twist> TJ(static_cast<std::size_t>(nc_) * nb_);  // twist of config unknown j at body b
  for (int j = 0; j < nc_; ++j)
    for (std::size_t b = 0; b < nb_; ++b) TJ[static_cast<std::size_t>(j) * nb_ + b] = twistAt(j, static_cast<int>(b));
  auto tj = [&](int j, std::size_t b) -> const Twist& { return TJ[static_cast<std::size_t>(j) * nb_ + b]; };
  for (int j = 0; j < n_unknowns_; ++j) {
    if (j < nc_) {
      for (std::size_t b = 0; b < nb_; ++b) {
        SX.block<3, 1>(6 * eng_[b], j) = tj(j, b).v + tj(j, b).w.cross(G_[b]);
        SX.block<3, 1>(6 * eng_[b] + 3, j) = tj(j, b).w;
      }
      // The spin axes turn with the bodies that carry them.
      for (std::size_t k = 0; k < nw_; ++k) {
        const auto b = static_cast<std::size_t>(d_.wheels[k].body);
        const Joint& jt = d_.joints[static_cast<std::size_t>(d_.wheels[k].joint)];
        const Vec3 a = pose_[static_cast<std::size_t>(jt.parent)].R * jt.axis_W;
        W.block<3, 1>(6 * eng_[b] + 3, j) = x.omega[k] * tj(j, b).w.cross(a);
      }
    } else if (V_free_ && j == nc_) {
      for (std::size_t b = 0; b < nb_; ++b) W.block<3, 1>(6 * eng_[b], j) = d_W_;
    } else if (lateral_ && j == nc_ + (V_free_ ? 1 : 0)) {
      for (std::size_t b = 0; b < nb_; ++b) W.block<3, 1>(6 * eng_[b], j) = l_W_;
    } else {
      for (std::size_t k = 0; k < nw_; ++k)
        if (spin_unknown_[k] == j) {
          const Joint& jt = d_.joints[static_cast<std::size_t>(d_.wheels[k].joint)];
          W.block<3, 1>(6 * eng_[static_cast<std::size_t>(d_.wheels[k].body)] + 3, j) =
              pose_[static_cast<std::size_t>(jt.parent)].R * jt.axis_W;
        }
    }
  }
  // The force Jacobian couples only the bodies of each element (wheels,
  // actuator and torque pairs): sparse products.
  const Eigen::SparseMatrix<double> Dx = fjac_.denseDx().sparseView(), Dv = fjac_.denseDv().sparseView();
  MatrixXd DF = Dx * SX;
  DF += Dv * W;
  if (!V_free_) DF.middleRows<3>(6 * static_cast<Eigen::Index>(main)) -= d_W_ * (Sx.transpose() * DF);  // d(drawbar)/du (S_x world-fixed)
  J->setZero(ne, n_unknowns_);
  for (int i = 0; i < ne; ++i) {
    const int m = equations_[static_cast<std::size_t>(i)];
    J->row(i) = S[static_cast<std::size_t>(i)].transpose() * DF;
    for (int j = 0; j < nc_; ++j) {
      // dS_m/du_j: the twists of m attached to bodies moved by j turn with
      // them (Lie bracket), and every CoM moves by j's twist.
      double dQ = 0.0;
      for (std::size_t b = 0; b < nb_; ++b) {
        Vec3 dlin = Vec3::Zero(), dang = Vec3::Zero();
        bool any = false;
        for (const Piece& p : motions_[static_cast<std::size_t>(m)].pieces) {
          if (!p.moves[b]) continue;
          any = true;
          const Twist tm = twistOf(p);
          const Vec3 dG = tj(j, b).v + tj(j, b).w.cross(G_[b]);
          Vec3 dw = Vec3::Zero(), dv = Vec3::Zero();
          if (p.attach >= 0) {
            const Twist& ta = tj(j, static_cast<std::size_t>(p.attach));
            dw = ta.w.cross(tm.w);
            dv = ta.v.cross(tm.w) + ta.w.cross(tm.v);
          }
          dlin += dv + dw.cross(G_[b]) + tm.w.cross(dG);
          dang += dw;
        }
        if (any) dQ += dlin.dot(F_.segment<3>(6 * eng_[b])) + dang.dot(F_.segment<3>(6 * eng_[b] + 3));
      }
      (*J)(i, j) += dQ;
    }
    J->row(i) *= scale(i);
  }
}

State Problem::step(const State& x, const VectorXd& dx, double alpha) const {
  State y = x;
  // Main body: the world-fixed screw h y + (pitch l + roll d) about c.
  const Vec3 w = alpha * (dx(1) * l_W_ + dx(2) * d_W_);
  const Mat3 E = w.norm() > 0.0 ? rotation(w, w.norm()) : Mat3::Identity();
  y.main.R = E * x.main.R;
  y.main.o = E * (x.main.o - c_W_) + c_W_ + alpha * dx(0) * y_W_;
  for (std::size_t i = 0; i < y.beta.size(); ++i) y.beta[i] += alpha * dx(static_cast<Eigen::Index>(3 + i));
  int j = nc_;
  if (V_free_) y.V += alpha * dx(j++);
  if (lateral_) y.v_y += alpha * dx(j++);
  for (std::size_t k = 0; k < nw_; ++k)
    if (spin_unknown_[k] >= 0) y.omega[k] += alpha * dx(spin_unknown_[k]);
  return y;
}

State Problem::start() {
  State x;
  x.beta.assign(static_cast<std::size_t>(nc_ - 3), 0.0);
  x.omega.assign(nw_, 0.0);
  for (std::size_t k = 0; k < nw_; ++k)
    if (spin_[k].kind == Spin::Kind::Rate) x.omega[k] = spin_[k].rate;
  // Speed: the driven wheels' rim speed at the start slip; wheels with a
  // torque law roll at that speed (or 1 rad/s with nothing prescribed).
  double rim = wheelRimSpeed(x);
  bool any_rate = false;
  for (const Spin& sp : spin_) any_rate = any_rate || (sp.kind == Spin::Kind::Rate && sp.rate != 0.0);
  for (const Spin& sp : spin_) if (sp.kind == Spin::Kind::VelocityMotor && sp.omega_ref != 0.0) any_rate = true;
  double V = std::isfinite(s_.body_velocity) ? s_.body_velocity : 0.0;
  if (!std::isfinite(s_.body_velocity)) {
    if (any_rate && std::abs(rim) > 0.0) V = (1.0 - kStartSlip) * rim;
    else if (!any_rate) V = 0.1;  // torque control: a start of 0.1 m/s
    if (rim == 0.0 && any_rate) {
      // Velocity motors: their reference rate.
      State tmp = x;
      for (std::size_t k = 0; k < nw_; ++k)
        if (spin_[k].kind == Spin::Kind::VelocityMotor) tmp.omega[k] = spin_[k].omega_ref;
      V = (1.0 - kStartSlip) * wheelRimSpeed(tmp);
    }
  }
  x.V = V;
  for (std::size_t k = 0; k < nw_; ++k) {
    if (spin_[k].kind == Spin::Kind::Rate) continue;
    const Wheel& w = d_.wheels[k];
    const Joint& jt = d_.joints[static_cast<std::size_t>(w.joint)];
    const Vec3 t = w.axis_W.cross(y_W_);
    const double sgn = (t.dot(d_W_) >= 0 ? 1.0 : -1.0) * jt.axis_W.dot(w.axis_W);
    x.omega[k] = sgn * V / ((1.0 - (spin_[k].kind == Spin::Kind::Torque && spin_[k].torque == 0.0 ? 0.0 : kStartSlip)) *
                            w.radius);
  }
  // Pose: lowered by the single-wheel sinkages under the rigid-ground static
  // loads (scaled by cos a on the slope), fitted by least squares in h,
  // pitch, roll.
  const double cos_a = -g_W_.dot(y_W_) / s_.gravity;
  std::vector<double> N(nw_, weight_ * cos_a / static_cast<double>(nw_));
  try {
    const WheelLoads L = staticWheelLoads(d_, s_.gravity * cos_a, t_);
    for (std::size_t k = 0; k < nw_; ++k) N[k] = L.normal_N[k];
  } catch (const Error&) {
    // Not statically determinate: equal shares.
  }
  MatrixXd A(nw_, 3);
  VectorXd b(nw_);
  for (std::size_t k = 0; k < nw_; ++k) {
    const Vec3 P = d_.contactPoint(static_cast<int>(k));
    const double load = std::max(N[k], 0.2 * weight_ / static_cast<double>(nw_));
    double z = 0.0;
    try {
      const terra::WongReeceWheel wheel(terra::Wheel{d_.wheels[k].radius, d_.wheels[k].width, 0.0}, s_.soil,
                                        s_.wheel_options);
      z = terra::solveQuasiStatic(wheel, load, kStartSlip).sinkage;
    } catch (const Error&) {
      z = 0.3 * d_.wheels[k].radius;  // the soil cannot carry the static share: start deep
    }
    A(static_cast<Eigen::Index>(k), 0) = 1.0;
    A(static_cast<Eigen::Index>(k), 1) = l_W_.cross(P - c_W_).dot(y_W_);
    A(static_cast<Eigen::Index>(k), 2) = d_W_.cross(P - c_W_).dot(y_W_);
    b(static_cast<Eigen::Index>(k)) = -z;
  }
  const VectorXd hpr = A.colPivHouseholderQr().solve(b);
  VectorXd dx = VectorXd::Zero(n_unknowns_);
  dx.head<3>() = hpr;
  State s0 = x;
  return step(s0, dx, 1.0);
}

QuasiStaticResult Problem::rigidLoads() {
  // Frictionless rigid ground at rest: the design pose, a vertical force N_k
  // at each contact (on the vertical through the wheel centre), equations the
  // virtual work of h, pitch, roll and every passive coordinate.
  for (const Spin& sp : spin_)
    if (sp.kind != Spin::Kind::Rate || sp.rate != 0.0 || (std::isfinite(s_.body_velocity) && s_.body_velocity != 0.0))
      throw InputError("quasi-static rover: rigid (frictionless) ground is for the rover at rest: zero wheel rates "
                       "and body velocity");
  State x;
  x.beta.assign(static_cast<std::size_t>(nc_ - 3), 0.0);
  x.omega.assign(nw_, 0.0);
  equations_.resize(static_cast<std::size_t>(nc_));
  for (int m = 0; m < nc_; ++m) equations_[static_cast<std::size_t>(m)] = m;
  VectorXd R;
  evaluate(x, R, nullptr);  // fills F_ (gravity, internal torques, actuators)
  const auto n = static_cast<Eigen::Index>(nw_);
  if (nc_ != n)
    throw ComputationError("quasi-static rover '" + d_.name + "' on rigid ground: not statically determinate (" +
                           std::to_string(n) + " wheel loads, " + std::to_string(nc_) + " equations)");
  MatrixXd A(n, n);
  VectorXd rhs(n);
  for (int m = 0; m < nc_; ++m) {
    const VectorXd S = column(m);
    rhs(m) = -S.dot(F_);
    for (Eigen::Index k = 0; k < n; ++k)
      A(m, k) = S.segment<3>(6 * eng_[static_cast<std::size_t>(d_.wheels[static_cast<std::size_t>(k)].body)]).dot(y_W_);
  }
  const Eigen::FullPivLU<MatrixXd> lu(A);
  if (lu.rank() < n)
    throw ComputationError("quasi-static rover '" + d_.name + "' on rigid ground: singular equilibrium equations");
  const VectorXd N = lu.solve(rhs);
  QuasiStaticResult out;
  out.weight_N = weight_;
  out.travel_W = d_W_;
  std::vector<double> normals;
  for (std::size_t k = 0; k < nw_; ++k) {
    QuasiStaticWheel w;
    w.name = d_.wheels[k].name;
    w.normal_N = N(static_cast<Eigen::Index>(k));
    normals.push_back(w.normal_N);
    out.wheels.push_back(w);
    out.unknowns.emplace_back(w.name + ".normal_N", w.normal_N);
  }
  // Residuals of the balance along d, l and about y (zero on flat ground).
  VectorXd F = F_;
  for (std::size_t k = 0; k < nw_; ++k)
    F.segment<3>(6 * eng_[static_cast<std::size_t>(d_.wheels[k].body)]) += N(static_cast<Eigen::Index>(k)) * y_W_;
  out.lateral_force_N = column(m_lat_).dot(F);
  out.yaw_moment_Nm = column(m_yaw_).dot(F);
  out.residual = (A * N - rhs).cwiseAbs().maxCoeff() / weight_;
  out.nfd_sample_N = terra::normalForceDispersion(normals, terra::DispersionForm::Sample);
  out.nfd_population_N = terra::normalForceDispersion(normals, terra::DispersionForm::Population);
  out.method = "rigid frictionless ground at rest: linear virtual-work balance at the design pose";
  return out;
}

QuasiStaticResult Problem::report(const State& x, int iterations, double residual) {
  VectorXd R;
  evaluate(x, R, nullptr);
  QuasiStaticResult out;
  out.weight_N = weight_;
  out.travel_W = d_W_;
  out.iterations = iterations;
  out.residual = residual;
  out.body_speed_m_s = x.V;
  out.lateral_speed_m_s = x.v_y;
  const double rim = wheelRimSpeed(x);
  out.rover_slip = std::abs(rim) > 1e-4 ? 1.0 - x.V / rim : 0.0;  // rover_sim's kStillSpeed
  if (!V_free_) out.drawbar_pull_N = drawbar_;
  if (!lateral_) out.lateral_force_N = column(m_lat_).dot(F_);
  out.yaw_moment_Nm = column(m_yaw_).dot(F_);
  const auto& soil = data_->forceData<wheelsoil::WheelSoilData>(*model_.soil);
  std::vector<double> normals;
  for (std::size_t k = 0; k < nw_; ++k) {
    const auto& rd = soil.reading(static_cast<int>(k));
    QuasiStaticWheel w;
    w.name = d_.wheels[k].name;
    w.normal_N = rd.forces.normal;
    w.traction_N = rd.forces.traction;
    w.resistance_N = rd.forces.resistance;
    w.resisting_torque_Nm = rd.forces.resisting_torque;
    w.drawbar_pull_N = rd.forces.drawbar_pull;
    w.lateral_N = rd.forces.lateral;
    w.slip = rd.forces.slip;
    w.sinkage_m = rd.state.z;
    w.pass = rd.pass;
    w.omega_rad_s = x.omega[k];
    // Spin balance of the wheel: T + a . n_G = 0.
    if (spin_[k].kind == Spin::Kind::Rate)
      w.motor_torque_Nm = -column(m_spin0_ + static_cast<int>(k)).dot(F_);
    else if (spin_[k].element)
      w.motor_torque_Nm = data_->forceData<mbd::VelocityMotor::Data>(*spin_[k].element).torque;  // the engine's law
    else
      w.motor_torque_Nm = spin_[k].prescribedTorque();
    normals.push_back(w.normal_N);
    out.wheels.push_back(w);
  }
  out.nfd_sample_N = terra::normalForceDispersion(normals, terra::DispersionForm::Sample);
  out.nfd_population_N = terra::normalForceDispersion(normals, terra::DispersionForm::Population);
  for (int m = 0; m < nc_; ++m) {
    double value = 0.0;
    if (m == 0) value = x.main.o.dot(y_W_) + (x.main.R * c_W_ - c_W_).dot(y_W_);  // height change of the design CoM
    else if (m == 1) value = std::asin(std::clamp(-(x.main.R * d_W_).dot(y_W_), -1.0, 1.0));
    else if (m == 2) value = std::asin(std::clamp((x.main.R * l_W_).dot(y_W_), -1.0, 1.0));
    else value = x.beta[static_cast<std::size_t>(m - 3)];
    out.unknowns.emplace_back(coord_names_[static_cast<std::size_t>(m)], value);
  }
  for (std::size_t b = 0; b < nb_; ++b) {  // placed by evaluate() above
    out.body_com_W.push_back(G_[b]);
    out.body_rotation.emplace_back(pose_[b].R);
  }
  if (V_free_) out.unknowns.emplace_back("V_m_s", x.V);
  if (lateral_) out.unknowns.emplace_back("v_y_m_s", x.v_y);
  for (std::size_t k = 0; k < nw_; ++k)
    if (spin_unknown_[k] >= 0) out.unknowns.emplace_back(d_.wheels[k].name + ".omega_rad_s", x.omega[k]);
  out.method = "Newton on the virtual work of the multibody model at a rigid translation (exact Jacobians, "
               "line search)";
  return out;
}

QuasiStaticResult Problem::solve() {
  if (!soft_) return rigidLoads();
  State x = start();
  VectorXd R, dx;
  MatrixXd J;
  evaluate(x, R, &J);
  double merit = 0.5 * R.squaredNorm();
  std::vector<double> history{R.cwiseAbs().maxCoeff()};
  int it = 0;
  bool converged = false;
  for (; it < s_.max_iterations; ++it) {
    if (!R.allFinite()) break;
    if (R.cwiseAbs().maxCoeff() <= s_.tolerance) {
      converged = true;
      break;
    }
    dx = J.colPivHouseholderQr().solve(-R);
    if (!dx.allFinite()) break;
    // Trust limits: 0.1 rad per angle, a third of a radius per metre (the
    // contact model is stiff and one-sided), half the rim speed for speeds.
    double limit = 1.0;
    const double r = length_;
    if (std::abs(dx(0)) > r / 3.0) limit = std::min(limit, r / 3.0 / std::abs(dx(0)));
    for (int j = 1; j < nc_; ++j)
      if (std::abs(dx(j)) > 0.1) limit = std::min(limit, 0.1 / std::abs(dx(j)));
    double alpha = limit;
    State y;
    VectorXd Ry;
    MatrixXd Jy;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
      y = step(x, dx, alpha);
      evaluate(y, Ry, nullptr);
      const double my = 0.5 * Ry.squaredNorm();
      if (Ry.allFinite() && my <= (1.0 - 1e-4 * alpha) * merit) {
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
    x = y;
    evaluate(x, R, &J);
    merit = 0.5 * R.squaredNorm();
    history.push_back(R.cwiseAbs().maxCoeff());
  }
  const double residual = R.allFinite() ? R.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
  if (!converged) {
    // Is there a steady state at all? The drawbar pull at (nearly) 100 %
    // slip tells whether the rover can climb this slope.
    if (V_free_ && s_.drive != QuasiStaticScenario::Drive::Torques) {
      QuasiStaticScenario stalled = s_;
      const double rim = wheelRimSpeed(x);
      stalled.body_velocity = 1e-3 * rim;
      if (rim > 0.0) {
        double dbp = std::numeric_limits<double>::quiet_NaN();
        try {
          dbp = Problem(d_, stalled).solve().drawbar_pull_N;
        } catch (const Error&) {
        }
        if (std::isfinite(dbp) && dbp < 0.0)
          throw NoSteadyStateError(NoSteadyState::SlidesBack,
                                   "quasi-static rover '" + d_.name + "': no steady state on a " +
                                 formatNumber(s_.slope_deg) + " deg slope: the rover cannot climb (drawbar pull at "
                                 "99.9 % slip " + formatNumber(dbp) + " N < 0, it slides back)");
      }
    }
    // Where Newton stalled tells why when nothing else did: a wheel out of
    // contact (its Jacobian columns vanish: the suspension has no equilibrium
    // with all wheels on the ground, the dynamic model's wheel lifts), or,
    // with every wheel loaded, a net force down the travel that no change of
    // speed or pose reduces (the traction saturated: the rover cannot climb).
    if (R.allFinite()) {
      evaluate(x, R, nullptr);
      const auto& soil = data_->forceData<wheelsoil::WheelSoilData>(*model_.soil);
      for (std::size_t k = 0; k < nw_; ++k) {
        const double N = soil.reading(static_cast<int>(k)).forces.normal;
        if (!(N > 1e-3 * weight_))
          throw NoSteadyStateError(NoSteadyState::LiftOff,
                                   "quasi-static rover '" + d_.name + "': no steady state on a " +
                                 formatNumber(s_.slope_deg) + " deg slope: wheel '" + d_.wheels[k].name +
                                 "' lifts off (Newton stalled with its normal force at " + formatNumber(N) + " N)");
      }
      Eigen::Index worst = 0;
      R.cwiseAbs().maxCoeff(&worst);
      if (V_free_ && equations_[static_cast<std::size_t>(worst)] == m_x_ && R(worst) < 0.0)
        throw NoSteadyStateError(NoSteadyState::SlidesBack,
                                 "quasi-static rover '" + d_.name + "': no steady state on a " +
                               formatNumber(s_.slope_deg) + " deg slope: the rover cannot climb (Newton stalled at " +
                               formatNumber(report(x, it, residual).rover_slip) + " slip with a net force of " +
                               formatNumber(R(worst) * weight_) + " N along the travel: the traction saturates)");
    }
    throw NoSteadyStateError(NoSteadyState::NoConvergence,
                             "quasi-static rover '" + d_.name + "': Newton did not converge in " + std::to_string(it) +
                           " iterations (scaled residual " + formatNumber(residual) + ")");
  }
  QuasiStaticResult out = report(x, it, residual);
  out.residual_history = history;
  for (const QuasiStaticWheel& w : out.wheels)
    if (!(w.normal_N > 1e-6 * weight_) || !(w.sinkage_m > 0.0))
      throw NoSteadyStateError(NoSteadyState::LiftOff, "quasi-static rover '" + d_.name + "': no steady state: wheel '" + w.name +
                             "' lifts off (normal force " + formatNumber(w.normal_N) + " N)");
  const double rim = wheelRimSpeed(x);
  if (V_free_ && rim > 1e-4 && !(x.V > 0.0))
    throw NoSteadyStateError(NoSteadyState::SlidesBack,
                             "quasi-static rover '" + d_.name + "': no steady state on a " + formatNumber(s_.slope_deg) +
                           " deg slope: the rover slides back (V = " + formatNumber(x.V) + " m/s with the wheels "
                           "driving forward)");
  return out;
}

}  // namespace

QuasiStaticResult solveQuasiStatic(const RoverDescription& desc, const QuasiStaticScenario& scenario) {
  Problem p(desc, scenario);
  return p.solve();
}

}  // namespace rover::quasistatic
