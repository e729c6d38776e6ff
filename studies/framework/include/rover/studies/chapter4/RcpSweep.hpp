#pragma once
/// \file RcpSweep.hpp
/// The Chapter 3 one-variable studies (alpha_sweep, radius_sweep, com_sweep)
/// generalized to a 3-D rover description (default the RCP): rcp_alpha_sweep,
/// rcp_radius_sweep, rcp_com_sweep share this sweep (issue 16). Per value of
/// the swept variable, three models of the same design on the same slope:
///   observative  rigid-slope statics with the friction-coefficient view
///                (RcpModels.hpp observativeLoads; torque split: the shares;
///                otherwise equal friction coefficients), columns obs_*;
///   quasi-static solveQuasiStatic (description drive) or solveTorqueSplit
///                (variable torque_ratio), columns qs_*;
///   dynamic      at `dynamic_points` values spread over the list (first,
///                last, evenly between): the rover_sim run of RoverRuns.hpp
///                (torque split: the wheels under constant internal torques at
///                the quasi-static torques, the body speed prescribed), columns
///                dyn_* (nan elsewhere).
/// A design without a quasi-static steady state is an ok row with
/// qs_steady = 0 and nan qs_* values (an infeasible design, not a failed run).
/// Report: trend_agreement.csv (Spearman rank correlation of each
/// indicator-quantity pair over the rows where both are finite, with the sign
/// the physics leads one to expect), plots of the per-axle normal forces, slip,
/// NFD and energy per metre against the variable.

#include <string>
#include <vector>

#include "rover/studies/Study.hpp"

namespace rover::study::chapter4 {

struct RcpSweepSpec {
  std::string variable;               ///< "torque_ratio" or a description design parameter
  std::string variable_label;         ///< axis label with unit
  std::vector<double> values;         ///< default sweep values
  double slope_deg = 5.0;             ///< default slope
  std::vector<std::string> design;    ///< default fixed assignments "name=value"
  bool log_x = false;
  double value_min = 0.0, value_max = 0.0;  ///< plausible range of the values (the parameter's own range)
};

void declareRcpSweep(Parameters& p, const RcpSweepSpec& spec);
Plan planRcpSweep(const Parameters& p, const RcpSweepSpec& spec);
void reportRcpSweep(Report& r, const RcpSweepSpec& spec);

/// The trend pairs (indicator column, quantity column, expected sign) every
/// rcp_*_sweep writes to trend_agreement.csv.
struct RcpTrendPair {
  std::string name, indicator, quantity;
  int expected_sign;  ///< +1 / -1
};
std::vector<RcpTrendPair> rcpTrendPairs();

}  // namespace rover::study::chapter4
