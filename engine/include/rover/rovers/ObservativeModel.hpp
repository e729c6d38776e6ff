#pragma once
/// \file ObservativeModel.hpp
/// The observative model of the planar rover (thesis Section 3.4.2): no slip
/// and no penetration at both contact points, and the forward motion
/// specified, on flat ground. The wheel-ground reactions it needs are the
/// performance indicators of Section 3.3: the tangential reactions
/// lambda_u1, lambda_u2 (how much traction the soil must develop to avoid
/// slip) and the normal reactions lambda_v1, lambda_v2.
///
/// Three independent code paths give the same reactions:
///   observativeReactions()        Eq. (3.19) through the engine
///                                 (rover::mbd::observativeReactions on the
///                                 PlanarRover with the specifications of
///                                 observativeSpecifications());
///   virtualWorkReactions()        Eq. (3.41), lambda = J^-T (M q'' + c - f_o),
///                                 with J of Eq. (3.39);
///   closedFormReactions()         Eqs. (3.23)-(3.26) and (3.42) (flat
///                                 ground, psi = 0, no slip).
/// and torqueDrivenReactions() is Eq. (3.14): the drive torque is given
/// (lambda_d) instead of the acceleration, which then follows from the
/// dynamics (no soil information at all).
///
/// Signs: lambda_u is the horizontal force of the ground on the wheel (+x
/// forward), lambda_v the vertical one (+y up), T_1 the counter-clockwise
/// torque on the front wheel (negative to drive forward, Eq. 3.42); the rear
/// wheel's torque is alpha T_1. Gravity is the rover's `gravity` along -y.
///
/// Cost: a 5x5 dense solve (microseconds); thread-safe (no shared state).

#include "rover/rovers/PlanarRover.hpp"

namespace rover::rovers {

/// Wheel-ground reactions of the observative model.
struct ObservativeReactions {
  double tangential[2] = {0.0, 0.0};  ///< lambda_u1 (front), lambda_u2 (rear) [N]
  double normal[2] = {0.0, 0.0};      ///< lambda_v1, lambda_v2 [N]
  double drive_torque = 0.0;          ///< T_1 (thesis sign); rear wheel alpha T_1 [N m]
  double acceleration = 0.0;          ///< x_G'' of the motion [m/s^2]

  /// Largest |lambda_u / lambda_v| over the wheels: the virtual friction
  /// coefficient of Section 2.4 (the friction a wheel needs not to slip).
  double virtualFriction() const;
  /// lambda_v1 - lambda_v2, front minus rear [N].
  double normalDifference() const { return normal[0] - normal[1]; }
};

/// Eq. (3.19) via rover::mbd::observativeReactions at the rolling state of
/// speed `speed` (any value: on flat ground the reactions do not depend on it).
ObservativeReactions observativeReactions(const PlanarRoverParameters& p, double alpha, double acceleration,
                                          double speed = 1.0);

/// Eq. (3.41) with J of Eq. (3.39) and q'' of the specifications (3.33)-(3.34).
ObservativeReactions virtualWorkReactions(const PlanarRoverParameters& p, double alpha, double acceleration);

/// Eqs. (3.23)-(3.26) and (3.42).
ObservativeReactions closedFormReactions(const PlanarRoverParameters& p, double alpha, double acceleration);

/// Eq. (3.14): the drive torques tau_1 = T/(1+alpha), tau_2 = alpha T/(1+alpha)
/// (forward-driving sense, T >= 0 forward) are given; with no slip and no
/// penetration the acceleration follows (1 DoF left). Returns the reactions
/// and that acceleration; drive_torque is -tau_1.
ObservativeReactions torqueDrivenReactions(const PlanarRoverParameters& p, double alpha, double total_torque);

}  // namespace rover::rovers
