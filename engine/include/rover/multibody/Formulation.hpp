#pragma once
/// \file Formulation.hpp
/// The dynamics formulations of Section B.5: given the terms of a
/// DynamicSystem at (t, q, v), find the accelerations vdot and the multipliers
/// lambda of  M vdot + c = f_a + A^T lambda  (Eq. B.18).
///
///   Unconstrained        M vdot = f_a - c                               (B.13)
///   DirectKKT            [M -A^T; -A 0][vdot; lambda] = [f_a - c; gamma]  (B.20)
///   Baumgarte            same with gamma + 2 xi omega (A v + b) + omega^2 phi  (B.21-B.22)
///   Penalty              (M + A^T alpha A) vdot = f_a - c - A^T alpha s,
///                        lambda = -alpha (A vdot + s)                   (B.23-B.25)
///   AugmentedLagrangian  (M + A^T alpha A) vdot_(i+1) = f_a - c + A^T lambda_i - A^T alpha s,
///                        lambda_(i+1) = lambda_i - alpha (A vdot_(i+1) + s)   (B.26-B.28)
///                        + mass-orthogonal projections of q and v      (B.29-B.32)
/// with s = gamma + 2 xi omega (A v + b) + omega^2 phi.
///
/// Sign convention. The thesis writes the penalty matrix H and the lead matrix
/// M - A^T H A, positive definite for H negative definite. Here alpha = -H is a
/// positive diagonal matrix and the lead matrix is L = M + A^T alpha A
/// (LeadMatrix.hpp); with this mapping every equation above is the thesis's,
/// term by term, and lambda has the sign of Eq. (B.18) in all formulations.
///
/// Penalty factors ("a matrix of penalty factors", B.23): alpha_i = penalty x
/// weight_i x scale_i. The default scale (PenaltyScaling::EffectiveMass) is
/// the mass that equation i sees, 1 / (A_i M^-1 A_i^T), evaluated once (and
/// after every topology change): alpha_i A_i M^-1 A_i^T = penalty for every
/// row whatever its units (m, rad) and the body's mass or inertia, which keeps
/// the conditioning of L at ~penalty. PenaltyScaling::LargestMass is the
/// thesis's "10^7 times the largest term of the mass matrix" [128]. The
/// penalty formulation's answer depends on alpha (default penalty 1e7); the
/// augmented Lagrangian's does not, only its convergence rate (default 1e6).
///
/// Implementation notes.
///  - Unconstrained and Penalty factor L at every solve (Eq. B.25 exactly).
///  - ALF is solved in residual form,
///      vdot <- vdot + L^-1 (f_a - c + A^T lambda - M vdot - A^T alpha (A vdot + s)),
///    which is the thesis's iteration (B.26-B.28) when L is factored at the
///    current terms, and converges to the exact solution of the current terms
///    with a frozen factorization of nearby terms too. The contraction of
///    that iteration degrades like penalty x (relative change of A)^2, so a
///    frozen L is refreshed when A or M moved by more than refactor_threshold
///    since its factorization (staleness()) and, as a safeguard, when an
///    iteration reduces the change by less than contraction_limit.
///  - Stopping rule (B.28): ||vdot_(i+1) - vdot_i||_inf <= max(tolerance
///    (||vdot||_inf + acceleration_scale), absolute_tolerance of the caller),
///    at most max_iterations; lambda and vdot are warm-started by the caller.
///  - Penalty violation floor. Eq. (B.23) gives A vdot + s = -lambda / alpha:
///    the constraints hold only up to the deflection of the penalty
///    "springs". With the stabilization of s, phi'' + 2 xi omega phi' +
///    omega^2 phi = -lambda / alpha, so a holonomic row cannot settle below
///    |lambda_i| / (alpha_i omega^2) (a velocity-level row below |lambda_i| /
///    (2 xi alpha_i omega)), whatever the step. After every Penalty solve
///    that floor is computed (penaltyFloor()); a solve whose floor exceeds
///    penalty_floor_warning is counted (penaltyFloorHits()) and reported once
///    to the warning handler, so a run that stalls at the floor says so.
///  - DirectKKT and Baumgarte eliminate vdot (block diagonal M) and factor the
///    Schur complement A M^-1 A^T with a sparse LDL^T analyzed once per
///    topology. A pivot below rank_tolerance x the largest means A is rank
///    deficient: a rover::ComputationError names the equation instead of
///    returning a meaningless lambda.
///  - Projections (ALF only, as in the thesis). Positions, Eq. (B.29): min
///    1/2 d^T M d subject to phi(q* (+) d) = 0; velocities, Eq. (B.30): min
///    1/2 (v - v*)^T M (v - v*) subject to A v + b = 0 at the projected q. Both
///    are solved by augmented Lagrangian iterations with the lead matrix of
///    Eqs. (B.31)-(B.32) (Gauss-Newton on phi for the positions), in residual
///    form so that a frozen L gives the exact mass-orthogonal projection; the
///    multipliers are warm-started from the previous projection (consecutive
///    steps drift alike), which usually makes one correction enough. They stop
///    at projection_tolerance or projection_iterations. Nonholonomic rows have
///    phi = 0 and keep the position correction in their null space.

