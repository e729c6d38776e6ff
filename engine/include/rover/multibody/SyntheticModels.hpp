#pragma once
/// \file SyntheticModels.hpp
/// Two generated mechanisms used by the benchmarks and tests of the engine's
/// cost and scaling (they are not models of a specific vehicle).
///
/// Pendulum chain (buildChain): n identical rods (mass 1 kg, length 0.2 m,
/// 0.02 m square section) joined end to end by revolute joints about the
/// world z axis, the first pinned to the world at the origin; initially
/// straight and at rest at `angle` from the downward vertical (gravity
/// -9.81 m/s^2 along y). 5n equations, no redundancy.
///
/// Rover-like tree (buildRoverLikeTree): 28 bodies with the RCP topology of
/// Section 4.5 -- a main body, three bogies (two side bogies pivoting about
/// the lateral axis y, a rear bogie pivoting about the longitudinal axis x)
/// and six legs of four bodies each (steering drive, walking drive, traction
/// drive, wheel, r = 0.175 m) -- standing on the flat rigid ground z = 0 with
/// gravity -9.81 m/s^2 along z. The 183 equations:
///   27 revolute joints x 5                                        = 135
///      (body-bogie x3, bogie-steering drive x6, steering joint x6,
///       walking joint x6, wheel joint x6)
///   12 rheonomic locks: wheel joints (rate wheel_rate(t)) and
///      steering joints (rate 0), velocity level                    =  12
///   12 rigid locks: bogie-steering drive and walking joints, which
///      are rigid in the RCP ("connected rigidly", "walking joints
///      are locked"), holonomic                                     =  12
///    6 rigid wheel-ground contacts x 4 (no penetration, two no-slip
///      rows, no tilt)                                              =  24
///                                                             total  183
/// The wheels close six loops through the ground; with the legs locked the
/// contacts leave no free motion besides the prescribed driving, and 15 of
/// the 183 equations are redundant (rank 168), which only the penalty and
/// augmented Lagrangian formulations accept. Total mass 126 kg, 1.2 m x 0.9 m.

#include "rover/multibody/MultibodySystem.hpp"

namespace rover::mbd {

/// Appends the pendulum chain of n rods and finalizes the system.
void buildChain(MultibodySystem& system, int n, double angle = 0.5235987755982988);

struct RoverLikeTreeOptions {
  /// Prescribed wheel joint rate [rad/s]: rate (1 + modulation sin(2 pi f t)),
  /// so that the rover (forward speed r x rate) speeds up and slows down.
  double wheel_rate = 1.0;
  double modulation = 0.5;
  double frequency = 0.5;  ///< [Hz]
  /// The rigid ground plane of the wheel contacts (default z = 0). The bodies
  /// are always placed for flat ground; with another plane, solve the
  /// position problem to put the rover on it.
  Vec3 ground_point = Vec3::Zero();
  Vec3 ground_normal = Vec3::UnitZ();
};

/// Builds the 28-body, 183-equation rover-like tree and finalizes the system.
void buildRoverLikeTree(MultibodySystem& system, const RoverLikeTreeOptions& options = {});

}  // namespace rover::mbd
