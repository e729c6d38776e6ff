#include "rover/multibody/Formulation.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include <Eigen/Cholesky>

#include "rover/core/Error.hpp"

namespace rover::mbd {

const char* toString(Formulation f) {
  switch (f) {
    case Formulation::Unconstrained: return "Unconstrained";
    case Formulation::DirectKKT: return "DirectKKT";
    case Formulation::Baumgarte: return "Baumgarte";
    case Formulation::Penalty: return "Penalty";
    case Formulation::AugmentedLagrangian: return "AugmentedLagrangian";
  }
  return "?";
}

ForwardDynamics::ForwardDynamics(const DynamicSystem& system, SystemData& data, FormulationOptions options)
    : sys_(system), data_(data), opt_(std::move(options)) {
  warn_ = [](const std::string& msg) { std::cerr << "rover::mbd warning: " << msg << '\n'; };
}

void ForwardDynamics::recordPenaltyFloor(const Terms& terms, const Eigen::VectorXd& lambda) {
  const BlockLayout& L = sys_.layout();
  PenaltyFloor f;
  const double w2 = opt_.omega * opt_.omega;
  const double c1 = 2.0 * opt_.xi * opt_.omega;
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < L.row_blocks.size(); ++c) {
    if (!terms.active[c]) continue;
    const auto& rb = L.row_blocks[c];
    for (int r = rb.row; r < rb.row + rb.rows; ++r) {
      if (!(alpha_[r] > 0.0)) continue;
      // Eq. (B.23): A vdot + s = -lambda / alpha, the residual the penalty leaves.
      const double a = std::abs(lambda[r]) / alpha_[r];
      f.acceleration = std::max(f.acceleration, a);
      if (L.holonomic[static_cast<std::size_t>(r)])
        f.position = std::max(f.position, w2 > 0.0 ? a / w2 : (a > 0.0 ? inf : 0.0));
      else
        f.velocity = std::max(f.velocity, c1 > 0.0 ? a / c1 : (a > 0.0 ? inf : 0.0));
    }
  }
  floor_ = f;
  if (std::max(f.position, f.velocity) > opt_.penalty_floor_warning) {
    ++floor_hits_;
    if (!floor_warned_) {
      floor_warned_ = true;
      std::ostringstream os;
      os << "Penalty: the penalty factors set a constraint-violation floor of " << f.position
         << " m (rad) on positions and " << f.velocity
         << " m/s (rad/s) on velocity-level rows (|lambda| / (alpha omega^2), |lambda| / (2 xi alpha omega)), above "
            "penalty_floor_warning = "
         << opt_.penalty_floor_warning
         << "; the violation cannot fall below it at any step size: raise the penalty or use "
            "AugmentedLagrangian (further solves counted in penaltyFloorHits())";
      if (warn_) warn_(os.str());
    }
  }
}

double ForwardDynamics::penaltyValue() const {
  if (opt_.penalty > 0.0) return opt_.penalty;
  return opt_.kind == Formulation::AugmentedLagrangian ? 1e6 : 1e7;
}

bool ForwardDynamics::usesLeadMatrix() const {
  return opt_.kind == Formulation::Unconstrained || opt_.kind == Formulation::Penalty ||
         opt_.kind == Formulation::AugmentedLagrangian;
}

bool ForwardDynamics::projects() const {
  return opt_.kind == Formulation::AugmentedLagrangian &&
         (opt_.project_positions || opt_.project_velocities);
}

