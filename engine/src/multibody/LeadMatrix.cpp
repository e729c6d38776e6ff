#include "rover/multibody/LeadMatrix.hpp"

#include <algorithm>

#include <Eigen/LU>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "rover/core/Error.hpp"

namespace rover::mbd {

namespace {

// In-place Cholesky of the lower triangle of the n x n column-major block a,
// followed by in-place inversion of the factor: on return a holds G^{-1}
// (lower triangular, upper part zeroed) with G G^T = a. False if not SPD.
template <int BS>
bool choleskyInverse(double* a, int n_runtime) {
  const int n = BS > 0 ? BS : n_runtime;
  auto at = [a, n](int i, int j) -> double& { return a[j * n + i]; };
  for (int j = 0; j < n; ++j) {
    double d = at(j, j);
    for (int k = 0; k < j; ++k) d -= at(j, k) * at(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double g = std::sqrt(d);
    at(j, j) = g;
    const double inv = 1.0 / g;
    for (int i = j + 1; i < n; ++i) {
      double s = at(i, j);
      for (int k = 0; k < j; ++k) s -= at(i, k) * at(j, k);
      at(i, j) = s * inv;
    }
  }
  for (int j = 0; j < n; ++j) {
    const double xjj = 1.0 / at(j, j);
    for (int i = j + 1; i < n; ++i) {
      double s = at(i, j) * xjj;
      for (int k = j + 1; k < i; ++k) s += at(i, k) * at(k, j);
      at(i, j) = -s / at(i, i);
    }
    at(j, j) = xjj;
    for (int i = 0; i < j; ++i) at(i, j) = 0.0;
  }
  return true;
}

}  // namespace

int LeadMatrix::findOff(int row_pos, int col_pos) const {
  const auto first = off_row_.begin() + col_begin_[col_pos];
  const auto last = off_row_.begin() + col_begin_[col_pos + 1];
  const auto it = std::lower_bound(first, last, row_pos);
  if (it == last || *it != row_pos) return -1;
  return static_cast<int>(it - off_row_.begin());
}

void LeadMatrix::analyze(const BlockLayout& layout, std::span<const std::pair<int, int>> extra_couplings) {
  bs_ = layout.block_size;
  nb_ = layout.num_blocks;
  // Block graph: an edge wherever a constraint couples two bodies.
  std::vector<std::set<int>> g(nb_);
  int edges = 0;
  for (const auto& rb : layout.row_blocks)
    for (int a = 0; a < rb.num_slots; ++a)
      for (int b = a + 1; b < rb.num_slots; ++b) {
        const int u = layout.slot_block[rb.first_slot + a];
        const int w = layout.slot_block[rb.first_slot + b];
        if (g[u].insert(w).second) {
          g[w].insert(u);
          ++edges;
        }
      }
  for (const auto& [u, w] : extra_couplings)
    if (u != w && g[u].insert(w).second) {
      g[w].insert(u);
      ++edges;
    }
  // Minimum-degree elimination on the block graph (n is small: O(n^2) is fine).
  perm_.clear();
  std::vector<char> done(nb_, 0);
  std::vector<std::vector<int>> pattern(nb_);
  for (int step = 0; step < nb_; ++step) {
    int best = -1;
    std::size_t best_deg = 0;
    for (int v = 0; v < nb_; ++v)
      if (!done[v] && (best < 0 || g[v].size() < best_deg)) {
        best = v;
        best_deg = g[v].size();
      }
    perm_.push_back(best);
    done[best] = 1;
    pattern[best].assign(g[best].begin(), g[best].end());
    for (int a : pattern[best]) {
      g[a].erase(best);
      for (int b : pattern[best])
        if (b != a) g[a].insert(b);
    }
  }
  iperm_.assign(nb_, 0);
  for (int j = 0; j < nb_; ++j) iperm_[perm_[j]] = j;
  col_begin_.assign(nb_ + 1, 0);
  off_row_.clear();
  for (int j = 0; j < nb_; ++j) {
    std::vector<int> rows;
    for (int u : pattern[perm_[j]]) rows.push_back(iperm_[u]);
    std::sort(rows.begin(), rows.end());
    off_row_.insert(off_row_.end(), rows.begin(), rows.end());
    col_begin_[j + 1] = static_cast<int>(off_row_.size());
  }
  fill_ = static_cast<int>(off_row_.size()) - edges;
  values_.assign((static_cast<std::size_t>(nb_) + off_row_.size()) * bs_ * bs_, 0.0);
  upper_.assign(off_row_.size() * bs_ * bs_, 0.0);
  upper_current_ = false;
  work_.assign(static_cast<std::size_t>(bs_) * bs_ + 2 * bs_, 0.0);

  asm_begin_.assign(layout.row_blocks.size() + 1, 0);
  asm_.clear();
  for (std::size_t c = 0; c < layout.row_blocks.size(); ++c) {
    const auto& rb = layout.row_blocks[c];
    for (int p = rb.first_slot; p < rb.first_slot + rb.num_slots; ++p)
      for (int q = rb.first_slot; q < rb.first_slot + rb.num_slots; ++q) {
        const int pp = iperm_[layout.slot_block[p]];
        const int pq = iperm_[layout.slot_block[q]];
        if (pp < pq) continue;
        const int target = pp == pq ? static_cast<int>(diagOffset(pp))
                                    : static_cast<int>(offOffset(findOff(pp, pq)));
        asm_.push_back({p, q, target});
      }
    asm_begin_[c + 1] = static_cast<int>(asm_.size());
  }

  upd_begin_.assign(nb_ + 1, 0);
  upd_target_.clear();
  upd_a_.clear();
  upd_b_.clear();
  for (int j = 0; j < nb_; ++j) {
    for (int ka = col_begin_[j]; ka < col_begin_[j + 1]; ++ka)
      for (int kb = col_begin_[j]; kb <= ka; ++kb) {
        const int ra = off_row_[ka];
        const int rbw = off_row_[kb];
        const int target = ra == rbw ? static_cast<int>(diagOffset(ra))
                                     : static_cast<int>(offOffset(findOff(ra, rbw)));
        upd_target_.push_back(target);
        upd_a_.push_back(ka);
        upd_b_.push_back(kb);
      }
    upd_begin_[j + 1] = static_cast<int>(upd_target_.size());
  }
  analyzed_ = true;
}

template <int BS>
void LeadMatrix::assembleImpl(const BlockLayout& layout, const Terms& terms,
                              const Eigen::VectorXd& alpha) {
  const int bs = BS > 0 ? BS : bs_;
  using Blk = Eigen::Matrix<double, BS, BS>;
  using Vec = Eigen::Matrix<double, BS, 1>;
  std::fill(values_.begin(), values_.end(), 0.0);
  for (int k = 0; k < nb_; ++k) {
    Eigen::Map<Blk>(values_.data() + diagOffset(iperm_[k]), bs, bs) =
        Eigen::Map<const Blk>(terms.M.data() + static_cast<std::size_t>(k) * bs * bs, bs, bs);
  }
  for (std::size_t c = 0; c < layout.row_blocks.size(); ++c) {
    if (!terms.active[c]) continue;
    const auto& rb = layout.row_blocks[c];
    const double* w = alpha.data() + rb.row;
    for (int e = asm_begin_[c]; e < asm_begin_[c + 1]; ++e) {
      const AssemblyEntry& en = asm_[e];
      const double* ap = terms.A.data() + layout.slot_offset[en.p];
      const double* aq = terms.A.data() + layout.slot_offset[en.q];
      Eigen::Map<Blk> T(values_.data() + en.target, bs, bs);
      // Block (p, q) of A^T alpha A as a sum of rank-one updates, one per equation.
      if constexpr (BS == 6) {
        // The same updates, T(i, j) += (w_r a_p,i) a_q,j in the order of the
        // equations (bit-for-bit the generic loop's), with three columns of T
        // held in registers over all the equations instead of reloaded and
        // stored per equation: two passes of three columns each.
        for (int half = 0; half < 6; half += 3) {
          Vec c0 = T.col(half), c1 = T.col(half + 1), c2 = T.col(half + 2);
          for (int r = 0; r < rb.rows; ++r) {
            const Vec wp = w[r] * Eigen::Map<const Vec>(ap + r * 6);
            const double* q = aq + r * 6 + half;
            c0 += wp * q[0];
            c1 += wp * q[1];
            c2 += wp * q[2];
          }
          T.col(half) = c0;
          T.col(half + 1) = c1;
          T.col(half + 2) = c2;
        }
      } else {
        for (int r = 0; r < rb.rows; ++r) {
          const Eigen::Map<const Vec> a_p(ap + r * bs, bs);
          const Eigen::Map<const Vec> a_q(aq + r * bs, bs);
          T.noalias() += (w[r] * a_p) * a_q.transpose();
        }
      }
    }
  }
}

void LeadMatrix::assemble(const BlockLayout& layout, const Terms& terms,
                          const Eigen::VectorXd& alpha) {
  upper_current_ = false;
  if (bs_ == 6)
    assembleImpl<6>(layout, terms, alpha);
  else
    assembleImpl<Eigen::Dynamic>(layout, terms, alpha);
}

void LeadMatrix::addBlock(int row, int col, const double* B) {
  const int pr = iperm_[row];
  const int pc = iperm_[col];
  const int n = bs_;
  if (pr == pc) {
    double* T = values_.data() + diagOffset(pr);
    for (int i = 0; i < n * n; ++i) T[i] += B[i];
    return;
  }
  // Only the lower triangle (by elimination position) is stored.
  const bool lower = pr > pc;
  const int k = lower ? findOff(pr, pc) : findOff(pc, pr);
  if (k < 0) throw std::logic_error("LeadMatrix::addBlock: block pair not in the analyzed pattern");
  double* T = values_.data() + offOffset(k);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) T[j * n + i] += lower ? B[j * n + i] : B[i * n + j];
}

void LeadMatrix::ensureUpper() {
  if (upper_current_) return;
  const std::size_t nb2 = static_cast<std::size_t>(bs_) * bs_;
  for (std::size_t k = 0; k < off_row_.size(); ++k) {
    const double* Lk = values_.data() + offOffset(static_cast<int>(k));
    double* Uk = upper_.data() + k * nb2;
    for (int j = 0; j < bs_; ++j)
      for (int i = 0; i < bs_; ++i) Uk[j * bs_ + i] = Lk[i * bs_ + j];
  }
  upper_current_ = true;
}

void LeadMatrix::addGeneralBlock(int row, int col, const double* B) {
  if (bs_ != 6) throw std::logic_error("LeadMatrix: the unsymmetric mode needs 6 x 6 blocks");
  ensureUpper();
  const int pr = iperm_[row];
  const int pc = iperm_[col];
  const int n = bs_;
  double* T;
  if (pr == pc) {
    T = values_.data() + diagOffset(pr);
  } else {
    const int k = pr > pc ? findOff(pr, pc) : findOff(pc, pr);
    if (k < 0) throw std::logic_error("LeadMatrix::addGeneralBlock: block pair not in the analyzed pattern");
    T = pr > pc ? values_.data() + offOffset(k) : upper_.data() + static_cast<std::size_t>(k) * n * n;
  }
  for (int i = 0; i < n * n; ++i) T[i] += B[i];
}

bool LeadMatrix::factorizeLU() {
  using Blk = Eigen::Matrix<double, 6, 6>;
  ensureUpper();
  const std::size_t nb2 = 36;
  auto upperAt = [this](std::size_t value_offset) {
    return upper_.data() + (value_offset - static_cast<std::size_t>(nb_) * 36);
  };
  for (int j = 0; j < nb_; ++j) {
    Eigen::Map<Blk> D(values_.data() + diagOffset(j));
    const Eigen::PartialPivLU<Blk> lu(D);
    const double det = lu.determinant();
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
    D = lu.inverse();  // D_j^-1 of the updated pivot block
    for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
      Eigen::Map<Blk> Lk(values_.data() + offOffset(k));
      Eigen::Map<Blk> tmp(work_.data());
      tmp.noalias() = Lk * D;  // L_kj = A_kj D_j^-1; U_jk = A_jk stays in upper_
      Lk = tmp;
    }
    for (int u = upd_begin_[j]; u < upd_begin_[j + 1]; ++u) {
      const int ka = upd_a_[u], kb = upd_b_[u];
      const Eigen::Map<const Blk> La(values_.data() + offOffset(ka));
      const Eigen::Map<const Blk> Ub(upper_.data() + static_cast<std::size_t>(kb) * nb2);
      const std::size_t target = static_cast<std::size_t>(upd_target_[u]);
      Eigen::Map<Blk> T(values_.data() + target);
      // Schur update A_ab -= L_aj U_jb (and, off the diagonal, A_ba -= L_bj U_ja).
      T.noalias() -= La * Ub;
      if (ka != kb) {
        const Eigen::Map<const Blk> Lb(values_.data() + offOffset(kb));
        const Eigen::Map<const Blk> Ua(upper_.data() + static_cast<std::size_t>(ka) * nb2);
        Eigen::Map<Blk> Tu(upperAt(target));
        Tu.noalias() -= Lb * Ua;
      }
    }
  }
  return true;
}

