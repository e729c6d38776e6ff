#pragma once
/// \file RevoluteStop.hpp
/// Unilateral angle stops on a revolute joint: a mechanical end stop (a bogie
/// beam hitting a bracket) as a penalty torque between the joint's two bodies
/// about the joint axis u.
///
/// theta is the joint angle of RevoluteJoint::angle (body j relative to body i
/// about u, zero at the pose the joint was built in: the design pose of a
/// rover description). Inside [theta_min, theta_max] the torque is zero. Past
/// a stop, with the penetration delta > 0 (theta_min - theta below the lower
/// stop, theta - theta_max above the upper one) and its rate delta_dot,
///   T = max(0, k delta + c delta delta_dot)                  (Hunt-Crossley, n = 1)
/// pushes j back towards the range: +s T u on j and -s T u on i, s = +1 at the
/// lower stop and -1 at the upper one (an internal pair: no net torque on the
/// mechanism).
///
/// Why Hunt-Crossley and not a linear damper k delta + c delta_dot: the
/// linear damper jumps from 0 to c delta_dot at first contact and pulls the
/// bodies together just before separation (T < 0 while delta > 0), a torque
/// discontinuous in time. The trapezoidal corrector and its Newton iteration
/// assume forces smooth within a step (a jump costs corrector iterations, and
/// the frozen Jacobian is wrong across it). With the damping proportional to
/// the penetration the torque is continuous: zero at contact and at
/// separation, whatever the impact rate. The max(0, .) removes the small
/// pull that remains when the stop is left fast (delta_dot < -k / c).
/// (MuJoCo's joint limits are soft constraints with solref/solimp, an
/// impedance that also ramps in with the violation; Chrono's link limits are
/// penalty springs-dampers. This element is a force, not a constraint, so
/// the formulations and the quasi-static model see it like any other.)
///
/// Energy: k delta^2 / 2 is the element's potential (potentialEnergy), so an
/// undamped stop conserves T + V; the damped one dissipates
/// c delta delta_dot^2 >= 0.
///
/// Static penetration: a constant moment M pressing the joint onto a stop
/// settles at delta = M / k.
///
/// Channels: <name>.angle_rad (theta), <name>.penetration_rad (delta, 0
/// inside the range), <name>.torque_Nm (signed torque on j about u: s T),
/// <name>.rate_rad_per_s (theta_dot).

#include "rover/multibody/Constraints.hpp"
#include "rover/multibody/ForceElement.hpp"

namespace rover::mbd {

class MultibodySystem;

class RevoluteStop : public ForceElement {
 public:
  /// Last evaluation.
  struct Data : ForceElementData {
    double angle = 0.0;        ///< theta [rad]
    double rate = 0.0;         ///< theta_dot [rad/s]
    double penetration = 0.0;  ///< delta [rad], 0 inside the range
    double torque = 0.0;       ///< s T [N m] on body j about u
  };
  /// On the revolute `joint` (its bodies, axis and angle). theta_min <
  /// theta_max [rad] within (-pi, pi) (either may be -/+infinity for a
  /// one-sided stop), stiffness k [N m/rad] > 0, damping c [N m s/rad^2] >= 0,
  /// all finite except the one-sided limits. std::invalid_argument otherwise.
  RevoluteStop(std::string name, const RevoluteJoint& joint, double theta_min, double theta_max, double stiffness,
               double damping);
  std::unique_ptr<ForceElementData> makeData() const override { return std::make_unique<Data>(); }
  void apply(const ForceInput& in, ForceElementData* data, WrenchSink& out) const override;
  /// Exact Jacobian (ForceElement.hpp convention). With g_j = dtheta/dtheta_j
  /// (= u on the joint's manifold, exact off it) and g_i = -g_j, w = omega_j -
  /// omega_i, on a stop: dn_j/dtheta_j = -(k + c delta_dot) u g_j^T,
  /// dn_j/dtheta_i = -u [(k + c delta_dot) g_i^T + c delta (u x w)^T] - s T [u]x,
  /// dn_j/domega_j = -c delta u u^T = -dn_j/domega_i; n_i = -n_j.
  bool jacobian(const ForceInput& in, ForceElementData* data, ForceJacobianSink& out) const override;
  std::vector<BodyIndex> bodies() const override { return {bi_, bj_}; }
  double potentialEnergy(const ForceInput& in) const override;
  int numChannels() const override { return 4; }
  std::string channelName(int k) const override;
  double channelValue(const ForceElementData* data, int k) const override;

  double lowerLimit() const { return lo_; }
  double upperLimit() const { return hi_; }
  double stiffness() const { return k_; }
  double damping() const { return c_; }

  /// The law, for a joint angle and rate (no state needed): signed torque on
  /// j about u [N m]; `penetration` receives delta (0 inside the range).
  double torque(double theta, double theta_dot, double* penetration = nullptr) const;
  /// Joint angle theta [rad] at the bodies' kinematics.
  double angle(const ForceInput& in) const;

 private:
  BodyIndex bi_, bj_;
  JointAxes axes_;
  double lo_, hi_, k_, c_;
};

/// Adds a RevoluteStop on the revolute joint `revolute` of `system`.
ForceIndex addRevoluteStop(MultibodySystem& system, std::string name, ConstraintIndex revolute, double theta_min,
                           double theta_max, double stiffness, double damping);

}  // namespace rover::mbd