void ForwardDynamics::prepare() {
  const BlockLayout& L = sys_.layout();
  if (prepared_ && topo_ == sys_.topologyVersion(data_) && layout_ptr_ == &L) return;
  const bool resized = !prepared_ || alpha_.size() != L.m || pterms_.c.size() != L.nv() ||
                       pterms_.A.size() != L.jacobian_size;
  if (usesLeadMatrix()) lead_.analyze(L);
  alpha_set_ = false;  // new rows (an activated pin) need their own factor
  if (opt_.kind == Formulation::DirectKKT || opt_.kind == Formulation::Baumgarte) analyzeSchur(L);
  if (resized) {
    const int nv = L.nv();
    const int m = L.m;
    alpha_.setZero(m);
    alpha_set_ = false;
    s_.setZero(m);
    w_.setZero(m);
    z_.setZero(m);
    fc_.setZero(nv);
    r_.setZero(nv);
    Mx_.setZero(nv);
    dv_.setZero(nv);
    d_.setZero(nv);
    vstar_.setZero(nv);
    q_start_.setZero(L.nq);
    mu_.setZero(m);
    mu_pos_.setZero(m);
    mu_vel_.setZero(m);
    pterms_.resize(L);
    if (opt_.weights.size() != 0 && opt_.weights.size() != m)
      throw InputError("FormulationOptions.weights must have one entry per constraint equation (" +
                       std::to_string(m) + ")");
  }
  topo_ = sys_.topologyVersion(data_);
  layout_ptr_ = &L;
  prepared_ = true;
}

bool ForwardDynamics::anyActive(const Terms& terms) const {
  for (unsigned char a : terms.active)
    if (a) return true;
  return false;
}

void ForwardDynamics::setPenaltyFactors(const Terms& terms) {
  const BlockLayout& L = sys_.layout();
  const int bs = L.block_size;
  double mmax = 0.0;
  for (int k = 0; k < L.num_blocks; ++k)
    for (int i = 0; i < bs; ++i)
      mmax = std::max(mmax, std::abs(terms.M[static_cast<Eigen::Index>(k) * bs * bs + i * bs + i]));
  if (!(mmax > 0.0)) throw ComputationError("mass matrix has no positive diagonal term");
  Eigen::VectorXd eff = Eigen::VectorXd::Zero(L.m);
  if (opt_.scaling == PenaltyScaling::EffectiveMass) {
    // 1 / (A_i M^-1 A_i^T): the mass that equation i sees, so that alpha_i A_i M^-1 A_i^T = penalty.
    std::vector<Eigen::MatrixXd> Minv(static_cast<std::size_t>(L.num_blocks));
    for (int k = 0; k < L.num_blocks; ++k) {
      Eigen::Map<const Eigen::MatrixXd> Mk(terms.M.data() + static_cast<Eigen::Index>(k) * bs * bs, bs, bs);
      Eigen::LLT<Eigen::MatrixXd> llt(Mk);
      if (llt.info() != Eigen::Success)
        throw ComputationError("mass matrix block " + std::to_string(k) + " is not positive definite");
      Minv[static_cast<std::size_t>(k)] = llt.solve(Eigen::MatrixXd::Identity(bs, bs));
    }
    for (const auto& rb : L.row_blocks)
      for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
        const double* a = terms.A.data() + L.slot_offset[static_cast<std::size_t>(s)];
        const Eigen::MatrixXd& Mi = Minv[static_cast<std::size_t>(L.slot_block[static_cast<std::size_t>(s)])];
        for (int r = 0; r < rb.rows; ++r) {
          const Eigen::Map<const Eigen::VectorXd> ar(a + r * bs, bs);
          eff[rb.row + r] += ar.dot(Mi * ar);
        }
      }
  }
  for (int i = 0; i < L.m; ++i) {
    // Rows without a Jacobian yet (a released pin) fall back to the largest mass.
    const double base = eff[i] > 0.0 ? 1.0 / eff[i] : mmax;
    alpha_[i] = penaltyValue() * base * (opt_.weights.size() ? opt_.weights[i] : 1.0);
  }
  if (L.m > 0 && !(alpha_.minCoeff() > 0.0))
    throw InputError("penalty factors must be positive (penalty and weights)");
  alpha_set_ = true;
}

