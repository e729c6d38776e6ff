#pragma once
/// \file BoundedSearch.hpp
/// The local phase of a bounded design search (issue 16, items 3-4; the
/// global screening is a Sweep::latinHypercube evaluated by the sweep
/// runner): a derivative-free minimization from the best screening point
/// (NLopt BOBYQA:
/// bound constraints only, a quadratic trust-region model; the objectives of
/// the design studies are solves of a model without derivatives).
///
/// Constraints are the caller's: an infeasible design (a failed solve, a
/// wheel lifting off, a motor over its torque limit) returns a value worse
/// than every feasible one (a penalty), which BOBYQA treats as a cliff and
/// steps back from. Thread safety: none needed (one run per call).

#include <functional>
#include <vector>

namespace rover::opt {

struct LocalSearchOptions {
  int max_evaluations = 60;
  /// Stop when a step changes every variable by less than this fraction of
  /// its range [-] (NLopt xtol_abs = x_rel_tolerance * (hi - lo)).
  double x_rel_tolerance = 1e-3;
  /// Initial trust-region step as a fraction of the range [-].
  double initial_step = 0.1;
};

struct LocalSearchResult {
  std::vector<double> x;  ///< the best point evaluated
  double f = 0.0;         ///< its value
  int evaluations = 0;
  const char* stop = "";  ///< NLopt's result name
};

/// Minimizes f over [lo, hi] from x0 with BOBYQA. f is called with a point
/// inside the box; it must return a finite value (a penalty for an
/// infeasible design). The best point is tracked here (BOBYQA's last point
/// need not be its best), so the answer is never worse than f(x0).
LocalSearchResult localBoundedSearch(const std::function<double(const std::vector<double>&)>& f,
                                     std::vector<double> x0, const std::vector<double>& lo,
                                     const std::vector<double>& hi, const LocalSearchOptions& options);

}  // namespace rover::opt
