#include "rover/rovers/quasistatic/ClimbableSlope.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "rover/core/Error.hpp"

namespace rover::quasistatic {

ClimbableSlope maxClimbableSlopeQuasiStatic(const description::RoverDescription& desc,
                                            const QuasiStaticScenario& scenario,
                                            const ClimbableSlopeOptions& options) {
  if (!(options.max_slope_deg > 0.0 && options.max_slope_deg < 60.0))
    throw InputError("maxClimbableSlopeQuasiStatic: max_slope_deg must lie in (0, 60)");
  if (!(options.tolerance_deg > 0.0)) throw InputError("maxClimbableSlopeQuasiStatic: tolerance_deg must be > 0");
  if (!(options.slip_limit > 0.0 && options.slip_limit <= 1.0))
    throw InputError("maxClimbableSlopeQuasiStatic: slip_limit must lie in (0, 1]");
  ClimbableSlope out;
  std::string last_reason;
  // A failed steady state is the answer "not climbable" here, not an error:
  // ComputationError carries why (slides back, lift-off, no convergence).
  auto climb = [&](double slope) -> std::optional<QuasiStaticResult> {
    QuasiStaticScenario s = scenario;
    s.slope_deg = slope;
    ++out.solves;
    try {
      QuasiStaticResult r = solveQuasiStatic(desc, s);
      if (r.rover_slip < options.slip_limit) return r;
      last_reason = "rover slip " + std::to_string(r.rover_slip) + " >= " + std::to_string(options.slip_limit);
    } catch (const ComputationError& e) {
      last_reason = e.what();
    }
    return std::nullopt;
  };
  std::optional<QuasiStaticResult> at_lo = climb(0.0);
  if (!at_lo) throw ComputationError("maxClimbableSlopeQuasiStatic: no climbable steady state on flat ground: " + last_reason);
  double lo = 0.0, hi = options.max_slope_deg;
  if (std::optional<QuasiStaticResult> at_hi = climb(hi)) {
    out.slope_deg = out.upper_deg = hi;
    out.bracket_limited = true;
    out.state = std::move(*at_hi);
    return out;
  }
  while (hi - lo > options.tolerance_deg) {
    const double mid = 0.5 * (lo + hi);
    if (std::optional<QuasiStaticResult> r = climb(mid)) {
      lo = mid;
      at_lo = std::move(r);
    } else {
      hi = mid;
    }
  }
  out.slope_deg = lo;
  out.upper_deg = hi;
  out.state = std::move(*at_lo);
  return out;
}

}  // namespace rover::quasistatic