void ForwardDynamics::factorLeadMatrix(const Terms& terms) {
  prepare();
  if (!usesLeadMatrix()) return;
  const BlockLayout& L = sys_.layout();
  if (!alpha_set_) setPenaltyFactors(terms);
  if (opt_.kind == Formulation::Unconstrained) {
    // M only: the constraint blocks receive nothing.
    z_.setZero();
    lead_.assemble(L, terms, z_);
  } else {
    lead_.assemble(L, terms, alpha_);
  }
  lead_.factorize();
  ++factorizations_;
  A_factored_ = terms.A;
  M_factored_ = terms.M;
  A_factored_norm_ = std::max(A_factored_.size() ? A_factored_.lpNorm<Eigen::Infinity>() : 0.0, 1e-300);
  M_factored_norm_ = std::max(M_factored_.lpNorm<Eigen::Infinity>(), 1e-300);
}

double ForwardDynamics::staleness(const Terms& terms) const {
  if (A_factored_.size() != terms.A.size() || M_factored_.size() != terms.M.size())
    return std::numeric_limits<double>::infinity();
  const double dA = A_factored_.size() ? (terms.A - A_factored_).cwiseAbs().maxCoeff() : 0.0;
  const double dM = (terms.M - M_factored_).cwiseAbs().maxCoeff();
  return std::max(dA / A_factored_norm_, dM / M_factored_norm_);
}

void ForwardDynamics::stabilizedTerm(const Terms& terms, const Eigen::VectorXd& v, bool stabilize) {
  s_ = terms.gamma;
  if (!stabilize) return;
  // s = gamma + 2 xi omega (A v + b) + omega^2 phi   (Eq. B.21)
  multiplyA(sys_.layout(), terms, v, w_);
  const double c1 = 2.0 * opt_.xi * opt_.omega;
  const double c2 = opt_.omega * opt_.omega;
  s_.noalias() += c1 * (w_ + terms.b) + c2 * terms.phi;
}

SolveReport ForwardDynamics::solve(const Terms& terms, const Eigen::VectorXd& v,
                                   Eigen::VectorXd& vdot, Eigen::VectorXd& lambda,
                                   bool lead_is_current, double absolute_tolerance) {
  prepare();
  const BlockLayout& L = sys_.layout();
  if (vdot.size() != L.nv()) vdot.setZero(L.nv());
  if (lambda.size() != L.m) lambda.setZero(L.m);
  for (std::size_t c = 0; c < L.row_blocks.size(); ++c)
    if (!terms.active[c]) lambda.segment(L.row_blocks[c].row, L.row_blocks[c].rows).setZero();
  switch (opt_.kind) {
    case Formulation::Unconstrained:
      if (anyActive(terms))
        throw ComputationError(
            "Unconstrained formulation on a system with active constraints; choose a constrained "
            "formulation or release the constraints");
      stabilizedTerm(terms, v, false);
      // M is block diagonal here: factoring it at every solve is cheap and exact.
      if (!lead_is_current) factorLeadMatrix(terms);
      return solveLead(terms, vdot, lambda, true, 0.0);
    case Formulation::Penalty:
      // Eq. (B.25) is solved directly at every evaluation: with large penalty
      // factors a frozen L is too poor a preconditioner for refinement.
      stabilizedTerm(terms, v, true);
      if (!lead_is_current) factorLeadMatrix(terms);
      {
        const SolveReport rep = solveLead(terms, vdot, lambda, true, 0.0);
        recordPenaltyFloor(terms, lambda);
        return rep;
      }
    case Formulation::AugmentedLagrangian:
      stabilizedTerm(terms, v, true);
      return solveLead(terms, vdot, lambda, lead_is_current, absolute_tolerance);
    case Formulation::DirectKKT:
      stabilizedTerm(terms, v, false);
      solveSchur(terms, vdot, lambda);
      return {};
    case Formulation::Baumgarte:
      stabilizedTerm(terms, v, true);
      solveSchur(terms, vdot, lambda);
      return {};
  }
  return {};
}

