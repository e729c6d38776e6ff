#pragma once
/// \file StudentT.hpp
/// Student's t distribution, for the confidence intervals of a least-squares
/// fit with N - p degrees of freedom: written here rather than adding a
/// statistics dependency.
///
/// Method. CDF through the regularized incomplete beta function,
///   F(t; nu) = 1 - I_x(nu/2, 1/2) / 2,  x = nu / (nu + t^2),  for t >= 0,
/// with I_x evaluated by its continued fraction (modified Lentz, relative
/// tolerance 1e-15, using I_x(a,b) = 1 - I_{1-x}(b,a) on the slowly converging
/// side). The quantile solves F(t) = p by Newton steps on the density,
/// safeguarded by a bisection bracket. Accuracy: |F - p| <= 1e-14 at the
/// returned t; the tests compare with the closed forms for nu = 1, 2 and with
/// published 97.5 % quantiles to 1e-9.

namespace rover::ident {

/// Regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double regularizedIncompleteBeta(double a, double b, double x);

/// Density of Student's t with nu > 0 degrees of freedom.
double studentTDensity(double t, double nu);

/// Cumulative distribution P(T <= t) for nu > 0 degrees of freedom.
double studentTCdf(double t, double nu);

/// Quantile: the t with P(T <= t) = p, p in (0, 1), nu > 0. Throws
/// std::invalid_argument outside the domain.
double studentTQuantile(double p, double nu);

}  // namespace rover::ident
