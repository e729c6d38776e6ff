#include "rover/identify/Identifiability.hpp"

namespace rover::ident {

IdentifiabilityReport analyzeIdentifiability(const Eigen::MatrixXd& J, double rank_tolerance, double participation) {
  IdentifiabilityReport out;
  const Eigen::Index p = J.cols();
  out.column_norms = J.colwise().norm().transpose();
  Eigen::MatrixXd Js = J;
  for (Eigen::Index j = 0; j < p; ++j)
    if (out.column_norms[j] > 0.0) Js.col(j) /= out.column_norms[j];  // a zero column stays zero: null direction e_j

  // Thin SVD of J_s; with fewer rows than columns the missing singular values are 0.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeFullV);
  Eigen::VectorXd sigma = Eigen::VectorXd::Zero(p);
  sigma.head(svd.singularValues().size()) = svd.singularValues();
  out.singular_values = sigma;
  const double sigma_max = sigma.size() > 0 ? sigma[0] : 0.0;
  std::vector<Eigen::Index> null_cols;
  for (Eigen::Index k = 0; k < p; ++k) {
    if (sigma[k] >= rank_tolerance * sigma_max && sigma_max > 0.0) ++out.rank;
    else null_cols.push_back(k);
  }
  out.null_directions.resize(p, static_cast<Eigen::Index>(null_cols.size()));
  for (std::size_t c = 0; c < null_cols.size(); ++c) out.null_directions.col(c) = svd.matrixV().col(null_cols[c]);
  for (Eigen::Index j = 0; j < p; ++j)
    if (out.null_directions.cols() > 0 && out.null_directions.row(j).norm() >= participation)
      out.confounded.push_back(static_cast<int>(j));
  return out;
}

}  // namespace rover::ident
