#include "rover/rovers/description/StaticWheelLoads.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "rover/core/Error.hpp"

namespace rover::description {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// One virtual-work row: the moment about axis u through p of the forces on
// the bodies with in[b] true; wheel coefficients of N_k in `row` (normal
// force N_k y and tangential c_k N_k x), the known moments (gravity, the
// given tangential shares f_k x, internal torques, actuators) returned.
double leverRow(const RoverDescription& d, const std::vector<bool>& in, const Vec3& p, const Vec3& u,
                const StaticLoadCase& lc, Eigen::Ref<Eigen::RowVectorXd> row) {
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY();
  auto momentOf = [&](const Vec3& point, const Vec3& force) { return u.dot((point - p).cross(force)); };
  double known = 0.0;
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    const auto ki = static_cast<Eigen::Index>(k);
    row(ki) = 0.0;
    if (!in[static_cast<std::size_t>(d.wheels[k].body)]) continue;
    const Vec3 c = d.contactPoint(static_cast<int>(k));
    row(ki) = momentOf(c, y);
    if (!lc.friction.empty()) row(ki) += lc.friction[k] * momentOf(c, x);
    if (!lc.tangential_N.empty()) known += lc.tangential_N[k] * momentOf(c, x);
  }
  for (std::size_t b = 0; b < d.bodies.size(); ++b)
    if (in[b]) known += momentOf(d.bodies[b].com_W, d.bodies[b].mass * lc.gravity_W);
  for (const Payload& pl : d.payloads)
    if (in[static_cast<std::size_t>(pl.at.body)]) known += momentOf(pl.at.point_W, pl.mass * lc.gravity_W);
  for (const InternalTorque& it : d.internal_torques) {
    const double T = it.torque * it.shape.value(lc.t);
    const bool in1 = in[static_cast<std::size_t>(it.body_1)], in2 = in[static_cast<std::size_t>(it.body_2)];
    if (in2 && !in1) known += T * u.dot(it.axis_W);
    if (in1 && !in2) known -= T * u.dot(it.axis_W);
  }
  for (const Actuator& a : d.actuators) {
    const Vec3 e = (a.p2.point_W - a.p1.point_W).normalized();
    const double F = a.force * a.shape.value(lc.t);
    const bool in1 = in[static_cast<std::size_t>(a.p1.body)], in2 = in[static_cast<std::size_t>(a.p2.body)];
    if (in2 && !in1) known += momentOf(a.p2.point_W, F * e);
    if (in1 && !in2) known += momentOf(a.p1.point_W, -F * e);
  }
  return known;
}

}  // namespace

WheelLoads staticWheelLoads(const RoverDescription& d, double g, double t) {
  StaticLoadCase lc;
  lc.gravity_W = Vec3(0.0, -g, 0.0);
  lc.t = t;
  return staticWheelLoads(d, lc);
}

