#pragma once
/// \file WongReeceWheel.hpp
/// The rigid wheel on deformable soil (Sections 3.2.3 and 4.3): from the wheel
/// state in its own plane (sinkage z, sinkage rate, forward velocity v_t of the
/// centre, angular velocity omega) to the soil reactions F_t, R_c, F_n, T_r
/// (Eqs. 3.7-3.10), the drawbar pull F_D = F_t - R_c (Eq. 4.1) and the reactions
/// resolved at the contact point. Knows nothing of multibody systems.
///
/// Signs (wheel plane, x forward, z up; omega > 0 rolls the wheel towards +x):
///   traction F_t  : x-component of the shear force on the wheel [N]
///   resistance R_c: compaction resistance, the x-force on the wheel is -R_c;
///                   it always opposes v_t (R_c has the sign of v_t) [N]
///   normal F_n    : upward soil reaction, never negative [N]
///   torque T_r    : shear torque about the axle; the torque on the wheel is
///                   -T_r about +omega. It opposes the rotation when driving or
///                   skidding; when braking (|v_t| > |r omega|, same signs) the
///                   shear acts backwards and T_r assists the rotation: that is
///                   the torque the brake works against.
///
/// Motion regimes (Section 4.3). Slip generalizes Eq. (3.12) to every regime:
///   i = (r omega - v_t) / max(|r omega|, |v_t|)   (in the direction of travel)
/// which is Eq. (3.12) when driving (|r omega| >= |v_t|, i in [0, 1]) and Wong's
/// skid (r omega - v_t)/v_t when braking (i in [-1, 0)); i = -1 is a locked
/// wheel, i < -1 skidding (wheel turning against the travel). The contact patch
/// lies ahead of the wheel in the direction of travel, so a wheel moving
/// backwards is the mirror image of one moving forwards.
///
/// Regularization (parameter speed_regularization = v_eps, default 1 mm/s):
///   - for |v_t| < v_eps the forward and backward patches are blended with a
///     C1 smoothstep of v_t/v_eps, so R_c, F_t and T_r change sign continuously;
///   - the slip handed to the stress integrals and the shear stress are both
///     scaled by kappa, a C1 smoothstep of max(|v_t|, |r omega|)/v_eps, so that
///     at rest the reaction is purely normal, the same from every direction of
///     approach, and the undefined slip at (0, 0) cannot produce a jump.
///   Outside these bands (|v_t| >= v_eps, or max speed >= v_eps) the model is
///   exactly the classical one. The forces are continuous in (z, dz/dt, v_t, omega).
///
/// Damping (Azimi et al., Eq. 3.9): F_n gains c_z dz/dt, where dz/dt is the
/// sinkage rate (positive when sinking), i.e. the thesis's -c_z zdot with zdot
/// the upward velocity of the centre: the term resists the motion in both
/// directions and vanishes at steady state. It engages linearly over the first
/// damping_engagement_depth of sinkage (Hunt-Crossley style) so that F_n is
/// continuous at touchdown, and F_n is clipped at zero (soil does not pull).
///
/// Lateral force (options.lateral, LateralForce.hpp): with
/// LateralModel::Ishigami2007 and a lateral velocity v_y of the centre along
/// the wheel axis, the side shear and the side-wall bulldozing of Ishigami et
/// al. (2007) on the same normal stress and quadrature; with LateralModel::None
/// (default) the lateral outputs are zero and nothing else changes.

#include <string>

#include "rover/terramechanics/ContactPatch.hpp"
#include "rover/terramechanics/LateralForce.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::terra {

/// Rigid wheel geometry.
struct Wheel {
  double radius = 0.175;        ///< [m] (RCP wheel)
  double width = 0.15;          ///< [m]
  double grouser_height = 0.0;  ///< [m], added to the radius (Section 2.3)
  double effectiveRadius() const { return radius + grouser_height; }
};