#include <cstdint>
#include <functional>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include "rover/multibody/DynamicSystem.hpp"
#include "rover/multibody/LeadMatrix.hpp"

namespace rover::mbd {

enum class Formulation { Unconstrained, DirectKKT, Baumgarte, Penalty, AugmentedLagrangian };

/// How the penalty factors are scaled (see file comment).
enum class PenaltyScaling {
  EffectiveMass,  ///< alpha_i = penalty * weight_i / (A_i M^-1 A_i^T)  (default)
  LargestMass     ///< alpha_i = penalty * weight_i * max_k M_kk          (thesis, after [128])
};

const char* toString(Formulation f);

struct FormulationOptions {
  Formulation kind = Formulation::AugmentedLagrangian;
  double xi = 1.0;       ///< Baumgarte damping ratio (B.21) [-]
  double omega = 10.0;   ///< Baumgarte frequency (B.21) [rad/s]
  /// Dimensionless size of the penalty factors (see scaling). The thesis
  /// recommends 1e7 for the penalty formulation; the augmented Lagrangian
  /// converges with much smaller factors and is then robust to reusing a
  /// factorization over a step (see file comment).
  /// Values <= 0 select the default: 1e7 for Penalty, 1e6 for AugmentedLagrangian.
  double penalty = 0.0;
  PenaltyScaling scaling = PenaltyScaling::EffectiveMass;
  /// Optional relative weights of the penalty matrix, one per equation (m);
  /// empty means all ones.
  Eigen::VectorXd weights;
  int max_iterations = 20;           ///< ALF cap (p_forml of Fig. B.2)
  /// ALF and projections with a frozen L: if an iteration reduces the change
  /// by less than this factor, L is refactored at the current terms.
  double contraction_limit = 0.5;
  /// ALF: a frozen L is refactored before use once the relative change of A
  /// or M since its factorization exceeds this (see staleness()).
  double refactor_threshold = 5e-4;
  double tolerance = 1e-12;          ///< see stopping rule
  double acceleration_scale = 1.0;   ///< absolute floor of the stopping rule [m/s^2, rad/s^2]
  bool project_positions = true;     ///< ALF: Eq. (B.29)/(B.31)
  bool project_velocities = true;    ///< ALF: Eq. (B.30)/(B.32)
  int projection_iterations = 3;
  double projection_tolerance = 1e-10;  ///< on ||phi||_inf [m, rad] and ||A v + b||_inf [m/s, rad/s]
  double rank_tolerance = 1e-10;        ///< DirectKKT / Baumgarte, relative pivot
  /// Penalty: count and warn when the violation floor set by the penalty
  /// factors exceeds this [m, rad] (see file comment).
  double penalty_floor_warning = 1e-6;
};

/// Constraint-violation floor set by the penalty factors at the last Penalty
/// solve (see file comment); zeros for other formulations.
struct PenaltyFloor {
  double acceleration = 0.0;  ///< max |lambda_i| / alpha_i [m/s^2, rad/s^2]
  double position = 0.0;      ///< max over holonomic rows of |lambda_i| / (alpha_i omega^2) [m, rad]
  double velocity = 0.0;      ///< max over velocity-level rows of |lambda_i| / (2 xi alpha_i omega) [m/s, rad/s]
};

/// Outcome of one forward-dynamics solve.
struct SolveReport {
  int iterations = 0;
  bool converged = true;
  int refactorizations = 0;  ///< safeguard refactorizations of a frozen L
};

/// Solves the forward dynamics of one DynamicSystem (a const model) for one
/// simulation's data with one formulation and owns what the solves reuse: the lead matrix and its factorization, the
/// Schur-complement factorization, the penalty factors and workspaces.
/// No allocation after the first call with a given layout (Penalty, ALF,
/// Unconstrained; the Schur path may allocate inside Eigen's sparse LDL^T).
class ForwardDynamics {
 public:
  /// `data` (made by system.makeData()) must outlive this object; the
  /// projections evaluate into it.
  ForwardDynamics(const DynamicSystem& system, SystemData& data, FormulationOptions options);

