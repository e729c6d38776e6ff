#include "rover/optimize/loads/DrawbarPullCurve.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::opt {

PolynomialCurve::PolynomialCurve(std::vector<double> coefficients) : c_(std::move(coefficients)) {
  if (c_.empty()) throw InputError("polynomial curve: no coefficients");
  for (std::size_t k = 0; k < c_.size(); ++k)
    if (!std::isfinite(c_[k]))
      throw InputError("polynomial curve: coefficient c" + std::to_string(k) + " is not finite");
}

CurveValue PolynomialCurve::evaluate(double x) const {
  // Horner for p, p' and p'' at once.
  double p = 0.0, p1 = 0.0, p2 = 0.0;
  for (auto it = c_.rbegin(); it != c_.rend(); ++it) {
    p2 = p2 * x + 2.0 * p1;
    p1 = p1 * x + p;
    p = p * x + *it;
  }
  return {p, p1, p2};
}

int PolynomialCurve::degree() const {
  int d = static_cast<int>(c_.size()) - 1;
  while (d > 0 && c_[d] == 0.0) --d;
  return d;
}

std::string PolynomialCurve::describe() const {
  std::string s = "polynomial degree ";
  s += std::to_string(degree());
  s += ", c0..c";
  s += std::to_string(c_.size() - 1);
  s += " =";
  for (double c : c_) {
    s += ' ';
    s += formatNumber(c);
  }
  return s;
}

std::vector<double> realPolynomialRoots(const std::vector<double>& coefficients, double lo, double hi) {
  std::vector<double> c = coefficients;
  while (!c.empty() && c.back() == 0.0) c.pop_back();
  std::vector<double> roots;
  const int d = static_cast<int>(c.size()) - 1;
  if (d < 1) return roots;
  // Companion matrix of the monic polynomial x^d + (c_{d-1}/c_d) x^{d-1} + ...
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
  for (int k = 0; k < d; ++k) C(0, k) = -c[d - 1 - k] / c[d];
  for (int k = 1; k < d; ++k) C(k, k - 1) = 1.0;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(C, false).eigenvalues();
  const PolynomialCurve p(c);
  for (int k = 0; k < d; ++k) {
    const double re = ev(k).real();
    // Multiple roots come out as close complex pairs: accept a small imaginary part.
    if (std::abs(ev(k).imag()) > 1e-6 * (1.0 + std::abs(re))) continue;
    double x = re;
    for (int it = 0; it < 20; ++it) {
      const CurveValue v = p.evaluate(x);
      if (v.slope == 0.0) break;
      const double step = v.drawbar_pull / v.slope;
      if (!std::isfinite(step)) break;
      x -= step;
      if (std::abs(step) <= 1e-15 * (1.0 + std::abs(x))) break;
    }
    if (std::abs(x - re) > 1e-3 * (1.0 + std::abs(re))) x = re;  // Newton wandered off: keep the eigenvalue
    if (x >= lo && x <= hi) roots.push_back(x);
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

std::optional<std::pair<double, double>> PolynomialCurve::nonNegativeHull(double lo, double hi) const {
  // The sign of p is constant between consecutive real roots: test each piece
  // of [lo, hi] at an interior point (beyond the last root when hi is infinite).
  std::vector<double> cuts = {lo};
  for (double r : realPolynomialRoots(c_, lo, hi))
    if (r > cuts.back()) cuts.push_back(r);
  if (hi > cuts.back()) cuts.push_back(hi);
  double first = std::numeric_limits<double>::infinity();
  double last = -std::numeric_limits<double>::infinity();
  auto take = [&](double a, double b) {
    first = std::min(first, a);
    last = std::max(last, b);
  };
  for (double x : cuts)  // the roots (p = 0) and the ends where p >= 0
    if (std::isfinite(x) && evaluate(x).drawbar_pull >= -1e-12 * (1.0 + std::abs(x))) take(x, x);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    const double mid = std::isfinite(b) ? 0.5 * (a + b) : 2.0 * std::abs(a) + 1.0;
    if (evaluate(mid).drawbar_pull > 0.0) take(a, b);
  }
  return std::make_pair(first, last);
}

}  // namespace rover::opt
