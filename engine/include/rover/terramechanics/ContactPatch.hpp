#pragma once
/// \file ContactPatch.hpp
/// The stress integrals of the Bekker / Wong-Reece model over the contact patch
/// of a rigid wheel travelling forward (Eqs. 3.7-3.13), written once as a
/// template on the scalar type so that the same code serves plain doubles (the
/// force model), forward-mode dual numbers (dF_n/dz in the quasi-static solver)
/// and Ceres Jets (exact parameter derivatives in soil identification).
///
/// Conventions (wheel plane; x along the direction of travel, z up):
///   theta is measured from the bottom of the wheel, positive towards the front;
///   the soil is entered at theta_1 = acos(1 - z/r) and left at theta_2 = 0.
///   F_t (traction) > 0 pushes the wheel forward; R_c (compaction resistance)
///   > 0 pushes it backward; T_r > 0 opposes a forward (driving) rotation.
///
/// Normal stress, Eq. (3.11): sigma = (k_c/b + k_phi) (r (cos theta - cos theta_1))^n.
/// With the Wong-Reece rear region (StressModel::WongReece) the stress peaks at
/// theta_m = (a0 + a1 i) theta_1 and behind it, for theta < theta_m, sigma is
/// evaluated at the equivalent front angle theta_1 - (theta/theta_m)(theta_1 - theta_m).
/// StressModel::Literal is Eq. (3.11) as printed (peak at the bottom).
///
/// Shear stress, Eq. (3.13), Janosi-Hanamoto with the shear displacement
///   j(theta) = r [theta_1 - theta - (1 - i)(sin theta_1 - sin theta)]
/// and tau = (c + sigma tan phi) sgn(j) (1 - exp(-|j|/K)): for negative slip
/// (braking) j < 0 and the shear is mobilized backwards with the same law
/// (Eq. 3.13 as printed would grow without bound for j < 0).
///
/// Quadrature. sigma behaves like (theta_1 - theta)^n at the entry point (and,
/// with the rear region, like theta^n at the exit point), which a plain
/// Gauss-Legendre rule integrates slowly for non-integer n. Each interval
/// [front: theta_m..theta_1, rear: 0..theta_m] is mapped to u in [0, 1] with the
/// singular end at u = 0 and theta - end = width * u^p (p = kMapPower), which
/// turns (theta_1 - theta)^n du into u^(p n + p - 1) du, smooth enough for a
/// fixed Gauss-Legendre rule of kNodes nodes to reach 1e-6 relative accuracy
/// over n in [0.5, 1.5] (tests/terramechanics/QuadratureTest.cpp). The nodes
/// are fixed, so the discrete model is smooth in every parameter.
/// Both intervals use the same u nodes, so the rear node k sees exactly the
/// normal stress of front node k: one pow() per node pair.

#include <array>
#include <cmath>
#include <type_traits>

