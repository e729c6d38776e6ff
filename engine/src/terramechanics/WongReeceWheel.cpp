#include "rover/terramechanics/WongReeceWheel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "rover/terramechanics/Dual.hpp"

namespace rover::terra {

namespace detail {
namespace {
PatchRule makePatchRule() {
  // Gauss-Legendre nodes on [-1, 1] by Newton on P_N, mapped to [0, 1].
  constexpr int N = PatchRule::kNodes;
  PatchRule rule;
  for (int i = 0; i < N; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (N + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= N; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = N * (x * p1 - p0) / (x * x - 1.0);
      double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    double w = 2.0 / ((1.0 - x * x) * dp * dp);
    double u = 0.5 * (1.0 - x);  // ascending in i
    constexpr int p = PatchRule::kMapPower;
    rule.u_pow[i] = std::pow(u, p);
    rule.weight[i] = 0.5 * w * p * std::pow(u, p - 1);
  }
  return rule;
}
}  // namespace

const PatchRule& patchRule() {
  static const PatchRule rule = makePatchRule();
  return rule;
}
}  // namespace detail

const char* toString(MotionRegime regime) {
  switch (regime) {
    case MotionRegime::NoContact: return "no_contact";
    case MotionRegime::Rest: return "rest";
    case MotionRegime::DrivingForward: return "driving_forward";
    case MotionRegime::BrakingForward: return "braking_forward";
    case MotionRegime::DrivingBackward: return "driving_backward";
    case MotionRegime::BrakingBackward: return "braking_backward";
    case MotionRegime::SkiddingForward: return "skidding_forward";
    case MotionRegime::SkiddingBackward: return "skidding_backward";
  }
  return "unknown";
}

double generalizedSlip(double v_t, double omega, double radius) {
  const double rw = radius * omega;
  const double scale = std::max(std::abs(rw), std::abs(v_t));
  if (scale == 0.0) return 0.0;
  return std::clamp((rw - v_t) / scale, -2.0, 2.0);
}

MotionRegime classifyRegime(double v_t, double omega, double radius, double v_eps) {
  const double rw = radius * omega;
  if (std::max(std::abs(v_t), std::abs(rw)) < v_eps) return MotionRegime::Rest;
  if (v_t >= 0.0 && rw > 0.0) return rw >= v_t ? MotionRegime::DrivingForward : MotionRegime::BrakingForward;
  if (v_t > 0.0 && rw == 0.0) return MotionRegime::BrakingForward;
  if (v_t <= 0.0 && rw < 0.0) return -rw >= -v_t ? MotionRegime::DrivingBackward : MotionRegime::BrakingBackward;
  if (v_t < 0.0 && rw == 0.0) return MotionRegime::BrakingBackward;
  if (v_t > 0.0) return MotionRegime::SkiddingForward;
  return MotionRegime::SkiddingBackward;
}

SoilParamsT<double> soilParams(const Soil& s) {
  return {s.n, s.c, std::tan(s.phi), s.k_c, s.k_phi, s.K, s.stress_peak.a0, s.stress_peak.a1};
}

double lateralSweepSpeed(double v, double omega, double radius) {
  // v_s = v / (1 - i) with i = (r omega - v) / max(|r omega|, v), case by case
  // so that the removable 0/0 of i = 1 (v = 0 < r omega) cancels analytically.
  const double vc = std::max(v, 0.0);
  const double rw = radius * omega;
  const double a = std::abs(rw);
  if (rw >= 0.0 && rw >= vc) return rw;        // driving: 1 - i = v / (r omega)
  if (vc > a) return vc * vc / (2.0 * vc - rw);  // braking (skid form): 1 - i = (2v - r omega)/v
  const double den = 2.0 * a + vc;              // turning against the travel, a >= v
  return den > 0.0 ? vc * a / den : 0.0;
}

double regularizedSweepSpeed(double sweep, double v_eps) {
  if (!(v_eps > 0.0) || sweep >= v_eps) return sweep;
  return 0.5 * v_eps + sweep * sweep / (2.0 * v_eps);  // C1 at v_eps, v_eps/2 at rest
}

WongReeceWheel::WongReeceWheel(const Wheel& wheel, const Soil& soil, const WheelModelOptions& options)
    : wheel_(wheel), soil_(soil), options_(options) {
  setSoil(soil);
}

void WongReeceWheel::setSoil(const Soil& soil) {
  soil_ = soil;
  params_ = soilParams(soil);
  bulldozingCoefficients(params_.tan_phi, D1_, D2_);
}

PatchForcesT<double> WongReeceWheel::patch(double z, double slip, const LateralPatchT<double>* lateral) const {
  return patchForces<double>(params_, wheel_.effectiveRadius(), wheel_.width, z, slip, options_.stress, lateral);
}

LateralPatchT<double> WongReeceWheel::lateralPatch(double displacement_per_rad) const {
  LateralPatchT<double> lat;
  lat.displacement_per_rad = displacement_per_rad;
  lat.K_y = soil_.lateralShearModulus();
  lat.D1 = D1_;
  lat.D2 = D2_;
  lat.unit_weight = soil_.density_kg_m3 * options_.gravity;
  return lat;
}

void WongReeceWheel::applyLateral(WheelForces& f, double side_shear, double bulldozing) const {
  // The integrals carry the sign of v_y; the soil pushes the wheel back.
  f.side_shear = -side_shear;
  f.bulldozing = -bulldozing;
  f.lateral = f.side_shear + f.bulldozing;
}

namespace {

void fillResolved(WheelForces& f, double r) {
  f.drawbar_pull = f.traction - f.resistance;
  f.contact_tangential = f.drawbar_pull;
  f.contact_normal = f.normal;
  f.contact_torque = f.resisting_torque - r * f.drawbar_pull;
}
}  // namespace

WheelForces WongReeceWheel::evaluateAtSlip(double z, double slip) const {
  return evaluateAtSlip(z, slip, 0.0);
}

WheelForces WongReeceWheel::evaluateAtSlip(double z, double slip, double slip_angle) const {
  WheelForces f;
  const bool lateral = options_.lateral == LateralModel::Ishigami2007;
  const double lateral_slip = lateral ? (1.0 - slip) * std::tan(slip_angle) : 0.0;
  const auto lat = lateralPatch(wheel_.effectiveRadius() * lateral_slip);
  const auto p = patch(z, slip, lateral ? &lat : nullptr);
  if (lateral) {
    applyLateral(f, p.side_shear, p.bulldozing);
    f.slip_angle = slip_angle;
    f.lateral_slip = lateral_slip;
  }
  f.traction = p.traction;
  f.resistance = p.resistance;
  f.normal = std::max(0.0, p.normal_sigma + p.normal_tau);
  f.resisting_torque = p.torque;
  f.slip = slip;
  f.contact_slip = slip;
  f.theta1 = p.theta1;
  f.theta_m = p.theta_m;
  f.shear_displacement_exit = p.shear_exit;
  f.regime = z > 0.0 ? (slip >= 0.0 ? MotionRegime::DrivingForward : MotionRegime::BrakingForward)
                     : MotionRegime::NoContact;
  fillResolved(f, wheel_.effectiveRadius());
  return f;
}

namespace detail {
// Soil inputs of the dynamic model on a scalar type.
template <class T>
struct EvalSoilT {
  SoilParamsT<T> p;
  T K_y, unit_weight, c_z;
};
template <class T>
struct EvalOutT {
  T traction{}, resistance{}, normal{}, torque{}, damping{}, side_shear{}, bulldozing{}, contact_slip{};
};
}  // namespace detail

namespace {
inline double value(double x) { return x; }
inline double value(const Dual& x) { return x.v; }

template <class T>
T maxT(const T& a, const T& b) {
  return a < b ? b : a;  // std::max(a, b) for doubles (returns a when equal)
}
template <class T>
T absT(const T& x) {
  using std::abs;
  return abs(x);
}
template <class T>
T smoothstepT(T t) {
  if (t < T(0.0)) t = T(0.0);
  if (t > T(1.0)) t = T(1.0);
  return t * t * (T(3.0) - T(2.0) * t);
}
// generalizedSlip() on any scalar (same operations for doubles).
template <class T>
T generalizedSlipT(const T& v_t, const T& omega, double radius) {
  const T rw = radius * omega;
  const T scale = maxT(absT(rw), absT(v_t));
  if (value(scale) == 0.0) return T(0.0);
  T i = (rw - v_t) / scale;
  if (i < T(-2.0)) i = T(-2.0);
  if (i > T(2.0)) i = T(2.0);
  return i;
}
// lateralSweepSpeed() and regularizedSweepSpeed() on any scalar.
template <class T>
T sweepSpeedT(const T& v, const T& omega, double radius) {
  const T vc = maxT(v, T(0.0));
  const T rw = radius * omega;
  const T a = absT(rw);
  if (rw >= T(0.0) && rw >= vc) return rw;
  if (vc > a) return vc * vc / (T(2.0) * vc - rw);
  const T den = T(2.0) * a + vc;
  return den > T(0.0) ? T(vc * a / den) : T(0.0);
}
template <class T>
T regularizedSweepT(const T& sweep, double v_eps) {
  if (!(v_eps > 0.0) || sweep >= T(v_eps)) return sweep;
  return 0.5 * v_eps + sweep * sweep / (2.0 * v_eps);
}
}  // namespace

template <class T>
detail::EvalOutT<T> WongReeceWheel::evaluateT(const WheelState& s, const T& z, const T& z_dot, const T& v_t,
                                              const T& omega, const T& v_y, const detail::EvalSoilT<T>& soil,
                                              WheelForces& f) const {
  const double r = wheel_.effectiveRadius();
  const double v_eps = options_.speed_regularization;
  detail::EvalOutT<T> out;
  // Direction of travel: forward patch for v >= 0 (and for v = 0 the blend below).
  const bool forward = s.v_t > 0.0 || (s.v_t == 0.0 && s.omega >= 0.0);
  f.slip = forward ? generalizedSlip(s.v_t, s.omega, r) : generalizedSlip(-s.v_t, -s.omega, r);
  // Weight of the forward patch: 1 for v >= v_eps, 0 for v <= -v_eps.
  const T w_fwd = v_eps > 0.0 ? smoothstepT(T(0.5 * (v_t / v_eps + 1.0))) : T(forward ? 1.0 : 0.0);
  const T speed = maxT(absT(v_t), absT(T(r * omega)));
  const T kappa = v_eps > 0.0 ? smoothstepT(T(speed / v_eps)) : T(1.0);
  // The patches' slips, kappa i(v, omega) ahead and kappa i(-v, -omega) =
  // -kappa i(v, omega) behind, weighted as their forces are below.
  out.contact_slip = kappa * (T(2.0) * w_fwd - T(1.0)) * generalizedSlipT(v_t, omega, r);
  f.contact_slip = value(out.contact_slip);
  if (!(s.z > 0.0)) {
    f.regime = MotionRegime::NoContact;
    return out;
  }
  f.regime = classifyRegime(s.v_t, s.omega, r, v_eps);

  const bool lateral = options_.lateral == LateralModel::Ishigami2007;
  T Ft{}, Rc{}, Fn_sigma{}, Fn_tau{}, Tr{}, Fs{}, Fu{};
  auto add = [&](const T& weight, double sign, const T& v, const T& om) {
    // Lateral: (1 - i) tan(beta) = v_y / v_s in this patch's direction of
    // travel, v_s floored near rest (LateralForce.hpp). The mirror image x -> -x
    // keeps y: the lateral integrals are not multiplied by `sign`.
    LateralPatchT<T> lat;
    T lateral_slip{};
    if (lateral) {
      const T vs = regularizedSweepT(sweepSpeedT(v, om, r), v_eps);
      if constexpr (std::is_same_v<T, double>) {
        lateral_slip = s.v_y == 0.0 ? 0.0
                       : vs > 0.0   ? s.v_y / vs
                                    : std::copysign(std::numeric_limits<double>::infinity(), s.v_y);
      } else {
        // Derivatives: keep v_y / v_s at v_y = 0 too (value 0, slope 1/v_s).
        lateral_slip = vs > T(0.0) ? T(v_y / vs) : T(0.0);
      }
      lat.displacement_per_rad = r * lateral_slip;
      lat.K_y = soil.K_y;
      lat.D1 = D1_;
      lat.D2 = D2_;
      lat.unit_weight = soil.unit_weight;
    }
    // The slip fades with kappa as well: at rest both patches see slip 0, so
    // the limits at (0, 0) agree whatever the direction of approach.
    const auto p = patchForces<T>(soil.p, T(r), T(wheel_.width), z, T(kappa * generalizedSlipT(v, om, r)),
                                  options_.stress, lateral ? &lat : nullptr);
    Fs += weight * p.side_shear;
    Fu += weight * p.bulldozing;
    Ft += weight * sign * p.traction;
    Rc += weight * sign * p.resistance;
    Tr += weight * sign * p.torque;
    Fn_sigma += weight * p.normal_sigma;
    Fn_tau += weight * p.normal_tau;
    if ((sign > 0) == forward) {
      f.theta1 = value(p.theta1);
      f.theta_m = value(p.theta_m);
      f.shear_displacement_exit = sign * value(p.shear_exit);
      f.lateral_slip = value(lateral_slip);
    }
  };
  if (w_fwd > T(0.0)) add(w_fwd, +1.0, v_t, omega);
  if (w_fwd < T(1.0)) add(T(1.0 - w_fwd), -1.0, T(-v_t), T(-omega));

  out.traction = kappa * Ft;
  out.resistance = Rc;
  out.torque = kappa * Tr;
  const double depth = options_.damping_engagement_depth;
  const T engage = depth > 0.0 ? (s.z / depth < 1.0 ? T(z / depth) : T(1.0)) : T(1.0);
  out.damping = soil.c_z * z_dot * engage;  // Eq. (3.9), see file comment for the sign
  out.normal = maxT(T(0.0), T(Fn_sigma + kappa * Fn_tau + out.damping));
  if (lateral) {
    // The integrals carry the sign of v_y; the soil pushes the wheel back.
    out.side_shear = -Fs;
    out.bulldozing = -Fu;
    f.slip_angle = std::atan2(s.v_y, std::abs(s.v_t));
  }
  return out;
}

WheelForces WongReeceWheel::evaluate(const WheelState& s) const {
  WheelForces f;
  const detail::EvalSoilT<double> soil{params_, soil_.lateralShearModulus(), soil_.density_kg_m3 * options_.gravity,
                                       soil_.c_z};
  const auto o = evaluateT<double>(s, s.z, s.z_dot, s.v_t, s.omega, s.v_y, soil, f);
  if (f.regime == MotionRegime::NoContact) return f;
  f.traction = o.traction;
  f.resistance = o.resistance;
  f.resisting_torque = o.torque;
  f.damping = o.damping;
  f.normal = o.normal;
  if (options_.lateral == LateralModel::Ishigami2007) applyLateral(f, -o.side_shear, -o.bulldozing);
  fillResolved(f, wheel_.effectiveRadius());
  return f;
}

WheelForces WongReeceWheel::evaluate(const WheelState& s, const WheelState& ds, const SoilTangent& dsoil,
                                     WheelForces& d) const {
  d = WheelForces{};
  WheelForces f;
  const auto& p = params_;
  const detail::EvalSoilT<Dual> soil{
      SoilParamsT<Dual>{p.n, Dual(p.c, dsoil.c), p.tan_phi, Dual(p.k_c, dsoil.k_c), Dual(p.k_phi, dsoil.k_phi),
                        Dual(p.K, dsoil.K), p.a0, p.a1},
      Dual(soil_.lateralShearModulus(), dsoil.K_y),
      Dual(soil_.density_kg_m3 * options_.gravity, dsoil.density * options_.gravity), Dual(soil_.c_z)};
  const auto o = evaluateT<Dual>(s, Dual(s.z, ds.z), Dual(s.z_dot, ds.z_dot), Dual(s.v_t, ds.v_t),
                                 Dual(s.omega, ds.omega), Dual(s.v_y, ds.v_y), soil, f);
  d.contact_slip = o.contact_slip.d;
  if (f.regime == MotionRegime::NoContact) return f;
  f.traction = o.traction.v;
  f.resistance = o.resistance.v;
  f.resisting_torque = o.torque.v;
  f.damping = o.damping.v;
  f.normal = o.normal.v;
  d.traction = o.traction.d;
  d.resistance = o.resistance.d;
  d.resisting_torque = o.torque.d;
  d.damping = o.damping.d;
  d.normal = o.normal.d;
  d.drawbar_pull = d.traction - d.resistance;
  if (options_.lateral == LateralModel::Ishigami2007) {
    applyLateral(f, -o.side_shear.v, -o.bulldozing.v);
    applyLateral(d, -o.side_shear.d, -o.bulldozing.d);
  }
  fillResolved(f, wheel_.effectiveRadius());
  return f;
}

}  // namespace rover::terra
