#include "rover/multibody/MultibodySystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rover::mbd {

namespace {
void requireUnitQuaternionOf(const Mat3& R) {
  if (!(R.transpose() * R).isIdentity(1e-9) || R.determinant() < 0.0)
    throw std::invalid_argument("MultibodySystem::addBody: R_WB is not a rotation matrix");
}
}  // namespace

int MultibodySystem::addBody(Body body, const Vec3& p_WG, const Mat3& R_WB, const Vec3& v_WG,
                             const Vec3& omega_W) {
  if (!(body.mass > 0.0)) throw std::invalid_argument("body '" + body.name + "': mass must be > 0");
  if (!body.inertia_B.isApprox(body.inertia_B.transpose(), 1e-12))
    throw std::invalid_argument("body '" + body.name + "': inertia must be symmetric");
  requireUnitQuaternionOf(R_WB);
  BodyKinematics k;
  k.p_WG = p_WG;
  const Vec4 e = eulerFromRotation(R_WB);
  k.q_WB = Quat(e(3), e(0), e(1), e(2));
  k.R_WB = k.q_WB.toRotationMatrix();
  k.v_WG = v_WG;
  k.omega_W = omega_W;
  bodies_.push_back(std::move(body));
  initial_.push_back(k);
  finalized_ = false;
  return static_cast<int>(bodies_.size()) - 1;
}

int MultibodySystem::addConstraint(std::unique_ptr<Constraint> constraint) {
  if (!constraint) throw std::invalid_argument("MultibodySystem::addConstraint: null");
  bool any_body = false;
  for (int b : constraint->bodies()) {
    requireBody(b, true);
    any_body = any_body || b >= 0;
  }
  if (!any_body)
    throw std::invalid_argument("constraint '" + constraint->name() + "' involves no body");
  if (constraint->size() <= 0)
    throw std::invalid_argument("constraint '" + constraint->name() + "' has no equation");
  constraints_.push_back(std::move(constraint));
  released_.push_back(0);
  finalized_ = false;
  return static_cast<int>(constraints_.size()) - 1;
}

int MultibodySystem::addForce(std::unique_ptr<ForceElement> force) {
  if (!force) throw std::invalid_argument("MultibodySystem::addForce: null");
  forces_.push_back(std::move(force));
  return static_cast<int>(forces_.size()) - 1;
}

void MultibodySystem::requireBody(int i, bool allow_ground) const {
  if (i == kGround && allow_ground) return;
  if (i < 0 || i >= numBodies())
    throw std::invalid_argument("body index " + std::to_string(i) + " out of range");
}

const BodyKinematics& MultibodySystem::initialPose(int i) const {
  requireBody(i, true);
  return i < 0 ? ground_ : initial_[static_cast<std::size_t>(i)];
}

JointAxes MultibodySystem::jointAxes(int body_i, int body_j, const Vec3& point_W,
                                     const Vec3& axis_W, const Vec3& reference_W) const {
  const BodyKinematics& ki = initialPose(body_i);
  const BodyKinematics& kj = initialPose(body_j);
  if (!(axis_W.norm() > 0.0)) throw std::invalid_argument("joint axis must be nonzero");
  const Vec3 u = axis_W.normalized();
  Vec3 f = reference_W - reference_W.dot(u) * u;
  f = f.norm() > 1e-9 ? Vec3(f.normalized()) : anyPerpendicular(u);
  JointAxes a;
  a.s_i_B = ki.R_WB.transpose() * (point_W - ki.p_WG);
  a.s_j_B = kj.R_WB.transpose() * (point_W - kj.p_WG);
  a.u_i_B = ki.R_WB.transpose() * u;
  a.u_j_B = kj.R_WB.transpose() * u;
  a.f_i_B = ki.R_WB.transpose() * f;
  a.f_j_B = kj.R_WB.transpose() * f;
  return a;
}

int MultibodySystem::addSpherical(std::string name, int body_i, int body_j, const Vec3& point_W) {
  const BodyKinematics& ki = initialPose(body_i);
  const BodyKinematics& kj = initialPose(body_j);
  return addConstraint(std::make_unique<SphericalJoint>(
      std::move(name), body_i, ki.R_WB.transpose() * (point_W - ki.p_WG), body_j,
      kj.R_WB.transpose() * (point_W - kj.p_WG)));
}

int MultibodySystem::addRevolute(std::string name, int body_i, int body_j, const Vec3& point_W,
                                 const Vec3& axis_W, const Vec3& reference_W) {
  return addConstraint(std::make_unique<RevoluteJoint>(
      std::move(name), body_i, body_j, jointAxes(body_i, body_j, point_W, axis_W, reference_W)));
}

