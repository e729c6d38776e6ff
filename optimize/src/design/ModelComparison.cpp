#include "rover/optimize/design/ModelComparison.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::opt {

std::vector<SoilVariant> soilVariants(const terra::Soil& base, const std::string& base_label,
                                      const std::vector<double>& kc, const std::vector<double>& kphi) {
  if (kc.size() != kphi.size() || kc.empty())
    throw InputError("soil variants: kc_factors and kphi_factors must have the same (non-zero) length (" +
                     std::to_string(kc.size()) + " vs " + std::to_string(kphi.size()) + ")");
  std::vector<SoilVariant> out;
  std::set<std::string> labels;
  for (std::size_t k = 0; k < kc.size(); ++k) {
    if (!(kc[k] > 0.0) || !(kphi[k] > 0.0))
      throw InputError("soil variants: factor pair " + std::to_string(k) + " must be > 0");
    SoilVariant v;
    v.soil = base;
    v.soil.k_c *= kc[k];
    v.soil.k_phi *= kphi[k];
    v.label = base_label;
    if (kc[k] != 1.0) v.label += "_kc" + formatNumber(kc[k]);
    if (kphi[k] != 1.0) v.label += "_kphi" + formatNumber(kphi[k]);
    v.soil.name = v.label;
    if (!labels.insert(v.label).second) throw InputError("soil variants: pair " + std::to_string(k) + " repeats " + v.label);
    terra::validateSoil(v.soil, v.label);
    out.push_back(std::move(v));
  }
  return out;
}

TorqueComparison compareTorqueDriven(const rovers::PlanarRoverParameters& rover, const rovers::SoilContact& contact,
                                     const rovers::TorqueRunOptions& options) {
  TorqueComparison c;
  c.predictive = rovers::simulateTorqueDriven(rover, contact, options);
  const double a = c.predictive.acceleration;
  c.observative = rovers::observativeReactions(rover, options.alpha, a);
  c.closed_form = rovers::closedFormReactions(rover, options.alpha, a);
  c.torque_driven = rovers::torqueDrivenReactions(rover, options.alpha, options.torque.peak);
  double e = std::abs(c.observative.drive_torque - c.closed_form.drive_torque) / rover.wheel_radius;
  for (int i = 0; i < 2; ++i) {
    e = std::max(e, std::abs(c.observative.tangential[i] - c.closed_form.tangential[i]));
    e = std::max(e, std::abs(c.observative.normal[i] - c.closed_form.normal[i]));
  }
  c.closed_form_error = e;
  return c;
}

std::vector<std::string> torqueComparisonColumns() {
  return {"acceleration_m_s2", "acceleration_std_m_s2", "final_speed_m_s", "F_u1_N", "F_u2_N", "net_tangential_N",
          "F_v1_N", "F_v2_N", "slip1", "slip2", "sinkage1_m", "sinkage2_m", "T_r1_Nm", "T_r2_Nm",
          "lambda_u1_N", "lambda_u2_N", "lambda_v1_N", "lambda_v2_N", "T1_obs_Nm", "virtual_friction",
          "closed_form_error_N", "lambda_u1_torque_N", "lambda_u2_torque_N", "acceleration_torque_m_s2", "steps",
          "min_step_s"};
}

Outputs torqueComparisonOutputs(const TorqueComparison& c) {
  const auto& P = c.predictive;
  const auto& O = c.observative;
  const auto& Q = c.torque_driven;
  return {{"acceleration_m_s2", P.acceleration},
          {"acceleration_std_m_s2", P.acceleration_std},
          {"final_speed_m_s", P.final_speed},
          {"F_u1_N", P.axles[0].tangential},
          {"F_u2_N", P.axles[1].tangential},
          {"net_tangential_N", P.axles[0].tangential + P.axles[1].tangential},
          {"F_v1_N", P.axles[0].normal},
          {"F_v2_N", P.axles[1].normal},
          {"slip1", P.axles[0].slip},
          {"slip2", P.axles[1].slip},
          {"sinkage1_m", P.axles[0].sinkage},
          {"sinkage2_m", P.axles[1].sinkage},
          {"T_r1_Nm", P.axles[0].torque},
          {"T_r2_Nm", P.axles[1].torque},
          {"lambda_u1_N", O.tangential[0]},
          {"lambda_u2_N", O.tangential[1]},
          {"lambda_v1_N", O.normal[0]},
          {"lambda_v2_N", O.normal[1]},
          {"T1_obs_Nm", O.drive_torque},
          {"virtual_friction", O.virtualFriction()},
          {"closed_form_error_N", c.closed_form_error},
          {"lambda_u1_torque_N", Q.tangential[0]},
          {"lambda_u2_torque_N", Q.tangential[1]},
          {"acceleration_torque_m_s2", Q.acceleration},
          {"steps", static_cast<double>(P.steps)},
          {"min_step_s", P.min_step_used}};
}

CoupledComparison compareCoupled(const rovers::PlanarRoverParameters& rover, const rovers::SoilContact& contact,
                                 const rovers::DrawbarRunOptions& options, double acceleration) {
  CoupledComparison c;
  c.predictive = rovers::simulateCoupledDrawbarPull(rover, contact, options);
  c.observative = rovers::observativeReactions(rover, 1.0, acceleration);
  c.offset = rover.centreOfMassOffset();
  return c;
}

std::vector<std::string> coupledComparisonColumns() {
  return {"offset_m", "drawbar_pull_N", "drawbar_pull_std_N", "net_tangential_N", "drive_torque_Nm", "F_u1_N",
          "F_u2_N", "F_v1_N", "F_v2_N", "normal_difference_pred_N", "normal_balance_pred_N", "slip1", "slip2", "sinkage1_m", "sinkage2_m",
          "lambda_v1_N", "lambda_v2_N", "normal_difference_obs_N", "normal_balance_obs_N"};
}

Outputs coupledComparisonOutputs(const CoupledComparison& c) {
  const auto& P = c.predictive;
  const auto& O = c.observative;
  return {{"offset_m", c.offset},
          {"drawbar_pull_N", P.drawbar_pull},
          {"drawbar_pull_std_N", P.drawbar_pull_std},
          {"net_tangential_N", P.net_tangential},
          {"drive_torque_Nm", P.drive_torque},
          {"F_u1_N", P.axles[0].tangential},
          {"F_u2_N", P.axles[1].tangential},
          {"F_v1_N", P.axles[0].normal},
          {"F_v2_N", P.axles[1].normal},
          {"normal_difference_pred_N", P.axles[0].normal - P.axles[1].normal},
          {"normal_balance_pred_N", -std::abs(P.axles[0].normal - P.axles[1].normal)},
          {"slip1", P.axles[0].slip},
          {"slip2", P.axles[1].slip},
          {"sinkage1_m", P.axles[0].sinkage},
          {"sinkage2_m", P.axles[1].sinkage},
          {"lambda_v1_N", O.normal[0]},
          {"lambda_v2_N", O.normal[1]},
          {"normal_difference_obs_N", O.normalDifference()},
          // The indicator: the more even the normal reactions, the higher the traction (Section 3.5).
          {"normal_balance_obs_N", -std::abs(O.normalDifference())}};
}

}  // namespace rover::opt
