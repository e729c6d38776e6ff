#pragma once
/// \file RcpModels.hpp
/// The three models the issue-16 RCP design studies compare (rcp_alpha_sweep,
/// rcp_radius_sweep, rcp_com_sweep, rcp_design_optimum), beyond what
/// solveQuasiStatic and runRover give directly:
///
/// - Energy per metre of a steady state: E = sum_k T_k omega_k / V, the
///   mechanical shaft power of the wheel motors over the body speed [J/m].
///   Motor, gearbox and electrical losses are not modelled (documented choice:
///   rover descriptions carry no motor efficiency map; E is the energy the
///   shafts deliver to the wheels). In a steady state the power balance gives
///   E = W sin(a) + (power dissipated in the soil) / V (+ the drawbar pull when
///   the body speed is prescribed), so E >= W sin(a) + sum R_c (every slip in
///   [0, 1): the Wong-Reece resisting torque is at least r F_t).
///
/// - Torque ratio alpha (design parameter `torque_ratio`): the torque-controlled
///   wheels' split front -> middle -> rear. Axles are the distinct wheel-centre
///   x of the design pose (1 mm apart at least), numbered 0 at the front (+x,
///   the thesis frame's forward direction); wheel k on axle a_k gets
///     T_k = T alpha^a_k / sum_j alpha^a_j,
///   so alpha = T_{a+1} / T_a between consecutive axles: for a two-axle rover
///   it is the T_2/T_1 of Eq. (3.43); alpha = 1 splits the torque equally.
///   The total T is not a design variable: it is the torque the steady climb
///   needs, found so that the drawbar pull at the prescribed body speed V is
///   zero (with constant torques the steady wheel-soil forces depend on the
///   slips only, so V is free; it enters only through the 1 mm/s speed
///   regularization of the wheel model).
///
/// - Observative model (the Chapter 3 observative model, Eqs. 3.14/3.19: no
///   slip, no penetration, no soil law, only rigid-body statics) applied to a
///   3-D rover: the rover at its design pose on a rigid plane slope of angle
///   a, the description's frame taken as the slope frame (x up the slope,
///   y normal), gravity g (-sin a, -cos a, 0). Each wheel k takes a normal
///   force N_k and a tangential force F_k along +x at its contact point; the
///   tangential forces hold the rover (sum F_k = W sin a):
///     torque split (shares s_k): F_k = s_k W sin a (the Eq. 3.14 view: the
///       reaction is the applied torque over the radius, scaled to what the
///       climb needs);
///     velocity drive (no shares): every wheel mobilizes the same friction
///       coefficient mu = tan a, F_k = mu N_k (the "friction-coefficient
///       view": equal slips on equal wheels).
///   The normal forces then follow from the virtual-work equations of the
///   remaining mechanism (as StaticWheelLoads, with the tilted gravity and the
///   tangential forces' moments): each passive revolute joint (about its axis
///   through its pivot, on its subtree), each differential, the whole rover's
///   force along y and moments about x and z. At a = 0 the loads are
///   staticWheelLoads. Indicators: the loads' sample NFD, the smallest load,
///   and mu_k = F_k / N_k (the friction coefficient each wheel must develop;
///   its largest value is the wheel that slips first).

#include <string>
#include <vector>

#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"

namespace rover::study::chapter4 {

/// sum_k T_k omega_k / V [J/m] of a steady state (motor_torque_Nm,
/// omega_rad_s, body_speed_m_s). ComputationError when V <= 0.
double energyPerMetre(const quasistatic::QuasiStaticResult& r);

/// Axle of each wheel (description order), 0 = front (largest centre x).
std::vector<int> axleOf(const description::RoverDescription& desc);

/// Torque shares s_k = alpha^a_k / sum_j alpha^a_j (sum 1). InputError for
/// alpha <= 0 or not finite.
std::vector<double> torqueShares(const description::RoverDescription& desc, double torque_ratio);

/// A torque-split steady state (file comment): the drawbar pull at
/// `body_speed` is zero to 1e-9 W.
struct TorqueSplitState {
  quasistatic::QuasiStaticResult state;
  double total_torque_Nm = 0.0;
  std::vector<double> wheel_torques_Nm;  ///< description order
  int solves = 0;                        ///< solveQuasiStatic calls
};

/// `base` gives slope, soil, gravity, multipass (its drive and body_velocity
/// are replaced). ComputationError when no total torque gives a steady climb
/// (a wheel lifts off or spins out before the drawbar pull reaches zero).
TorqueSplitState solveTorqueSplit(const description::RoverDescription& desc,
                                  const quasistatic::QuasiStaticScenario& base, double torque_ratio,
                                  double body_speed_m_s);

/// Steepest slope (bisection on [0, max_slope_deg] to tolerance_deg) where the
/// torque split climbs: solveTorqueSplit succeeds and the rover slip is below
/// slip_limit (0.9, as maxClimbableSlopeQuasiStatic). ComputationError when
/// slope 0 is not climbable.
struct TorqueSplitSlope {
  double slope_deg = 0.0;
  TorqueSplitState state;  ///< at slope_deg
  int solves = 0;
};
TorqueSplitSlope maxClimbableSlopeTorqueSplit(const description::RoverDescription& desc,
                                              const quasistatic::QuasiStaticScenario& base, double torque_ratio,
                                              double body_speed_m_s, double tolerance_deg = 0.01,
                                              double slip_limit = 0.9, double max_slope_deg = 45.0);

/// The description with each wheel's motor replaced by a constant internal
/// torque T_k about the wheel joint's axis, on the wheel (body_2) against the
/// joint's parent (body_1): torque-controlled wheels for the dynamic model
/// (and a second path into solveQuasiStatic). InputError for a size mismatch.
description::RoverDescription torqueDrivenDescription(const description::RoverDescription& desc,
                                                      const std::vector<double>& wheel_torques_Nm);

/// Observative loads (file comment).
struct ObservativeLoads {
  std::vector<double> normal_N, tangential_N, friction;  ///< per wheel, description order
  double weight_N = 0.0;
  double nfd_sample_N = 0.0;       ///< 1/(p-1) std of normal_N (THESIS_CH4 A1)
  double min_normal_N = 0.0;
  double max_friction = 0.0;       ///< max_k F_k / N_k (inf when a load is <= 0)
  double residual = 0.0;           ///< max |equation residual| [N or N m]
};

/// `shares`: tangential shares (sum 1, torque split) or empty (equal friction
/// coefficient). ComputationError when the statics is not determinate.
ObservativeLoads observativeLoads(const description::RoverDescription& desc, double slope_deg, double gravity,
                                  const std::vector<double>& shares = {}, double t = 0.0);

/// Energy per metre of a dynamic steady state with the wheels at prescribed
/// rates (lock motors): sum_k T_k omega_k / V with T_k the steady mean motor
/// torque, omega_k the motor rate and V = (1 - rover slip) mean(omega r).
double dynamicEnergyPerMetre(const description::RoverDescription& desc, const description::SteadyState& s);

}  // namespace rover::study::chapter4