void LeadMatrix::solveLUInPlace(Eigen::VectorXd& x) const {
  using Blk = Eigen::Matrix<double, 6, 6>;
  using Vec = Eigen::Matrix<double, 6, 1>;
  Eigen::Map<Vec> tmp(work_.data() + 36);
  for (int j = 0; j < nb_; ++j) {
    const Eigen::Map<const Vec> xj(x.data() + perm_[j] * 6);
    for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
      Eigen::Map<Vec> xr(x.data() + perm_[off_row_[k]] * 6);
      xr.noalias() -= Eigen::Map<const Blk>(values_.data() + offOffset(k)) * xj;
    }
  }
  for (int j = nb_ - 1; j >= 0; --j) {
    Eigen::Map<Vec> xj(x.data() + perm_[j] * 6);
    for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
      const Eigen::Map<const Vec> xr(x.data() + perm_[off_row_[k]] * 6);
      xj.noalias() -= Eigen::Map<const Blk>(upper_.data() + static_cast<std::size_t>(k) * 36) * xr;
    }
    tmp.noalias() = Eigen::Map<const Blk>(values_.data() + diagOffset(j)) * xj;
    xj = tmp;
  }
}

template <int BS>
void LeadMatrix::factorizeImpl() {
  const int bs = BS > 0 ? BS : bs_;
  using Blk = Eigen::Matrix<double, BS, BS>;
  for (int j = 0; j < nb_; ++j) {
    double* D = values_.data() + diagOffset(j);
    if (!choleskyInverse<BS>(D, bs))
      throw ComputationError("lead matrix M + A^T alpha A is not positive definite at body block " +
                             std::to_string(perm_[j]) +
                             " (a body with zero mass or inertia that no constraint holds?)");
    const Eigen::Map<const Blk> Ginv(D, bs, bs);
    for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
      Eigen::Map<Blk> Lk(values_.data() + offOffset(k), bs, bs);
      Eigen::Map<Blk> tmp(work_.data(), bs, bs);
      tmp.noalias() = Lk * Ginv.transpose();
      Lk = tmp;
    }
    for (int u = upd_begin_[j]; u < upd_begin_[j + 1]; ++u) {
      const Eigen::Map<const Blk> La(values_.data() + offOffset(upd_a_[u]), bs, bs);
      const Eigen::Map<const Blk> Lb(values_.data() + offOffset(upd_b_[u]), bs, bs);
      Eigen::Map<Blk> T(values_.data() + upd_target_[u], bs, bs);
      T.noalias() -= La * Lb.transpose();
    }
  }
}

