#include "rover/optimize/design/RankCorrelation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "rover/core/Error.hpp"

namespace rover::opt {

std::vector<double> averageRanks(std::span<const double> x) {
  const std::size_t n = x.size();
  for (double v : x)
    if (!std::isfinite(v)) throw InputError("averageRanks: values must be finite");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && x[order[j]] == x[order[i]]) ++j;
    // Positions i..j-1 hold equal values: ranks i+1..j, mean (i + 1 + j) / 2.
    const double r = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) rank[order[k]] = r;
    i = j;
  }
  return rank;
}

double spearman(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw InputError("spearman: the two samples have different sizes");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = x.size();
  const std::vector<double> rx = averageRanks(x), ry = averageRanks(y);
  if (n < 2) return nan;
  const double mean = 0.5 * static_cast<double>(n + 1);  // mean of fractional ranks
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = rx[i] - mean, dy = ry[i] - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0.0 || syy == 0.0) return nan;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace rover::opt
