#pragma once
// Shared helpers of the rovers tests: random planar rovers and an independent
// description of the geometry of Fig. 3.2 (positions of the three masses from
// q), used to derive the dynamics terms without the model's formulas.
#include <array>
#include <cmath>
#include <random>

#include <Eigen/Core>

#include "rover/rovers/PlanarRover.hpp"

namespace rover::rovers::support {

inline double uniform(std::mt19937& g, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(g);
}

/// A random but physical planar rover (h may be negative: G below the axles).
inline PlanarRoverParameters randomRover(std::mt19937& g) {
  PlanarRoverParameters p;
  p.name = "random";
  p.body_mass = uniform(g, 5.0, 500.0);
  p.body_inertia = uniform(g, 0.1, 200.0);
  p.wheel_mass = uniform(g, 0.5, 40.0);
  p.wheel_inertia = uniform(g, 0.005, 2.0);
  p.wheel_radius = uniform(g, 0.05, 0.5);
  p.wheel_width = uniform(g, 0.05, 0.4);
  p.b1 = uniform(g, 0.1, 1.5);
  p.b2 = uniform(g, 0.1, 1.5);
  p.h = uniform(g, -0.2, 0.6);
  p.gravity = uniform(g, 1.6, 9.81);
  return p;
}

inline Eigen::VectorXd randomVector(std::mt19937& g, double scale) {
  Eigen::VectorXd v(5);
  for (int i = 0; i < 5; ++i) v[i] = uniform(g, -scale, scale);
  return v;
}

/// Centre of wheel i (0 front, 1 rear) from q, written from Fig. 3.2:
/// p_i = G + R(psi) (+b_1 or -b_2, -h).
inline Eigen::Vector2d wheelCentre(const PlanarRoverParameters& p, const Eigen::VectorXd& q, int i) {
  const double bx = i == 0 ? p.b1 : -p.b2, by = -p.h;
  const double c = std::cos(q[2]), s = std::sin(q[2]);
  return {q[0] + c * bx - s * by, q[1] + s * bx + c * by};
}

/// Kinetic energy from the positions (velocities by central differences of
/// the positions along v, O(eps^2) accurate) and the absolute rotations.
inline double kineticEnergy(const PlanarRoverParameters& p, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const double eps = 1e-6;
  const Eigen::VectorXd qp = q + eps * v, qm = q - eps * v;
  double T = 0.5 * p.body_mass * (v[0] * v[0] + v[1] * v[1]) + 0.5 * p.body_inertia * v[2] * v[2];
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d vi = (wheelCentre(p, qp, i) - wheelCentre(p, qm, i)) / (2.0 * eps);
    const double omega = v[2] + v[3 + i];  // absolute rotation psi + phi_i
    T += 0.5 * p.wheel_mass * vi.squaredNorm() + 0.5 * p.wheel_inertia * omega * omega;
  }
  return T;
}

/// Potential energy from the heights of the three masses (gravity along -y).
inline double potentialEnergy(const PlanarRoverParameters& p, const Eigen::VectorXd& q) {
  return p.gravity * (p.body_mass * q[1] + p.wheel_mass * (wheelCentre(p, q, 0).y() + wheelCentre(p, q, 1).y()));
}

}  // namespace rover::rovers::support
