#pragma once
/// \file ClimbableSlope.hpp
/// The steepest slope a rover climbs in the quasi-static model (issue 16,
/// item 5, objective max_slope): bisection on the slope angle of
/// solveQuasiStatic. A slope is climbable when the steady state exists (no
/// ComputationError: the rover does not slide back, no wheel lifts off,
/// Newton converges) and its rover slip is below `slip_limit` (0.9: beyond
/// it the rover barely advances, the usual "maximum slope" criterion of slip
/// curves; the thesis gives no number, documented choice).
///
/// Assumption: climbability is monotone in the slope (true for the
/// Wong-Reece wheel on a plane, where both the slip and the load transfer grow
/// with the slope); a non-monotone design would give one of its boundaries.

#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"

namespace rover::quasistatic {

struct ClimbableSlopeOptions {
  double slip_limit = 0.9;       ///< rover slip strictly below this counts as climbing [-]
  double max_slope_deg = 45.0;   ///< upper end of the bracket [deg]
  double tolerance_deg = 0.01;   ///< bracket width at the stop [deg]
};

struct ClimbableSlope {
  double slope_deg = 0.0;     ///< steepest climbable slope found (lower end of the final bracket) [deg]
  double upper_deg = 0.0;     ///< the upper end: first slope found not climbable (max_slope_deg if none) [deg]
  bool bracket_limited = false;  ///< climbable up to max_slope_deg (the true limit may be higher)
  QuasiStaticResult state;    ///< the steady state at slope_deg
  int solves = 0;             ///< solveQuasiStatic calls
};

/// Bisection from [0, max_slope_deg] on scenario (its slope_deg ignored).
/// ComputationError when the rover cannot even move on flat ground (slope 0
/// not climbable); InputError as solveQuasiStatic or for bad options.
ClimbableSlope maxClimbableSlopeQuasiStatic(const description::RoverDescription& desc,
                                            const QuasiStaticScenario& scenario,
                                            const ClimbableSlopeOptions& options = {});

}  // namespace rover::quasistatic