/// Model choices and regularization parameters.
struct WheelModelOptions {
  StressModel stress = StressModel::WongReece;
  double speed_regularization = 1e-3;      ///< v_eps [m/s], see file comment
  double damping_engagement_depth = 1e-3;  ///< [m]
  LateralModel lateral = LateralModel::None;  ///< lateral force model (LateralForce.hpp)
  /// Gravity [m/s^2] of the bulldozing unit weight rho g (lateral model only);
  /// standard gravity by default, as in the thesis's laboratory tests.
  double gravity = 9.80665;
};

/// Wheel state in the wheel plane.
struct WheelState {
  double z = 0.0;      ///< sinkage of the lowest point below the undisturbed surface [m]
  double z_dot = 0.0;  ///< sinkage rate, positive when sinking [m/s]
  double v_t = 0.0;    ///< forward velocity of the wheel centre [m/s]
  double omega = 0.0;  ///< angular velocity, positive rolls towards +x [rad/s]
  double v_y = 0.0;    ///< lateral velocity of the centre along the wheel axis [m/s] (lateral model)
};

enum class MotionRegime {
  NoContact,
  Rest,
  DrivingForward,   ///< v_t >= 0, r omega > 0, r omega >= v_t
  BrakingForward,   ///< v_t > 0, r omega >= 0, v_t > r omega
  DrivingBackward,  ///< v_t <= 0, r omega < 0, |r omega| >= |v_t|
  BrakingBackward,  ///< v_t < 0, r omega <= 0, |v_t| > |r omega|
  SkiddingForward,  ///< v_t > 0, r omega < 0
  SkiddingBackward  ///< v_t < 0, r omega > 0
};
const char* toString(MotionRegime regime);

/// Soil reactions and the internals worth recording.
struct WheelForces {
  double traction = 0.0;          ///< F_t [N]
  double resistance = 0.0;        ///< R_c [N]
  double normal = 0.0;            ///< F_n including damping [N]
  double resisting_torque = 0.0;  ///< T_r [N m]
  double drawbar_pull = 0.0;      ///< F_D = F_t - R_c, Eq. (4.1) [N]
  double damping = 0.0;           ///< the damping part of F_n [N]
  // Reactions resolved at the contact point (Section 3.2.3).
  double contact_tangential = 0.0;  ///< F_t - R_c [N]
  double contact_normal = 0.0;      ///< F_n [N]
  double contact_torque = 0.0;      ///< T_r - r (F_t - R_c) [N m]
  // Internals.
  double slip = 0.0;                     ///< generalized slip, see file comment [-]
  /// The slip the contact patches see: kappa (w_fwd i_fwd + (1 - w_fwd) i_bwd)
  /// = kappa (2 w_fwd - 1) i(v_t, omega) (file comment, Regularization). It is
  /// `slip` in motion (|v_t| >= v_eps), fades to 0 at rest and is continuous
  /// across v_t = 0, where `slip` jumps between +-1. The multipass compaction
  /// of a follower reads this one (WheelSoilForce): with `slip`, a leader
  /// standing still flipped the follower's soil between f(0) and f(1) of
  /// Eq. (4.8) with the sign of a 1e-9 m/s creep, a force jump no corrector
  /// can converge on. The steady model (evaluateAtSlip) sets it to `slip`.
  double contact_slip = 0.0;
  double theta1 = 0.0;                   ///< entry angle [rad]
  double theta2 = 0.0;                   ///< exit angle [rad] (always 0)
  double theta_m = 0.0;                  ///< angle of maximum normal stress [rad]
  double shear_displacement_exit = 0.0;  ///< j at theta_2, the largest |j| [m]
  MotionRegime regime = MotionRegime::NoContact;
  // Lateral model (zero with LateralModel::None). Forces on the wheel along the
  // wheel axis (+y, the direction of positive v_y): they oppose v_y.
  double lateral = 0.0;     ///< F_y = side_shear + bulldozing [N]
  double side_shear = 0.0;  ///< -F_s, the lateral shear under the rim [N]
  double bulldozing = 0.0;  ///< -F_u, the bulldozing on the side wall [N]
  double slip_angle = 0.0;  ///< beta = atan(v_y / |v_t|) [rad] (0 at rest; recorded, not used)
  /// (1 - i) tan(beta) as used, = v_y / v_s' (regularized sweep speed) in the
  /// direction of travel: j_y = r (theta_1 - theta) lateral_slip [-].
  double lateral_slip = 0.0;
};

