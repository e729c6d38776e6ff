#pragma once
/// \file Simulator.hpp
/// Numerical integration (Sections B.6-B.7): one Simulator couples a
/// DynamicSystem (a const model, possibly shared with other simulators and
/// threads), the per-simulation data it creates and owns (data(); for a
/// MultibodySystem, multibodyData() holds the constraint activation, the
/// force elements' readings, ...), a formulation (Formulation.hpp) and an
/// integrator.
///
///   ForwardEuler  v_(k+1) = v_k + h vdot_k,  q_(k+1) = q_k (+) h v_(k+1)        (B.33)
///   Trapezoidal   v_(k+1) = v_k + h/2 (vdot_k + vdot_(k+1)),
///                 q_(k+1) = q_k (+) h/2 (v_k + v_(k+1))                         (B.34)
///   Newmark       v_(k+1) = v_k + h ((1 - g) vdot_k + g vdot_(k+1)),
///                 q_(k+1) = q_k (+) (h v_k + h^2 ((1/2 - b) vdot_k + b vdot_(k+1)))
/// (+) is DynamicSystem::integrate. For bodies the configuration update is the
/// exponential map of the velocity-space increment, which keeps the Euler
/// parameters unit and is second-order consistent with B.34 (the thesis's
/// q_k + h/2 (N_k v_k + N_(k+1) v_(k+1)) differs at O(h^3) per step).
/// Newmark with b = 1/4, g = 1/2 is the trapezoidal rule.
///
/// The implicit rules are solved as in Fig. B.2: a predictor, then corrector
/// iterations (evaluate all terms and forces at the current
/// iterate, solve the formulation, apply the rule) until
///   ||q^(j+1) - q^(j)||_inf <= tolerance ||q^(j+1) - q_k||_inf + absolute_tolerance
/// or max_iterations. The predictor of Fig. B.2 is forward Euler (B.33);
/// the default instead evaluates the rule itself with the linearly
/// extrapolated acceleration 2 vdot_k - vdot_(k-1), which starts the
/// iterations O(h^3) instead of O(h^2) from their fixed point and saves about
/// one corrector iteration per step. The converged step is the same.
/// Hitting the cap is counted in stats() and reported once
/// per run to the warning handler (stderr by default). Then, for the
/// augmented Lagrangian, the mass-orthogonal projections of q and v, unless
/// the converged corrector's last evaluation predicts them idle (first order
/// in the last update; IntegratorOptions::predict_idle_projection): then the
/// projections' own evaluation is skipped, since it would correct nothing.
///
/// Factorization reuse (ALF): the lead matrix L = M + A^T alpha A is
/// assembled and factored at the predictor evaluation, but only every
/// refactor_interval steps; in between (and for every corrector iteration,
/// ALF iteration and projection) the frozen factorization is reused, a
/// modified-Newton scheme that the residual-form ALF keeps exact. The
/// formulation refreshes L on its own as soon as A or M has moved by more than
/// FormulationOptions::refactor_threshold, so a slowly moving system factors
/// rarely (the rover-like benchmark: once per 20 steps) and a fast one every
/// step. Penalty and Unconstrained factor at every evaluation.
///
/// Inexact inner solves: inside the corrector loop the ALF iterations stop at
/// inner_tolerance x the acceleration change of the previous corrector
/// iteration; the tolerance tightens as the corrector converges.
///
/// Newton corrector (IntegratorOptions::corrector). Let a = vdot_(k+1) be
/// the unknown. The rule (B.34, or Newmark) makes v_(k+1)(a) = v_k + h((1-g)
/// vdot_k + g a) and q_(k+1)(a) = q_k (+) x(a), x = h v_k + h^2((1/2-b) vdot_k
/// + b a), so dv/da = g h and dx/da = b h^2 (trapezoidal: h/2, h^2/4). One
/// fixed-point iteration is a -> G(a), the formulation's solution at the
/// terms of (q(a), v(a)); G(a) = a is the implicit step. Around a,
///   G'(a) ~ L^-1 K,   K = g h df/dv + b h^2 df/dx   (force Jacobians, ForceElement.hpp)
/// with L = M + A^T alpha A the lead matrix (its inverse is the constrained
/// inverse to O(1/penalty); dM/dq, dc/dv and dA/dq are left out: modified
/// Newton). Newton on a - G(a) = 0 gives
///   (L - K) da = L (G(a) - a),   a <- a + da,
/// i.e. the residual L (G - a) = f - c + A^T lambda - M a - A^T alpha(A a + s)
/// of the ALF residual form evaluated with the formulation's own solution,
/// and the iteration matrix J = M + A^T alpha A - g h df/dv - b h^2 df/dx.
/// With K = 0 the step is exactly the fixed point's. J is assembled in the
/// lead matrix's 6 x 6 block pattern extended by the force elements'
/// couplings (ForceElement::bodies()) and factored by the block LU of
/// LeadMatrix (J is unsymmetric: the wheel-soil traction couples spin and
/// forward speed one way only); no dense matrix. It is frozen (modified
/// Newton): the force Jacobian is re-evaluated at most every
/// jacobian_interval steps, at once when an iteration reduces the change of
/// q by less than newton_contraction, and J is re-assembled whenever the
/// formulation refactors L. The convergence test is the fixed point's.
/// Counters: newton_iterations, jacobian_evaluations (numeric_jacobians of
/// them by central differences per element), newton_factorizations.
/// Auto (default) takes Newton for a MultibodySystem with a lead-matrix
/// formulation when (a) at initialize() the contraction the fixed point
/// would have, estimated from the diagonal blocks max_b ||M_b^-1 K_bb||,
/// exceeds auto_threshold (0.1: the fixed point would need > 8 iterations to
/// reach 1e-8), or (b) a fixed-point step hits the cap or fails: that step
/// is redone with Newton. Newton is then kept for the run (unless
/// IntegratorOptions::auto_return_steps, opt-in, returns to the fixed point
/// after that many steps in which Newton converged in one iteration). Otherwise (and
/// always for DirectKKT, Baumgarte and minimal-coordinate systems) the fixed
/// point, bit for bit as before.
///
/// After step(), terms() are those of the last corrector evaluation,
/// acceleration() and lambda() its solution (stored as vdot_(k+1), lambda_(k+1),
/// Section B.7). Stepping allocates nothing (Penalty, ALF, Unconstrained).

