#pragma once
/// \file CentreOfMassOptimizer.hpp
/// The centre-of-mass position that equalizes the normal reactions of the
/// observative model at a given forward acceleration (Section 3.5: "the values
/// of b_1 and b_2 that provide a uniform force distribution can be found"
/// from Eqs. 3.25-3.26). Two design variables:
///   Offset           G of the main body moved along the body axis, offset d
///                    forward of the axles' midpoint (withCentreOfMassOffset);
///   PayloadPosition  the movable payload's x (RoverDescription::roverWithPayloadAt),
///                    the reconfiguration of the Juno experiment.
///
/// NLopt 2.7.1, SLSQP on  minimize (lambda_v1 - lambda_v2)^2 / W^2  over the
/// variable within bounds (W the weight), gradient by central differences;
/// the reactions come from Eq. (3.19) through the engine. The objective is a
/// quadratic in either variable (lambda_v is affine in b_1, b_2, Eqs.
/// 3.25-3.26), so SLSQP converges in a few iterations.
///
/// Closed form (for checks): lambda_v1 = lambda_v2 when
///   d* = a [m_b (h + r) + 2 m_w r + 2 I_w / r] / (m_b g),
/// G ahead of the midpoint to carry the load transfer of the acceleration.
///
/// Thread safety: one nlopt::opt per call.

#include <string>

#include "rover/rovers/PlanarRoverFile.hpp"

namespace rover::opt {

enum class BalanceVariable { Offset, PayloadPosition };
const char* toString(BalanceVariable v);

struct BalanceOptions {
  double lower = 0.0;            ///< bounds of the variable [m]
  double upper = 0.0;
  double x_tolerance = 1e-12;    ///< absolute, on the variable [m]
  int max_evaluations = 2000;
};

struct BalanceOptimum {
  double value = 0.0;               ///< the variable at the optimum [m]
  double normal_difference = 0.0;   ///< lambda_v1 - lambda_v2 there [N]
  rovers::PlanarRoverParameters rover;  ///< the rover at the optimum
  int evaluations = 0;
  std::string status;
};

/// Throws InputError on bad bounds or a payload variable without payload,
/// ComputationError when NLopt fails.
BalanceOptimum equalizeNormalReactions(const rovers::RoverDescription& rover, BalanceVariable variable,
                                       double acceleration, const BalanceOptions& options);

/// The rover for a value of the variable.
rovers::PlanarRoverParameters balanceDesign(const rovers::RoverDescription& rover, BalanceVariable variable,
                                            double value);

/// Default bounds: the offset within +-(L/2) x 0.95 of the combined rover,
/// the payload anywhere that keeps G within the same band.
BalanceOptions defaultBalanceBounds(const rovers::RoverDescription& rover, BalanceVariable variable);

/// Closed-form offset d* of the file comment.
double balancingOffset(const rovers::PlanarRoverParameters& rover, double acceleration);

/// Fine-sweep check: the value among `count` evenly spaced points of
/// [lower, upper] (ends included) with the smallest |lambda_v1 - lambda_v2|.
struct BalanceGridBest {
  double value = 0.0;
  double normal_difference = 0.0;
  double spacing = 0.0;
};
BalanceGridBest sweepNormalBalance(const rovers::RoverDescription& rover, BalanceVariable variable,
                                   double acceleration, const BalanceOptions& options, int count);

}  // namespace rover::opt
