#include "rover/multibody/Motors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rover/multibody/MultibodySystem.hpp"

namespace rover::mbd {

RateProfile RateProfile::constant(double w) {
  RateProfile p;
  p.kind_ = Kind::Constant;
  p.w0_ = w;
  return p;
}

RateProfile RateProfile::ramp(double w0, double w1, double t0, double t1) {
  if (!(t1 > t0)) throw std::invalid_argument("RateProfile::ramp: t1 must be > t0");
  RateProfile p;
  p.kind_ = Kind::Ramp;
  p.w0_ = w0;
  p.w1_ = w1;
  p.t0_ = t0;
  p.t1_ = t1;
  return p;
}

RateProfile RateProfile::steps(double w0, std::vector<std::pair<double, double>> switches) {
  for (std::size_t k = 1; k < switches.size(); ++k)
    if (!(switches[k].first > switches[k - 1].first))
      throw std::invalid_argument("RateProfile::steps: switch times must increase");
  RateProfile p;
  p.kind_ = Kind::Steps;
  p.w0_ = w0;
  p.switches_ = std::move(switches);
  return p;
}

RateProfile RateProfile::piecewiseLinear(std::vector<std::pair<double, double>> points) {
  if (points.empty()) throw std::invalid_argument("RateProfile::piecewiseLinear: needs at least one point");
  for (std::size_t k = 1; k < points.size(); ++k)
    if (!(points[k].first > points[k - 1].first))
      throw std::invalid_argument("RateProfile::piecewiseLinear: times must increase");
  RateProfile p;
  p.kind_ = Kind::PiecewiseLinear;
  p.w0_ = points.front().second;
  p.switches_ = std::move(points);
  return p;
}

double RateProfile::operator()(double t) const {
  switch (kind_) {
    case Kind::Constant: return w0_;
    case Kind::Ramp:
      if (t <= t0_) return w0_;
      if (t >= t1_) return w1_;
      return w0_ + (w1_ - w0_) * (t - t0_) / (t1_ - t0_);
    case Kind::Steps: {
      double w = w0_;
      for (const auto& [tk, wk] : switches_) {
        if (t < tk) break;
        w = wk;
      }
      return w;
    }
    case Kind::PiecewiseLinear: {
      if (t <= switches_.front().first) return switches_.front().second;
      if (t >= switches_.back().first) return switches_.back().second;
      std::size_t hi = 1;
      while (switches_[hi].first <= t) ++hi;
      const auto& [ta, wa] = switches_[hi - 1];
      const auto& [tb, wb] = switches_[hi];
      return wa + (wb - wa) * (t - ta) / (tb - ta);
    }
  }
  return w0_;
}

VelocityMotor::VelocityMotor(std::string name, const RevoluteJoint& joint, double gain, double torque_limit,
                             RateProfile reference, std::optional<double> lower_limit)
    : ForceElement(std::move(name)),
      bi_(joint.bodies()[0]),
      bj_(joint.bodies()[1]),
      u_i_B_(joint.axes().u_i_B),
      k_(gain),
      limit_(torque_limit),
      lower_(lower_limit ? *lower_limit : -torque_limit),
      ref_(std::move(reference)) {
  if (!(gain > 0.0) || !std::isfinite(gain))
    throw std::invalid_argument("VelocityMotor '" + this->name() + "': gain must be finite and > 0");
  if (!(torque_limit > 0.0))
    throw std::invalid_argument("VelocityMotor '" + this->name() + "': torque limit must be > 0");
  if (!(lower_ < limit_) || std::isnan(lower_))
    throw std::invalid_argument("VelocityMotor '" + this->name() + "': lower torque limit must be < the limit");
}

double VelocityMotor::torque(double t, double omega_rel, bool* saturated) const {
  // Eq. (4.4) with the stabilizing sign (file comment): k (omega_ref - omega).
  const double raw = k_ * (ref_(t) - omega_rel);
  const double T = std::clamp(raw, lower_, limit_);
  if (saturated) *saturated = raw > limit_ || raw < lower_;
  return T;
}

Vec3 VelocityMotor::axis(const ForceInput& in) const { return in.body(bi_).R_WB * u_i_B_; }

void VelocityMotor::apply(const ForceInput& in, ForceElementData* data, WrenchSink& out) const {
  Data& d = static_cast<Data&>(*data);
  const Vec3 u = axis(in);
  d.rate = u.dot(in.body(bj_).omega_W - in.body(bi_).omega_W);
  d.reference = ref_(in.t);
  d.torque = torque(in.t, d.rate, &d.saturated);
  out.addTorque(bj_, d.torque * u);
  out.addTorque(bi_, -d.torque * u);
}

bool VelocityMotor::jacobian(const ForceInput& in, ForceElementData*, ForceJacobianSink& out) const {
  const Vec3 u = axis(in);
  const Vec3 w = in.body(bj_).omega_W - in.body(bi_).omega_W;
  bool saturated = false;
  const double T = torque(in.t, u.dot(w), &saturated);
  const double kk = saturated ? 0.0 : k_;
  const Mat3 uu = u * u.transpose();
  const Mat3 ux = skew(u);
  // Torque on j: n_j = T u; on i: -n_j. Rows and columns 3..5: torque, rotation / angular rate.
  const Mat3 dn_dtheta_i = u * (kk * w.transpose() * ux) - T * ux;
  const Mat3 dn_domega_j = -kk * uu;
  Mat6 dx = Mat6::Zero(), dv = Mat6::Zero();
  // (j, i): df_j / d(body i)
  dx.bottomRightCorner<3, 3>() = dn_dtheta_i;
  dv.bottomRightCorner<3, 3>() = -dn_domega_j;
  out.add(bj_, bi_, dx, dv);
  out.add(bi_, bi_, -dx, -dv);  // n_i = -n_j
  dx.setZero();
  dv.bottomRightCorner<3, 3>() = dn_domega_j;
  out.addDv(bj_, bj_, dv);
  out.addDv(bi_, bj_, -dv);
  return true;
}

std::string VelocityMotor::channelName(int k) const {
  static const char* names[] = {"torque_Nm", "saturated", "rate_rad_per_s", "reference_rad_per_s"};
  return (k >= 0 && k < 4) ? name() + "." + names[k] : std::string();
}

double VelocityMotor::channelValue(const ForceElementData* data, int k) const {
  const Data& d = static_cast<const Data&>(*data);
  switch (k) {
    case 0: return d.torque;
    case 1: return d.saturated ? 1.0 : 0.0;
    case 2: return d.rate;
    case 3: return d.reference;
    default: return 0.0;
  }
}

ForceIndex addVelocityMotor(MultibodySystem& system, std::string name, ConstraintIndex revolute, double gain,
                            double torque_limit, RateProfile reference, std::optional<double> lower_limit) {
  const auto& joint = system.constraintAs<RevoluteJoint>(revolute);
  return system.addForce(std::make_unique<VelocityMotor>(std::move(name), joint, gain, torque_limit,
                                                         std::move(reference), lower_limit));
}

}  // namespace rover::mbd
