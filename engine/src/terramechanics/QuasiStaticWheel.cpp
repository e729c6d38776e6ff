#include "rover/terramechanics/QuasiStaticWheel.hpp"

#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/terramechanics/Dual.hpp"

namespace rover::terra {

void normalForceAndDerivative(const WongReeceWheel& wheel, double z, double slip, double& Fn, double& dFn_dz) {
  const auto& p = wheel.params();
  const SoilParamsT<Dual> dp{p.n, p.c, p.tan_phi, p.k_c, p.k_phi, p.K, p.a0, p.a1};
  const auto res = patchForces<Dual>(dp, Dual(wheel.wheel().effectiveRadius()), Dual(wheel.wheel().width),
                                     Dual(z, 1.0), Dual(slip), wheel.options().stress);
  Fn = res.normal_sigma.v + res.normal_tau.v;
  dFn_dz = res.normal_sigma.d + res.normal_tau.d;
}

double loadCapacity(const WongReeceWheel& wheel, double slip) {
  return wheel.evaluateAtSlip(wheel.wheel().effectiveRadius(), slip).normal;
}

namespace {
// Bekker's flat-plate estimate W = k b sqrt(2 r) B(n) z^(n + 1/2), with
// B(n) = int_0^1 (1 - u^2)^n du = sqrt(pi) Gamma(n+1) / (2 Gamma(n+3/2)).
double initialSinkage(const WongReeceWheel& wheel, double load) {
  const auto& s = wheel.soil();
  const double r = wheel.wheel().effectiveRadius();
  const double b = wheel.wheel().width;
  const double B = std::sqrt(kPi) * std::tgamma(s.n + 1.0) / (2.0 * std::tgamma(s.n + 1.5));
  const double k = s.pressureModulus(b);
  return std::pow(load / (k * b * std::sqrt(2.0 * r) * B), 1.0 / (s.n + 0.5));
}
}  // namespace

QuasiStaticResult solveQuasiStatic(const WongReeceWheel& wheel, double load, double slip,
                                   const QuasiStaticOptions& options) {
  if (!std::isfinite(load) || load <= 0.0)
    throw InputError("quasi-static wheel: the load must be positive, got " + formatNumber(load) + " N");
  if (!std::isfinite(slip) || slip < -1.0 || slip > 1.0)
    throw InputError("quasi-static wheel: the slip must be in [-1, 1], got " + formatNumber(slip));
  const double r = wheel.wheel().effectiveRadius();
  double lo = 0.0, hi = r;
  double Fn = 0.0, dFn = 0.0;
  normalForceAndDerivative(wheel, hi, slip, Fn, dFn);
  if (Fn < load)
    throw ComputationError("soil '" + wheel.soil().name + "' cannot carry " + formatNumber(load) +
                           " N at slip " + formatNumber(slip) + ": capacity " + formatNumber(Fn) +
                           " N when the sinkage reaches the wheel radius " + formatNumber(r) + " m");
  const double tol = options.load_tolerance * load;
  double z = std::min(initialSinkage(wheel, load), 0.5 * r);
  QuasiStaticResult out;
  out.load = load;
  out.slip = slip;
  for (int it = 1; it <= options.max_iterations; ++it) {
    normalForceAndDerivative(wheel, z, slip, Fn, dFn);
    const double g = Fn - load;
    out.iterations = it;
    if (std::abs(g) <= tol) {
      out.sinkage = z;
      out.forces = wheel.evaluateAtSlip(z, slip);
      return out;
    }
    if (g < 0.0) lo = z; else hi = z;
    double next = dFn > 0.0 ? z - g / dFn : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15 * r) break;
    z = next;
  }
  throw ComputationError("quasi-static wheel: no convergence for load " + formatNumber(load) + " N at slip " +
                         formatNumber(slip) + " (last sinkage " + formatNumber(z) + " m, residual " +
                         formatNumber(Fn - load) + " N)");
}

}  // namespace rover::terra
