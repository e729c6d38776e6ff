#pragma once
/// \file Dual.hpp
/// A forward-mode dual number (value and one derivative) for the scalar
/// templates of ContactPatch.hpp: it gives the exact derivative of the discrete
/// model, e.g. dF_n/dz for the Newton iterations of the quasi-static solver.
/// (Eigen's AutoDiffScalar returns expression types that do not fit the
/// `T x = cond ? a : b` style of the templates; this is 60 lines.)

#include <cmath>

namespace rover::terra {

struct Dual {
  double v = 0.0;  ///< value
  double d = 0.0;  ///< derivative
  constexpr Dual() = default;
  constexpr Dual(double value) : v(value) {}  // NOLINT: implicit from constants
  constexpr Dual(double value, double deriv) : v(value), d(deriv) {}
  Dual& operator+=(const Dual& o) { v += o.v; d += o.d; return *this; }
  Dual& operator-=(const Dual& o) { v -= o.v; d -= o.d; return *this; }
  Dual& operator*=(const Dual& o) { d = d * o.v + v * o.d; v *= o.v; return *this; }
};

inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(const Dual& a, const Dual& b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
inline bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
inline bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
inline bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }

inline Dual sin(const Dual& x) { return {std::sin(x.v), std::cos(x.v) * x.d}; }
inline Dual cos(const Dual& x) { return {std::cos(x.v), -std::sin(x.v) * x.d}; }
inline Dual exp(const Dual& x) { double e = std::exp(x.v); return {e, e * x.d}; }
inline Dual log(const Dual& x) { return {std::log(x.v), x.d / x.v}; }
inline Dual sqrt(const Dual& x) { double s = std::sqrt(x.v); return {s, x.d / (2.0 * s)}; }
inline Dual acos(const Dual& x) { return {std::acos(x.v), -x.d / std::sqrt(1.0 - x.v * x.v)}; }
inline Dual abs(const Dual& x) { return x.v < 0 ? -x : x; }

}  // namespace rover::terra
