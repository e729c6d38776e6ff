#pragma once
/// \file SecondOrderDual.hpp
/// A univariate second-order forward-mode number: value, first and second
/// derivative with respect to one seed variable. Passed through the scalar
/// template rover::terra::patchForces<T> (ContactPatch.hpp) it gives the exact
/// first and second derivatives of the discrete wheel model in the sinkage z,
/// which the implicit function theorem turns into dF_D/dW and d2F_D/dW2 for
/// Ipopt's exact Hessian (QuasiStaticCurve.hpp).
///
/// Rules (f, f', f'' of each operand):
///   (fg)'' = f''g + 2f'g' + fg''          (f/g)'' = (f'' - 2h'g' - hg'')/g, h = f/g
///   phi(f)'' = phi''(f) f'^2 + phi'(f) f''
/// Comparisons look at the value only (the templates branch on values).
/// rover::terra::Dual is the first-order sibling; this one adds the second
/// derivative and costs about twice as much per operation.

#include <cmath>

namespace rover::opt {

struct Dual2 {
  double v = 0.0;   ///< value
  double d = 0.0;   ///< first derivative
  double dd = 0.0;  ///< second derivative
  constexpr Dual2() = default;
  constexpr Dual2(double value) : v(value) {}  // NOLINT: implicit from constants, as the templates need
  constexpr Dual2(double value, double d1, double d2) : v(value), d(d1), dd(d2) {}
  /// The seed variable itself at `value` (derivative 1, curvature 0).
  static constexpr Dual2 variable(double value) { return {value, 1.0, 0.0}; }

  Dual2& operator+=(const Dual2& o) {
    v += o.v;
    d += o.d;
    dd += o.dd;
    return *this;
  }
  Dual2& operator-=(const Dual2& o) {
    v -= o.v;
    d -= o.d;
    dd -= o.dd;
    return *this;
  }
  Dual2& operator*=(const Dual2& o) {
    dd = dd * o.v + 2.0 * d * o.d + v * o.dd;
    d = d * o.v + v * o.d;
    v *= o.v;
    return *this;
  }
  Dual2& operator/=(const Dual2& o) {
    const double h = v / o.v;
    const double h1 = (d - h * o.d) / o.v;
    dd = (dd - 2.0 * h1 * o.d - h * o.dd) / o.v;
    d = h1;
    v = h;
    return *this;
  }
};

inline Dual2 operator+(Dual2 a, const Dual2& b) { return a += b; }
inline Dual2 operator-(Dual2 a, const Dual2& b) { return a -= b; }
inline Dual2 operator-(const Dual2& a) { return {-a.v, -a.d, -a.dd}; }
inline Dual2 operator*(Dual2 a, const Dual2& b) { return a *= b; }
inline Dual2 operator/(Dual2 a, const Dual2& b) { return a /= b; }
inline bool operator<(const Dual2& a, const Dual2& b) { return a.v < b.v; }
inline bool operator>(const Dual2& a, const Dual2& b) { return a.v > b.v; }
inline bool operator<=(const Dual2& a, const Dual2& b) { return a.v <= b.v; }
inline bool operator>=(const Dual2& a, const Dual2& b) { return a.v >= b.v; }

namespace detail {
/// phi(x) given phi(x.v), phi'(x.v), phi''(x.v).
inline Dual2 chain(const Dual2& x, double f0, double f1, double f2) {
  return {f0, f1 * x.d, f2 * x.d * x.d + f1 * x.dd};
}
}  // namespace detail

inline Dual2 sin(const Dual2& x) {
  const double s = std::sin(x.v);
  return detail::chain(x, s, std::cos(x.v), -s);
}
inline Dual2 cos(const Dual2& x) {
  const double c = std::cos(x.v);
  return detail::chain(x, c, -std::sin(x.v), -c);
}
inline Dual2 exp(const Dual2& x) {
  const double e = std::exp(x.v);
  return detail::chain(x, e, e, e);
}
inline Dual2 log(const Dual2& x) { return detail::chain(x, std::log(x.v), 1.0 / x.v, -1.0 / (x.v * x.v)); }
inline Dual2 sqrt(const Dual2& x) {
  const double s = std::sqrt(x.v);
  return detail::chain(x, s, 0.5 / s, -0.25 / (s * x.v));
}
inline Dual2 acos(const Dual2& x) {
  const double q = 1.0 - x.v * x.v;  // acos' = -1/sqrt(q), acos'' = -x/q^(3/2)
  const double rq = std::sqrt(q);
  return detail::chain(x, std::acos(x.v), -1.0 / rq, -x.v / (q * rq));
}
inline Dual2 abs(const Dual2& x) { return x.v < 0 ? -x : x; }

}  // namespace rover::opt