SolveReport ForwardDynamics::solveLead(const Terms& terms, Eigen::VectorXd& vdot,
                                       Eigen::VectorXd& lambda, bool lead_is_current,
                                       double absolute_tolerance) {
  const BlockLayout& L = sys_.layout();
  fc_ = terms.f - terms.c;
  SolveReport rep;
  rep.converged = false;
  auto tolerance = [&]() {
    return std::max(opt_.tolerance * (vdot.lpNorm<Eigen::Infinity>() + opt_.acceleration_scale),
                    absolute_tolerance);
  };
  if (opt_.kind == Formulation::AugmentedLagrangian) {
    multiplyA(L, terms, vdot, w_);
    double previous = std::numeric_limits<double>::infinity();
    bool current = lead_is_current;
    for (int i = 0; i < opt_.max_iterations; ++i) {
      // r = f - c + A^T (lambda_i - alpha (A vdot + s)) - M vdot   (B.26 in residual form)
      z_ = lambda - alpha_.cwiseProduct(w_ + s_);
      multiplyM(L, terms, vdot, Mx_);
      r_ = fc_ - Mx_;
      addMultiplyAt(L, terms, z_, 1.0, r_);
      lead_.solveInPlace(r_);
      vdot += r_;
      multiplyA(L, terms, vdot, w_);
      lambda.noalias() -= alpha_.cwiseProduct(w_ + s_);  // Eq. (B.27)
      rep.iterations = i + 1;
      const double change = r_.lpNorm<Eigen::Infinity>();
      if (change <= tolerance()) {
        rep.converged = true;
        break;
      }
      // Safeguard: a frozen L that no longer contracts the iteration is
      // refactored at the current terms (once per solve). The contraction is
      // judged from the third iteration on: the first change is the error of
      // the warm start and the second the response to the first multiplier
      // update, of the same size even with L factored at these very terms
      // (measured on the RCP: 3.1e-7 then 2.4e-7, then 1.4e-10), so their
      // ratio says nothing about a stale L (judging it refactored L at 95 %
      // of the steps of a climbing rover, for nothing).
      if (!current && ((i >= 2 && change > opt_.contraction_limit * previous) || i + 1 == opt_.max_iterations / 2)) {
        factorLeadMatrix(terms);
        ++rep.refactorizations;
        current = true;
      }
      previous = change;
    }
    return rep;
  }
  if (opt_.kind == Formulation::Penalty) {
    // Right-hand side of Eq. (B.25): f - c - A^T alpha s.
    z_ = alpha_.cwiseProduct(s_);
    addMultiplyAt(L, terms, z_, -1.0, fc_);
  }
  // Unconstrained and Penalty: L is current, one solve is exact; a second
  // residual solve polishes round-off only when requested by the caller.
  (void)lead_is_current;
  multiplyM(L, terms, vdot, Mx_);
  r_ = fc_ - Mx_;
  if (opt_.kind == Formulation::Penalty) {
    multiplyA(L, terms, vdot, w_);
    z_ = alpha_.cwiseProduct(w_);
    addMultiplyAt(L, terms, z_, -1.0, r_);
  }
  lead_.solveInPlace(r_);
  vdot += r_;
  rep.iterations = 1;
  rep.converged = true;
  if (opt_.kind == Formulation::Penalty) {
    multiplyA(L, terms, vdot, w_);
    lambda = -alpha_.cwiseProduct(w_ + s_);  // Eq. (B.23)
  }
  return rep;
}

