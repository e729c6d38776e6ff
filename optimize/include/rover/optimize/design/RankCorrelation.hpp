#pragma once
/// \file RankCorrelation.hpp
/// Spearman's rank correlation coefficient, the trend-agreement measure of
/// the Chapter 3 studies: +1 when two quantities rise and fall together
/// (whatever their scales or the shape of the relation), -1 when one rises
/// as the other falls, about 0 without a monotone relation.
///
/// Ties get the average of the ranks they span (the "fractional ranking"),
/// and the coefficient is then the Pearson correlation of the ranks, which is
/// the exact Spearman coefficient with ties (the textbook shortcut
/// 1 - 6 sum d^2 / (n (n^2 - 1)) holds only without ties).
///
/// Cost: O(n log n); no allocation beyond the rank vectors.

#include <span>
#include <vector>

namespace rover::opt {

/// Fractional ranks 1..n of x: ties share the mean of the ranks they span.
/// Throws InputError if a value is not finite.
std::vector<double> averageRanks(std::span<const double> x);

/// Spearman's rho of x and y (equal sizes). Returns NaN when it is undefined:
/// fewer than two points, or all x (or all y) equal. Throws InputError on
/// different sizes or a non-finite value.
double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace rover::opt
