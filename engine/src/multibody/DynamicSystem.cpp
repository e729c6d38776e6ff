#include "rover/multibody/DynamicSystem.hpp"

#include <stdexcept>
#include <type_traits>
#include <vector>

namespace rover::mbd {

int BlockLayout::addRowBlock(std::string name, int rows, std::span<const int> blocks,
                             std::span<const unsigned char> row_holonomic) {
  if (rows < 0 || static_cast<int>(row_holonomic.size()) != rows)
    throw std::invalid_argument("BlockLayout::addRowBlock: holonomic flags must match the rows");
  RowBlock rb;
  rb.row = m;
  rb.rows = rows;
  rb.first_slot = static_cast<int>(slot_block.size());
  rb.num_slots = static_cast<int>(blocks.size());
  rb.name = std::move(name);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i] < 0 || blocks[i] >= num_blocks)
      throw std::invalid_argument("BlockLayout::addRowBlock: column block out of range");
    for (std::size_t j = 0; j < i; ++j)
      if (blocks[j] == blocks[i])
        throw std::invalid_argument("BlockLayout::addRowBlock: repeated column block");
    slot_block.push_back(blocks[i]);
    slot_offset.push_back(jacobian_size);
    jacobian_size += rows * block_size;
  }
  holonomic.insert(holonomic.end(), row_holonomic.begin(), row_holonomic.end());
  m += rows;
  row_blocks.push_back(std::move(rb));
  return static_cast<int>(row_blocks.size()) - 1;
}

void Terms::resize(const BlockLayout& layout) {
  const int nv = layout.nv();
  M.setZero(static_cast<Eigen::Index>(layout.num_blocks) * layout.block_size * layout.block_size);
  c.setZero(nv);
  f.setZero(nv);
  A.setZero(layout.jacobian_size);
  b.setZero(layout.m);
  gamma.setZero(layout.m);
  phi.setZero(layout.m);
  active.assign(layout.row_blocks.size(), 1);
}

namespace {

// Kernels with the block size known at compile time (6 for bodies) or not.
template <int BS>
struct Kernels {
  static int size(const BlockLayout& l) { return BS > 0 ? BS : l.block_size; }

  static void multiplyM(const BlockLayout& l, const Terms& t, const Eigen::VectorXd& x,
                        Eigen::VectorXd& y) {
    const int bs = size(l);
    using Blk = Eigen::Matrix<double, BS, BS>;
    using Vec = Eigen::Matrix<double, BS, 1>;
    for (int k = 0; k < l.num_blocks; ++k) {
      Eigen::Map<const Blk> Mk(t.M.data() + static_cast<Eigen::Index>(k) * bs * bs, bs, bs);
      Eigen::Map<Vec>(y.data() + k * bs, bs).noalias() =
          Mk * Eigen::Map<const Vec>(x.data() + k * bs, bs);
    }
  }

  static void multiplyA(const BlockLayout& l, const Terms& t, const Eigen::VectorXd& x,
                        Eigen::VectorXd& y) {
    const int bs = size(l);
    using Vec = Eigen::Matrix<double, BS, 1>;
    for (std::size_t c = 0; c < l.row_blocks.size(); ++c) {
      const auto& rb = l.row_blocks[c];
      double* yr = y.data() + rb.row;
      for (int r = 0; r < rb.rows; ++r) yr[r] = 0.0;
      for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
        const Eigen::Map<const Vec> xb(x.data() + l.slot_block[s] * bs, bs);
        const double* a = t.A.data() + l.slot_offset[s];
        for (int r = 0; r < rb.rows; ++r) yr[r] += Eigen::Map<const Vec>(a + r * bs, bs).dot(xb);
      }
    }
  }

  static void addMultiplyAt(const BlockLayout& l, const Terms& t, const Eigen::VectorXd& lambda,
                            double scale, Eigen::VectorXd& y) {
    const int bs = size(l);
    using Vec = Eigen::Matrix<double, BS, 1>;
    for (std::size_t c = 0; c < l.row_blocks.size(); ++c) {
      const auto& rb = l.row_blocks[c];
      for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
        Eigen::Map<Vec> yb(y.data() + l.slot_block[s] * bs, bs);
        const double* a = t.A.data() + l.slot_offset[s];
        for (int r = 0; r < rb.rows; ++r)
          yb.noalias() += (scale * lambda[rb.row + r]) * Eigen::Map<const Vec>(a + r * bs, bs);
      }
    }
  }
};

// Bodies (6-wide blocks): the kernels of the ALF loop (Formulation.cpp),
// which run several times per solve. Same arithmetic, in the same order, as
// the generic kernels above (bit-for-bit equal results), with less memory
// traffic: each slot's block of x, or of y, stays in registers for all rows
// of a row block, and y is written once (no zeroing pass). Summing a row's
// products lane by lane over its slots, one reduction per row, was tried:
// 1 % fewer instructions for the RCP run, not worth the different rounding.
using Vec6 = Eigen::Matrix<double, 6, 1>;
using CMap6 = Eigen::Map<const Vec6>;