WheelLoads staticWheelLoads(const RoverDescription& d, const StaticLoadCase& lc) {
  const auto n = static_cast<Eigen::Index>(d.wheels.size());
  if (n == 0) throw ComputationError("static wheel loads of '" + d.name + "': the rover has no wheels");
  for (const auto* v : {&lc.friction, &lc.tangential_N})
    if (!v->empty() && v->size() != d.wheels.size())
      throw InputError("static wheel loads of '" + d.name + "': " + std::to_string(v->size()) +
                       " tangential coefficients for " + std::to_string(d.wheels.size()) + " wheels");
  // Which joints are rigid in statics: locked, lock-motored, or a wheel's spin
  // joint (a vertical contact force passes through its axis).
  std::vector<bool> rigid(d.joints.size(), false);
  for (const Lock& l : d.locks) rigid[static_cast<std::size_t>(l.joint)] = true;
  for (const Motor& m : d.motors)
    if (m.kind == Motor::Kind::Lock) rigid[static_cast<std::size_t>(m.joint)] = true;
  for (const Wheel& w : d.wheels) rigid[static_cast<std::size_t>(w.joint)] = true;
  std::vector<int> in_differential(d.joints.size(), -1);
  for (std::size_t k = 0; k < d.differentials.size(); ++k) {
    in_differential[static_cast<std::size_t>(d.differentials[k].left_joint)] = static_cast<int>(k);
    in_differential[static_cast<std::size_t>(d.differentials[k].right_joint)] = static_cast<int>(k);
  }
  const auto sub = d.subtrees();
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const Joint& jt = d.joints[j];
    if (rigid[j] || jt.type == JointType::Fixed || jt.type == JointType::Free) continue;
    if (jt.type != JointType::Revolute)
      throw ComputationError("static wheel loads of '" + d.name + "': passive " + toString(jt.type) + " joint '" +
                             jt.name + "' is not handled (passive revolute joints only)");
    for (const Motor& m : d.motors)
      if (m.joint == static_cast<int>(j))
        throw ComputationError("static wheel loads of '" + d.name + "': velocity motor '" + m.name +
                               "' on a suspension joint is not handled");
    if (in_differential[j] >= 0) continue;
    Eigen::RowVectorXd row(n);
    const double known = leverRow(d, sub[static_cast<std::size_t>(jt.child)], jt.point_W, jt.axis_W, lc, row);
    rows.push_back(row);
    rhs.push_back(-known);
  }
  for (const Differential& df : d.differentials) {
    // beta_l + beta_r = 0: virtual rotation +delta of the left side, -delta of
    // the right; both about the differential's axis through their own pivots.
    const Joint& jl = d.joints[static_cast<std::size_t>(df.left_joint)];
    const Joint& jr = d.joints[static_cast<std::size_t>(df.right_joint)];
    Eigen::RowVectorXd rl(n), rr(n);
    const double kl = leverRow(d, sub[static_cast<std::size_t>(df.left)], jl.point_W, df.axis_W, lc, rl);
    const double kr = leverRow(d, sub[static_cast<std::size_t>(df.right)], jr.point_W, df.axis_W, lc, rr);
    rows.push_back(rl - rr);
    rhs.push_back(-(kl - kr));
  }
  // The whole rover: the force along y, the moments about x and z through
  // the origin (internal torques and actuators cancel).
  WheelLoads out;
  const double m = d.totalMass();
  out.weight_N = m * lc.gravity_W.norm();
  rows.push_back(Eigen::RowVectorXd::Ones(n));
  rhs.push_back(-m * lc.gravity_W.y());
  const std::vector<bool> all(d.bodies.size(), true);
  for (const int axis : {0, 2}) {
    Eigen::RowVectorXd row(n);
    rhs.push_back(-leverRow(d, all, Vec3::Zero(), Vec3::Unit(axis), lc, row));
    rows.push_back(row);
  }

  const auto neq = static_cast<Eigen::Index>(rows.size());
  if (neq != n)
    throw ComputationError("static wheel loads of '" + d.name + "': not statically determinate (" +
                           std::to_string(n) + " wheel loads, " + std::to_string(neq) +
                           " equilibrium equations of the suspension and the whole rover)");
  MatrixXd A(n, n);
  VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A.row(i) = rows[static_cast<std::size_t>(i)];
    b(i) = rhs[static_cast<std::size_t>(i)];
  }
  const Eigen::FullPivLU<MatrixXd> lu(A);
  if (lu.rank() < n)
    throw ComputationError("static wheel loads of '" + d.name + "': the equilibrium equations are singular (rank " +
                           std::to_string(lu.rank()) + " of " + std::to_string(n) + ")");
  const VectorXd N = lu.solve(b);
  out.residual_N = (A * N - b).cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < n; ++k) {
    out.wheels.push_back(d.wheels[static_cast<std::size_t>(k)].name);
    out.normal_N.push_back(N(k));
  }
  return out;
}

double sampleNfd(const WheelLoads& loads) {
  const auto p = static_cast<double>(loads.normal_N.size());
  if (p < 2) return 0.0;
  double mean = 0.0;
  for (double f : loads.normal_N) mean += f / p;
  double ss = 0.0;
  for (double f : loads.normal_N) ss += (f - mean) * (f - mean);
  return std::sqrt(ss / (p - 1.0));
}

}  // namespace rover::description
