#include "rover/multibody/RevoluteStop.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rover/multibody/MultibodySystem.hpp"

namespace rover::mbd {

namespace {

// The joint's frame vectors in W: axis u and reference f_i (body i), f_j (body j).
struct StopFrame {
  Vec3 u, fi, fj;
};

StopFrame frameOf(const JointAxes& a, const BodyKinematics& ki, const BodyKinematics& kj) {
  return {ki.R_WB * a.u_i_B, ki.R_WB * a.f_i_B, kj.R_WB * a.f_j_B};
}

// theta = atan2(u . (f_i x f_j), f_i . f_j), the same angle as RevoluteJoint::angle.
double thetaOf(const StopFrame& f) { return std::atan2(f.u.dot(f.fi.cross(f.fj)), f.fi.dot(f.fj)); }

}  // namespace

RevoluteStop::RevoluteStop(std::string name, const RevoluteJoint& joint, double theta_min, double theta_max,
                           double stiffness, double damping)
    : ForceElement(std::move(name)),
      bi_(joint.bodies()[0]),
      bj_(joint.bodies()[1]),
      axes_(joint.axes()),
      lo_(theta_min),
      hi_(theta_max),
      k_(stiffness),
      c_(damping) {
  const std::string who = "RevoluteStop '" + this->name() + "': ";
  if (std::isnan(lo_) || std::isnan(hi_) || !(lo_ < hi_))
    throw std::invalid_argument(who + "the lower limit must be < the upper limit");
  // The angle is wrapped to (-pi, pi]: a stop at or beyond +-pi could never be
  // reached from the other side of the range without the wrap flipping delta.
  const double pi = std::numbers::pi;
  if (!(lo_ > -pi || lo_ == -INFINITY) || !(hi_ < pi || hi_ == INFINITY) || lo_ == INFINITY || hi_ == -INFINITY)
    throw std::invalid_argument(who + "limits must lie within (-pi, pi) (or be infinite for a one-sided stop)");
  if (!(k_ > 0.0) || !std::isfinite(k_)) throw std::invalid_argument(who + "stiffness must be finite and > 0");
  if (!(c_ >= 0.0) || !std::isfinite(c_)) throw std::invalid_argument(who + "damping must be finite and >= 0");
}

double RevoluteStop::angle(const ForceInput& in) const {
  return thetaOf(frameOf(axes_, in.body(bi_), in.body(bj_)));
}

double RevoluteStop::torque(double theta, double theta_dot, double* penetration) const {
  double s = 0.0, delta = 0.0;
  if (theta < lo_) {
    s = 1.0;
    delta = lo_ - theta;
  } else if (theta > hi_) {
    s = -1.0;
    delta = theta - hi_;
  }
  if (penetration) *penetration = delta;
  if (s == 0.0) return 0.0;
  // delta = s (limit - theta), so delta_dot = -s theta_dot.
  const double T = k_ * delta + c_ * delta * (-s * theta_dot);
  return T > 0.0 ? s * T : 0.0;
}

void RevoluteStop::apply(const ForceInput& in, ForceElementData* data, WrenchSink& out) const {
  Data& d = static_cast<Data&>(*data);
  const BodyKinematics& ki = in.body(bi_);
  const BodyKinematics& kj = in.body(bj_);
  const StopFrame f = frameOf(axes_, ki, kj);
  d.angle = thetaOf(f);
  d.rate = f.u.dot(kj.omega_W - ki.omega_W);
  d.torque = torque(d.angle, d.rate, &d.penetration);
  if (d.torque == 0.0) return;
  out.addTorque(bj_, d.torque * f.u);
  out.addTorque(bi_, -d.torque * f.u);
}

bool RevoluteStop::jacobian(const ForceInput& in, ForceElementData*, ForceJacobianSink& out) const {
  const BodyKinematics& ki = in.body(bi_);
  const BodyKinematics& kj = in.body(bj_);
  const StopFrame f = frameOf(axes_, ki, kj);
  const double theta = thetaOf(f);
  const Vec3 w = kj.omega_W - ki.omega_W;
  const double theta_dot = f.u.dot(w);
  double delta = 0.0;
  const double Ts = torque(theta, theta_dot, &delta);
  if (Ts == 0.0) return true;  // inside the range or separating: no torque, zero Jacobian
  const double s = theta < lo_ ? 1.0 : -1.0;
  const double delta_dot = -s * theta_dot;
  // Gradient of theta = atan2(a, b) in the rotation of body j (the exact
  // derivative, also off the joint's manifold): with a rotation dphi_j,
  // da = dphi_j . (f_j x (u x f_i)), db = dphi_j . (f_j x f_i); a rotation of
  // body i turns u and f_i and gives the opposite gradient (theta depends on
  // the relative rotation only).
  const Vec3 uxfi = f.u.cross(f.fi);
  const double a = f.u.dot(f.fi.cross(f.fj)), b = f.fi.dot(f.fj);
  const Vec3 g_j = (b * f.fj.cross(uxfi) - a * f.fj.cross(f.fi)) / (a * a + b * b);
  const double kk = k_ + c_ * delta_dot;  // dT/ddelta
  const double cd = c_ * delta;           // dT/ddelta_dot
  // n_j = s T u. Rows and columns 3..5: torque, rotation / angular rate.
  const Mat3 dn_dtheta_j = -kk * f.u * g_j.transpose();
  const Mat3 dn_dtheta_i = -f.u * (kk * (-g_j).transpose() + cd * f.u.cross(w).transpose()) - Ts * skew(f.u);
  const Mat3 dn_domega_j = -cd * f.u * f.u.transpose();
  Mat6 dx = Mat6::Zero(), dv = Mat6::Zero();
  dx.bottomRightCorner<3, 3>() = dn_dtheta_j;
  dv.bottomRightCorner<3, 3>() = dn_domega_j;
  out.add(bj_, bj_, dx, dv);
  out.add(bi_, bj_, -dx, -dv);  // n_i = -n_j
  dx.bottomRightCorner<3, 3>() = dn_dtheta_i;
  dv.bottomRightCorner<3, 3>() = -dn_domega_j;
  out.add(bj_, bi_, dx, dv);
  out.add(bi_, bi_, -dx, -dv);
  return true;
}

double RevoluteStop::potentialEnergy(const ForceInput& in) const {
  const double theta = angle(in);
  double delta = 0.0;
  if (theta < lo_) delta = lo_ - theta;
  else if (theta > hi_) delta = theta - hi_;
  return 0.5 * k_ * delta * delta;
}

std::string RevoluteStop::channelName(int k) const {
  static const char* names[] = {"angle_rad", "penetration_rad", "torque_Nm", "rate_rad_per_s"};
  return (k >= 0 && k < 4) ? name() + "." + names[k] : std::string();
}

double RevoluteStop::channelValue(const ForceElementData* data, int k) const {
  const Data& d = static_cast<const Data&>(*data);
  switch (k) {
    case 0: return d.angle;
    case 1: return d.penetration;
    case 2: return d.torque;
    case 3: return d.rate;
    default: return 0.0;
  }
}

ForceIndex addRevoluteStop(MultibodySystem& system, std::string name, ConstraintIndex revolute, double theta_min,
                           double theta_max, double stiffness, double damping) {
  const auto& joint = system.constraintAs<RevoluteJoint>(revolute);
  return system.addForce(
      std::make_unique<RevoluteStop>(std::move(name), joint, theta_min, theta_max, stiffness, damping));
}

}  // namespace rover::mbd
