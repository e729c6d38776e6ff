#pragma once
/// \file Motors.hpp
/// Torque-limited velocity motor on a revolute joint (Section 4.4, Eq. 4.4):
///   T = clamp(k (omega_ref(t) - omega_rel), T_low, T_lim),  T_low = -T_lim by default
/// with omega_rel = u . (omega_j - omega_i) the joint rate (u the joint axis,
/// fixed in body i). +T u acts on body j and -T u on body i, an internal pair:
/// the net torque on the mechanism is zero.
///
/// Sign. The thesis prints Eq. (4.4) as T = k (omega - omega_ref). With T
/// driving the joint rate (J omega_rel' = T + load), that law gives
/// omega_rel' = (k / J) (omega_rel - omega_ref): any error grows like
/// exp(k t / J), the motor runs away from its reference. The stabilizing law
/// is the one above (error decays like exp(-k t / J)), a proportional
/// velocity loop; the printed form is taken as a sign slip.
///
/// Steady state under a constant load torque tau_load (about u on j, against
/// the motor) when unsaturated: k (omega_ref - omega) = tau_load, i.e.
/// omega = omega_ref - tau_load / k (the droop of a proportional loop).
///
/// The rheonomic lock (RevoluteLock, Constraints.hpp) stays the model of
/// pure velocity control (infinite gain, no limit); its multiplier is the
/// motor torque. This element is the finite-gain, torque-limited motor.
///
/// Lower bound. The engine's default is the symmetric limit -T_lim. The
/// rover description format takes Eq. (4.4) as printed, an upper bound only
/// (T = min(T_lim, k (omega_ref - omega)), THESIS_CH4 A10: the thesis reports
/// negative wheel torques), i.e. T_low = -infinity.
///
/// Channels: <name>.torque_Nm, <name>.saturated (1 when |k e| > T_lim),
/// <name>.rate_rad_per_s (omega_rel), <name>.reference_rad_per_s.

#include <optional>
#include <utility>
#include <vector>

#include "rover/multibody/Constraints.hpp"
#include "rover/multibody/ForceElement.hpp"

namespace rover::mbd {

class MultibodySystem;

/// A reference joint rate omega_ref(t) [rad/s]: constant, linear ramp or
/// piecewise-constant steps. Evaluation does not allocate.
class RateProfile {
 public:
  /// omega_ref = w.
  static RateProfile constant(double w);
  /// w0 until t0, linear to w1 at t1, w1 after (t1 > t0).
  static RateProfile ramp(double w0, double w1, double t0, double t1);
  /// w0 before the first switch; w_k from t_k on ((t_k, w_k) with
  /// increasing t_k).
  static RateProfile steps(double w0, std::vector<std::pair<double, double>> switches);
  /// Linear between the points (t_k, w_k) (increasing t_k, at least one),
  /// held at the first and last value outside them.
  static RateProfile piecewiseLinear(std::vector<std::pair<double, double>> points);
  double operator()(double t) const;

 private:
  enum class Kind { Constant, Ramp, Steps, PiecewiseLinear } kind_ = Kind::Constant;
  double w0_ = 0.0, w1_ = 0.0, t0_ = 0.0, t1_ = 0.0;
  std::vector<std::pair<double, double>> switches_;
};

class VelocityMotor : public ForceElement {
 public:
  /// Last evaluation.
  struct Data : ForceElementData {
    double torque = 0.0;     ///< T [N m] on body j about u
    double rate = 0.0;       ///< omega_rel [rad/s]
    double reference = 0.0;  ///< omega_ref(t) [rad/s]
    bool saturated = false;
  };
  /// On the revolute `joint` (its bodies, axis and sense: omega_rel > 0 turns
  /// j positively about u relative to i). gain k [N m s/rad] > 0,
  /// torque_limit T_lim [N m] > 0 (infinity for none), lower_limit T_low
  /// < T_lim (default -T_lim; -infinity for none, see file comment).
  VelocityMotor(std::string name, const RevoluteJoint& joint, double gain, double torque_limit,
                RateProfile reference, std::optional<double> lower_limit = std::nullopt);
  std::unique_ptr<ForceElementData> makeData() const override { return std::make_unique<Data>(); }
  void apply(const ForceInput& in, ForceElementData* data, WrenchSink& out) const override;
  /// Exact Jacobian (ForceElement.hpp convention), for the Newton corrector:
  /// unsaturated, dT/domega_j = -k u^T, dT/domega_i = k u^T and, as u turns
  /// with body i, dT/dtheta_i = k (omega_j - omega_i)^T [u]x and
  /// d(T u)/dtheta_i = u dT/dtheta_i - T [u]x; saturated, T is constant and
  /// only the turning of u remains.
  bool jacobian(const ForceInput& in, ForceElementData* data, ForceJacobianSink& out) const override;
  std::vector<BodyIndex> bodies() const override { return {bi_, bj_}; }
  int numChannels() const override { return 4; }
  std::string channelName(int k) const override;
  double channelValue(const ForceElementData* data, int k) const override;

  double gain() const { return k_; }
  double torqueLimit() const { return limit_; }
  double lowerTorqueLimit() const { return lower_; }
  const RateProfile& reference() const { return ref_; }
  void setReference(RateProfile reference) { ref_ = std::move(reference); }
  /// Torque of the law at time t for joint rate omega_rel (no state needed).
  double torque(double t, double omega_rel, bool* saturated = nullptr) const;
  /// World axis u and joint rate for the bodies' kinematics.
  Vec3 axis(const ForceInput& in) const;

 private:
  BodyIndex bi_, bj_;
  Vec3 u_i_B_;
  double k_, limit_, lower_;
  RateProfile ref_;
};

/// Adds a VelocityMotor on the revolute joint `revolute` of `system`.
ForceIndex addVelocityMotor(MultibodySystem& system, std::string name, ConstraintIndex revolute, double gain,
                            double torque_limit, RateProfile reference,
                            std::optional<double> lower_limit = std::nullopt);

}  // namespace rover::mbd
