#pragma once
// Mechanisms shared by the multibody tests. Each builder documents its
// geometry so that the tests can state the analytic answer they check.

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "rover/multibody/Forces.hpp"
#include "rover/multibody/MultibodySystem.hpp"
#include "rover/multibody/Simulator.hpp"

namespace rover::mbd::testing {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kG = 9.81;

// Slender rod of length l along its body x axis with a square section of side
// w: I = m diag(w^2/6, l^2/12 + w^2/12, l^2/12 + w^2/12).
inline Body rod(const std::string& name, double mass, double length, double width) {
  Body b;
  b.name = name;
  b.mass = mass;
  b.inertia_B = Mat3::Zero();
  b.inertia_B(0, 0) = mass * width * width / 6.0;
  b.inertia_B(1, 1) = b.inertia_B(2, 2) = mass * (length * length + width * width) / 12.0;
  return b;
}

// "prefix<k>" (built with += : GCC 12 warns falsely on "literal" + std::string).
inline std::string named(const char* prefix, int k) {
  std::string s = prefix;
  s += std::to_string(k);
  return s;
}

// A two-body force element's exact Jacobian (ForceElement::jacobian) against
// central differences of its apply() at s0, over the 12 velocity coordinates
// of a system of exactly those two bodies: the largest entry of the
// difference quotients (`scale`) and the largest error (`worst`); `ok` is
// false when the element gives no Jacobian.
struct PairJacobianCheck {
  bool ok = false;
  double worst = 0.0, scale = 0.0;
};
inline PairJacobianCheck checkPairJacobian(const MultibodySystem& sys, MultibodyData& data, ForceIndex f,
                                           const State& s0, double eps = 1e-6) {
  const ForceElement& fe = sys.force(f);
  auto forces = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    State s = s0;
    s.q = q;
    s.v = v;
    sys.computeKinematics(s, data);
    Eigen::VectorXd out = Eigen::VectorXd::Zero(12);
    ForceInput in;
    in.t = s0.t;
    in.bodies = sys.bodies();
    in.kinematics = data.kinematics();
    in.q = &s.q;
    in.v = &s.v;
    WrenchSink sink(out, data.kinematics());
    fe.apply(in, data.forceData(f), sink);
    return out;
  };
  sys.computeKinematics(s0, data);
  const std::vector<BodyIndex> bodies = fe.bodies();
  std::vector<Mat6> dx(4, Mat6::Zero()), dv(4, Mat6::Zero());
  ForceJacobianSink sink(bodies, dx, dv);
  ForceInput in;
  in.t = s0.t;
  in.bodies = sys.bodies();
  in.kinematics = data.kinematics();
  in.q = &s0.q;
  in.v = &s0.v;
  PairJacobianCheck c;
  c.ok = fe.jacobian(in, data.forceData(f), sink);
  if (!c.ok) return c;
  for (int col = 0; col < 12; ++col) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(12);
    d[col] = eps;
    Eigen::VectorXd qp(14), qm(14);
    sys.integrate(s0.q, d, qp);
    sys.integrate(s0.q, -d, qm);
    const Eigen::VectorXd fx = (forces(qp, s0.v) - forces(qm, s0.v)) / (2 * eps);
    const Eigen::VectorXd fv = (forces(s0.q, s0.v + d) - forces(s0.q, s0.v - d)) / (2 * eps);
    for (int row = 0; row < 12; ++row) {
      const auto k = static_cast<std::size_t>((row / 6) * 2 + col / 6);
      c.worst = std::max({c.worst, std::abs(dx[k](row % 6, col % 6) - fx[row]), std::abs(dv[k](row % 6, col % 6) - fv[row])});
      c.scale = std::max({c.scale, std::abs(fx[row]), std::abs(fv[row])});
    }
  }
  return c;
}

inline Mat3 rotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

// Planar chain of n rods hanging from the world origin in the x-y plane,
// gravity -y, revolute joints about z at the rod ends. Rod k makes the angle
// theta[k] with the downward vertical (absolute angles).
struct Chain {
  std::vector<double> lengths;
  std::vector<double> masses;
  double width = 0.01;
};

inline void buildChain(MultibodySystem& sys, const Chain& c, const std::vector<double>& theta,
                       const std::vector<double>& theta_dot) {
  Vec3 joint = Vec3::Zero();
  Vec3 joint_vel = Vec3::Zero();
  BodyIndex prev = kGround;
  for (std::size_t k = 0; k < c.lengths.size(); ++k) {
    const double l = c.lengths[k];
    const Vec3 dir(std::sin(theta[k]), -std::cos(theta[k]), 0.0);  // along the rod, downwards
    const Mat3 R = rotZ(theta[k] - kPi / 2.0);                       // body x along dir
    const Vec3 omega(0.0, 0.0, theta_dot[k]);
    const Vec3 com = joint + 0.5 * l * dir;
    const Vec3 vcom = joint_vel + omega.cross(0.5 * l * dir);
    const BodyIndex b = sys.addBody(rod(named("rod", static_cast<int>(k)), c.masses[k], l, c.width), com, R, vcom, omega);
    sys.addRevolute(named("joint", static_cast<int>(k)), prev, b, joint, Vec3::UnitZ());
    joint = joint + l * dir;
    joint_vel = joint_vel + omega.cross(l * dir);
    prev = b;
  }
  sys.addForce(std::make_unique<Gravity>(Vec3(0.0, -kG, 0.0)));
  sys.finalize();
}

// Absolute angle of rod k from the downward vertical.
inline double rodAngle(const State& s, int k) {
  Quat q;
  q.coeffs() = s.q.segment<4>(7 * k + 3);
  const Vec3 x = q.toRotationMatrix().col(0);
  return std::atan2(x.x(), -x.y());
}


}  // namespace rover::mbd::testing
