#include "rover/identify/MeasurementModel.hpp"

#include <ceres/jet.h>

#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"

namespace rover::ident {

namespace {
terra::WongReeceWheel makeWheel(const terra::Soil& soil, const Measurement& m, terra::StressModel model) {
  terra::WheelModelOptions options;
  options.stress = model;
  return terra::WongReeceWheel(terra::Wheel{m.radius, m.width, 0.0}, terra::multipassSoil(soil, m.pass - 1, m.slip),
                               options);
}
}  // namespace

Prediction predictMeasurement(const terra::Soil& soil, const Measurement& m, terra::StressModel model) {
  const auto wheel = makeWheel(soil, m, model);
  const auto qs = terra::solveQuasiStatic(wheel, m.normal_load, m.slip);
  return {qs.forces.drawbar_pull, qs.sinkage};
}

MeasurementCost::MeasurementCost(const SoilParameterization& parameterization, const Measurement& m,
                                 double sinkage_weight, terra::StressModel model)
    : param_(parameterization), m_(m), sqrt_w_(std::sqrt(m.weight)), model_(model) {
  const bool sinkage = m.sinkage.has_value() && sinkage_weight > 0.0;
  sinkage_weight_ = sinkage ? sinkage_weight : 0.0;
  set_num_residuals(sinkage ? 2 : 1);
  mutable_parameter_block_sizes()->push_back(parameterization.size());
  multipass_factor_ = terra::multipassFactor(param_.prior().multipass, m.pass - 1, m.slip);
  if (!(2.0 - multipass_factor_ > 0.0))
    throw InputError("", m.line, "pass",
                     "pass " + std::to_string(m.pass) + " makes the multipass factor f = " +
                         formatNumber(multipass_factor_) + " >= 2, so K (2 - f) <= 0 (Eq. 4.10)");
}

template <class T>
void MeasurementCost::residualsAt(const T* x, double z0, double dFn_dz, T* out) const {
  const terra::SoilParamsT<T> p = param_.paramsAt<T>(x, multipass_factor_);
  const T r(m_.radius), b(m_.width), slip(m_.slip);
  // Implicit-function step (file comment of MeasurementModel.hpp).
  const auto at_z0 = terra::patchForces<T>(p, r, b, T(z0), slip, model_);
  const T g = at_z0.normal_sigma + at_z0.normal_tau - T(m_.normal_load);
  const T z = T(z0) - g / dFn_dz;
  const auto at_z = terra::patchForces<T>(p, r, b, z, slip, model_);
  out[0] = sqrt_w_ * (at_z.traction - at_z.resistance - T(m_.drawbar_pull));  // Eq. (4.1)
  if (sinkage_weight_ > 0.0) out[1] = (sqrt_w_ * sinkage_weight_) * (z - T(*m_.sinkage));
}

template <int N>
void MeasurementCost::jetResiduals(const double* x, double z0, double dFn_dz, double* residuals,
                                   double* jacobian) const {
  using J = ceres::Jet<double, N>;
  J xj[N];
  for (int k = 0; k < N; ++k) xj[k] = J(x[k], k);
  J out[2];
  residualsAt<J>(xj, z0, dFn_dz, out);
  for (int r = 0; r < num_residuals(); ++r) {
    residuals[r] = out[r].a;
    for (int k = 0; k < N; ++k) jacobian[r * N + k] = out[r].v[k];
  }
}

bool MeasurementCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const double* x = parameters[0];
  for (int k = 0; k < param_.size(); ++k)
    if (!std::isfinite(x[k])) return false;
  const terra::Soil soil = param_.soilAt(x);
  double z0 = 0.0, Fn = 0.0, dFn = 0.0;
  try {
    const auto wheel = makeWheel(soil, m_, model_);
    z0 = terra::solveQuasiStatic(wheel, m_.normal_load, m_.slip).sinkage;
    terra::normalForceAndDerivative(wheel, z0, m_.slip, Fn, dFn);
  } catch (const ComputationError&) {
    return false;  // the trial soil cannot carry the load: Ceres shortens the step
  }
  if (!(dFn > 0.0)) return false;

  if (jacobians == nullptr || jacobians[0] == nullptr) {
    residualsAt<double>(x, z0, dFn, residuals);
  } else {
    switch (param_.size()) {
      case 1: jetResiduals<1>(x, z0, dFn, residuals, jacobians[0]); break;
      case 2: jetResiduals<2>(x, z0, dFn, residuals, jacobians[0]); break;
      case 3: jetResiduals<3>(x, z0, dFn, residuals, jacobians[0]); break;
      case 4: jetResiduals<4>(x, z0, dFn, residuals, jacobians[0]); break;
      case 5: jetResiduals<5>(x, z0, dFn, residuals, jacobians[0]); break;
      case 6: jetResiduals<6>(x, z0, dFn, residuals, jacobians[0]); break;
      default: return false;
    }
  }
  for (int r = 0; r < num_residuals(); ++r)
    if (!std::isfinite(residuals[r])) return false;
  return true;
}

}  // namespace rover::ident
