#include "rover/studies/chapter4/RcpModels.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "rover/core/Error.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"
#include "rover/terramechanics/NormalForceDispersion.hpp"

namespace rover::study::chapter4 {

using namespace rover::description;
namespace qs = rover::quasistatic;

double energyPerMetre(const qs::QuasiStaticResult& r) {
  if (!(r.body_speed_m_s > 0.0))
    throw ComputationError("energy per metre: the body speed " + std::to_string(r.body_speed_m_s) +
                           " m/s is not positive (no travel)");
  double P = 0.0;
  for (const qs::QuasiStaticWheel& w : r.wheels) P += w.motor_torque_Nm * w.omega_rad_s;
  return P / r.body_speed_m_s;
}

std::vector<int> axleOf(const RoverDescription& d) {
  std::vector<double> xs;
  for (const Wheel& w : d.wheels) xs.push_back(d.bodies[static_cast<std::size_t>(w.body)].com_W.x());
  std::vector<double> axles = xs;
  std::sort(axles.begin(), axles.end(), std::greater<>());
  // Distinct positions 1 mm apart at least: one axle each.
  std::vector<double> unique;
  for (double x : axles)
    if (unique.empty() || unique.back() - x > 1e-3) unique.push_back(x);
  std::vector<int> out;
  for (double x : xs) {
    int a = 0;
    for (std::size_t k = 0; k < unique.size(); ++k)
      if (std::abs(unique[k] - x) <= 1e-3) a = static_cast<int>(k);
    out.push_back(a);
  }
  return out;
}

std::vector<double> torqueShares(const RoverDescription& d, double alpha) {
  if (!(alpha > 0.0) || !std::isfinite(alpha))
    throw InputError("torque_ratio: " + std::to_string(alpha) + " is not a positive number");
  const std::vector<int> axle = axleOf(d);
  std::vector<double> s;
  double sum = 0.0;
  for (int a : axle) {
    s.push_back(std::pow(alpha, a));
    sum += s.back();
  }
  for (double& v : s) v /= sum;
  return s;
}

TorqueSplitState solveTorqueSplit(const RoverDescription& d, const qs::QuasiStaticScenario& base, double alpha,
                                  double V) {
  if (!(V > 0.0)) throw InputError("torque split: the body speed must be > 0 m/s");
  const std::vector<double> share = torqueShares(d, alpha);
  const std::size_t n = d.wheels.size();
  // Solved through rate control: the wheel rates omega_k are the unknowns of
  // an outer Newton-Broyden iteration, each evaluation one solveQuasiStatic
  // with the rates and the body speed prescribed (the velocity-controlled
  // steady state converges from its default start over the whole design
  // box, where the torque-controlled one's Newton often stalls). Equations:
  // T_k(omega) - s_k sum_j T_j(omega) = 0 for all wheels but the last, and a
  // zero drawbar pull; T_k is the motor torque that holds rate omega_k.
  qs::QuasiStaticScenario s = base;
  s.drive = qs::QuasiStaticScenario::Drive::Rates;
  s.body_velocity = V;
  const double W = d.totalMass() * s.gravity;
  double r_mean = 0.0;
  for (const Wheel& w : d.wheels) r_mean += w.radius / static_cast<double>(n);
  TorqueSplitState out;
  using Eigen::VectorXd;
  auto residual = [&](const VectorXd& omega, VectorXd& R, qs::QuasiStaticResult& r) {
    s.wheel_rates.assign(omega.data(), omega.data() + omega.size());
    ++out.solves;
    try {
      r = qs::solveQuasiStatic(d, s);
    } catch (const ComputationError&) {
      return false;
    }
    double sum = 0.0;
    for (const qs::QuasiStaticWheel& w : r.wheels) sum += w.motor_torque_Nm;
    R.resize(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k + 1 < n; ++k)
      R(static_cast<Eigen::Index>(k)) = (r.wheels[k].motor_torque_Nm - share[k] * sum) / (W * r_mean);
    R(static_cast<Eigen::Index>(n - 1)) = r.drawbar_pull_N / W;
    return true;
  };
  // Start: every wheel at 20 % slip, in the sense that drives along +x.
  VectorXd omega(static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const Wheel& w = d.wheels[k];
    const Joint& j = d.joints[static_cast<std::size_t>(w.joint)];
    const double sgn = (w.axis_W.cross(Vec3::UnitY()).x() >= 0 ? 1.0 : -1.0) * j.axis_W.dot(w.axis_W);
    omega(static_cast<Eigen::Index>(k)) = sgn * V / (0.8 * w.radius);
  }
  VectorXd R;
  qs::QuasiStaticResult r;
  if (!residual(omega, R, r))
    throw ComputationError("torque split alpha = " + std::to_string(alpha) + " on " + std::to_string(s.slope_deg) +
                           " deg: no steady state at the start rates (20 % slip)");
  auto jacobian = [&](const VectorXd& x0, const VectorXd& R0, Eigen::MatrixXd& J) {
    J.resize(R0.size(), x0.size());
    for (Eigen::Index k = 0; k < x0.size(); ++k) {
      VectorXd x = x0, Rk;
      const double h = 1e-6 * std::max(1.0, std::abs(x0(k)));
      x(k) += h;
      qs::QuasiStaticResult rk;
      if (!residual(x, Rk, rk)) {
        x(k) = x0(k) - h;
        if (!residual(x, Rk, rk)) return false;
        J.col(k) = (R0 - Rk) / h;
      } else {
        J.col(k) = (Rk - R0) / h;
      }
    }
    return true;
  };
  Eigen::MatrixXd J;
  if (!jacobian(omega, R, J)) throw ComputationError("torque split: no steady state next to the start rates");
  const double tol = 1e-9;
  for (int it = 0; it < 40 && R.cwiseAbs().maxCoeff() > tol; ++it) {
    const VectorXd dx = -J.fullPivLu().solve(R);
    double step = 1.0;
    VectorXd x1, R1;
    qs::QuasiStaticResult r1;
    bool accepted = false;
    for (int ls = 0; ls < 10; ++ls, step *= 0.5) {
      x1 = omega + step * dx;
      if (residual(x1, R1, r1) && R1.norm() < (1.0 - 1e-4 * step) * R.norm()) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // A poor secant model: rebuild the Jacobian once, else give up.
      if (!jacobian(omega, R, J)) break;
      const VectorXd dx2 = -J.fullPivLu().solve(R);
      step = 1.0;
      for (int ls = 0; ls < 10 && !accepted; ++ls, step *= 0.5) {
        x1 = omega + step * dx2;
        accepted = residual(x1, R1, r1) && R1.norm() < (1.0 - 1e-4 * step) * R.norm();
      }
      if (!accepted) break;
    }
    // Broyden's rank-one update of the Jacobian.
    const VectorXd sx = x1 - omega, y = R1 - R;
    if (sx.squaredNorm() > 0.0) J += (y - J * sx) * sx.transpose() / sx.squaredNorm();
    omega = x1;
    R = R1;
    r = r1;
  }
  if (!(R.cwiseAbs().maxCoeff() <= tol))
    throw ComputationError("torque split alpha = " + std::to_string(alpha) + " on " + std::to_string(s.slope_deg) +
                           " deg: no steady climb with this split (scaled residual " +
                           std::to_string(R.cwiseAbs().maxCoeff()) + ", drawbar pull " +
                           std::to_string(r.drawbar_pull_N) + " N)");
  out.state = r;
  out.total_torque_Nm = 0.0;
  for (const qs::QuasiStaticWheel& w : r.wheels) out.total_torque_Nm += w.motor_torque_Nm;
  for (double sk : share) out.wheel_torques_Nm.push_back(sk * out.total_torque_Nm);
  return out;
}

TorqueSplitSlope maxClimbableSlopeTorqueSplit(const RoverDescription& d, const qs::QuasiStaticScenario& base,
                                              double alpha, double V, double tol, double slip_limit, double hi) {
  if (!(tol > 0.0) || !(hi > 0.0)) throw InputError("torque split slope: tolerance and bracket must be > 0");
  TorqueSplitSlope out;
  auto climbs = [&](double slope, TorqueSplitState& st) {
    qs::QuasiStaticScenario s = base;
    s.slope_deg = slope;
    try {
      st = solveTorqueSplit(d, s, alpha, V);
      out.solves += st.solves;
      return st.state.rover_slip < slip_limit;
    } catch (const ComputationError&) {
      out.solves += 1;
      return false;
    }
  };
  TorqueSplitState st;
  if (!climbs(0.0, st))
    throw ComputationError("torque split alpha = " + std::to_string(alpha) + ": no steady travel on flat ground");
  out.state = st;
  double lo = 0.0;
  if (climbs(hi, st)) {
    out.slope_deg = hi;
    out.state = st;
    return out;
  }
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    if (climbs(mid, st)) {
      lo = mid;
      out.state = st;
    } else {
      hi = mid;
    }
  }
  out.slope_deg = lo;
  return out;
}

