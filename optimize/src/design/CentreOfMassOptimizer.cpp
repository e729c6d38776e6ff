#include "rover/optimize/design/CentreOfMassOptimizer.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "rover/core/Error.hpp"
#include "rover/optimize/nlopt/NloptRun.hpp"
#include "rover/rovers/ObservativeModel.hpp"

namespace rover::opt {

const char* toString(BalanceVariable v) {
  return v == BalanceVariable::Offset ? "offset" : "payload";
}

rovers::PlanarRoverParameters balanceDesign(const rovers::RoverDescription& rover, BalanceVariable variable,
                                            double value) {
  if (variable == BalanceVariable::Offset) return rovers::withCentreOfMassOffset(rover.rover(), value);
  if (!(rover.payload.mass > 0.0))
    throw InputError(rover.source, 0, "payload", "the payload variable needs a rover with a payload");
  return rover.roverWithPayloadAt(value);
}

BalanceOptions defaultBalanceBounds(const rovers::RoverDescription& rover, BalanceVariable variable) {
  const rovers::PlanarRoverParameters c = rover.rover();
  const double band = 0.95 * 0.5 * c.wheelbase();
  BalanceOptions o;
  if (variable == BalanceVariable::Offset) {
    o.lower = -band;
    o.upper = band;
  } else {
    if (!(rover.payload.mass > 0.0))
      throw InputError(rover.source, 0, "payload", "the payload variable needs a rover with a payload");
    // Combined offset = base offset + m_p x_p / (m_base + m_p).
    const double m = rover.base.body_mass + rover.payload.mass;
    const double d0 = rover.base.centreOfMassOffset();
    o.lower = (-band - d0) * m / rover.payload.mass;
    o.upper = (band - d0) * m / rover.payload.mass;
  }
  return o;
}

double balancingOffset(const rovers::PlanarRoverParameters& p, double a) {
  const double r = p.wheel_radius;
  return a * (p.body_mass * (p.h + r) + 2.0 * p.wheel_mass * r + 2.0 * p.wheel_inertia / r) /
         (p.body_mass * p.gravity);
}

namespace {

struct BalanceContext {
  const rovers::RoverDescription* rover;
  BalanceVariable variable;
  double acceleration;
  double weight;
  double step;
  int evaluations = 0;
  double difference(double x) {
    ++evaluations;
    // Eq. (3.19); alpha does not enter the normal reactions (Eqs. 3.25-3.26).
    return rovers::observativeReactions(balanceDesign(*rover, variable, x), 1.0, acceleration).normalDifference();
  }
};

double balanceObjective(unsigned, const double* x, double* grad, void* data) {
  auto* c = static_cast<BalanceContext*>(data);
  const double d = c->difference(x[0]) / c->weight;
  if (grad) {
    const double dp = c->difference(x[0] + c->step) / c->weight;
    const double dm = c->difference(x[0] - c->step) / c->weight;
    grad[0] = (dp * dp - dm * dm) / (2.0 * c->step);
  }
  return d * d;
}

void checkBounds(const BalanceOptions& o) {
  if (!(o.upper > o.lower) || !std::isfinite(o.lower) || !std::isfinite(o.upper))
    throw InputError("equalizeNormalReactions: need finite bounds lower < upper");
}

}  // namespace

BalanceOptimum equalizeNormalReactions(const rovers::RoverDescription& rover, BalanceVariable variable,
                                       double acceleration, const BalanceOptions& o) {
  checkBounds(o);
  const rovers::PlanarRoverParameters c = rover.rover();
  BalanceContext ctx{&rover, variable, acceleration, c.totalMass() * c.gravity, 1e-6 * (o.upper - o.lower)};
  nlopt::opt opt(nlopt::LD_SLSQP, 1);
  opt.set_min_objective(balanceObjective, &ctx);
  opt.set_lower_bounds({o.lower});
  opt.set_upper_bounds({o.upper});
  opt.set_xtol_abs({o.x_tolerance});
  opt.set_ftol_abs(1e-30);
  opt.set_maxeval(o.max_evaluations);
  std::vector<double> x = {0.5 * (o.lower + o.upper)};
  double f = 0.0;
  // ROUNDOFF_LIMITED counts as converged (machine precision); the point is
  // evaluated again below.
  const nlopt::result result = optimizeOrThrow(opt, x, f, "equalizeNormalReactions");
  BalanceOptimum out;
  out.value = x[0];
  out.rover = balanceDesign(rover, variable, x[0]);
  out.normal_difference = rovers::observativeReactions(out.rover, 1.0, acceleration).normalDifference();
  out.evaluations = ctx.evaluations;
  out.status = nloptResultName(result);
  return out;
}

BalanceGridBest sweepNormalBalance(const rovers::RoverDescription& rover, BalanceVariable variable,
                                   double acceleration, const BalanceOptions& o, int count) {
  checkBounds(o);
  if (count < 2) throw InputError("sweepNormalBalance: need at least 2 points");
  BalanceGridBest best;
  best.spacing = (o.upper - o.lower) / (count - 1);
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const double x = k == count - 1 ? o.upper : o.lower + k * best.spacing;
    const double d =
        rovers::observativeReactions(balanceDesign(rover, variable, x), 1.0, acceleration).normalDifference();
    if (std::abs(d) < smallest) {
      smallest = std::abs(d);
      best.value = x;
      best.normal_difference = d;
    }
  }
  return best;
}

}  // namespace rover::opt
