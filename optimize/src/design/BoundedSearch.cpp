#include "rover/optimize/design/BoundedSearch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rover/core/Error.hpp"
#include "rover/optimize/nlopt/NloptRun.hpp"

namespace rover::opt {

namespace {
struct SearchContext {
  const std::function<double(const std::vector<double>&)>* f;
  LocalSearchResult* best;
};
double trampoline(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // BOBYQA is derivative-free
  auto* c = static_cast<SearchContext*>(data);
  std::vector<double> p(x, x + n);
  const double v = (*c->f)(p);
  ++c->best->evaluations;
  if (v < c->best->f) {
    c->best->f = v;
    c->best->x = p;
  }
  return v;
}
}  // namespace

LocalSearchResult localBoundedSearch(const std::function<double(const std::vector<double>&)>& f,
                                     std::vector<double> x0, const std::vector<double>& lo,
                                     const std::vector<double>& hi, const LocalSearchOptions& options) {
  if (x0.empty() || x0.size() != lo.size() || lo.size() != hi.size())
    throw Error("localBoundedSearch: x0 and bounds of different or zero size");
  LocalSearchResult best;
  best.f = std::numeric_limits<double>::infinity();
  for (std::size_t d = 0; d < x0.size(); ++d) x0[d] = std::clamp(x0[d], lo[d], hi[d]);
  SearchContext ctx{&f, &best};
  // BOBYQA needs n >= 2 (it builds a quadratic model on 2n+1 points); NLopt
  // accepts n = 1 for it, but a one-dimensional trust region is fine too.
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(x0.size()));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  std::vector<double> xtol(x0.size()), step(x0.size());
  for (std::size_t d = 0; d < x0.size(); ++d) {
    const double range = hi[d] - lo[d];
    xtol[d] = options.x_rel_tolerance * range;
    // Initial step inside the box from x0 (BOBYQA requires room on one side).
    step[d] = options.initial_step * range;
  }
  opt.set_xtol_abs(xtol);
  opt.set_initial_step(step);
  opt.set_maxeval(std::max(options.max_evaluations, 1));
  opt.set_min_objective(trampoline, &ctx);
  double fx = 0.0;
  const NloptOutcome out = runNlopt(opt, x0, fx);
  best.stop = out.name();
  if (best.evaluations == 0) {  // NLopt refused before any call: evaluate x0 so the answer is defined
    best.x = x0;
    best.f = f(x0);
    best.evaluations = 1;
  }
  return best;
}

}  // namespace rover::opt