  const FormulationOptions& options() const { return opt_; }
  FormulationOptions& options() { return opt_; }
  const DynamicSystem& system() const { return sys_; }
  SystemData& data() { return data_; }

  /// The dimensionless penalty in use (options().penalty or its default).
  double penaltyValue() const;
  /// Whether this formulation uses the lead matrix L = M + A^T alpha A.
  bool usesLeadMatrix() const;
  /// Whether projections apply (ALF with a projection flag on).
  bool projects() const;

  /// Sizes workspaces and analyzes the structures for the system's layout;
  /// called automatically when the layout or topology version changes.
  void prepare();

  /// Assembles and factors L at `terms` (also sets alpha from M the first
  /// time). No-op for formulations that do not use L.
  void factorLeadMatrix(const Terms& terms);

  /// Solves at `terms` (evaluated with eval::kAll at (t, q, v)). vdot and
  /// lambda are warm starts on input (resized if needed) and the solution on
  /// output. lead_is_current: L was factored at these very terms.
  /// absolute_tolerance (ALF): stop once the change is below it even if the
  /// relative rule is not met (inexact solves inside a corrector loop).
  SolveReport solve(const Terms& terms, const Eigen::VectorXd& v, Eigen::VectorXd& vdot,
                    Eigen::VectorXd& lambda, bool lead_is_current, double absolute_tolerance = 0.0);

  /// Mass-orthogonal projection of q, then of v, at time t (ALF; no-op
  /// otherwise), with the last factorization of L. The velocity projection
  /// reuses the terms of the last position evaluation (A and b at the
  /// projected q). Returns the number of position plus velocity corrections.
  int project(double t, Eigen::VectorXd& q, Eigen::VectorXd& v);

  /// Whether project() at (q, v) would correct nothing, predicted without
  /// evaluating at q: from `terms` (eval::kAll) at a nearby q0 with
  /// q = q0 (+) dq, phi(q) ~ phi(q0) + A(q0) dq and A(q) v + b(q) ~ A(q0) v +
  /// b(q0), first order in dq (the Simulator passes its corrector's last
  /// iterate: |dq| is below the corrector tolerance, ~1e-12, so the neglected
  /// terms are orders below projection_tolerance). True when each projected
  /// violation is predicted below kIdlePredictionMargin x projection_tolerance;
  /// then lastPositionViolation() and lastVelocityViolation() report the
  /// predictions. False: call project(), which measures and corrects.
  bool projectionIdle(const Terms& terms, const Eigen::VectorXd& dq, const Eigen::VectorXd& v);
  /// Margin of projectionIdle(): a prediction between it and 1 x the
  /// tolerance goes to project(), which then finds it idle or not itself.
  static constexpr double kIdlePredictionMargin = 0.5;