template <int NS>
inline void dotRows6(const Terms& t, const BlockLayout& l, const BlockLayout::RowBlock& rb,
                     const double* x, double* y) {
  Vec6 xs[NS];
  const double* a[NS];
  for (int k = 0; k < NS; ++k) {
    xs[k] = CMap6(x + 6 * l.slot_block[static_cast<std::size_t>(rb.first_slot + k)]);
    a[k] = t.A.data() + l.slot_offset[static_cast<std::size_t>(rb.first_slot + k)];
  }
  for (int r = 0; r < rb.rows; ++r) {
    // 0 + d_0 + d_1 ... as the generic kernel sums (0 + d_0 = d_0 but for the sign of a zero).
    double acc = 0.0 + CMap6(a[0] + 6 * r).dot(xs[0]);
    for (int k = 1; k < NS; ++k) acc += CMap6(a[k] + 6 * r).dot(xs[k]);
    y[r] = acc;
  }
}

void multiplyA6(const BlockLayout& l, const Terms& t, const double* x, double* y) {
  for (const auto& rb : l.row_blocks) {
    double* yr = y + rb.row;
    switch (rb.num_slots) {
      case 1: dotRows6<1>(t, l, rb, x, yr); break;
      case 2: dotRows6<2>(t, l, rb, x, yr); break;
      case 3: dotRows6<3>(t, l, rb, x, yr); break;
      default:
        for (int r = 0; r < rb.rows; ++r) yr[r] = 0.0;
        for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
          const Vec6 xs = CMap6(x + 6 * l.slot_block[static_cast<std::size_t>(s)]);
          const double* a = t.A.data() + l.slot_offset[static_cast<std::size_t>(s)];
          for (int r = 0; r < rb.rows; ++r) yr[r] += CMap6(a + 6 * r).dot(xs);
        }
    }
  }
}

void addMultiplyAt6(const BlockLayout& l, const Terms& t, const double* lambda, double scale, double* y) {
  for (const auto& rb : l.row_blocks) {
    const double* lr = lambda + rb.row;
    for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
      const double* a = t.A.data() + l.slot_offset[static_cast<std::size_t>(s)];
      double* ys = y + 6 * l.slot_block[static_cast<std::size_t>(s)];
      Vec6 acc = CMap6(ys);
      for (int r = 0; r < rb.rows; ++r) acc += (scale * lr[r]) * CMap6(a + 6 * r);
      Eigen::Map<Vec6> out(ys);
      out = acc;
    }
  }
}

}  // namespace

void multiplyM(const BlockLayout& layout, const Terms& terms, const Eigen::VectorXd& x,
               Eigen::VectorXd& y) {
  if (layout.block_size == 6)
    Kernels<6>::multiplyM(layout, terms, x, y);
  else
    Kernels<Eigen::Dynamic>::multiplyM(layout, terms, x, y);
}

void multiplyA(const BlockLayout& layout, const Terms& terms, const Eigen::VectorXd& x,
               Eigen::VectorXd& y) {
  if (layout.block_size == 6)
    multiplyA6(layout, terms, x.data(), y.data());
  else
    Kernels<Eigen::Dynamic>::multiplyA(layout, terms, x, y);
}

void addMultiplyAt(const BlockLayout& layout, const Terms& terms, const Eigen::VectorXd& lambda,
                   double scale, Eigen::VectorXd& y) {
  if (layout.block_size == 6)
    addMultiplyAt6(layout, terms, lambda.data(), scale, y.data());
  else
    Kernels<Eigen::Dynamic>::addMultiplyAt(layout, terms, lambda, scale, y);
}

double quadraticM(const BlockLayout& layout, const Terms& terms, const Eigen::VectorXd& x) {
  const int bs = layout.block_size;
  double acc = 0.0;
  for (int k = 0; k < layout.num_blocks; ++k) {
    Eigen::Map<const Eigen::MatrixXd> Mk(terms.M.data() + static_cast<Eigen::Index>(k) * bs * bs,
                                         bs, bs);
    const auto xk = x.segment(k * bs, bs);
    acc += xk.dot(Mk * xk);
  }
  return acc;
}

Eigen::SparseMatrix<double> massMatrix(const BlockLayout& layout, const Terms& terms) {
  const int bs = layout.block_size;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(layout.num_blocks) * bs * bs);
  for (int k = 0; k < layout.num_blocks; ++k)
    for (int j = 0; j < bs; ++j)
      for (int i = 0; i < bs; ++i) {
        const double val = terms.M[static_cast<Eigen::Index>(k) * bs * bs + j * bs + i];
        if (val != 0.0) trip.emplace_back(k * bs + i, k * bs + j, val);
      }
  Eigen::SparseMatrix<double> Ms(layout.nv(), layout.nv());
  Ms.setFromTriplets(trip.begin(), trip.end());
  return Ms;
}

Eigen::SparseMatrix<double> jacobianMatrix(const BlockLayout& layout, const Terms& terms) {
  const int bs = layout.block_size;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(layout.jacobian_size));
  for (const auto& rb : layout.row_blocks)
    for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
      const double* a = terms.A.data() + layout.slot_offset[s];
      for (int r = 0; r < rb.rows; ++r)
        for (int k = 0; k < bs; ++k)
          if (a[r * bs + k] != 0.0)
            trip.emplace_back(rb.row + r, layout.slot_block[s] * bs + k, a[r * bs + k]);
    }
  Eigen::SparseMatrix<double> As(layout.m, layout.nv());
  As.setFromTriplets(trip.begin(), trip.end());
  return As;
}

}  // namespace rover::mbd