int MultibodySystem::addPrismatic(std::string name, int body_i, int body_j, const Vec3& point_W,
                                  const Vec3& axis_W, const Vec3& reference_W) {
  return addConstraint(std::make_unique<PrismaticJoint>(
      std::move(name), body_i, body_j, jointAxes(body_i, body_j, point_W, axis_W, reference_W)));
}

int MultibodySystem::addRevoluteLock(std::string name, int revolute, MotionProfile profile) {
  if (revolute < 0 || revolute >= numConstraints())
    throw std::invalid_argument("addRevoluteLock: constraint index out of range");
  const auto* joint = dynamic_cast<const RevoluteJoint*>(constraints_[static_cast<std::size_t>(revolute)].get());
  if (!joint) throw std::invalid_argument("addRevoluteLock: constraint is not a RevoluteJoint");
  return addConstraint(std::make_unique<RevoluteLock>(std::move(name), *joint, std::move(profile)));
}

int MultibodySystem::addDifferential(std::string name, int body_a, int body_b1, int body_b2,
                                     const Vec3& axis_W) {
  const BodyKinematics& ka = initialPose(body_a);
  const BodyKinematics& k1 = initialPose(body_b1);
  const BodyKinematics& k2 = initialPose(body_b2);
  const Vec3 u = axis_W.normalized();
  const Vec3 f = anyPerpendicular(u);
  return addConstraint(std::make_unique<Differential>(
      std::move(name), body_a, body_b1, body_b2, ka.R_WB.transpose() * u, ka.R_WB.transpose() * f,
      k1.R_WB.transpose() * f, k2.R_WB.transpose() * f));
}

int MultibodySystem::addWheelContact(std::string name, int wheel, const Vec3& axis_W,
                                     double radius, const Vec3& plane_point_W,
                                     const Vec3& plane_normal_W, bool no_tilt) {
  const BodyKinematics& k = initialPose(wheel);
  return addConstraint(std::make_unique<WheelGroundContact>(
      std::move(name), wheel, k.R_WB.transpose() * axis_W.normalized(), radius, plane_point_W,
      plane_normal_W.normalized(), no_tilt));
}

int MultibodySystem::addPin(std::string name, int body, bool with_axis, const Vec3& axis_W) {
  const BodyKinematics& k = initialPose(body);
  const int c = addConstraint(std::make_unique<PinJoint>(std::move(name), body, with_axis,
                                                         k.R_WB.transpose() * axis_W.normalized()));
  released_[static_cast<std::size_t>(c)] = 1;
  return c;
}

void MultibodySystem::finalize() {
  layout_ = BlockLayout{};
  layout_.block_size = 6;
  layout_.num_blocks = numBodies();
  layout_.nq = 7 * numBodies();
  cslot_begin_.assign(1, 0);
  cslot_body_.clear();
  cslot_layout_.clear();
  int max_rows = 0;
  std::vector<int> blocks;
  std::vector<unsigned char> hol;
  for (const auto& c : constraints_) {
    blocks.clear();
    hol.clear();
    const int rows = c->size();
    max_rows = std::max(max_rows, rows);
    for (int r = 0; r < rows; ++r) hol.push_back(c->holonomic(r) ? 1 : 0);
    const int first_slot = static_cast<int>(layout_.slot_block.size());
    for (int b : c->bodies()) {
      cslot_body_.push_back(b);
      if (b >= 0) {
        cslot_layout_.push_back(first_slot + static_cast<int>(blocks.size()));
        blocks.push_back(b);
      } else {
        cslot_layout_.push_back(-1);
      }
    }
    cslot_begin_.push_back(static_cast<int>(cslot_body_.size()));
    layout_.addRowBlock(c->name(), rows, blocks, hol);
  }
  kin_ptr_.assign(cslot_body_.size(), nullptr);
  jac_ptr_.assign(cslot_body_.size(), nullptr);
  scratch_.assign(static_cast<std::size_t>(std::max(max_rows, 1)) * 6, 0.0);
  kin_ = initial_;
  kin_pe_ = initial_;
  zero_v_.setZero(6 * numBodies());
  finalized_ = true;
  ++topology_version_;
}

void MultibodySystem::requireFinalized() const {
  if (!finalized_)
    throw std::logic_error("MultibodySystem: call finalize() after adding bodies and constraints");
}