#include <functional>
#include <memory>
#include <string>

#include "rover/multibody/ForceJacobian.hpp"
#include "rover/multibody/Formulation.hpp"
#include "rover/multibody/LeadMatrix.hpp"

namespace rover::mbd {

enum class Integrator { ForwardEuler, Trapezoidal, Newmark };

/// Starting point of the corrector iterations of the implicit rules.
enum class Predictor {
  Euler,        ///< Eq. (B.33), as in Fig. B.2
  Extrapolated  ///< vdot_(k+1) ~ 2 vdot_k - vdot_(k-1) in the rule itself (default)
};

/// How the implicit rules' equations are solved (see file comment).
enum class Corrector {
  FixedPoint,  ///< Fig. B.2: evaluate, solve, apply the rule, repeat
  Newton,      ///< modified Newton with the force Jacobians (MultibodySystem; Unconstrained, Penalty, ALF)
  Auto         ///< Newton where it pays (rule in the file comment), else FixedPoint (default)
};

const char* toString(Integrator i);
const char* toString(Corrector c);

struct IntegratorOptions {
  Integrator kind = Integrator::Trapezoidal;
  double step = 1e-3;                 ///< h [s]
  Predictor predictor = Predictor::Extrapolated;
  int max_iterations = 10;            ///< corrector cap (p_int of Fig. B.2)
  double tolerance = 1e-8;            ///< relative corrector tolerance (see file comment)
  double absolute_tolerance = 1e-14;  ///< [units of q]
  double beta = 0.25;                 ///< Newmark beta
  double gamma = 0.5;                 ///< Newmark gamma
  Corrector corrector = Corrector::Auto;
  /// Newton: at most this many steps between force-Jacobian evaluations
  /// (the iteration matrix is refreshed earlier when the contraction degrades).
  int jacobian_interval = 20;
  /// Newton: refresh the iteration matrix when an iteration reduces the
  /// change of q by less than this factor.
  double newton_contraction = 0.25;
  /// Auto: Newton when the fixed-point contraction predicted at the initial
  /// state exceeds this (see file comment).
  double auto_threshold = 0.1;
  /// Auto, opt-in (0: off, the default: Newton is kept for the run): after
  /// this many consecutive steps in which Newton, chosen by Auto, converged
  /// in one corrector iteration (the predictor was already within the
  /// tolerance, so the fixed point's contraction no longer matters), return
  /// to the fixed point; rule (b) takes Newton back, with the failing step
  /// redone, if the fixed point then fails. For runs whose Newton switch was
  /// a start-up transient or the conservative estimate of rule (a).
  int auto_return_steps = 0;
  int refactor_interval = 20;         ///< ALF: at most this many steps between factorizations of L
  bool refactor_each_iteration = false; ///< factor L at every corrector iteration (exact Newton-like)
  bool project_each_iteration = false;  ///< project inside the corrector loop too (Fig. B.2)
  /// Skip the end-of-step projection when the corrector's last evaluation
  /// predicts it idle (ForwardDynamics::projectionIdle, Simulator::step). The
  /// trajectory is the same as without (the skipped projections would have
  /// corrected nothing); what differs: lastPositionViolation() and
  /// lastVelocityViolation() are the predictions, and the kinematics in
  /// multibodyData() are those of the corrector's last iterate (within the
  /// corrector tolerance of the new state) instead of the projection's.
  bool predict_idle_projection = true;
  /// ALF inside the corrector stops at this fraction of the previous
  /// corrector iteration's acceleration change (0: always to full tolerance,
  /// the default: 0.1 let a partly converged solve through at small h, which
  /// broke the order of convergence; see the README's convergence table).
  double inner_tolerance = 0.0;
};

/// Counters since the first initialize() of this Simulator.
struct SimulatorStats {
  long steps = 0;
  long evaluations = 0;            ///< dynamics evaluations (forces included)
  long factorizations = 0;         ///< lead-matrix factorizations
  long corrector_iterations = 0;
  long formulation_iterations = 0;
  long corrector_cap_hits = 0;     ///< steps whose corrector did not converge
  long formulation_cap_hits = 0;   ///< solves whose ALF/refinement did not converge
  long projection_corrections = 0;
  long projections_skipped = 0;    ///< steps whose projection was predicted idle (ForwardDynamics::projectionIdle)
  long safeguard_factorizations = 0;  ///< refactorizations of a frozen L that stopped contracting
  long newton_iterations = 0;      ///< corrector iterations that took a Newton step
  long jacobian_evaluations = 0;   ///< force-Jacobian evaluations (whole system)
  long numeric_jacobians = 0;      ///< element Jacobians obtained by central differences
  long newton_factorizations = 0;  ///< iteration-matrix factorizations (also in factorizations)
  long newton_fallbacks = 0;       ///< iteration matrices not positive definite (fixed-point steps until the next refresh)
  long corrector_switches = 0;     ///< Auto: switches to Newton (0 or 1; more with auto_return_steps)
  long corrector_returns = 0;      ///< Auto: returns to the fixed point (auto_return_steps)
  long redone_steps = 0;           ///< Auto: fixed-point steps that hit the cap and were redone with Newton
  double auto_contraction = 0.0;   ///< Auto: the contraction estimate at the last initialize()
  int last_corrector_iterations = 0;
  int last_formulation_iterations = 0;
};

class MultibodyData;

class Simulator {
 public:
  /// Makes its own data with system.makeData(). `system` must outlive the
  /// simulator and must not be edited while it runs.
  Simulator(const DynamicSystem& system, FormulationOptions formulation = {},
            IntegratorOptions integrator = {});

