#include "rover/multibody/Simulator.hpp"

#include <cmath>
#include <iostream>
#include <sstream>
#include <utility>

#include "rover/core/Error.hpp"
#include "rover/multibody/MultibodySystem.hpp"

namespace rover::mbd {

const char* toString(Integrator i) {
  switch (i) {
    case Integrator::ForwardEuler: return "ForwardEuler";
    case Integrator::Trapezoidal: return "Trapezoidal";
    case Integrator::Newmark: return "Newmark";
  }
  return "?";
}

const char* toString(Corrector c) {
  switch (c) {
    case Corrector::FixedPoint: return "FixedPoint";
    case Corrector::Newton: return "Newton";
    case Corrector::Auto: return "Auto";
  }
  return "?";
}

Simulator::Simulator(const DynamicSystem& system, FormulationOptions formulation,
                     IntegratorOptions integrator)
    : sys_(system), data_(system.makeData()), fd_(system, *data_, std::move(formulation)), iopt_(integrator) {
  if (!(iopt_.step > 0.0)) throw InputError("IntegratorOptions.step must be > 0");
  if (iopt_.max_iterations < 1) throw InputError("IntegratorOptions.max_iterations must be >= 1");
  warn_ = [](const std::string& msg) { std::cerr << "rover::mbd warning: " << msg << '\n'; };
  mbs_ = dynamic_cast<const MultibodySystem*>(&sys_);
  newton_supported_ = mbs_ != nullptr && fd_.usesLeadMatrix();
  if (iopt_.corrector == Corrector::Newton && !newton_supported_)
    throw InputError(
        "IntegratorOptions.corrector: Newton needs a MultibodySystem and a lead-matrix formulation "
        "(Unconstrained, Penalty, AugmentedLagrangian)");
  newton_active_ = iopt_.corrector == Corrector::Newton;
}

const Eigen::VectorXd& Simulator::leadAlpha() const {
  return fd_.options().kind == Formulation::Unconstrained ? zero_alpha_ : fd_.penaltyFactors();
}

// Modified Newton (file comment of Simulator.hpp): factor
//   J = M + A^T alpha A - (gamma h df/dv + beta h^2 df/dx)
// at the current iterate, in the lead matrix's block pattern extended by the
// force elements' couplings.
void Simulator::refreshNewton(double t, double cv, double cx, bool evaluate_jacobian) {
  const BlockLayout& L = sys_.layout();
  MultibodyData& D = mbs_->dataOf(*data_);
  if (newton_layout_ != &L || !newton_lead_.analyzed()) {
    fj_.prepare(*mbs_);
    newton_lead_.analyze(L, fj_.couplings());
    newton_layout_ = &L;
  }
  if (evaluate_jacobian) {
    fj_.evaluate(t, q1_, v1_, D);
    ++stats_.jacobian_evaluations;
    stats_.numeric_jacobians += fj_.numericElements();
    steps_since_jacobian_ = 0;
  }
  newton_fd_factorizations_ = fd_.factorizations();
  newton_lead_.assemble(L, terms_, leadAlpha());
  fj_.addIterationTerms(newton_lead_, cv, cx);
  ++stats_.newton_factorizations;
  newton_valid_ = true;
  newton_ready_ = newton_lead_.factorizeLU();
  // A singular pivot block: fixed-point steps until the next refresh.
  if (!newton_ready_) ++stats_.newton_fallbacks;
  stats_.factorizations = fd_.factorizations() + stats_.newton_factorizations;
}

// a <- a + J^-1 L (G(a) - a), with aprev_ = a and acc1_ = G(a) on entry.
void Simulator::newtonUpdate() {
  const BlockLayout& L = sys_.layout();
  nd_ = acc1_ - aprev_;
  multiplyM(L, terms_, nd_, ny_);
  if (L.m > 0 && fd_.options().kind != Formulation::Unconstrained) {
    multiplyA(L, terms_, nd_, nAd_);
    nAd_.array() *= fd_.penaltyFactors().array();
    addMultiplyAt(L, terms_, nAd_, 1.0, ny_);
  }
  newton_lead_.solveLUInPlace(ny_);
  acc1_ = aprev_ + ny_;
  ++stats_.newton_iterations;
}

MultibodyData& Simulator::multibodyData() { return data_->as<MultibodyData>(); }
const MultibodyData& Simulator::multibodyData() const { return data_->as<MultibodyData>(); }

void Simulator::warnOnce(bool& flag, const std::string& message) {
  if (flag) return;
  flag = true;
  if (warn_) warn_(message);
}

void Simulator::resize() {
  const BlockLayout& L = sys_.layout();
  if (terms_.c.size() != L.nv() || terms_.b.size() != L.m || terms_.A.size() != L.jacobian_size ||
      terms_.active.size() != L.row_blocks.size())
    terms_.resize(L);
  auto fit = [](Eigen::VectorXd& x, Eigen::Index n) {
    if (x.size() != n) x.setZero(n);
  };
  fit(acc_, L.nv());
  fit(acc1_, L.nv());
  fit(lam_, L.m);
  fit(lam1_, L.m);
  fit(q1_, L.nq);
  fit(qn_, L.nq);
  fit(v1_, L.nv());
  fit(vn_, L.nv());
  fit(dx_, L.nv());
  fit(aprev_, L.nv());
  fit(acc_prev_, L.nv());
  fit(nd_, L.nv());
  fit(ny_, L.nv());
  fit(nAd_, L.m);
  fit(zero_alpha_, L.m);
}

void Simulator::evaluateAndSolve(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                 bool factor_now, Eigen::VectorXd& acc, Eigen::VectorXd& lam,
                                 double absolute_tolerance) {
  sys_.evaluate(t, q, v, eval::kAll, terms_, *data_);
  ++stats_.evaluations;
  // A frozen L is refreshed as soon as A or M has drifted too far from it.
  if (!factor_now && fd_.options().kind == Formulation::AugmentedLagrangian &&
      fd_.staleness(terms_) > fd_.options().refactor_threshold)
    factor_now = true;
  if (factor_now && fd_.usesLeadMatrix()) {
    fd_.factorLeadMatrix(terms_);
    steps_since_factor_ = 0;
  }
  const SolveReport rep = fd_.solve(terms_, v, acc, lam, factor_now, absolute_tolerance);
  stats_.safeguard_factorizations += rep.refactorizations;
  stats_.factorizations = fd_.factorizations() + stats_.newton_factorizations;
  stats_.formulation_iterations += rep.iterations;
  stats_.last_formulation_iterations = rep.iterations;
  if (!rep.converged) {
    ++stats_.formulation_cap_hits;
    std::ostringstream os;
    os << toString(fd_.options().kind) << " did not converge in " << fd_.options().max_iterations
       << " iterations at t = " << t << " s (counted in stats().formulation_cap_hits)";
    warnOnce(warned_formulation_, os.str());
  }
}

void Simulator::project(State& s) {
  stats_.projection_corrections += fd_.project(s.t, s.q, s.v);
  stats_.factorizations = fd_.factorizations() + stats_.newton_factorizations;
}

void Simulator::initialize(State& s) {
  const BlockLayout& L = sys_.layout();
  if (s.q.size() != L.nq || s.v.size() != L.nv())
    throw InputError("Simulator: state sizes do not match the system (nq = " +
                     std::to_string(L.nq) + ", nv = " + std::to_string(L.nv()) + ")");
  if (!initialized_) stats_ = SimulatorStats{};
  resize();
  fd_.prepare();
  if (fd_.projects()) {
    // Project the initial state with a factorization at that state.
    sys_.evaluate(s.t, s.q, s.v, eval::kMass | eval::kPositions | eval::kJacobian | eval::kVelocity,
                  terms_, *data_);
    fd_.factorLeadMatrix(terms_);
    steps_since_factor_ = 0;
    project(s);
    evaluateAndSolve(s.t, s.q, s.v, false, acc_, lam_);
  } else {
    evaluateAndSolve(s.t, s.q, s.v, true, acc_, lam_);
  }
  initialized_ = true;
  have_prev_ = false;
  last_accel_change_ = 0.0;
  topo_ = sys_.topologyVersion(*data_);
  // The penalty factors may have changed with the topology.
  newton_ready_ = newton_valid_ = false;
  if (iopt_.corrector == Corrector::Auto && newton_supported_ && !newton_active_ &&
      iopt_.kind != Integrator::ForwardEuler) {
    // Auto rule (a): the fixed-point contraction predicted by the force
    // Jacobian's diagonal blocks at the initial state.
    const double h = iopt_.step;
    const bool newmark = iopt_.kind == Integrator::Newmark;
    const double beta = newmark ? iopt_.beta : 0.25;
    const double gam = newmark ? iopt_.gamma : 0.5;
    if (newton_layout_ != &L) {
      fj_.prepare(*mbs_);
      newton_lead_.analyze(L, fj_.couplings());
      newton_layout_ = &L;
    }
    fj_.evaluate(s.t, s.q, s.v, mbs_->dataOf(*data_));
    ++stats_.jacobian_evaluations;
    stats_.numeric_jacobians += fj_.numericElements();
    stats_.auto_contraction = fj_.contractionEstimate(terms_.M, gam * h, beta * h * h);
    if (stats_.auto_contraction > iopt_.auto_threshold) {
      newton_active_ = true;
      ++stats_.corrector_switches;
    }
  }
}

void Simulator::step(State& s) {
  if (!initialized_ || topo_ != sys_.topologyVersion(*data_)) initialize(s);
  const double h = iopt_.step;
  const double t1 = s.t + h;
  ++steps_since_factor_;
  const bool refactor = steps_since_factor_ >= iopt_.refactor_interval;
  const bool projects = fd_.projects();

  if (iopt_.kind == Integrator::ForwardEuler) {
    // Eq. (B.33) with vdot_k solved at the start of the step.
    v1_ = s.v + h * acc_;
    dx_ = h * v1_;
    sys_.integrate(s.q, dx_, q1_);
    s.t = t1;
    s.q.swap(q1_);
    s.v.swap(v1_);
    if (projects) project(s);  // refreshes L itself when it is stale
    evaluateAndSolve(s.t, s.q, s.v, refactor, acc_, lam_);
    stats_.last_corrector_iterations = 0;
    ++stats_.steps;
    return;
  }

  const bool newmark = iopt_.kind == Integrator::Newmark;
  const double beta = newmark ? iopt_.beta : 0.25;
  const double gam = newmark ? iopt_.gamma : 0.5;
  predict(s, h, beta, gam);
  int j = 0;
  const bool may_switch = !newton_active_ && iopt_.corrector == Corrector::Auto && newton_supported_;
  bool converged = false;
  try {
    converged = correct(s, t1, h, beta, gam, refactor, newton_active_, j);
  } catch (const ComputationError&) {
    // A diverging fixed point can make L indefinite (non-finite terms).
    if (!may_switch) throw;
    j = iopt_.max_iterations;
  }
  if (!converged && may_switch) {
    // Auto rule (b): the fixed point did not converge; redo the step with
    // Newton (from a fresh factorization) and keep Newton for the rest of the run.
    stats_.corrector_iterations += j;
    newton_active_ = true;
    ++stats_.corrector_switches;
    ++stats_.redone_steps;
    predict(s, h, beta, gam);
    converged = correct(s, t1, h, beta, gam, true, true, j);
  }
  stats_.corrector_iterations += j;
  stats_.last_corrector_iterations = j;
  if (iopt_.corrector == Corrector::Auto && iopt_.auto_return_steps > 0 && newton_active_) {
    // Auto return rule (IntegratorOptions::auto_return_steps).
    one_iteration_newton_steps_ = converged && j <= 1 ? one_iteration_newton_steps_ + 1 : 0;
    if (one_iteration_newton_steps_ >= iopt_.auto_return_steps) {
      newton_active_ = false;
      newton_valid_ = newton_ready_ = false;  // a later switch starts from a fresh iteration matrix
      one_iteration_newton_steps_ = 0;
      ++stats_.corrector_returns;
    }
  }
  if (!converged) {
    ++stats_.corrector_cap_hits;
    std::ostringstream os;
    os << toString(iopt_.kind) << " corrector reached its iteration cap (" << iopt_.max_iterations
       << ") at t = " << t1
       << " s; the solution may be inaccurate (further cases counted in stats().corrector_cap_hits)";
    warnOnce(warned_corrector_, os.str());
  }
  // Eqs. (B.29)-(B.30) correct the drift the step left; on a smooth run
  // (the RCP climbing on soil) ~98 % of the steps leave none above the
  // tolerance, and the projection's evaluation at the new state (a third of
  // a step's cost) only confirms it. A converged corrector's last evaluation,
  // terms_ at qn_ with q1_ = qn_ (+) dq, predicts that confirmation to first
  // order in dq. Only fixed-point and Newton steps that converged use it
  // (with project_each_iteration the corrector projected already).
  bool skip_projection = false;
  if (projects && converged && iopt_.predict_idle_projection && !iopt_.project_each_iteration) {
    sys_.difference(qn_, q1_, dx_);
    skip_projection = fd_.projectionIdle(terms_, dx_, v1_);
  }
  s.t = t1;
  s.q.swap(q1_);
  s.v.swap(v1_);
  if (skip_projection)
    ++stats_.projections_skipped;
  else if (projects)
    project(s);
  last_accel_change_ = (acc1_ - acc_).lpNorm<Eigen::Infinity>();
  acc_prev_ = acc_;
  have_prev_ = true;
  acc_.swap(acc1_);
  lam_.swap(lam1_);
  ++stats_.steps;
}

void Simulator::predict(const State& s, double h, double beta, double gam) {
  acc1_ = acc_;
  lam1_ = lam_;
  if (iopt_.predictor == Predictor::Extrapolated && have_prev_) {
    // The rule evaluated with vdot_(k+1) ~ 2 vdot_k - vdot_(k-1).
    acc1_ = 2.0 * acc_ - acc_prev_;
    // The multipliers are not extrapolated alike: with redundant
    // constraints their component in the null space of A^T is not
    // corrected by the ALF, and 2 lambda_k - lambda_(k-1) lets it grow
    // without bound (tried: the Bricard mechanism's ALF then stops
    // converging after ~1 s).
    v1_ = s.v + h * ((1.0 - gam) * acc_ + gam * acc1_);
    dx_ = h * s.v + (h * h) * ((0.5 - beta) * acc_ + beta * acc1_);
  } else {
    // Eq. (B.33).
    v1_ = s.v + h * acc_;
    dx_ = h * v1_;
  }
  sys_.integrate(s.q, dx_, q1_);
}

bool Simulator::correct(const State& s, double t1, double h, double beta, double gam, bool refactor,
                        bool newton, int& iterations) {
  const bool projects = fd_.projects();
  const bool consistent_start = iopt_.predictor == Predictor::Extrapolated && have_prev_;
  if (newton) ++steps_since_jacobian_;
  bool converged = false;
  bool refresh_requested = false;
  int refreshed_at = -2;
  double prev_change = 0.0;
  int j = 0;
  // Inexact inner solves: the ALF iterations of corrector iteration j stop at
  // a fraction of the acceleration change of the previous iteration (of the
  // previous step for j = 0); the tolerance tightens as the corrector converges.
  double accel_change = last_accel_change_;
  for (; j < iopt_.max_iterations; ++j) {
    aprev_ = acc1_;
    // A due force-Jacobian refresh factors L at the same iterate, so that
    // the iteration matrix, which must follow every new L, is refreshed once
    // for both (not once per interval for each).
    const bool jacobian_due = newton && newton_valid_ && j == 0 && steps_since_jacobian_ > iopt_.jacobian_interval;
    const bool factor_now = (refactor && j == 0) || jacobian_due || iopt_.refactor_each_iteration;
    evaluateAndSolve(t1, q1_, v1_, factor_now, acc1_, lam1_, iopt_.inner_tolerance * accel_change);
    if (newton) {
      if (!newton_valid_ || refresh_requested || jacobian_due) {
        refreshNewton(t1, gam * h, beta * h * h, true);
        refreshed_at = j;
        refresh_requested = false;
      } else if (fd_.factorizations() != newton_fd_factorizations_) {
        // The formulation refreshed L (A or M moved, or its interval): the
        // penalty part of J must follow, or J^-1 L is far from the identity
        // in the constrained directions. The force blocks are kept unless
        // they are half an interval old: then they are refreshed too, which
        // keeps L and J on one rhythm (one refresh per interval, not two).
        refreshNewton(t1, gam * h, beta * h * h, 2 * steps_since_jacobian_ >= iopt_.jacobian_interval);
      }
      if (newton_ready_) newtonUpdate();
    }
    accel_change = (acc1_ - aprev_).lpNorm<Eigen::Infinity>();
    // Corrector: Eq. (B.34), or the Newmark formulas.
    vn_ = s.v + h * ((1.0 - gam) * acc_ + gam * acc1_);
    dx_ = h * s.v + (h * h) * ((0.5 - beta) * acc_ + beta * acc1_);
    sys_.integrate(s.q, dx_, qn_);
    const double change = (qn_ - q1_).lpNorm<Eigen::Infinity>();
    const double increment = (qn_ - s.q).lpNorm<Eigen::Infinity>();
    q1_.swap(qn_);
    v1_.swap(vn_);
    if (iopt_.project_each_iteration && projects)
      stats_.projection_corrections += fd_.project(t1, q1_, v1_);
    if (change <= iopt_.tolerance * increment + iopt_.absolute_tolerance) {
      converged = true;
      ++j;
      break;
    }
    // Modified Newton: a frozen iteration matrix that stopped contracting is
    // refreshed at the next iterate (not twice in a row: then it is current).
    // The Euler predictor's state is not the rule's at its acceleration, so
    // its first change is no measure of the contraction.
    if (newton && (j > 1 || (j == 1 && consistent_start)) && change > iopt_.newton_contraction * prev_change &&
        refreshed_at < j)
      refresh_requested = true;
    prev_change = change;
  }
  iterations = j;
  return converged;
}

void Simulator::advance(State& s, double t_end, const std::function<void(const State&)>& after_step) {
  while (s.t < t_end - 0.5 * iopt_.step) {
    step(s);
    if (after_step) after_step(s);
  }
}

}  // namespace rover::mbd
