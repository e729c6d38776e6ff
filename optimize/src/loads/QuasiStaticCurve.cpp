#include "rover/optimize/loads/QuasiStaticCurve.hpp"

#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/loads/SecondOrderDual.hpp"
#include "rover/terramechanics/ContactPatch.hpp"
#include "rover/terramechanics/Multipass.hpp"

namespace rover::opt {

SinkageDerivatives sinkageDerivatives(const terra::WongReeceWheel& wheel, double z, double slip) {
  const auto& p = wheel.params();
  const terra::SoilParamsT<Dual2> dp{p.n, p.c, p.tan_phi, p.k_c, p.k_phi, p.K, p.a0, p.a1};
  const auto f = terra::patchForces<Dual2>(dp, Dual2(wheel.wheel().effectiveRadius()), Dual2(wheel.wheel().width),
                                           Dual2::variable(z), Dual2(slip), wheel.options().stress);
  const Dual2 Fn = f.normal_sigma + f.normal_tau;  // Eq. (3.9)
  const Dual2 FD = f.traction - f.resistance;      // Eq. (4.1)
  return {Fn.v, Fn.d, Fn.dd, FD.v, FD.d, FD.dd};
}

QuasiStaticCurve::QuasiStaticCurve(const terra::WongReeceWheel& wheel, double slip, double min_load)
    : wheel_(wheel), slip_(slip), min_load_(min_load) {
  if (!std::isfinite(slip) || slip < -1.0 || slip > 1.0)
    throw InputError("quasi-static curve: the slip must be in [-1, 1], got " + formatNumber(slip));
  capacity_ = terra::loadCapacity(wheel_, slip_);
  max_load_ = capacity_ * (1.0 - 1e-6);
  if (!(min_load > 0.0) || !(min_load < max_load_))
    throw InputError("quasi-static curve: the smallest load must be in (0, " + formatNumber(max_load_) +
                     ") N (the soil's capacity), got " + formatNumber(min_load));
  // Tighter than the solver's default: the optimizers' stationarity tests see
  // the residual load error through the slope.
  solve_options_.load_tolerance = 1e-12;
}

CurveValue QuasiStaticCurve::evaluate(double W) const {
  if (!(W >= min_load_ && W <= max_load_))
    throw InputError("quasi-static curve: load " + formatNumber(W) + " N outside the model's range [" +
                     formatNumber(min_load_) + ", " + formatNumber(max_load_) + "] N");
  const terra::QuasiStaticResult r = terra::solveQuasiStatic(wheel_, W, slip_, solve_options_);
  const SinkageDerivatives s = sinkageDerivatives(wheel_, r.sinkage, slip_);
  if (!(s.normal_dz > 0.0))
    throw ComputationError("quasi-static curve: dF_n/dz = " + formatNumber(s.normal_dz) + " N/m at load " +
                           formatNumber(W) + " N; the load does not determine the sinkage");
  // Implicit function theorem on F_n(z) = W.
  const double slope = s.drawbar_pull_dz / s.normal_dz;
  const double curvature = (s.drawbar_pull_dz2 - slope * s.normal_dz2) / (s.normal_dz * s.normal_dz);
  return {r.forces.drawbar_pull, slope, curvature};
}

std::string QuasiStaticCurve::describe() const {
  return "quasi-static wheel model, soil '" + wheel_.soil().name + "', slip " + formatNumber(slip_) + ", loads [" +
         formatNumber(min_load_) + ", " + formatNumber(max_load_) + "] N";
}

terra::WongReeceWheel passWheel(const terra::Wheel& wheel, const terra::Soil& untouched, int pass, double slip,
                                const terra::WheelModelOptions& options) {
  if (pass < 1) throw InputError("multipass: the pass number must be >= 1, got " + std::to_string(pass));
  return terra::WongReeceWheel(wheel, terra::multipassSoil(untouched, pass - 1, slip), options);
}

}  // namespace rover::opt