RoverDescription torqueDrivenDescription(const RoverDescription& desc, const std::vector<double>& torques) {
  if (torques.size() != desc.wheels.size())
    throw InputError("torque-driven description: " + std::to_string(torques.size()) + " torques for " +
                     std::to_string(desc.wheels.size()) + " wheels");
  RoverDescription d = desc;
  std::vector<Motor> kept;
  for (const Motor& m : d.motors) {
    bool on_wheel = false;
    for (const Wheel& w : d.wheels) on_wheel = on_wheel || m.joint == w.joint;
    if (!on_wheel) kept.push_back(m);
  }
  d.motors = kept;
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    const Wheel& w = d.wheels[k];
    const Joint& j = d.joints[static_cast<std::size_t>(w.joint)];
    InternalTorque it;
    it.name = "drive_" + w.name;
    it.body_1 = j.parent;
    it.body_2 = w.body;
    it.axis_W = j.axis_W;
    it.torque = torques[k];
    d.internal_torques.push_back(it);
  }
  return d;
}

ObservativeLoads observativeLoads(const RoverDescription& d, double slope_deg, double g, const std::vector<double>& shares,
                                  double t) {
  if (d.wheels.empty()) throw ComputationError("observative loads of '" + d.name + "': the rover has no wheels");
  if (!shares.empty() && shares.size() != d.wheels.size())
    throw InputError("observative loads: " + std::to_string(shares.size()) + " shares for " +
                     std::to_string(d.wheels.size()) + " wheels");
  // The observative contact force of wheel k is N_k y + F_k x with
  // F_k = c_k N_k + f_k: an equal friction coefficient c (no shares) or the
  // given shares f of the downhill weight.
  const double a = slope_deg * std::numbers::pi / 180.0;
  const double W = d.totalMass() * g;
  StaticLoadCase lc;
  lc.gravity_W = Vec3(-g * std::sin(a), -g * std::cos(a), 0.0);
  lc.t = t;
  lc.friction.assign(d.wheels.size(), shares.empty() ? std::tan(a) : 0.0);
  lc.tangential_N.assign(d.wheels.size(), 0.0);
  for (std::size_t k = 0; k < shares.size(); ++k) lc.tangential_N[k] = shares[k] * W * std::sin(a);
  const WheelLoads loads = staticWheelLoads(d, lc);
  ObservativeLoads out;
  out.weight_N = W;
  out.residual = loads.residual_N;
  out.min_normal_N = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    const double N = loads.normal_N[k];
    out.normal_N.push_back(N);
    out.tangential_N.push_back(lc.friction[k] * N + lc.tangential_N[k]);
    out.friction.push_back(N > 0.0 ? out.tangential_N.back() / N : std::numeric_limits<double>::infinity());
    out.min_normal_N = std::min(out.min_normal_N, N);
    out.max_friction = std::max(out.max_friction, out.friction.back());
  }
  out.nfd_sample_N = terra::normalForceDispersion(out.normal_N, terra::DispersionForm::Sample);
  return out;
}

double dynamicEnergyPerMetre(const RoverDescription& d, const SteadyState& s) {
  double P = 0.0, rim = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < d.wheels.size() && k < s.wheels.size(); ++k) {
    double omega = std::numeric_limits<double>::quiet_NaN();
    for (const Motor& m : d.motors)
      if (m.joint == d.wheels[k].joint && m.kind == Motor::Kind::Lock) omega = m.omega * m.shape.value(1e30);
    if (!std::isfinite(omega))
      throw InputError("dynamic energy per metre: wheel '" + d.wheels[k].name + "' has no lock motor (prescribed rate)");
    P += s.wheels[k].motor_torque * omega;
    rim += omega * d.wheels[k].radius;
    ++n;
  }
  const double V = (1.0 - s.rover_slip) * rim / n;
  if (!(V > 0.0)) throw ComputationError("dynamic energy per metre: the rover does not advance");
  return P / V;
}

}  // namespace rover::study::chapter4
