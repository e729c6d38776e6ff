#include "rover/optimize/design/TorqueSplitOptimizer.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "rover/core/Error.hpp"
#include "rover/optimize/nlopt/NloptRun.hpp"

namespace rover::opt {
namespace {

struct SplitContext {
  const rovers::PlanarRoverParameters* rover = nullptr;
  double acceleration = 0.0;
  double last_u = std::numeric_limits<double>::quiet_NaN();
  rovers::ObservativeReactions last;
  int evaluations = 0;

  // Eq. (3.19) at alpha = e^u, cached: the four constraints share it.
  const rovers::ObservativeReactions& at(double u) {
    if (u != last_u) {
      last = rovers::observativeReactions(*rover, std::exp(u), acceleration);
      last_u = u;
      ++evaluations;
      for (double n : last.normal)
        if (!(n > 0.0)) throw ComputationError("minimizeVirtualFriction: a wheel lifts off (lambda_v <= 0)");
    }
    return last;
  }
};

struct ConstraintData {
  SplitContext* context;
  int wheel;
  double sign;
};

double objective(unsigned, const double* x, double* grad, void*) {
  if (grad) {
    grad[0] = 0.0;
    grad[1] = 1.0;
  }
  return x[1];
}

// +-lambda_ui / lambda_vi - t <= 0 (the epigraph of the virtual friction).
double frictionConstraint(unsigned, const double* x, double* grad, void* data) {
  auto* d = static_cast<ConstraintData*>(data);
  const rovers::ObservativeReactions& r = d->context->at(x[0]);
  if (grad) throw Error("frictionConstraint: COBYLA needs no gradient");
  return d->sign * r.tangential[d->wheel] / r.normal[d->wheel] - x[1];
}

void checkBounds(const TorqueSplitOptions& o) {
  if (!(o.alpha_min > 0.0) || !(o.alpha_max > o.alpha_min) || !std::isfinite(o.alpha_max))
    throw InputError("torque split: need 0 < alpha_min < alpha_max");
}

}  // namespace

TorqueSplitOptimum minimizeVirtualFriction(const rovers::PlanarRoverParameters& rover, double acceleration,
                                           const TorqueSplitOptions& o) {
  checkBounds(o);
  if (acceleration == 0.0 || !std::isfinite(acceleration))
    throw InputError("minimizeVirtualFriction: the acceleration must be finite and non-zero "
                     "(at a = 0 no traction is needed and every alpha is optimal)");
  SplitContext ctx;
  ctx.rover = &rover;
  ctx.acceleration = acceleration;
  nlopt::opt opt(nlopt::LN_COBYLA, 2);
  opt.set_min_objective(objective, nullptr);
  ConstraintData data[4] = {{&ctx, 0, 1.0}, {&ctx, 0, -1.0}, {&ctx, 1, 1.0}, {&ctx, 1, -1.0}};
  for (auto& d : data) opt.add_inequality_constraint(frictionConstraint, &d, 0.0);
  opt.set_lower_bounds({std::log(o.alpha_min), 0.0});
  opt.set_upper_bounds({std::log(o.alpha_max), HUGE_VAL});
  opt.set_xtol_abs({o.x_tolerance, o.x_tolerance});
  opt.set_maxeval(o.max_evaluations);
  opt.set_initial_step({0.5, 0.1});
  // Start at alpha = 1 on the epigraph boundary.
  std::vector<double> x = {0.0, ctx.at(0.0).virtualFriction()};
  double f = 0.0;
  const nlopt::result result = optimizeOrThrow(opt, x, f, "minimizeVirtualFriction");
  TorqueSplitOptimum out;
  out.alpha = std::exp(x[0]);
  out.reactions = rovers::observativeReactions(rover, out.alpha, acceleration);
  out.virtual_friction = out.reactions.virtualFriction();
  out.evaluations = ctx.evaluations;
  out.status = nloptResultName(result);
  return out;
}

double equalFrictionAlpha(const rovers::PlanarRoverParameters& p, double acceleration) {
  const rovers::ObservativeReactions r = rovers::closedFormReactions(p, 1.0, acceleration);
  const double k = p.wheel_inertia / (p.wheel_radius * p.wheel_radius);
  const double m = p.totalMass() + k;
  const double N1 = r.normal[0], N2 = r.normal[1];
  return (m * N2 + k * N1) / (m * N1 + k * N2);
}

TorqueSplitGridBest sweepVirtualFriction(const rovers::PlanarRoverParameters& rover, double acceleration,
                                         const TorqueSplitOptions& o, int count) {
  checkBounds(o);
  if (count < 2) throw InputError("sweepVirtualFriction: need at least 2 points");
  const double u0 = std::log(o.alpha_min), u1 = std::log(o.alpha_max);
  TorqueSplitGridBest best;
  best.virtual_friction = std::numeric_limits<double>::infinity();
  best.spacing = (u1 - u0) / (count - 1);
  for (int k = 0; k < count; ++k) {
    const double u = k == count - 1 ? u1 : u0 + k * best.spacing;
    const double alpha = std::exp(u);
    const double mu = rovers::observativeReactions(rover, alpha, acceleration).virtualFriction();
    if (mu < best.virtual_friction) {
      best.virtual_friction = mu;
      best.alpha = alpha;
    }
  }
  return best;
}

}  // namespace rover::opt
