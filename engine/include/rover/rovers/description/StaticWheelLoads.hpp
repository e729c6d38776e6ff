#pragma once
/// \file StaticWheelLoads.hpp
/// Statically determinate wheel normal forces of a rover at rest on flat
/// rigid ground, from its description alone (no multibody engine): the
/// independent check of the engine's static equilibrium (issue 14, item 5).
///
/// Model. Bodies joined by locked joints (locks and lock motors) or by wheel
/// joints form rigid groups (a vertical contact force passes through the
/// wheel axis, so a wheel's spin joint carries no moment in statics). The
/// passive revolute joints of the tree (no lock, no lock motor, not a wheel
/// joint) remain, each the pivot of the subtree below it; differentials
/// couple two of them. At the design pose every wheel k has a vertical
/// normal force N_k at its contact point c_k = (x_k, 0, z_k). Unknowns: the
/// N_k. Equations (virtual work of the remaining mechanism):
///   1. each passive revolute joint j not in a differential, axis u_j
///      through p_j, subtree S_j:
///        sum_{k in S_j} N_k u_j.((c_k - p_j) x y) = - M_j
///      with M_j the moment about u_j of gravity on S_j (bodies and payloads,
///      -m g y at each CoM) plus the internal torques and actuator forces
///      that act across the joint on S_j;
///      (the RCP: each side bogie a lever about its lateral pivot carrying
///      its front and middle wheels, the rear bogie a lever about its
///      longitudinal pivot carrying the two rear wheels);
///   2. each differential (beta_left + beta_right = 0, so its reaction puts
///      the same moment on both sides): moment(left subtree) - moment(right
///      subtree) = 0 about the axis, with the same terms;
///   3. the whole rover: sum N_k = m g, and moment balance about the world x
///      and z axes through the origin: sum N_k z_k = m g z_G and
///      sum N_k x_k = m g x_G (internal torques and actuators cancel).
/// The system must be square and non-singular (statically determinate);
/// otherwise ComputationError (e.g. a rigid four-wheeled chassis: 4
/// unknowns, 3 equations).
/// Cost: one dense solve of size (number of wheels); microseconds.
///
/// The general case (StaticLoadCase) is the same mechanism in the frame of a
/// plane slope (x along the travel, y normal to the plane): gravity g_W of
/// any direction and, at each contact, a tangential force along x
/// F_k = c_k N_k + f_k besides N_k y (the observative model of Section 3.3
/// on a slope: c_k an equal friction coefficient, f_k a given share of the
/// downhill weight). Every moment above gains the terms of g_W and F_k; the
/// whole-rover equations become sum N_k = -m g_W.y and the moments about
/// x and z through the origin (the force along x holds by the choice of
/// F_k, the moment about y is what the steering would carry).

#include <string>
#include <vector>

#include "rover/rovers/description/RoverDescription.hpp"

namespace rover::description {

struct WheelLoads {
  std::vector<std::string> wheels;  ///< wheel names, description order
  std::vector<double> normal_N;     ///< N_k [N], >= 0 not enforced (a negative one lifts off)
  double weight_N = 0.0;            ///< m g of bodies and payloads [N]
  double residual_N = 0.0;          ///< max |equation residual| [N or N m], a solver check
};

/// The loads of the general case (file comment).
struct StaticLoadCase {
  Vec3 gravity_W = Vec3(0.0, -9.81, 0.0);  ///< in the frame of the plane [m/s^2]
  std::vector<double> friction;            ///< c_k per wheel, or empty (0) [-]
  std::vector<double> tangential_N;        ///< f_k per wheel, or empty (0) [N]
  double t = 0.0;                          ///< time of the internal-torque and actuator shapes [s]
};

/// Loads at time t of the internal-torque and actuator shapes (default 0).
/// `gravity` > 0 [m/s^2].
WheelLoads staticWheelLoads(const RoverDescription& desc, double gravity, double t = 0.0);
/// The general case; `weight_N` is m |g_W|. InputError when friction or
/// tangential_N is neither empty nor one per wheel.
WheelLoads staticWheelLoads(const RoverDescription& desc, const StaticLoadCase& load_case);

/// Normal-force dispersion of the loads, sample standard deviation over the
/// wheels (1/(p-1): THESIS_CH4 A1, the normalization the thesis's reported
/// values match) [N].
double sampleNfd(const WheelLoads& loads);

}  // namespace rover::description