int ForwardDynamics::project(double t, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  if (!projects()) return 0;
  prepare();
  const BlockLayout& L = sys_.layout();
  int corrections = 0;
  const unsigned what = eval::kPositions | eval::kJacobian | eval::kVelocity | eval::kMass;
  sys_.evaluate(t, q, v, what, pterms_, data_);
  // Both projections are solved by augmented Lagrangian iterations in residual
  // form, so that they converge to the mass-orthogonal projection with a
  // factorization of L from earlier in the step, provided it is not too stale
  // (a penalty step -L^-1 A^T alpha phi with a stale L would move the free
  // coordinates by ~ staleness x penalty x phi): L is refreshed here when A or
  // M moved by more than refactor_threshold, when that displacement,
  // staleness x penalty x violation, would exceed the projection tolerance
  // (it is not seen by the stopping rule on phi and accumulates over the
  // steps: with L refreshed only every refactor_interval steps, the Bricard
  // order test lost its second order at 0.25 ms without this), and when an
  // iteration diverges.
  //
  // Both tests concern the correction steps only: when the state already
  // meets the tolerances (phi and A v + b, Eqs. B.29-B.30, the common case:
  // the RCP climbing on soil needs a correction in ~1.5 % of its steps) no
  // step is taken, nothing is displaced, and L is left as it is (the next
  // solve checks its staleness against its own terms). Refactoring anyway,
  // as before, spent 1704 factorizations in the 2000 settling steps of the
  // RCP run on states whose violation (1.5-2e-11) was below the tolerance.
  {
    const double phi_norm = L.m ? pterms_.phi.lpNorm<Eigen::Infinity>() : 0.0;
    double vel_norm = 0.0;
    if (L.m && opt_.project_velocities) {
      multiplyA(L, pterms_, v, w_);
      w_ += pterms_.b;
      vel_norm = w_.lpNorm<Eigen::Infinity>();
    }
    const bool positions_ok = !opt_.project_positions || phi_norm <= opt_.projection_tolerance;
    const bool velocities_ok = !opt_.project_velocities || vel_norm <= opt_.projection_tolerance;
    if (positions_ok && velocities_ok) {
      // What the loops below would report after zero corrections.
      if (opt_.project_positions) last_phi_ = phi_norm;
      if (opt_.project_velocities) last_vel_ = vel_norm;
      return 0;
    }
    const double stale = staleness(pterms_);
    const double violation = std::max(phi_norm, vel_norm);
    if (stale > opt_.refactor_threshold || stale * penaltyValue() * violation > opt_.projection_tolerance)
      factorLeadMatrix(pterms_);
  }
  if (opt_.project_positions) {
    // Eq. (B.29)/(B.31): min 1/2 d^T M d  s.t.  phi(q* (+) d) = 0, Gauss-Newton steps.
    q_start_ = q;
    d_.setZero();
    mu_ = mu_pos_;  // warm start: the drift of consecutive steps is alike
    double previous = std::numeric_limits<double>::infinity();
    bool restarted = false;
    for (int it = 0;; ++it) {
      last_phi_ = L.m ? pterms_.phi.lpNorm<Eigen::Infinity>() : 0.0;
      if (last_phi_ <= opt_.projection_tolerance || it >= opt_.projection_iterations) break;
      if (last_phi_ > opt_.contraction_limit * previous) {
        if (restarted) break;  // diverging even from a fresh factorization: keep the last iterate
        // Restart from q* with L factored there and no warm start.
        q = q_start_;
        sys_.evaluate(t, q, v, what, pterms_, data_);
        factorLeadMatrix(pterms_);
        d_.setZero();
        mu_.setZero();
        restarted = true;
        last_phi_ = L.m ? pterms_.phi.lpNorm<Eigen::Infinity>() : 0.0;
      }
      previous = last_phi_;
      multiplyM(L, pterms_, d_, Mx_);
      z_ = mu_ - alpha_.cwiseProduct(pterms_.phi);
      r_ = -Mx_;
      addMultiplyAt(L, pterms_, z_, 1.0, r_);
      lead_.solveInPlace(r_);
      d_ += r_;
      sys_.integrate(q, r_, q);
      sys_.evaluate(t, q, v, what, pterms_, data_);
      mu_.noalias() -= alpha_.cwiseProduct(pterms_.phi);
      ++corrections;
    }
    if (corrections > 0) mu_pos_ = mu_;
  }
  if (opt_.project_velocities) {
    // Eq. (B.30)/(B.32): min 1/2 (v - v*)^T M (v - v*)  s.t.  A v + b = 0 at the projected q.
    vstar_ = v;
    mu_ = mu_vel_;
    const int before = corrections;
    multiplyA(L, pterms_, v, w_);
    w_ += pterms_.b;
    double previous = std::numeric_limits<double>::infinity();
    bool restarted = false;
    for (int it = 0;; ++it) {
      last_vel_ = L.m ? w_.lpNorm<Eigen::Infinity>() : 0.0;
      if (last_vel_ <= opt_.projection_tolerance || it >= opt_.projection_iterations) break;
      if (last_vel_ > opt_.contraction_limit * previous) {
        if (restarted) break;
        v = vstar_;
        factorLeadMatrix(pterms_);
        mu_.setZero();
        multiplyA(L, pterms_, v, w_);
        w_ += pterms_.b;
        restarted = true;
        last_vel_ = L.m ? w_.lpNorm<Eigen::Infinity>() : 0.0;
      }
      previous = last_vel_;
      dv_ = vstar_ - v;
      multiplyM(L, pterms_, dv_, r_);
      z_ = mu_ - alpha_.cwiseProduct(w_);
      addMultiplyAt(L, pterms_, z_, 1.0, r_);
      lead_.solveInPlace(r_);
      v += r_;
      multiplyA(L, pterms_, v, w_);
      w_ += pterms_.b;
      mu_.noalias() -= alpha_.cwiseProduct(w_);
      ++corrections;
    }
    if (corrections > before) mu_vel_ = mu_;
  }
  return corrections;
}