namespace rover::terra {

/// Which normal-stress distribution to use (see the file comment).
enum class StressModel {
  WongReece,  ///< stress peak at theta_m = (a0 + a1 i) theta_1 (default)
  Literal,    ///< Eq. (3.11) as printed: no rear region
};

/// Soil parameters in the form the integrals use, on any scalar type.
template <class T>
struct SoilParamsT {
  T n, c, tan_phi, k_c, k_phi, K, a0, a1;
};

/// Result of the patch integrals for forward travel at a given slip.
template <class T>
struct PatchForcesT {
  T traction{};         ///< F_t, Eq. (3.8) [N]
  T resistance{};       ///< R_c, Eq. (3.7) [N]
  T normal_sigma{};     ///< normal-stress part of F_n, Eq. (3.9) [N]
  T normal_tau{};       ///< shear-stress part of F_n, Eq. (3.9) [N]
  T torque{};           ///< T_r, Eq. (3.10) [N m]
  T theta1{};           ///< entry angle [rad]
  T theta_m{};          ///< angle of maximum normal stress [rad] (0 for Literal)
  T shear_exit{};       ///< shear displacement j at the exit angle theta_2 = 0 [m]
};

namespace detail {

/// Gauss-Legendre rule on [0, 1] pre-combined with the map theta = end + w u^p.
struct PatchRule {
  static constexpr int kNodes = 10;
  static constexpr int kMapPower = 3;
  std::array<double, kNodes> u_pow{};   ///< u_k^p
  std::array<double, kNodes> weight{};  ///< W_k p u_k^(p-1)
};
const PatchRule& patchRule();

template <class T>
inline T powPositive(const T& x, const T& n) {
  if constexpr (std::is_same_v<T, double>) {
    if (n == 1.0) return x;
    return std::pow(x, n);
  } else {
    using std::exp;
    using std::log;
    return exp(n * log(x));  // x > 0 at every node: the nodes are interior
  }
}

/// sgn(j) (1 - exp(-|j|/K)): Janosi-Hanamoto, odd in j.
template <class T>
inline T shearMobilization(const T& j, const T& K) {
  using std::exp;
  if (j >= T(0.0)) return T(1.0) - exp(-j / K);
  return exp(j / K) - T(1.0);
}

}  // namespace detail

/// Stress integrals for forward travel with slip `slip` (1 = spinning in place,
/// 0 = pure rolling, -1 = locked wheel) at sinkage z of the lowest point below
/// the undisturbed surface. r is the effective radius, b the width. Sinkage is
/// clamped to (0, r]; z <= 0 returns zeros. Cost: 2 kNodes sin/cos pairs,
/// kNodes pow and 2 kNodes exp (half with StressModel::Literal).
template <class T>
PatchForcesT<T> patchForces(const SoilParamsT<T>& soil, const T& r, const T& b, T z, const T& slip,
                            StressModel model) {
  using std::acos;
  using std::cos;
  using std::sin;
  using std::sqrt;
  PatchForcesT<T> out;
  if (!(z > T(0.0))) return out;
  if (z > r) z = r;

  const T zr = z / r;
  const T cos1 = T(1.0) - zr;
  const T sin1 = sqrt(zr * (T(2.0) - zr));
  const T theta1 = acos(cos1);
  const T k = soil.k_c / b + soil.k_phi;  // Eq. (3.11)
  const T one_minus_i = T(1.0) - slip;

  T ratio = T(0.0);
  if (model == StressModel::WongReece) {
    T i_peak = slip;
    if (i_peak > T(1.0)) i_peak = T(1.0);
    if (i_peak < T(-1.0)) i_peak = T(-1.0);
    ratio = soil.a0 + soil.a1 * i_peak;
    if (ratio < T(0.0)) ratio = T(0.0);
    if (ratio > T(1.0)) ratio = T(1.0);
  }
  const T theta_m = ratio * theta1;
  const T front_width = theta1 - theta_m;
  const bool has_rear = ratio > T(0.0);

  T Rc{}, Ft{}, Fns{}, Fnt{}, Tr{};
  const auto& rule = detail::patchRule();
  for (int k_node = 0; k_node < detail::PatchRule::kNodes; ++k_node) {
    const double up = rule.u_pow[k_node];
    const double wk = rule.weight[k_node];
    // Front node: theta = theta_1 - delta, delta = front_width * u^p. Writing
    // cos(theta) - cos(theta_1) through delta avoids the cancellation near theta_1.
    const T delta = front_width * up;
    const T sd = sin(delta);
    const T cd = cos(delta);
    const T one_minus_cd = sd * sd / (T(1.0) + cd);
    const T dcos = sin1 * sd - cos1 * one_minus_cd;  // cos(theta) - cos(theta_1) > 0
    const T cos_t = cos1 + dcos;
    const T sin_t = sin1 * cd - cos1 * sd;
    const T sigma = k * detail::powPositive(T(r * dcos), soil.n);
    const T strength = soil.c + sigma * soil.tan_phi;
    {
      const T j = r * (delta - one_minus_i * (sin1 - sin_t));
      const T tau = strength * detail::shearMobilization(j, soil.K);
      const T w = front_width * wk;
      Rc += w * sigma * sin_t;
      Ft += w * tau * cos_t;
      Fns += w * sigma * cos_t;
      Fnt += w * tau * sin_t;
      Tr += w * tau;
    }
    if (has_rear) {
      // Rear node: theta = theta_m u^p maps to the equivalent front angle
      // theta_1 - u^p (theta_1 - theta_m), i.e. the same delta: same sigma.
      const T theta = theta_m * up;
      const T st = sin(theta);
      const T ct = cos(theta);
      const T j = r * (theta1 - theta - one_minus_i * (sin1 - st));
      const T tau = strength * detail::shearMobilization(j, soil.K);
      const T w = theta_m * wk;
      Rc += w * sigma * st;
      Ft += w * tau * ct;
      Fns += w * sigma * ct;
      Fnt += w * tau * st;
      Tr += w * tau;
    }
  }
  const T rb = r * b;
  out.traction = rb * Ft;
  out.resistance = rb * Rc;
  out.normal_sigma = rb * Fns;
  out.normal_tau = rb * Fnt;
  out.torque = r * rb * Tr;
  out.theta1 = theta1;
  out.theta_m = theta_m;
  out.shear_exit = r * (theta1 - one_minus_i * sin1);
  return out;
}

}  // namespace rover::terra
