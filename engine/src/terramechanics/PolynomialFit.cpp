#include "rover/terramechanics/PolynomialFit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "rover/core/Error.hpp"

namespace rover::terra {

double evaluatePolynomial(const std::vector<double>& c, double x) {
  double y = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) y = y * x + *it;
  return y;
}

double PolynomialFit::operator()(double x) const { return evaluatePolynomial(coefficients, x); }

double PolynomialFit::derivative(double x) const {
  double y = 0.0;
  for (std::size_t k = coefficients.size(); k-- > 1;) y = y * x + k * coefficients[k];
  return y;
}

double PolynomialFit::secondDerivative(double x) const {
  double y = 0.0;
  for (std::size_t k = coefficients.size(); k-- > 2;) y = y * x + k * (k - 1) * coefficients[k];
  return y;
}

PolynomialFit fitPolynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  if (degree < 0) throw InputError("polynomial fit: degree must be >= 0");
  if (x.size() != y.size()) throw InputError("polynomial fit: x and y have different sizes");
  const int m = static_cast<int>(x.size());
  const int p = degree + 1;
  if (m < p)
    throw InputError("polynomial fit: " + std::to_string(m) + " samples cannot determine " + std::to_string(p) +
                     " coefficients");
  const auto [mn, mx] = std::minmax_element(x.begin(), x.end());
  const double center = 0.5 * (*mn + *mx);
  const double half = std::max(0.5 * (*mx - *mn), 1e-300);
  Eigen::MatrixXd V(m, p);
  Eigen::VectorXd Y(m);
  for (int i = 0; i < m; ++i) {
    const double t = (x[i] - center) / half;
    double tk = 1.0;
    for (int k = 0; k < p; ++k, tk *= t) V(i, k) = tk;
    Y(i) = y[i];
  }
  const Eigen::VectorXd a = V.colPivHouseholderQr().solve(Y);
  // Back to powers of x: p(x) = sum_k a_k ((x - center)/half)^k.
  std::vector<double> c(p, 0.0);
  std::vector<double> binom(p, 0.0);
  for (int k = 0; k < p; ++k) {
    // ((x - center)/half)^k = half^-k sum_j C(k,j) x^j (-center)^(k-j)
    double coef = a(k) / std::pow(half, k);
    double comb = 1.0;
    for (int j = 0; j <= k; ++j) {
      c[j] += coef * comb * std::pow(-center, k - j);
      comb = comb * (k - j) / (j + 1);
    }
  }
  PolynomialFit fit;
  fit.coefficients = c;
  double ss_res = 0.0, ss_tot = 0.0, mean = Y.mean();
  for (int i = 0; i < m; ++i) {
    const double res = y[i] - evaluatePolynomial(c, x[i]);
    ss_res += res * res;
    ss_tot += (y[i] - mean) * (y[i] - mean);
    fit.max_residual = std::max(fit.max_residual, std::abs(res));
  }
  fit.rms_residual = std::sqrt(ss_res / m);
  fit.r_squared = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 1.0;
  return fit;
}

}  // namespace rover::terra