bool ForwardDynamics::projectionIdle(const Terms& terms, const Eigen::VectorXd& dq, const Eigen::VectorXd& v) {
  if (!projects()) return true;
  prepare();
  const BlockLayout& L = sys_.layout();
  const double limit = kIdlePredictionMargin * opt_.projection_tolerance;
  double phi = 0.0, vel = 0.0;
  if (L.m && opt_.project_positions) {
    multiplyA(L, terms, dq, w_);
    w_ += terms.phi;
    phi = w_.lpNorm<Eigen::Infinity>();
    if (!(phi <= limit)) return false;
  }
  if (L.m && opt_.project_velocities) {
    multiplyA(L, terms, v, w_);
    w_ += terms.b;
    vel = w_.lpNorm<Eigen::Infinity>();
    if (!(vel <= limit)) return false;
  }
  if (opt_.project_positions) last_phi_ = phi;
  if (opt_.project_velocities) last_vel_ = vel;
  return true;
}

// ------------------------------------------------------------ Schur complement

void ForwardDynamics::analyzeSchur(const BlockLayout& layout) {
  Schur& S = schur_;
  const int bs = layout.block_size;
  const int m = layout.m;
  S.Minv.assign(static_cast<std::size_t>(layout.num_blocks) * bs * bs, 0.0);
  S.W.assign(static_cast<std::size_t>(layout.jacobian_size), 0.0);
  S.pairs.clear();
  S.col_start.clear();
  S.y.setZero(layout.nv());
  S.rhs.setZero(m);
  S.lam.setZero(m);
  int max_rows = 0;
  std::vector<std::vector<std::pair<int, int>>> incidence(static_cast<std::size_t>(layout.num_blocks));
  for (std::size_t c = 0; c < layout.row_blocks.size(); ++c) {
    const auto& rb = layout.row_blocks[c];
    max_rows = std::max(max_rows, rb.rows);
    for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s)
      incidence[static_cast<std::size_t>(layout.slot_block[static_cast<std::size_t>(s)])].push_back(
          {static_cast<int>(c), s});
  }
  S.block.assign(static_cast<std::size_t>(max_rows) * max_rows, 0.0);
  std::set<std::pair<int, int>> blocks;
  for (const auto& inc : incidence)
    for (const auto& [c, p] : inc)
      for (const auto& [d, q] : inc)
        if (c >= d) {
          S.pairs.push_back({c, d, p, q, 0});
          blocks.insert({c, d});
        }
  std::vector<Eigen::Triplet<double>> trip;
  for (const auto& [c, d] : blocks) {
    const auto& rc = layout.row_blocks[static_cast<std::size_t>(c)];
    const auto& rd = layout.row_blocks[static_cast<std::size_t>(d)];
    for (int j = 0; j < rd.rows; ++j)
      for (int i = 0; i < rc.rows; ++i)
        if (c > d || i >= j) trip.emplace_back(rc.row + i, rd.row + j, 1.0);
  }
  for (int i = 0; i < m; ++i) trip.emplace_back(i, i, 1.0);  // every row has a diagonal
  S.S.resize(m, m);
  S.S.setFromTriplets(trip.begin(), trip.end(), [](double a, double) { return a; });
  S.S.makeCompressed();
  for (auto& pr : S.pairs) {
    pr.start_offset = static_cast<int>(S.col_start.size());
    const auto& rc = layout.row_blocks[static_cast<std::size_t>(pr.c)];
    const auto& rd = layout.row_blocks[static_cast<std::size_t>(pr.d)];
    for (int j = 0; j < rd.rows; ++j) {
      const int col = rd.row + j;
      const int first_row = pr.c > pr.d ? rc.row : rd.row + j;
      const int* inner = S.S.innerIndexPtr();
      const int b = S.S.outerIndexPtr()[col];
      const int e = S.S.outerIndexPtr()[col + 1];
      const int* it = std::lower_bound(inner + b, inner + e, first_row);
      S.col_start.push_back(static_cast<int>(it - inner));
    }
  }
  if (m > 0) S.ldlt.analyzePattern(S.S);
  S.analyzed = true;
}

