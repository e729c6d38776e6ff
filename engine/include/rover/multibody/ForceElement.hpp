#pragma once
/// \file ForceElement.hpp
/// The extension point for applied forces (Section B.4.3): anything that adds
/// wrenches to f_a from the state, evaluated at every evaluation of the
/// system, i.e. at every solver iteration of every step (the thesis's
/// updateForces). The wheel-soil (terramechanics) element is built on it.
///
/// An element reads the full state (time, every body's pose R_WB, p_WG and
/// twist v_WG, omega_W, the raw q and v) and adds wrenches through a
/// WrenchSink. It may keep internals of its last evaluation (slip, sinkage,
/// reactions, ...) and expose them as named scalar channels, which a Recorder
/// samples (Recorder::addForceChannels).

#include <span>
#include <string>

#include <Eigen/Core>

#include "rover/multibody/Body.hpp"

namespace rover::mbd {

/// What a force element reads.
struct ForceInput {
  double t = 0.0;
  std::span<const Body> bodies;               ///< inertial data
  std::span<const BodyKinematics> kinematics; ///< pose and twist of every body
  const Eigen::VectorXd* q = nullptr;         ///< coordinates (7 per body)
  const Eigen::VectorXd* v = nullptr;         ///< velocities (6 per body)
  const BodyKinematics& body(int i) const { return kinematics[static_cast<std::size_t>(i)]; }
};

/// Accumulates wrenches into f_a (6 per body: force at G, torque about G, both
/// in W). Calls naming kGround are ignored (the reaction on the world).
class WrenchSink {
 public:
  WrenchSink(Eigen::VectorXd& f, std::span<const BodyKinematics> kinematics)
      : f_(f), kin_(kinematics) {}
  /// Force F_W [N] through the centre of mass.
  void addForceAtCoM(int body, const Vec3& F_W) {
    if (body < 0) return;
    f_.segment<3>(6 * body) += F_W;
  }
  /// Force F_W [N] applied at the world point P_W [m].
  void addForceAtPoint(int body, const Vec3& F_W, const Vec3& P_W) {
    if (body < 0) return;
    f_.segment<3>(6 * body) += F_W;
    f_.segment<3>(6 * body + 3) += (P_W - kin_[static_cast<std::size_t>(body)].p_WG).cross(F_W);
  }
  /// Force F_W [N] at the material point with body-frame offset s_B from G [m].
  void addForceAtBodyPoint(int body, const Vec3& F_W, const Vec3& s_B) {
    if (body < 0) return;
    f_.segment<3>(6 * body) += F_W;
    f_.segment<3>(6 * body + 3) += (kin_[static_cast<std::size_t>(body)].R_WB * s_B).cross(F_W);
  }
  /// Torque n_W [N m].
  void addTorque(int body, const Vec3& n_W) {
    if (body < 0) return;
    f_.segment<3>(6 * body + 3) += n_W;
  }
  /// Wrench [F_W; n_G_W] (force at G, torque about G).
  void addWrench(int body, const Vec6& w) {
    if (body < 0) return;
    f_.segment<6>(6 * body) += w;
  }

 private:
  Eigen::VectorXd& f_;
  std::span<const BodyKinematics> kin_;
};

class ForceElement {
 public:
  explicit ForceElement(std::string name) : name_(std::move(name)) {}
  virtual ~ForceElement() = default;
  ForceElement(const ForceElement&) = default;
  ForceElement& operator=(const ForceElement&) = default;

  const std::string& name() const { return name_; }

  /// Adds this element's wrenches for the state in `in`. Must not allocate.
  virtual void apply(const ForceInput& in, WrenchSink& out) = 0;
  /// Potential energy of the conservative part of the element [J] (0 if none).
  virtual double potentialEnergy(const ForceInput& in) const {
    (void)in;
    return 0.0;
  }
  /// Named scalar channels describing the element's last evaluation.
  virtual int numChannels() const { return 0; }
  virtual std::string channelName(int k) const {
    (void)k;
    return {};
  }
  virtual double channelValue(int k) const {
    (void)k;
    return 0.0;
  }

 private:
  std::string name_;
};

}  // namespace rover::mbd
