#include "rover/multibody/Kinematics.hpp"

#include <limits>
#include <sstream>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseQR>

#include "KinematicsDetail.hpp"
#include "rover/core/Error.hpp"

namespace rover::mbd {

using namespace kinematics_detail;

KinematicReport solvePositionProblem(DynamicSystem& system, State& s, const KinematicOptions& opt) {
  const BlockLayout& L = system.layout();
  const Partition P = partition(L.nv(), opt.independent);
  Terms T;
  T.resize(L);
  KinematicReport rep;
  rep.unknowns = P.n_dep;
  double previous = std::numeric_limits<double>::infinity();
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(L.nv());
  for (int it = 0;; ++it) {
    system.evaluate(s.t, s.q, s.v, eval::kPositions | eval::kJacobian, T);
    const std::vector<int> rows = selectRows(L, T, true);
    const Eigen::VectorXd phi = selected(T.phi, rows);
    rep.equations = static_cast<int>(rows.size());
    rep.residual = phi.size() ? phi.lpNorm<Eigen::Infinity>() : 0.0;
    rep.iterations = it;
    if (rep.residual <= opt.tolerance) break;
    // Below acceptance, stop once Newton no longer gains (round-off floor).
    if (rep.residual <= opt.acceptance && rep.residual > 0.5 * previous) break;
    if (it >= opt.max_iterations) break;
    previous = rep.residual;
    Sparse AD, AI;
    split(L, T, rows, P, AD, AI);
    const Eigen::VectorXd dxd = leastSquares(AD, -phi, opt.rank_threshold, rep.rank);  // Eq. (B.36)
    dx.setZero();
    scatterDependent(dxd, P, dx);
    system.integrate(s.q, dx, s.q);
  }
  if (!(rep.residual <= opt.acceptance)) {
    std::ostringstream os;
    os << "position problem did not converge: ||phi||_inf = " << rep.residual << " after "
       << rep.iterations << " iterations (" << rep.equations << " holonomic equations, "
       << rep.unknowns << " dependent coordinates, rank " << rep.rank
       << "); check the independent coordinates and the initial guess";
    throw ComputationError(os.str());
  }
  return rep;
}

KinematicReport solveVelocityProblem(DynamicSystem& system, State& s, const KinematicOptions& opt) {
  const BlockLayout& L = system.layout();
  const Partition P = partition(L.nv(), opt.independent);
  Terms T;
  T.resize(L);
  system.evaluate(s.t, s.q, s.v, eval::kJacobian | eval::kVelocity, T);
  const std::vector<int> rows = selectRows(L, T, false);
  Sparse AD, AI;
  split(L, T, rows, P, AD, AI);
  // Eq. (B.41): A_D v_D = -A_I v_I - b.
  const Eigen::VectorXd rhs = -(AI * gather(s.v, P, false)) - selected(T.b, rows);
  KinematicReport rep;
  rep.equations = static_cast<int>(rows.size());
  rep.unknowns = P.n_dep;
  const Eigen::VectorXd vd = leastSquares(AD, rhs, opt.rank_threshold, rep.rank);
  scatterDependent(vd, P, s.v);
  Eigen::VectorXd w(L.m);
  multiplyA(L, T, s.v, w);
  rep.residual = rows.empty() ? 0.0 : selected(w + T.b, rows).lpNorm<Eigen::Infinity>();
  return rep;
}

KinematicReport solveAccelerationProblem(DynamicSystem& system, const State& s,
                                         Eigen::VectorXd& vdot, const KinematicOptions& opt) {
  const BlockLayout& L = system.layout();
  if (vdot.size() != L.nv()) vdot.setZero(L.nv());
  const Partition P = partition(L.nv(), opt.independent);
  Terms T;
  T.resize(L);
  system.evaluate(s.t, s.q, s.v, eval::kJacobian | eval::kVelocity, T);
  const std::vector<int> rows = selectRows(L, T, false);
  Sparse AD, AI;
  split(L, T, rows, P, AD, AI);
  // Eq. (B.44): A_D vdot_D = -A_I vdot_I - gamma.
  const Eigen::VectorXd rhs = -(AI * gather(vdot, P, false)) - selected(T.gamma, rows);
  KinematicReport rep;
  rep.equations = static_cast<int>(rows.size());
  rep.unknowns = P.n_dep;
  const Eigen::VectorXd ad = leastSquares(AD, rhs, opt.rank_threshold, rep.rank);
  scatterDependent(ad, P, vdot);
  Eigen::VectorXd w(L.m);
  multiplyA(L, T, vdot, w);
  rep.residual = rows.empty() ? 0.0 : selected(w + T.gamma, rows).lpNorm<Eigen::Infinity>();
  return rep;
}

}  // namespace rover::mbd
