#pragma once
/// \file MeasurementModel.hpp
/// The model of one drawbar-pull measurement: the quasi-static wheel of
/// QuasiStaticWheel.hpp (what single_wheel uses by default: Wong-Reece rear
/// region with the soil file's a0, a1; no grousers) and its exact derivatives
/// with respect to the freed soil parameters, for Ceres.
///
/// Implicit-function derivative. The sinkage z(p) solves F_n(z, p) = W, so
///   dz/dp = -(dF_n/dp) / (dF_n/dz),   dF_D/dp = dF_D/dp|_z + dF_D/dz dz/dp.
/// It is obtained without differentiating the bisection/Newton iterations:
///   1. z0 = solveQuasiStatic(W, i) in doubles (any number of iterations);
///   2. in the Jet type, g = F_n(z0; p) - W (value ~ 0, derivative dF_n/dp);
///   3. one Newton step z = z0 - g / (dF_n/dz)(z0), dF_n/dz in doubles: the
///      Jet part of z is exactly -dF_n/dp / dF_n/dz (the derivative of the
///      double denominator is multiplied by g ~ 0 and drops out);
///   4. F_D(z; p) = F_t - R_c (Eq. 4.1) in Jets.
/// The stress integrals use the fixed Gauss-Legendre nodes of ContactPatch.hpp,
/// so the discrete model is smooth in every parameter.
///
/// Residuals of a row (weight w, sinkage weight lambda [N/m]):
///   r_D = sqrt(w) (F_D,model - F_D,measured)            [N]
///   r_z = sqrt(w) lambda (z_model - z_measured)          [N], only when z is measured
/// lambda converts metres of sinkage into newtons of drawbar pull; for honest
/// intervals choose lambda = sigma_DBP / sigma_z (the noise ratio), so that all
/// residuals share one variance (the s^2 of the covariance).

#include <ceres/cost_function.h>

#include "rover/identify/Experiment.hpp"
#include "rover/identify/SoilParameters.hpp"
#include "rover/terramechanics/ContactPatch.hpp"
#include "rover/terramechanics/Soil.hpp"
#include "rover/terramechanics/WongReeceWheel.hpp"

namespace rover::ident {

/// Model output for one measurement.
struct Prediction {
  double drawbar_pull = 0.0;  ///< F_D [N]
  double sinkage = 0.0;       ///< z [m]
};

/// The plain double pipeline (multipassSoil, solveQuasiStatic, evaluateAtSlip)
/// for the row's geometry, load, slip and pass on `soil`. Throws
/// ComputationError when the soil cannot carry the load.
Prediction predictMeasurement(const terra::Soil& soil, const Measurement& m,
                              terra::StressModel model = terra::StressModel::WongReece);

/// Ceres cost of one row: 1 residual (drawbar pull) or 2 (plus sinkage), one
/// parameter block of the freed scaled parameters (SoilParameterization).
/// Evaluate() returns false (Ceres then shortens the step) when the soil at the
/// trial point cannot carry the row's load. Thread-safe (const, no state).
/// Cost: one quasi-static solve (~5 Newton steps in dual numbers) and two
/// patch evaluations, in Jets of dimension size() when Jacobians are asked for.
class MeasurementCost final : public ceres::CostFunction {
 public:
  /// `parameterization` must outlive the cost. sinkage_weight = lambda [N/m];
  /// the sinkage residual is added only when the row has a sinkage and
  /// sinkage_weight > 0.
  MeasurementCost(const SoilParameterization& parameterization, const Measurement& m, double sinkage_weight,
                  terra::StressModel model = terra::StressModel::WongReece);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  bool hasSinkageResidual() const { return num_residuals() == 2; }

 private:
  template <class T>
  void residualsAt(const T* x, double z0, double dFn_dz, T* out) const;
  template <int N>
  void jetResiduals(const double* x, double z0, double dFn_dz, double* residuals, double* jacobian) const;

  const SoilParameterization& param_;
  Measurement m_;
  double sqrt_w_ = 1.0;
  double sinkage_weight_ = 0.0;
  double multipass_factor_ = 1.0;
  terra::StressModel model_;
};

}  // namespace rover::ident