State MultibodySystem::initialState() const {
  State s;
  s.t = 0.0;
  s.q.resize(7 * numBodies());
  s.v.resize(6 * numBodies());
  for (int i = 0; i < numBodies(); ++i) {
    const BodyKinematics& k = initial_[static_cast<std::size_t>(i)];
    s.q.segment<3>(7 * i) = k.p_WG;
    s.q.segment<4>(7 * i + 3) = k.q_WB.coeffs();  // x y z w = e1 e2 e3 e0
    s.v.segment<3>(6 * i) = k.v_WG;
    s.v.segment<3>(6 * i + 3) = k.omega_W;
  }
  return s;
}

void MultibodySystem::release(int constraint) {
  if (!released_.at(static_cast<std::size_t>(constraint))) {
    released_[static_cast<std::size_t>(constraint)] = 1;
    ++topology_version_;
  }
}

void MultibodySystem::activate(int constraint) {
  if (released_.at(static_cast<std::size_t>(constraint))) {
    released_[static_cast<std::size_t>(constraint)] = 0;
    ++topology_version_;
  }
}

void MultibodySystem::activatePin(int pin, const State& s, const Vec3& p_W) {
  auto* joint = dynamic_cast<PinJoint*>(constraints_.at(static_cast<std::size_t>(pin)).get());
  if (!joint) throw std::invalid_argument("activatePin: constraint is not a PinJoint");
  const int b = joint->bodies()[0];
  std::vector<BodyKinematics> kin(kin_);
  fillKinematics(s.q, &s.v, kin);
  const BodyKinematics& k = kin[static_cast<std::size_t>(b)];
  joint->place(k.R_WB.transpose() * (p_W - k.p_WG), p_W, k.R_WB * joint->axisBody());
  released_[static_cast<std::size_t>(pin)] = 0;
  ++topology_version_;
}

int MultibodySystem::findBody(const std::string& name) const {
  for (int i = 0; i < numBodies(); ++i)
    if (bodies_[static_cast<std::size_t>(i)].name == name) return i;
  return -1;
}

int MultibodySystem::findConstraint(const std::string& name) const {
  for (int i = 0; i < numConstraints(); ++i)
    if (constraints_[static_cast<std::size_t>(i)]->name() == name) return i;
  return -1;
}

int MultibodySystem::findForce(const std::string& name) const {
  for (int i = 0; i < numForces(); ++i)
    if (forces_[static_cast<std::size_t>(i)]->name() == name) return i;
  return -1;
}

Mat3 MultibodySystem::inertiaWorld(int i) const {
  const BodyKinematics& k = kin_[static_cast<std::size_t>(i)];
  return k.R_WB * bodies_[static_cast<std::size_t>(i)].inertia_B * k.R_WB.transpose();
}

void MultibodySystem::fillKinematics(const Eigen::VectorXd& q, const Eigen::VectorXd* v,
                                     std::vector<BodyKinematics>& kin) const {
  const int nb = numBodies();
  for (int i = 0; i < nb; ++i) {
    BodyKinematics& k = kin[static_cast<std::size_t>(i)];
    k.p_WG = q.segment<3>(7 * i);
    k.q_WB.coeffs() = q.segment<4>(7 * i + 3);
    k.R_WB = k.q_WB.toRotationMatrix();  // Eq. (B.6)
    if (v) {
      k.v_WG = v->segment<3>(6 * i);
      k.omega_W = v->segment<3>(6 * i + 3);
    } else {
      k.v_WG.setZero();
      k.omega_W.setZero();
    }
  }
}

void MultibodySystem::computeKinematics(const State& s) {
  requireFinalized();
  fillKinematics(s.q, &s.v, kin_);
}

