#pragma once
/// \file Identifiability.hpp
/// Which freed parameters the data cannot separate, from the singular values
/// of the Jacobian of the residuals at the optimum.
///
/// The Jacobian J (residuals x freed parameters) is first equilibrated, each
/// column divided by its norm, so that the test does not depend on the units
/// or scaling of the parameters. A singular value sigma_k < rank_tolerance *
/// sigma_max marks a near-null direction v_k: moving the parameters along v_k
/// leaves the residuals unchanged to first order. A parameter is "confounded"
/// when its unit vector has a projection of at least `participation` onto the
/// near-null space (the norm of its row of V restricted to the near-null
/// columns, which does not depend on the basis chosen in that space).
/// Example: k_c and k_phi freed with a single wheel width enter the model only
/// through k_c / b + k_phi (Eq. 3.11): their columns are proportional, one
/// singular value is zero to rounding, and both are confounded.
///
/// rank_tolerance = 1e-7 matches ceres::Covariance's default
/// min_reciprocal_condition_number = 1e-14 on the eigenvalues of J^T J
/// (sigma^2). It sits far above the relative error of the exact derivatives
/// (~1e-10, the tolerance of the quasi-static solve) and far below the
/// conditioning of merely poorly determined problems (k_phi from drawbar pull
/// alone: ~1e-2), which get honest wide intervals instead.

#include <Eigen/Dense>
#include <vector>

namespace rover::ident {

struct IdentifiabilityReport {
  /// Singular values of the equilibrated Jacobian, descending.
  Eigen::VectorXd singular_values;
  /// Norms of the Jacobian's columns (the equilibration).
  Eigen::VectorXd column_norms;
  /// Number of singular values >= rank_tolerance * sigma_max.
  int rank = 0;
  /// Near-null directions in equilibrated coordinates, one per column.
  Eigen::MatrixXd null_directions;
  /// Indices (columns of J) of the confounded parameters, ascending.
  std::vector<int> confounded;
};

/// Analyses J (rows >= 1, cols >= 1). Cost: one dense SVD, O(rows cols^2).
IdentifiabilityReport analyzeIdentifiability(const Eigen::MatrixXd& jacobian, double rank_tolerance = 1e-7,
                                             double participation = 0.1);

}  // namespace rover::ident
