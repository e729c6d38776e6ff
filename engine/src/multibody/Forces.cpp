#include "rover/multibody/Forces.hpp"

#include <stdexcept>

namespace rover::mbd {

namespace {
Vec3 inWorld(const ForceInput& in, int body, const Vec3& x, Frame frame) {
  if (frame == Frame::World || body < 0) return x;
  return in.body(body).R_WB * x;
}
}  // namespace

PointForce::PointForce(std::string name, int body, const Vec3& force, Frame force_frame,
                       const Vec3& offset, Frame offset_frame)
    : ForceElement(std::move(name)),
      body_(body),
      F_(force),
      F_frame_(force_frame),
      s_(offset),
      s_frame_(offset_frame) {}

void PointForce::apply(const ForceInput& in, WrenchSink& out) {
  const Vec3 F = inWorld(in, body_, F_, F_frame_);
  const Vec3 s = inWorld(in, body_, s_, s_frame_);
  out.addForceAtPoint(body_, F, in.body(body_).p_WG + s);
}

PointTorque::PointTorque(std::string name, int body, const Vec3& torque, Frame frame)
    : ForceElement(std::move(name)), body_(body), n_(torque), frame_(frame) {}

void PointTorque::apply(const ForceInput& in, WrenchSink& out) {
  out.addTorque(body_, inWorld(in, body_, n_, frame_));
}

ForcePair::ForcePair(std::string name, int body_1, const Vec3& s_1_B, int body_2,
                     const Vec3& s_2_B, const Vec3& force, Frame force_frame)
    : ForceElement(std::move(name)),
      b1_(body_1),
      b2_(body_2),
      s1_(s_1_B),
      s2_(s_2_B),
      F_(force),
      frame_(force_frame) {}

void ForcePair::apply(const ForceInput& in, WrenchSink& out) {
  const Vec3 F = inWorld(in, b1_, F_, frame_);
  if (b1_ >= 0) out.addForceAtBodyPoint(b1_, F, s1_);
  if (b2_ >= 0) out.addForceAtBodyPoint(b2_, -F, s2_);
}

TorquePair::TorquePair(std::string name, int body_1, int body_2, const Vec3& torque, Frame frame)
    : ForceElement(std::move(name)), b1_(body_1), b2_(body_2), n_(torque), frame_(frame) {}

void TorquePair::apply(const ForceInput& in, WrenchSink& out) {
  const Vec3 n = inWorld(in, b1_, n_, frame_);
  out.addTorque(b1_, n);
  out.addTorque(b2_, -n);
}

Gravity::Gravity(const Vec3& g_W, std::string name) : ForceElement(std::move(name)), g_(g_W) {}

void Gravity::apply(const ForceInput& in, WrenchSink& out) {
  for (std::size_t i = 0; i < in.bodies.size(); ++i)
    out.addForceAtCoM(static_cast<int>(i), in.bodies[i].mass * g_);
}

double Gravity::potentialEnergy(const ForceInput& in) const {
  double V = 0.0;
  for (std::size_t i = 0; i < in.bodies.size(); ++i)
    V -= in.bodies[i].mass * g_.dot(in.kinematics[i].p_WG);
  return V;
}

LinearActuator::LinearActuator(std::string name, int body_1, const Vec3& s_1_B, int body_2,
                               const Vec3& s_2_B)
    : ForceElement(std::move(name)), b1_(body_1), b2_(body_2), s1_(s_1_B), s2_(s_2_B) {
  if (body_1 < 0 && body_2 < 0)
    throw std::invalid_argument("LinearActuator: at least one end must be on a body");
}

void LinearActuator::setCommand(double force) {
  command_ = force;
  law_ = nullptr;
}

void LinearActuator::setSpring(double stiffness, double rest_length, double damping) {
  k_ = stiffness;
  L0_ = rest_length;
  c_ = damping;
}

void LinearActuator::endpoints(const ForceInput& in, Vec3& A, Vec3& B, Vec3& vA, Vec3& vB) const {
  if (b1_ >= 0) {
    A = in.body(b1_).pointPosition(s1_);
    vA = in.body(b1_).pointVelocity(s1_);
  } else {
    A = s1_;
    vA.setZero();
  }
  if (b2_ >= 0) {
    B = in.body(b2_).pointPosition(s2_);
    vB = in.body(b2_).pointVelocity(s2_);
  } else {
    B = s2_;
    vB.setZero();
  }
}

void LinearActuator::apply(const ForceInput& in, WrenchSink& out) {
  Vec3 A, B, vA, vB;
  endpoints(in, A, B, vA, vB);
  const Vec3 d = B - A;
  L_ = d.norm();
  if (!(L_ > 0.0)) {
    Ldot_ = 0.0;
    F_ = 0.0;
    return;  // coincident end points: no line of action
  }
  const Vec3 e = d / L_;
  Ldot_ = e.dot(vB - vA);
  const double cmd = law_ ? law_(in.t, L_, Ldot_) : command_;
  F_ = cmd - k_ * (L_ - L0_) - c_ * Ldot_;
  if (b2_ >= 0) out.addForceAtPoint(b2_, F_ * e, B);
  if (b1_ >= 0) out.addForceAtPoint(b1_, -F_ * e, A);
}

double LinearActuator::potentialEnergy(const ForceInput& in) const {
  if (k_ == 0.0) return 0.0;
  Vec3 A, B, vA, vB;
  endpoints(in, A, B, vA, vB);
  const double x = (B - A).norm() - L0_;
  return 0.5 * k_ * x * x;
}

std::string LinearActuator::channelName(int k) const {
  static const char* names[] = {"length_m", "rate_m_per_s", "force_N"};
  return (k >= 0 && k < 3) ? name() + "." + names[k] : std::string();
}

double LinearActuator::channelValue(int k) const {
  switch (k) {
    case 0: return L_;
    case 1: return Ldot_;
    case 2: return F_;
    default: return 0.0;
  }
}

}  // namespace rover::mbd