void MultibodySystem::evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               unsigned what, Terms& T) {
  requireFinalized();
  fillKinematics(q, &v, kin_);
  const int nb = numBodies();
  if (what & eval::kMass) {
    for (int i = 0; i < nb; ++i) {
      const BodyKinematics& k = kin_[static_cast<std::size_t>(i)];
      const Mat3 J = k.R_WB * bodies_[static_cast<std::size_t>(i)].inertia_B * k.R_WB.transpose();  // Eq. (B.9)
      Eigen::Map<Mat6> Mi(T.M.data() + 36 * i);
      Mi.setZero();
      Mi.topLeftCorner<3, 3>().diagonal().setConstant(bodies_[static_cast<std::size_t>(i)].mass);
      Mi.bottomRightCorner<3, 3>() = J;
      T.c.segment<3>(6 * i).setZero();
      T.c.segment<3>(6 * i + 3) = k.omega_W.cross(J * k.omega_W);  // Eq. (B.8)
    }
  }
  if (what & eval::kForces) {
    T.f.setZero();
    ForceInput in;
    in.t = t;
    in.bodies = bodies_;
    in.kinematics = kin_;
    in.q = &q;
    in.v = &v;
    WrenchSink sink(T.f, kin_);
    for (auto& fe : forces_) fe->apply(in, sink);
  }
  const int nc = numConstraints();
  for (int c = 0; c < nc; ++c) {
    const auto& rb = layout_.row_blocks[static_cast<std::size_t>(c)];
    const int begin = cslot_begin_[static_cast<std::size_t>(c)];
    const int n = cslot_begin_[static_cast<std::size_t>(c) + 1] - begin;
    if (released_[static_cast<std::size_t>(c)]) {
      T.active[static_cast<std::size_t>(c)] = 0;
      for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s)
        std::fill_n(T.A.data() + layout_.slot_offset[static_cast<std::size_t>(s)], rb.rows * 6, 0.0);
      for (int r = 0; r < rb.rows; ++r) T.phi[rb.row + r] = T.b[rb.row + r] = T.gamma[rb.row + r] = 0.0;
      continue;
    }
    T.active[static_cast<std::size_t>(c)] = 1;
    for (int k = 0; k < n; ++k) {
      const int b = cslot_body_[static_cast<std::size_t>(begin + k)];
      const int ls = cslot_layout_[static_cast<std::size_t>(begin + k)];
      kin_ptr_[static_cast<std::size_t>(begin + k)] = b >= 0 ? &kin_[static_cast<std::size_t>(b)] : &ground_;
      jac_ptr_[static_cast<std::size_t>(begin + k)] =
          ls >= 0 ? T.A.data() + layout_.slot_offset[static_cast<std::size_t>(ls)] : scratch_.data();
    }
    ConstraintInput in;
    in.t = t;
    in.slots = std::span<const BodyKinematics* const>(kin_ptr_.data() + begin, static_cast<std::size_t>(n));
    ConstraintOutput out;
    out.rows = rb.rows;
    out.jacobian_data = std::span<double* const>(jac_ptr_.data() + begin, static_cast<std::size_t>(n));
    out.phi = T.phi.data() + rb.row;
    out.b = T.b.data() + rb.row;
    out.gamma = T.gamma.data() + rb.row;
    constraints_[static_cast<std::size_t>(c)]->evaluate(in, out);
    for (int r = 0; r < rb.rows; ++r)
      if (!layout_.holonomic[static_cast<std::size_t>(rb.row + r)]) T.phi[rb.row + r] = 0.0;
  }
}

void MultibodySystem::integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& dx,
                                Eigen::VectorXd& q_out) const {
  const int nb = numBodies();
  for (int i = 0; i < nb; ++i) {
    q_out.segment<3>(7 * i) = q.segment<3>(7 * i) + dx.segment<3>(6 * i);
    q_out.segment<4>(7 * i + 3) = rotateEuler(q.segment<4>(7 * i + 3), dx.segment<3>(6 * i + 3));
  }
}

void MultibodySystem::difference(const Eigen::VectorXd& q_a, const Eigen::VectorXd& q_b,
                                 Eigen::VectorXd& dx) const {
  const int nb = numBodies();
  for (int i = 0; i < nb; ++i) {
    dx.segment<3>(6 * i) = q_b.segment<3>(7 * i) - q_a.segment<3>(7 * i);
    Quat a;
    a.coeffs() = q_a.segment<4>(7 * i + 3);
    Quat b;
    b.coeffs() = q_b.segment<4>(7 * i + 3);
    Quat d = b * a.conjugate();  // world-frame rotation taking a to b
    if (d.w() < 0.0) d.coeffs() = -d.coeffs();
    const double sn = d.vec().norm();
    const double angle = 2.0 * std::atan2(sn, d.w());
    dx.segment<3>(6 * i + 3) = sn > 1e-300 ? Vec3(d.vec() * (angle / sn)) : Vec3(2.0 * d.vec());
  }
}

double MultibodySystem::potentialEnergy(double t, const Eigen::VectorXd& q) {
  requireFinalized();
  fillKinematics(q, nullptr, kin_pe_);
  ForceInput in;
  in.t = t;
  in.bodies = bodies_;
  in.kinematics = kin_pe_;
  in.q = &q;
  in.v = &zero_v_;
  double V = 0.0;
  for (const auto& fe : forces_) V += fe->potentialEnergy(in);
  return V;
}

}  // namespace rover::mbd
