#pragma once
/// \file PolynomialFit.hpp
/// Least-squares polynomial fit of F_D-vs-F_n samples (Section 4.12.1.1: "each
/// curve is then approximated by a polynomial").

#include <vector>

namespace rover::terra {

struct PolynomialFit {
  /// Coefficients c0..cd of y = c0 + c1 x + ... + cd x^d.
  std::vector<double> coefficients;
  double rms_residual = 0.0;  ///< sqrt(mean((y - p(x))^2)), units of y
  double max_residual = 0.0;  ///< max |y - p(x)|
  double r_squared = 0.0;     ///< 1 - SS_res / SS_tot

  double operator()(double x) const;
  /// dp/dx and d2p/dx2.
  double derivative(double x) const;
  double secondDerivative(double x) const;
};

/// Fits a degree-`degree` polynomial by least squares (column-pivoting QR on a
/// Vandermonde matrix in x scaled to [-1, 1], for conditioning). Throws
/// InputError when there are fewer samples than coefficients or the sizes differ.
PolynomialFit fitPolynomial(const std::vector<double>& x, const std::vector<double>& y, int degree);

/// Evaluates c0 + c1 x + ... by Horner's rule.
double evaluatePolynomial(const std::vector<double>& coefficients, double x);

}  // namespace rover::terra
