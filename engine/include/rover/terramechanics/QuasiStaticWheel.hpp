#pragma once
/// \file QuasiStaticWheel.hpp
/// Steady state of the rigidly guided wheel of Section 4.3.1 (the single-wheel
/// test bed): given the vertical load W and the slip i, find the sinkage z at
/// which F_n(z) = W, then report F_D, T_r and the rest.
///
/// Method: Newton on F_n(z) - W with the exact derivative of the discrete model
/// (forward-mode dual numbers through ContactPatch.hpp), safeguarded by a
/// bracket [z_lo, z_hi] that every iterate keeps: a Newton step that leaves
/// the bracket is replaced by bisection. Start: Bekker's flat-plate estimate.
/// Converged when |F_n - W| <= load_tolerance * W (default 1e-10).

#include "rover/terramechanics/WongReeceWheel.hpp"

namespace rover::terra {

struct QuasiStaticOptions {
  double load_tolerance = 1e-10;  ///< relative tolerance on F_n - W [-]
  int max_iterations = 60;
};

struct QuasiStaticResult {
  double load = 0.0;   ///< W [N]
  double slip = 0.0;   ///< i [-]
  double sinkage = 0.0;  ///< z [m]
  WheelForces forces;  ///< at (z, i); forces.normal == W within tolerance
  int iterations = 0;
};

/// Largest load the soil carries at slip i before the sinkage reaches the
/// effective radius (F_n at z = r) [N].
double loadCapacity(const WongReeceWheel& wheel, double slip);

/// Solves the steady state. Throws InputError when W <= 0 (or not finite) or
/// slip is outside [-1, 1]; ComputationError when the soil cannot carry W
/// before z reaches r, or Newton/bisection fails to converge.
QuasiStaticResult solveQuasiStatic(const WongReeceWheel& wheel, double load, double slip,
                                   const QuasiStaticOptions& options = {});

/// F_n(z) and dF_n/dz at slip i (exact derivative of the discrete model).
void normalForceAndDerivative(const WongReeceWheel& wheel, double z, double slip, double& Fn, double& dFn_dz);

}  // namespace rover::terra
