#pragma once
/// \file QuasiStaticCurve.hpp
/// The model-based objective source (beyond the thesis, which fits
/// polynomials): F_D(F_n) of one wheel evaluated by the quasi-static test bed
/// itself (rover::terra::solveQuasiStatic, Section 4.3.1), no fit.
///
/// Derivatives, exact for the discrete model, by the implicit function
/// theorem. At steady state the load W equals F_n(z) at the solved sinkage z,
/// so with primes for d/dz at fixed slip:
///   dF_D/dW   = F_D' / F_n'
///   d2F_D/dW2 = (F_D'' - (F_D'/F_n') F_n'') / F_n'^2
/// F_n', F_n'', F_D', F_D'' come from one pass of the stress integrals
/// (rover::terra::patchForces) in the second-order dual number Dual2, seeded
/// in z. Nothing is differentiated through the Newton/bisection iterations.
///
/// Cost of evaluate(): one quasi-static solve (a few Newton steps, each one
/// first-order dual evaluation of the patch) plus one Dual2 evaluation of the
/// patch: median 9 us per evaluation (Google Benchmark, this machine's class).

#include <string>

#include "rover/optimize/loads/DrawbarPullCurve.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::opt {

/// F_n and F_D of the wheel at sinkage z and slip i, and their first two
/// derivatives in z (exact for the discrete model). Forward travel, no damping.
struct SinkageDerivatives {
  double normal = 0.0;            ///< F_n [N]
  double normal_dz = 0.0;         ///< dF_n/dz [N/m]
  double normal_dz2 = 0.0;        ///< d2F_n/dz2 [N/m^2]
  double drawbar_pull = 0.0;      ///< F_D = F_t - R_c, Eq. (4.1) [N]
  double drawbar_pull_dz = 0.0;   ///< dF_D/dz [N/m]
  double drawbar_pull_dz2 = 0.0;  ///< d2F_D/dz2 [N/m^2]
};

/// The derivatives above at sinkage z in (0, r], slip in [-1, 1].
SinkageDerivatives sinkageDerivatives(const terra::WongReeceWheel& wheel, double z, double slip);

/// F_D(W) of a wheel at a fixed slip by the quasi-static solver. A small value
/// type (the wheel is copied); evaluate() is thread-safe.
class QuasiStaticCurve final : public DrawbarPullCurve {
 public:
  /// Load range [min_load, capacity], where capacity is the load carried when
  /// the sinkage reaches the wheel radius (terra::loadCapacity), less 1 ppm so
  /// that the clamped patch (z = r) is never touched. min_load (default 1 N)
  /// keeps away from W -> 0, where dF_D/dW grows without bound (cohesion gives
  /// F_t ~ W^(1/3)). Throws InputError when slip is outside [-1, 1] or
  /// min_load is not positive or not below the capacity.
  QuasiStaticCurve(const terra::WongReeceWheel& wheel, double slip, double min_load = 1.0);

  /// Throws InputError for a load outside [minLoad(), maxLoad()];
  /// ComputationError when the quasi-static solver fails.
  CurveValue evaluate(double normal_load) const override;
  double minLoad() const override { return min_load_; }
  double maxLoad() const override { return max_load_; }
  std::string describe() const override;

  const terra::WongReeceWheel& wheel() const { return wheel_; }
  double slip() const { return slip_; }
  /// Load at which the sinkage reaches the wheel radius [N].
  double capacity() const { return capacity_; }

 private:
  terra::WongReeceWheel wheel_;
  double slip_;
  double min_load_, max_load_, capacity_;
  terra::QuasiStaticOptions solve_options_;
};

/// The wheel that makes pass `pass` (1 = the first wheel, on untouched soil)
/// of a train running at slip `slip`, every earlier pass at the same slip:
/// the soil is terra::multipassSoil(untouched, pass - 1, slip) (Eqs. 4.8-4.10).
/// Throws InputError for pass < 1 or when the multipass model does not
/// extend to that many passes.
terra::WongReeceWheel passWheel(const terra::Wheel& wheel, const terra::Soil& untouched, int pass, double slip,
                                const terra::WheelModelOptions& options = {});

}  // namespace rover::opt