void ForwardDynamics::solveSchur(const Terms& terms, Eigen::VectorXd& vdot, Eigen::VectorXd& lambda) {
  const BlockLayout& L = sys_.layout();
  Schur& S = schur_;
  const int bs = L.block_size;
  const int m = L.m;
  // Inverse mass blocks (small: 6 x 6 per body).
  for (int k = 0; k < L.num_blocks; ++k) {
    Eigen::Map<const Eigen::MatrixXd> Mk(terms.M.data() + static_cast<Eigen::Index>(k) * bs * bs, bs, bs);
    Eigen::LLT<Eigen::MatrixXd> llt(Mk);
    if (llt.info() != Eigen::Success)
      throw ComputationError("mass matrix block " + std::to_string(k) + " is not positive definite");
    Eigen::Map<Eigen::MatrixXd>(S.Minv.data() + static_cast<std::size_t>(k) * bs * bs, bs, bs) =
        llt.solve(Eigen::MatrixXd::Identity(bs, bs));
  }
  fc_ = terms.f - terms.c;
  for (int k = 0; k < L.num_blocks; ++k)
    S.y.segment(k * bs, bs) =
        Eigen::Map<const Eigen::MatrixXd>(S.Minv.data() + static_cast<std::size_t>(k) * bs * bs, bs, bs) *
        fc_.segment(k * bs, bs);
  if (m == 0 || !anyActive(terms)) {
    vdot = S.y;
    lambda.setZero(m);
    return;
  }
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (const auto& rb : L.row_blocks)
    for (int s = rb.first_slot; s < rb.first_slot + rb.num_slots; ++s) {
      const Eigen::Map<const RowMat> As(terms.A.data() + L.slot_offset[static_cast<std::size_t>(s)], rb.rows, bs);
      const int k = L.slot_block[static_cast<std::size_t>(s)];
      Eigen::Map<Eigen::MatrixXd>(S.W.data() + L.slot_offset[static_cast<std::size_t>(s)], bs, rb.rows) =
          Eigen::Map<const Eigen::MatrixXd>(S.Minv.data() + static_cast<std::size_t>(k) * bs * bs, bs, bs) *
          As.transpose();
    }
  std::fill(S.S.valuePtr(), S.S.valuePtr() + S.S.nonZeros(), 0.0);
  for (const auto& pr : S.pairs) {
    const auto& rc = L.row_blocks[static_cast<std::size_t>(pr.c)];
    const auto& rd = L.row_blocks[static_cast<std::size_t>(pr.d)];
    const Eigen::Map<const RowMat> Ap(terms.A.data() + L.slot_offset[static_cast<std::size_t>(pr.p)], rc.rows, bs);
    const Eigen::Map<const Eigen::MatrixXd> Wq(S.W.data() + L.slot_offset[static_cast<std::size_t>(pr.q)], bs, rd.rows);
    Eigen::Map<Eigen::MatrixXd> B(S.block.data(), rc.rows, rd.rows);
    B.noalias() = Ap * Wq;
    double* val = S.S.valuePtr();
    for (int j = 0; j < rd.rows; ++j) {
      const int i0 = pr.c > pr.d ? 0 : j;
      double* dst = val + S.col_start[static_cast<std::size_t>(pr.start_offset + j)];
      for (int i = i0; i < rc.rows; ++i) *dst++ += B(i, j);
    }
  }
  for (std::size_t c = 0; c < L.row_blocks.size(); ++c)
    if (!terms.active[c]) {
      // Released rows: identity keeps the pattern and gives lambda = 0.
      const auto& rb = L.row_blocks[c];
      for (int r = rb.row; r < rb.row + rb.rows; ++r) S.S.coeffRef(r, r) = 1.0;
    }
  S.ldlt.factorize(S.S);
  const Eigen::VectorXd& D = S.ldlt.vectorD();
  double dmax = 0.0;
  for (int i = 0; i < m; ++i)
    if (std::isfinite(D[i])) dmax = std::max(dmax, std::abs(D[i]));
  for (int i = 0; i < m; ++i) {
    if (!(D[i] > opt_.rank_tolerance * dmax)) {
      const int row = S.ldlt.permutationPinv().indices()[i];
      std::string name = "?";
      int local = 0;
      for (const auto& rb : L.row_blocks)
        if (row >= rb.row && row < rb.row + rb.rows) {
          name = rb.name;
          local = row - rb.row;
        }
      std::ostringstream os;
      os << toString(opt_.kind)
         << ": the constraint Jacobian is rank deficient (redundant or singular constraints): "
         << "equation " << local << " of constraint '" << name
         << "' depends on the others (relative pivot " << (dmax > 0.0 ? D[i] / dmax : 0.0)
         << "); use Penalty or AugmentedLagrangian, which handle redundant constraints";
      throw ComputationError(os.str());
    }
  }
  // Eq. (B.20): A M^-1 A^T lambda = -s - A M^-1 (f - c);  M vdot = f - c + A^T lambda.
  multiplyA(L, terms, S.y, S.rhs);
  S.rhs = -s_ - S.rhs;
  S.lam = S.ldlt.solve(S.rhs);
  lambda = S.lam;
  r_ = fc_;
  addMultiplyAt(L, terms, lambda, 1.0, r_);
  for (int k = 0; k < L.num_blocks; ++k)
    vdot.segment(k * bs, bs) =
        Eigen::Map<const Eigen::MatrixXd>(S.Minv.data() + static_cast<std::size_t>(k) * bs * bs, bs, bs) *
        r_.segment(k * bs, bs);
}

}  // namespace rover::mbd
