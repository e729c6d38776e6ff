#pragma once
/// \file ModelComparison.hpp
/// One point of the Chapter 3 studies: the predictive and the observative
/// model of the same planar rover in the same motion (Section 3.4.3), as the
/// named outputs of a results table (columns with units).
///
/// Torque-driven comparison (alpha and wheel-radius sweeps, Figs. 3.3-3.5):
///   1. predictive: simulateTorqueDriven (torque trapezoid split by alpha),
///      averages over the 2.5-12 s window;
///   2. observative: Eq. (3.19) at the predictive steady acceleration (the
///      thesis's procedure), checked against the closed forms Eqs.
///      (3.23)-(3.26), (3.42) (closed_form_error_N);
///   3. observative at the applied torque instead, Eq. (3.14): no soil
///      information at all (the *_torque_* columns).
/// Coupled-wheel comparison (CoM sweep and Juno, Fig. 3.7, Section 3.5):
///   1. predictive: simulateCoupledDrawbarPull at a slip;
///   2. observative normal reactions, Eq. (3.19) at a given acceleration
///      (0 for the constant-speed drawbar-pull test).
///
/// Soil variants: the studies vary k_c and k_phi of a base soil by factors
/// (Section 3.4.3, Fig. 3.4), labelled "<base>_kc<f>_kphi<g>".

#include <string>
#include <vector>

#include "rover/optimize/sweep/ResultFile.hpp"
#include "rover/rovers/ObservativeModel.hpp"
#include "rover/rovers/PredictiveModel.hpp"

namespace rover::opt {

struct SoilVariant {
  std::string label;
  terra::Soil soil;
};

/// Pairs (kc_factors[k], kphi_factors[k]) applied to `base`; label `base_label`
/// for the pair (1, 1), else base_label + "_kc<f>" and/or "_kphi<g>". Throws
/// InputError on lists of different lengths, a factor <= 0 or a repeated pair.
std::vector<SoilVariant> soilVariants(const terra::Soil& base, const std::string& base_label,
                                      const std::vector<double>& kc_factors,
                                      const std::vector<double>& kphi_factors);

struct TorqueComparison {
  rovers::TorqueRunResult predictive;
  rovers::ObservativeReactions observative;   ///< Eq. (3.19) at the predictive acceleration
  rovers::ObservativeReactions closed_form;   ///< Eqs. (3.23)-(3.26), (3.42), same acceleration
  rovers::ObservativeReactions torque_driven; ///< Eq. (3.14) at the applied (hold) torque
  double closed_form_error = 0.0;             ///< largest |Eq. 3.19 - closed form| [N]
};

TorqueComparison compareTorqueDriven(const rovers::PlanarRoverParameters& rover, const rovers::SoilContact& contact,
                                     const rovers::TorqueRunOptions& options);
/// Output columns of compareTorqueDriven, in order.
std::vector<std::string> torqueComparisonColumns();
Outputs torqueComparisonOutputs(const TorqueComparison& c);

struct CoupledComparison {
  rovers::DrawbarRunResult predictive;
  rovers::ObservativeReactions observative;  ///< Eq. (3.19) at `acceleration`
  double offset = 0.0;                       ///< CoM offset of the main body [m]
};

CoupledComparison compareCoupled(const rovers::PlanarRoverParameters& rover, const rovers::SoilContact& contact,
                                 const rovers::DrawbarRunOptions& options, double acceleration = 0.0);
std::vector<std::string> coupledComparisonColumns();
Outputs coupledComparisonOutputs(const CoupledComparison& c);

}  // namespace rover::opt
