#pragma once
// Internal helpers shared by Kinematics.cpp and VelocityTransformation.cpp:
// the dependent/independent partition (Eq. B.37), row selection, the split
// A = [A_D A_I] (Eq. B.38) and the rank-revealing least-squares solve.

#include <limits>
#include <vector>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseQR>

#include "rover/core/Error.hpp"
#include "rover/multibody/DynamicSystem.hpp"

namespace rover::mbd::kinematics_detail {

using Sparse = Eigen::SparseMatrix<double>;

// Column partition of the velocity space (Eq. B.37).
struct Partition {
  std::vector<int> dep_of;  // column -> dependent index or -1
  std::vector<int> ind_of;  // column -> independent index or -1
  int n_dep = 0;
  int n_ind = 0;
};

inline Partition partition(int nv, const std::vector<int>& independent) {
  Partition p;
  p.dep_of.assign(static_cast<std::size_t>(nv), -1);
  p.ind_of.assign(static_cast<std::size_t>(nv), -1);
  for (int c : independent) {
    if (c < 0 || c >= nv)
      throw InputError("kinematic problem: independent index " + std::to_string(c) +
                       " outside the velocity space (nv = " + std::to_string(nv) + ")");
    if (p.ind_of[static_cast<std::size_t>(c)] >= 0)
      throw InputError("kinematic problem: independent index " + std::to_string(c) + " repeated");
    p.ind_of[static_cast<std::size_t>(c)] = p.n_ind++;
  }
  for (int c = 0; c < nv; ++c)
    if (p.ind_of[static_cast<std::size_t>(c)] < 0) p.dep_of[static_cast<std::size_t>(c)] = p.n_dep++;
  return p;
}

// Rows to use: active constraints, optionally holonomic rows only.
inline std::vector<int> selectRows(const BlockLayout& L, const Terms& T, bool holonomic_only) {
  std::vector<int> rows;
  for (std::size_t c = 0; c < L.row_blocks.size(); ++c) {
    if (!T.active[c]) continue;
    const auto& rb = L.row_blocks[c];
    for (int r = rb.row; r < rb.row + rb.rows; ++r)
      if (!holonomic_only || L.holonomic[static_cast<std::size_t>(r)]) rows.push_back(r);
  }
  return rows;
}

inline void split(const BlockLayout& L, const Terms& T, const std::vector<int>& rows, const Partition& P,
           Sparse& AD, Sparse& AI) {
  const Sparse A = jacobianMatrix(L, T);
  std::vector<int> row_of(static_cast<std::size_t>(L.m), -1);
  for (std::size_t k = 0; k < rows.size(); ++k) row_of[static_cast<std::size_t>(rows[k])] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> td, ti;
  for (int col = 0; col < A.outerSize(); ++col)
    for (Sparse::InnerIterator it(A, col); it; ++it) {
      const int r = row_of[static_cast<std::size_t>(it.row())];
      if (r < 0) continue;
      const int d = P.dep_of[static_cast<std::size_t>(col)];
      if (d >= 0)
        td.emplace_back(r, d, it.value());
      else
        ti.emplace_back(r, P.ind_of[static_cast<std::size_t>(col)], it.value());
    }
  AD.resize(static_cast<Eigen::Index>(rows.size()), P.n_dep);
  AD.setFromTriplets(td.begin(), td.end());
  AD.makeCompressed();
  AI.resize(static_cast<Eigen::Index>(rows.size()), P.n_ind);
  AI.setFromTriplets(ti.begin(), ti.end());
  AI.makeCompressed();
}

// Least-squares (basic) solution of AD x = rhs by rank-revealing sparse QR.
inline Eigen::VectorXd leastSquares(const Sparse& AD, const Eigen::VectorXd& rhs, double threshold, int& rank) {
  if (AD.rows() == 0 || AD.cols() == 0) {
    rank = 0;
    return Eigen::VectorXd::Zero(AD.cols());
  }
  Eigen::SparseQR<Sparse, Eigen::COLAMDOrdering<int>> qr;
  if (threshold > 0.0) qr.setPivotThreshold(threshold);
  qr.compute(AD);
  if (qr.info() != Eigen::Success) throw ComputationError("kinematic problem: sparse QR of A_D failed");
  rank = static_cast<int>(qr.rank());
  Eigen::VectorXd x = qr.solve(rhs);
  if (qr.info() != Eigen::Success || !x.allFinite())
    throw ComputationError("kinematic problem: sparse QR solve failed");
  return x;
}

inline Eigen::VectorXd gather(const Eigen::VectorXd& full, const Partition& P, bool dependent) {
  Eigen::VectorXd out(dependent ? P.n_dep : P.n_ind);
  for (std::size_t c = 0; c < P.dep_of.size(); ++c) {
    const int k = dependent ? P.dep_of[c] : P.ind_of[c];
    if (k >= 0) out[k] = full[static_cast<Eigen::Index>(c)];
  }
  return out;
}

inline void scatterDependent(const Eigen::VectorXd& xd, const Partition& P, Eigen::VectorXd& full) {
  for (std::size_t c = 0; c < P.dep_of.size(); ++c)
    if (P.dep_of[c] >= 0) full[static_cast<Eigen::Index>(c)] = xd[P.dep_of[c]];
}

inline Eigen::VectorXd selected(const Eigen::VectorXd& x, const std::vector<int>& rows) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) out[static_cast<Eigen::Index>(k)] = x[rows[k]];
  return out;
}

}  // namespace rover::mbd::kinematics_detail
