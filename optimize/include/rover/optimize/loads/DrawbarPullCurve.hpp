#pragma once
/// \file DrawbarPullCurve.hpp
/// The objective source of the load-distribution maximization (Section
/// 4.12.1.1): the drawbar pull F_D of one wheel as a function of its normal
/// load F_n, with the first and second derivatives the optimizers need.
///
/// Two sources implement it:
///   - PolynomialCurve (this file): F_D = c0 + c1 F_n + c2 F_n^2 + ..., the
///     thesis's method (a polynomial fitted to single-wheel samples, or the
///     polynomials printed in the thesis, or the user's own);
///   - QuasiStaticCurve (QuasiStaticCurve.hpp): the quasi-static wheel model
///     itself, no fit.
/// It is a virtual interface because it is a real extension point (a curve
/// from measurements, from a dynamic simulation, ...).
///
/// Units: F_n and F_D in N, slope in N/N, curvature in 1/N.

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rover::opt {

/// F_D and its first two derivatives at one normal load.
struct CurveValue {
  double drawbar_pull = 0.0;  ///< F_D [N]
  double slope = 0.0;         ///< dF_D/dF_n [-]
  double curvature = 0.0;     ///< d2F_D/dF_n2 [1/N]
};

class DrawbarPullCurve {
 public:
  virtual ~DrawbarPullCurve() = default;
  /// F_D, dF_D/dF_n and d2F_D/dF_n2 at normal load `normal_load` [N], which
  /// must lie in [minLoad(), maxLoad()]. Throws ComputationError when the
  /// underlying model cannot be evaluated there. Thread-safe (const, no state).
  virtual CurveValue evaluate(double normal_load) const = 0;
  /// Smallest normal load at which the curve is defined [N].
  virtual double minLoad() const { return 0.0; }
  /// Largest normal load at which the curve is defined [N] (may be +inf).
  virtual double maxLoad() const { return std::numeric_limits<double>::infinity(); }
  /// The smallest interval holding every load of [lo, hi] with F_D >= 0, if
  /// the curve can tell (empty optional: unknown). A hull with first > second
  /// means F_D < 0 on the whole of [lo, hi]. Used to report an infeasible
  /// problem as bad input before any solver runs.
  virtual std::optional<std::pair<double, double>> nonNegativeHull(double lo, double hi) const {
    (void)lo;
    (void)hi;
    return std::nullopt;
  }
  /// One line for messages and files (e.g. "polynomial degree 2").
  virtual std::string describe() const = 0;
};

/// F_D = sum_k c_k F_n^k (any degree), defined for every F_n >= 0.
class PolynomialCurve final : public DrawbarPullCurve {
 public:
  /// `coefficients` c0..cd (at least one; trailing zeros are kept). Throws
  /// InputError on an empty list or a non-finite coefficient.
  explicit PolynomialCurve(std::vector<double> coefficients);

  CurveValue evaluate(double normal_load) const override;
  /// Real roots of the polynomial bracket the sign changes; see the base class.
  std::optional<std::pair<double, double>> nonNegativeHull(double lo, double hi) const override;
  std::string describe() const override;

  const std::vector<double>& coefficients() const { return c_; }
  /// Degree ignoring trailing zero coefficients (0 for a constant).
  int degree() const;

 private:
  std::vector<double> c_;
};

/// Real roots of c0 + c1 x + ... + cd x^d inside [lo, hi] (finite bounds),
/// ascending, each polished by Newton's method. Trailing zero coefficients are
/// dropped; the zero polynomial has no isolated roots (returns none). Cost:
/// eigenvalues of the d x d companion matrix.
std::vector<double> realPolynomialRoots(const std::vector<double>& coefficients, double lo, double hi);

}  // namespace rover::opt
