#pragma once
/// \file Rotation.hpp
/// Euler-parameter kinematics of one rigid body (Section B.3.1).
///
/// Euler parameters p = [e1 e2 e3 e0] (Eq. B.2) are stored in that order, which
/// is also the coefficient order of Eigen::Quaterniond (x, y, z, w), so a slice
/// of the coordinate vector can be mapped onto an Eigen quaternion directly.
/// Angular velocities omega_W are expressed in the world (global) frame W, as in
/// Eq. (B.1). All functions are allocation-free and O(1).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rover::mbd {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

/// Skew-symmetric matrix of Eq. (B.4): skew(a) * b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// E = [e0 I + skew(e), -e] of Eq. (B.3) (3x4) for p = [e1 e2 e3 e0].
inline Eigen::Matrix<double, 3, 4> eulerE(const Vec4& p) {
  const Vec3 e = p.head<3>();
  Eigen::Matrix<double, 3, 4> E;
  E.leftCols<3>() = p(3) * Mat3::Identity() + skew(e);
  E.col(3) = -e;
  return E;
}

/// Rotation matrix R_WB of Eq. (B.6): R = (e0^2 - e.e) I + 2 e e^T + 2 e0 skew(e).
/// (The thesis prints the last term as "2 e0 E"; E is 3x4, the 3x3 term meant
/// is 2 e0 skew(e), which is what makes R the standard Euler-parameter rotation.)
inline Mat3 rotationFromEuler(const Vec4& p) {
  const Vec3 e = p.head<3>();
  const double e0 = p(3);
  return (e0 * e0 - e.dot(e)) * Mat3::Identity() + 2.0 * e * e.transpose() + 2.0 * e0 * skew(e);
}

/// N_i of Eq. (B.5) (7x6): qdot_i = N_i v_i with v_i = [v_WG; omega_W].
/// The rotational block is (1/2) E^T, i.e. pdot = (1/2) omega_W (x) p.
inline Eigen::Matrix<double, 7, 6> bodyN(const Vec4& p) {
  Eigen::Matrix<double, 7, 6> N = Eigen::Matrix<double, 7, 6>::Zero();
  N.topLeftCorner<3, 3>().setIdentity();
  N.bottomRightCorner<4, 3>() = 0.5 * eulerE(p).transpose();
  return N;
}

/// Unit quaternion exp(theta/2) for a rotation vector theta [rad], with a
/// Taylor series near zero so that tiny increments keep full precision.
inline Quat quatExp(const Vec3& theta) {
  const double a2 = theta.squaredNorm();
  const double a = std::sqrt(a2);
  double s;  // sin(a/2)/a
  double c;  // cos(a/2)
  if (a < 1e-4) {
    s = 0.5 - a2 / 48.0;
    c = 1.0 - a2 / 8.0;
  } else {
    s = std::sin(0.5 * a) / a;
    c = std::cos(0.5 * a);
  }
  return Quat(c, s * theta.x(), s * theta.y(), s * theta.z());
}

/// Applies the world-frame rotation vector theta_W to p: returns
/// exp(theta_W/2) (x) p, normalized. To first order this is p + (1/2) E^T theta
/// (Eq. B.5); unlike the additive update it stays on the unit sphere.
inline Vec4 rotateEuler(const Vec4& p, const Vec3& theta_W) {
  Quat q(p(3), p(0), p(1), p(2));
  Quat r = quatExp(theta_W) * q;
  r.normalize();
  return Vec4(r.x(), r.y(), r.z(), r.w());
}

/// Euler parameters [e1 e2 e3 e0] of a rotation matrix, with e0 >= 0.
inline Vec4 eulerFromRotation(const Mat3& R) {
  Quat q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return Vec4(q.x(), q.y(), q.z(), q.w());
}

/// Rotation vector (log map) of R, |theta| <= pi [rad].
inline Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// A unit vector perpendicular to the unit vector u (deterministic choice).
inline Vec3 anyPerpendicular(const Vec3& u) {
  const Vec3 trial = std::abs(u.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (trial - trial.dot(u) * u).normalized();
}

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace rover::mbd