void LeadMatrix::factorize() {
  if (bs_ == 6)
    factorizeImpl<6>();
  else
    factorizeImpl<Eigen::Dynamic>();
}

template <int BS>
void LeadMatrix::solveImpl(Eigen::VectorXd& x) const {
  if constexpr (BS == 6) {
    // The same products in the same order as the generic loops below
    // (bit-for-bit equal x), with the pivot block's part of x held in
    // registers while it updates (or is updated by) its column's
    // off-diagonal blocks.
    using Blk = Eigen::Matrix<double, 6, 6>;
    using Vec = Eigen::Matrix<double, 6, 1>;
    for (int j = 0; j < nb_; ++j) {
      Eigen::Map<Vec> xm(x.data() + perm_[j] * 6);
      const Vec xj = Eigen::Map<const Blk>(values_.data() + diagOffset(j)) * xm;
      xm = xj;
      for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
        Eigen::Map<Vec> xr(x.data() + perm_[off_row_[k]] * 6);
        xr.noalias() -= Eigen::Map<const Blk>(values_.data() + offOffset(k)) * xj;
      }
    }
    for (int j = nb_ - 1; j >= 0; --j) {
      Eigen::Map<Vec> xm(x.data() + perm_[j] * 6);
      Vec xj = xm;
      for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
        const Eigen::Map<const Vec> xr(x.data() + perm_[off_row_[k]] * 6);
        xj.noalias() -= Eigen::Map<const Blk>(values_.data() + offOffset(k)).transpose() * xr;
      }
      xm.noalias() = Eigen::Map<const Blk>(values_.data() + diagOffset(j)).transpose() * xj;
    }
    return;
  }
  const int bs = BS > 0 ? BS : bs_;
  using Blk = Eigen::Matrix<double, BS, BS>;
  using Vec = Eigen::Matrix<double, BS, 1>;
  Eigen::Map<Vec> tmp(work_.data() + bs * bs, bs);
  for (int j = 0; j < nb_; ++j) {
    Eigen::Map<Vec> xj(x.data() + perm_[j] * bs, bs);
    tmp.noalias() = Eigen::Map<const Blk>(values_.data() + diagOffset(j), bs, bs) * xj;
    xj = tmp;
    for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
      Eigen::Map<Vec> xr(x.data() + perm_[off_row_[k]] * bs, bs);
      xr.noalias() -= Eigen::Map<const Blk>(values_.data() + offOffset(k), bs, bs) * xj;
    }
  }
  for (int j = nb_ - 1; j >= 0; --j) {
    Eigen::Map<Vec> xj(x.data() + perm_[j] * bs, bs);
    for (int k = col_begin_[j]; k < col_begin_[j + 1]; ++k) {
      const Eigen::Map<const Vec> xr(x.data() + perm_[off_row_[k]] * bs, bs);
      xj.noalias() -= Eigen::Map<const Blk>(values_.data() + offOffset(k), bs, bs).transpose() * xr;
    }
    tmp.noalias() = Eigen::Map<const Blk>(values_.data() + diagOffset(j), bs, bs).transpose() * xj;
    xj = tmp;
  }
}

void LeadMatrix::solveInPlace(Eigen::VectorXd& x) const {
  if (bs_ == 6)
    solveImpl<6>(x);
  else
    solveImpl<Eigen::Dynamic>(x);
}

}  // namespace rover::mbd