  /// Starts a run at s: projects it (ALF) and solves vdot, lambda there.
  /// Called automatically by step() on the first step and whenever the
  /// system's topology version changed (a constraint released or activated),
  /// which also makes velocities consistent with newly active constraints.
  void initialize(State& s);
  /// Advances s by one step h.
  void step(State& s);
  /// Steps until s.t >= t_end - h/2, calling after_step(s) after each step.
  void advance(State& s, double t_end, const std::function<void(const State&)>& after_step = {});

  const DynamicSystem& system() const { return sys_; }
  /// This simulation's data (release constraints, read force elements, ...).
  SystemData& data() { return *data_; }
  const SystemData& data() const { return *data_; }
  /// data() of a MultibodySystem (std::invalid_argument for another system).
  MultibodyData& multibodyData();
  const MultibodyData& multibodyData() const;
  ForwardDynamics& formulation() { return fd_; }
  const IntegratorOptions& integratorOptions() const { return iopt_; }
  IntegratorOptions& integratorOptions() { return iopt_; }

  /// Terms of the last dynamics evaluation (M, c, f_a, A, b, gamma, phi).
  const Terms& terms() const { return terms_; }
  /// vdot and lambda solved at the last dynamics evaluation.
  const Eigen::VectorXd& acceleration() const { return acc_; }
  const Eigen::VectorXd& lambda() const { return lam_; }
  const SimulatorStats& stats() const { return stats_; }
  /// Whether the corrector currently takes Newton steps (Newton, or Auto
  /// after it chose Newton).
  bool newtonActive() const { return newton_active_; }
  /// The force Jacobian of the last Newton refresh (MultibodySystem only).
  const ForceJacobian& forceJacobian() const { return fj_; }
  /// Receives warnings (corrector or formulation iteration cap reached; once
  /// per run each). Default: one line on stderr.
  void setWarningHandler(std::function<void(const std::string&)> handler) {
    warn_ = std::move(handler);
  }