  /// Penalty factors alpha (m), set by the first factorLeadMatrix().
  const Eigen::VectorXd& penaltyFactors() const { return alpha_; }
  /// The terms evaluated by the last projection (phi, A, b at the projected state).
  const Terms& projectionTerms() const { return pterms_; }
  /// Violation measured at the end of the last projections.
  double lastPositionViolation() const { return last_phi_; }
  double lastVelocityViolation() const { return last_vel_; }
  const LeadMatrix& leadMatrix() const { return lead_; }
  /// Relative change of A and M since the last factorization of L (max-norm
  /// of the change over max-norm of the factored values); infinity if none.
  double staleness(const Terms& terms) const;
  /// Number of lead-matrix factorizations so far.
  long factorizations() const { return factorizations_; }
  /// Penalty: the floor of the last solve and the number of solves whose
  /// position or velocity floor exceeded options().penalty_floor_warning.
  const PenaltyFloor& penaltyFloor() const { return floor_; }
  long penaltyFloorHits() const { return floor_hits_; }
  /// Receives the penalty-floor warning (once per object). Default: one
  /// line on stderr; an empty function silences it (the counter still counts).
  void setWarningHandler(std::function<void(const std::string&)> handler) { warn_ = std::move(handler); }

 private:
  const DynamicSystem& sys_;
  SystemData& data_;
  FormulationOptions opt_;
  LeadMatrix lead_;
  bool alpha_set_ = false;
  bool prepared_ = false;
  std::uint64_t topo_ = 0;
  const BlockLayout* layout_ptr_ = nullptr;
  Eigen::VectorXd alpha_;
  Eigen::VectorXd s_, w_, z_, fc_, r_, Mx_, dv_;
  Terms pterms_;
  double last_phi_ = 0.0, last_vel_ = 0.0;
  long factorizations_ = 0;
  PenaltyFloor floor_;
  long floor_hits_ = 0;
  bool floor_warned_ = false;
  std::function<void(const std::string&)> warn_;
  void recordPenaltyFloor(const Terms& terms, const Eigen::VectorXd& lambda);
  double A_factored_norm_ = 1.0, M_factored_norm_ = 1.0;

  // Schur complement A M^-1 A^T (DirectKKT, Baumgarte).
  struct Schur {
    bool analyzed = false;
    Eigen::SparseMatrix<double> S;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    std::vector<double> Minv;  // per block, bs x bs
    std::vector<double> W;     // per slot, bs x rows (column-major)
    struct Pair {
      int c, d;          // row blocks, c >= d
      int p, q;          // slots (same column block) of c and d
      int start_offset;  // index into col_start of the first of rows_d columns
    };
    std::vector<Pair> pairs;
    std::vector<int> col_start;  // per (pair, column of d): value index of first row of c
    std::vector<double> block;   // workspace rows_c x rows_d
    Eigen::VectorXd y, rhs, lam;
  } schur_;

  Eigen::VectorXd d_, mu_, vstar_, mu_pos_, mu_vel_, A_factored_, M_factored_, q_start_;
  void setPenaltyFactors(const Terms& terms);
  void stabilizedTerm(const Terms& terms, const Eigen::VectorXd& v, bool stabilize);
  SolveReport solveLead(const Terms& terms, Eigen::VectorXd& vdot, Eigen::VectorXd& lambda,
                        bool lead_is_current, double absolute_tolerance);
  void solveSchur(const Terms& terms, Eigen::VectorXd& vdot, Eigen::VectorXd& lambda);
  void analyzeSchur(const BlockLayout& layout);
  bool anyActive(const Terms& terms) const;
};

}  // namespace rover::mbd