/// Generalized slip of the file comment, in the direction of travel of the
/// patch (v >= 0 side). Returns 0 when both speeds are zero.
double generalizedSlip(double v_t, double omega, double radius);
/// Section 4.3 regime of a state (Rest below the regularization speed).
MotionRegime classifyRegime(double v_t, double omega, double radius, double speed_regularization);

/// The soil parameters of `soil` in the template form of ContactPatch.hpp.
SoilParamsT<double> soilParams(const Soil& soil);

/// A direction in the space of the soil parameters the dynamic model reads
/// (for directional derivatives, e.g. along the multipass compaction factor).
struct SoilTangent {
  double c = 0.0, K = 0.0, k_c = 0.0, k_phi = 0.0;
  double K_y = 0.0;      ///< of lateralShearModulus() (K_y, or K when unset)
  double density = 0.0;  ///< [kg/m^3]
};

namespace detail {
template <class T>
struct EvalSoilT;
template <class T>
struct EvalOutT;
}  // namespace detail

/// A wheel on a soil: a small value type, cheap to copy (about 200 bytes).
class WongReeceWheel {
 public:
  WongReeceWheel(const Wheel& wheel, const Soil& soil, const WheelModelOptions& options = {});

  /// All regimes, with regularization and damping (the dynamic model).
  WheelForces evaluate(const WheelState& state) const;
  /// The same, and in `d` the exact derivative (forward-mode dual numbers
  /// through the same code, the discrete model's own derivative) of traction,
  /// resistance, normal, damping, resisting_torque, drawbar_pull, lateral,
  /// side_shear, bulldozing and contact_slip along the state direction `ds`
  /// and the soil direction `dsoil` (the other fields of `d` are zero). Where the model has
  /// a kink (pure rolling, i = 0; the clip F_n >= 0; the touchdown z = 0) it
  /// is the derivative of the branch the value takes.
  WheelForces evaluate(const WheelState& state, const WheelState& ds, const SoilTangent& dsoil,
                       WheelForces& d) const;

  /// Steady forward travel at slip i in [-1, 1] and sinkage z: no damping, no
  /// regularization (the quasi-static test bed of Section 4.3.1).
  WheelForces evaluateAtSlip(double z, double slip) const;
  /// The same with slip angle beta (|beta| < pi/2) of steady travel: the
  /// lateral model (if selected) with j_y = r (theta_1 - theta)(1 - i) tan(beta)
  /// exactly as printed, no regularization.
  WheelForces evaluateAtSlip(double z, double slip, double slip_angle) const;

  /// Replaces the soil (e.g. by the multipass soil of Multipass.hpp).
  void setSoil(const Soil& soil);

  const Wheel& wheel() const { return wheel_; }
  const Soil& soil() const { return soil_; }
  const WheelModelOptions& options() const { return options_; }
  const SoilParamsT<double>& params() const { return params_; }

 private:
  PatchForcesT<double> patch(double z, double slip, const LateralPatchT<double>* lateral = nullptr) const;
  LateralPatchT<double> lateralPatch(double displacement_per_rad) const;
  void applyLateral(WheelForces& f, double side_shear, double bulldozing) const;
  // The dynamic model on any scalar (double, Dual): one code path for
  // evaluate() and its derivative.
  template <class T>
  detail::EvalOutT<T> evaluateT(const WheelState& value, const T& z, const T& z_dot, const T& v_t, const T& omega,
                                const T& v_y, const detail::EvalSoilT<T>& soil, WheelForces& f) const;

  Wheel wheel_;
  Soil soil_;
  WheelModelOptions options_;
  SoilParamsT<double> params_;
  double D1_ = 0.0, D2_ = 0.0;  // bulldozing coefficients of the current soil
};

}  // namespace rover::terra