 private:
  const DynamicSystem& sys_;
  std::unique_ptr<SystemData> data_;  // heap: fd_ keeps a reference across moves
  ForwardDynamics fd_;
  IntegratorOptions iopt_;
  Terms terms_;
  Eigen::VectorXd acc_, lam_;      // at the current state
  Eigen::VectorXd acc_prev_;       // vdot_(k-1), for the extrapolated predictor
  bool have_prev_ = false;
  Eigen::VectorXd acc1_, lam1_;    // corrector iterates
  Eigen::VectorXd q1_, v1_, qn_, vn_, dx_, aprev_;
  double last_accel_change_ = 0.0;
  bool initialized_ = false;
  std::uint64_t topo_ = 0;
  long steps_since_factor_ = 0;
  bool warned_corrector_ = false, warned_formulation_ = false;
  SimulatorStats stats_;
  std::function<void(const std::string&)> warn_;

  // Newton corrector.
  const MultibodySystem* mbs_ = nullptr;
  bool newton_supported_ = false;
  bool newton_active_ = false;
  bool newton_ready_ = false;    // iteration matrix factored and usable
  bool newton_valid_ = false;    // iteration matrix computed for this run (possibly not PD)
  long steps_since_jacobian_ = 0;
  long one_iteration_newton_steps_ = 0;  // Auto return rule (IntegratorOptions::auto_return_steps)
  ForceJacobian fj_;
  LeadMatrix newton_lead_;
  const BlockLayout* newton_layout_ = nullptr;
  Eigen::VectorXd nd_, ny_, nAd_, zero_alpha_;

  void resize();
  void predict(const State& s, double h, double beta, double gam);
  bool correct(const State& s, double t1, double h, double beta, double gam, bool refactor, bool newton,
               int& iterations);
  void refreshNewton(double t, double cv, double cx, bool evaluate_jacobian);
  long newton_fd_factorizations_ = -1;  // fd_.factorizations() when J was assembled
  void newtonUpdate();
  const Eigen::VectorXd& leadAlpha() const;
  void evaluateAndSolve(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                        bool factor_now, Eigen::VectorXd& acc, Eigen::VectorXd& lam,
                        double absolute_tolerance = 0.0);
  void project(State& s);
  void warnOnce(bool& flag, const std::string& message);
};

}  // namespace rover::mbd
