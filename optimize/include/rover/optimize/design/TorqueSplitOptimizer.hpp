#pragma once
/// \file TorqueSplitOptimizer.hpp
/// The torque ratio alpha = T_2 / T_1 (Eq. 3.43) that minimizes the virtual
/// friction coefficient of Section 2.4 on the observative model: the largest
/// ratio |lambda_u / lambda_v| over the wheels at a given forward
/// acceleration (the friction the soil must supply for the manoeuvre
/// without slip; Lamon et al.'s criterion [77], Section 3.1).
///
/// NLopt 2.7.1, COBYLA on the epigraph form (smooth constraints in place of
/// the non-smooth max):
///     minimize t over (u = ln alpha, t)
///     subject to  +-lambda_ui(alpha) / lambda_vi - t <= 0,  i = 1, 2
///                 ln alpha_min <= u <= ln alpha_max
/// (log scale: alpha = 0.1 and alpha = 10 are symmetric choices of which axle
/// gets more torque). The reactions come from Eq. (3.19) through the engine
/// (rover::rovers::observativeReactions).
///
/// Closed form (for checks): lambda_v does not depend on alpha (Eqs. 3.25-3.26)
/// and, with m' = m_b + 2 m_w + k, k = I_w / r^2, Eqs. (3.23)-(3.24) give
/// lambda_u1 = (m' - alpha k) a/(1 + alpha), lambda_u2 = (alpha m' - k) a/(1 + alpha);
/// for a > 0 their sum is positive and the optimum is where the two ratios
/// are equal: alpha* = (m' N_2 + k N_1) / (m' N_1 + k N_2) (N_i = lambda_vi);
/// without wheel inertia alpha* = N_2 / N_1, torque in proportion to load.
///
/// Thread safety: one nlopt::opt per call (nothing shared).

#include <string>

#include "rover/rovers/ObservativeModel.hpp"

namespace rover::opt {

struct TorqueSplitOptions {
  double alpha_min = 0.05;
  double alpha_max = 20.0;
  double x_tolerance = 1e-10;  ///< absolute tolerance on ln alpha
  int max_evaluations = 5000;
};

struct TorqueSplitOptimum {
  double alpha = 0.0;
  double virtual_friction = 0.0;  ///< max_i |lambda_ui / lambda_vi| at alpha
  rovers::ObservativeReactions reactions;
  int evaluations = 0;
  std::string status;             ///< NLopt's result
};

/// Throws InputError for bad bounds or a = 0 (every alpha is optimal), and
/// ComputationError when NLopt fails or a wheel lifts off (lambda_v <= 0).
TorqueSplitOptimum minimizeVirtualFriction(const rovers::PlanarRoverParameters& rover, double acceleration,
                                           const TorqueSplitOptions& options = {});

/// The closed-form optimum alpha* of the file comment (Eqs. 3.23-3.26).
double equalFrictionAlpha(const rovers::PlanarRoverParameters& rover, double acceleration);

/// The best of `count` log-spaced alphas in [alpha_min, alpha_max] (ends
/// included): the fine-sweep check of the optimizer. `spacing` is the grid
/// step in ln alpha.
struct TorqueSplitGridBest {
  double alpha = 0.0;
  double virtual_friction = 0.0;
  double spacing = 0.0;
};
TorqueSplitGridBest sweepVirtualFriction(const rovers::PlanarRoverParameters& rover, double acceleration,
                                         const TorqueSplitOptions& options, int count);

}  // namespace rover::opt
