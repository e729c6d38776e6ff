#include "rover/optimize/design/ReplayableMinimizer.hpp"

#include <nlopt.hpp>

#include "rover/core/Error.hpp"
#include "rover/optimize/nlopt/NloptRun.hpp"

namespace rover::opt {

namespace {
nlopt::algorithm algorithmOf(const std::string& name) {
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  throw InputError("replayMinimizer: unknown algorithm '" + name + "' (neldermead, bobyqa, cobyla, sbplx)");
}

struct ReplayContext {
  const ReplayObjective* objective;
  std::size_t last;
  std::size_t calls = 0;
  bool cut = false;
};
}  // namespace

ReplayOutcome replayMinimizer(const ReplayableMinimizerOptions& o, std::size_t last, const ReplayObjective& objective) {
  const std::size_t n = o.start.size();
  if (n == 0 || o.lower.size() != n || o.upper.size() != n)
    throw InputError("replayMinimizer: start, lower and upper need the same non-zero size");
  if (o.max_evaluations < 1) throw InputError("replayMinimizer: max_evaluations must be >= 1");
  std::vector<double> step(n), xtol(n, o.x_tolerance_abs), x = o.start;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(o.lower[i] < o.upper[i]) || o.start[i] < o.lower[i] || o.start[i] > o.upper[i])
      throw InputError("replayMinimizer: variable " + std::to_string(i) + ": need lower < upper and start inside");
    step[i] = o.initial_step_fraction * (o.upper[i] - o.lower[i]);
  }
  nlopt::opt opt(algorithmOf(o.algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(o.lower);
  opt.set_upper_bounds(o.upper);
  opt.set_initial_step(step);
  opt.set_xtol_abs(xtol);
  opt.set_ftol_abs(o.f_tolerance_abs);
  opt.set_maxeval(o.max_evaluations);
  ReplayContext ctx{&objective, last};
  opt.set_min_objective(
      [](const std::vector<double>& xv, std::vector<double>&, void* data) -> double {
        ReplayContext& c = *static_cast<ReplayContext*>(data);
        if (c.calls > c.last) {
          c.cut = true;
          throw nlopt::forced_stop();
        }
        const std::optional<double> f = (*c.objective)(c.calls, xv);
        if (!f) {
          c.cut = true;
          throw nlopt::forced_stop();
        }
        ++c.calls;
        return *f;
      },
      &ctx);
  ReplayOutcome out;
  double f = 0.0;
  const NloptOutcome r = runNlopt(opt, x, f);
  out.stop = r.name();
  out.stopped_by_caller = ctx.cut;
  out.calls = ctx.calls;
  out.x = x;
  out.f = f;
  return out;
}

}  // namespace rover::opt
