#pragma once
/// \file GoldenSection.hpp
/// Golden-section search for the maximum of a function of one variable that
/// is unimodal on [a, b]. Used where a bracket is known and derivatives are
/// not (a drawbar-pull envelope, a total along one angle of the load
/// simplex): each iteration shrinks the bracket by 0.618 with one new
/// evaluation, so 40 iterations take a 1 N range to ~1e-8.

#include <cmath>

namespace rover::opt {

/// The argmax of f on [a, b] after `iterations` reductions: the midpoint of
/// the final bracket. f may return -infinity for infeasible probes.
template <class F>
double goldenSectionMax(F&& f, double a, double b, int iterations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < iterations; ++it) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace rover::opt
