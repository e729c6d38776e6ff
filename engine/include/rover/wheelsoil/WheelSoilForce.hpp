#pragma once
/// \file WheelSoilForce.hpp
/// The spatial implementation of planar terramechanics (Section 4.3, Figs. 4.1
/// and 4.2, claim of originality iv) as a force element of the multibody
/// engine: at every solver iteration, for every wheel body,
///   1. find the contact: the terrain below the wheel centre G, the in-plane
///      normal n_p = (n - (n.u)u)/|.| (u the wheel axis in W), the lowest rim
///      point P = G - r n_p, refined once with the terrain below P;
///   2. build the wheel-plane frame: longitudinal t = u x n_p (the direction a
///      positive spin omega = u . omega_W rolls towards), normal n_p, axis u;
///   3. compute the planar state: sinkage z = n . (p_ground - P) along the
///      terrain normal, sinkage rate dz/dt = -n . v_G, v_t = t . v_G, omega;
///      with a lateral model also v_y = u . v_G (the centre's velocity, like
///      v_t: the contact point's would add r t . omega_W, the roll rate of
///      the wheel about t, which is not a side slip of the patch);
///   4. call the wheel-soil model (WongReeceWheel, all motion regimes);
///   5. map the reactions back into f_a: the force (F_t - R_c) t + F_n n_p at
///      the wheel centre, where Eqs. (3.7)-(3.10) resolve them, and the
///      torque -T_r u; with a lateral model (WheelModelOptions::lateral,
///      Ishigami et al. 2007) the lateral force F_y u at the contact point P,
///      where the side shear and the side-wall bulldozing act (as Ishigami
///      et al. apply it), i.e. F_y u at the centre plus the overturning
///      moment (P - G) x F_y u = r F_y t.
/// The longitudinal reactions stay in the wheel plane, as in the planar
/// model; on a cambered wheel the normal reaction follows n_p rather than n.
/// With LateralModel::None (default) v_y stays 0 and nothing is added: every
/// output is bit-identical to the planar element.
///
/// Multipass along the track (Section 4.12): each wheel knows the wheel ahead
/// of it in the same rut (followIn / assignRutsByPosition); a wheel of pass p
/// sees multipassSoil(untouched, p - 1, slip of the wheel ahead), with that
/// slip from the same evaluation (wheels are evaluated leaders first).
///
/// Model and data: the element (wheel specs, terrain, options, rut order and
/// the wheel models on untouched soil) is part of the model and const while
/// simulating. What changes lives in its WheelSoilData (one per simulation,
/// in MultibodyData::forceData): each wheel's last reading, the multipass
/// soil it currently sees and the wheel model on that soil.
///
/// Recording: per wheel the channels <wheel>.slip, .sinkage_m, .sinkage_rate_m_s,
/// .v_t_m_s, .omega_rad_s, .traction_N, .resistance_N, .normal_N, .torque_Nm,
/// .drawbar_pull_N, .pass, .regime (MotionRegime as a number), 12 per wheel,
/// wheel after wheel; then, only with a lateral model, 5 per wheel:
/// <wheel>.v_y_m_s, .lateral_N, .side_shear_N, .bulldozing_N, .slip_angle_rad
/// (so the planar channels keep their indices, and a planar model records
/// exactly what it did before). WheelSoilData::reading(k) gives the full last
/// evaluation (frames included).

#include <memory>
#include <string>
#include <vector>

#include "rover/multibody/ForceElement.hpp"
#include "rover/terrain/Terrain.hpp"
#include "rover/terramechanics/WongReeceWheel.hpp"

namespace rover::wheelsoil {

/// One wheel on soft soil.
struct WheelSpec {
  std::string name;
  mbd::BodyIndex body{0};                      ///< index of the wheel body
  mbd::Vec3 axis_B = mbd::Vec3::UnitZ();       ///< wheel axis in the body frame (unit)
  mbd::Vec3 center_B = mbd::Vec3::Zero();      ///< wheel centre offset from the CoM, body frame [m]
  terra::Wheel wheel;                          ///< radius, width, grousers
  terra::Soil soil;                            ///< the untouched soil under this wheel
};

/// The last evaluation of one wheel.
struct WheelReading {
  terra::WheelState state;    ///< planar state handed to the model
  terra::WheelForces forces;  ///< its reactions
  mbd::Vec3 center_W = mbd::Vec3::Zero();   ///< wheel centre [m]
  mbd::Vec3 contact_W = mbd::Vec3::Zero();  ///< lowest rim point P [m]
  mbd::Vec3 t_W = mbd::Vec3::UnitX();       ///< longitudinal direction
  mbd::Vec3 n_W = mbd::Vec3::UnitY();       ///< terrain normal
  mbd::Vec3 u_W = mbd::Vec3::UnitZ();       ///< wheel axis
  mbd::Vec3 np_W = mbd::Vec3::UnitY();      ///< in-plane normal n_p (wheel-plane frame: t, n_p, u)
  mbd::Vec3 force_W = mbd::Vec3::Zero();    ///< total force, applied at the centre [N]
  mbd::Vec3 torque_W = mbd::Vec3::Zero();   ///< total torque about the centre (-T_r u + r F_y t) [N m]
  int pass = 1;
};

/// The run-time data of a WheelSoilForce (see file comment).
class WheelSoilData final : public mbd::ForceElementData {
 public:
  int numWheels() const { return static_cast<int>(wheels_.size()); }
  /// Last evaluation of wheel k (std::out_of_range if k is not a wheel).
  const WheelReading& reading(int k) const { return wheels_.at(static_cast<std::size_t>(k)).reading; }
  /// The wheel model on the soil wheel k saw at the last evaluation.
  const terra::WongReeceWheel& model(int k) const { return wheels_.at(static_cast<std::size_t>(k)).model; }

 private:
  friend class WheelSoilForce;
  struct Wheel {
    terra::WongReeceWheel model;  // on the current soil (multipass)
    terra::Soil current;          // the soil this wheel sees, reused storage
    WheelReading reading;
    // d(contact_slip)/d[x | v] of this wheel's body at the last jacobian(),
    // for the multipass block of its follower.
    Eigen::Matrix<double, 1, 12> dslip = Eigen::Matrix<double, 1, 12>::Zero();
  };
  std::vector<Wheel> wheels_;
};

class WheelSoilForce final : public mbd::ForceElement {
 public:
  /// `terrain` is shared (immutable, thread-safe to query).
  WheelSoilForce(std::string name, std::shared_ptr<const terrain::Terrain> terrain,
                 const terra::WheelModelOptions& options = {});

  /// Adds a wheel; returns its index in this element.
  int addWheel(const WheelSpec& spec);
  int numWheels() const { return static_cast<int>(wheels_.size()); }

  /// Wheel `follower` runs in the rut of wheel `leader` (its pass number is the
  /// leader's plus one). Throws InputError on a cycle or a bad index.
  void followIn(int follower, int leader);
  /// Default rut assignment: wheels whose centres lie within lateral_tolerance
  /// [m] of each other across the heading share a rut; in each rut they follow
  /// one another in order along heading_W (the frontmost is pass 1).
  void assignRutsByPosition(std::span<const mbd::BodyKinematics> kinematics, const mbd::Vec3& heading_W,
                            double lateral_tolerance);
  /// Pass number of a wheel (1 = untouched soil).
  int pass(int wheel) const { return slots_[static_cast<std::size_t>(wheel)].pass; }

  const WheelSpec& wheel(int k) const { return wheels_.at(static_cast<std::size_t>(k)); }
  /// The wheel model on the untouched soil.
  const terra::WongReeceWheel& model(int k) const { return slots_.at(static_cast<std::size_t>(k)).model; }

  std::unique_ptr<mbd::ForceElementData> makeData() const override;
  void apply(const mbd::ForceInput& in, mbd::ForceElementData* data, mbd::WrenchSink& out) const override;
  /// Exact df/dx and df/dv (ForceElement.hpp): the wheel model's partials by
  /// dual numbers, the contact geometry by the chain rule with the terrain
  /// taken as its tangent plane at the contact (exact on flat and inclined
  /// planes; on a height field the curvature term dn/dx is left out), and for
  /// a multipass follower the block with respect to its leader's body (its
  /// soil depends on the leader's slip). Updates `data` as apply() does.
  bool jacobian(const mbd::ForceInput& in, mbd::ForceElementData* data,
                mbd::ForceJacobianSink& out) const override;
  std::vector<mbd::BodyIndex> bodies() const override;
  int numChannels() const override {
    return (kPlanarChannels + (lateral_ ? kLateralChannels : 0)) * numWheels();
  }
  std::string channelName(int k) const override;
  double channelValue(const mbd::ForceElementData* data, int k) const override;

 private:
  static constexpr int kPlanarChannels = 12;
  static constexpr int kLateralChannels = 5;
  struct Slot {
    terra::WongReeceWheel model;  // on the untouched soil
    int leader = -1;
    int pass = 1;
  };
  // The contact geometry of one evaluation, for the Jacobian.
  struct Geometry {
    mbd::Vec3 s, u, n, n_p, t, vG, omega;  // centre offset R c_B, frames, centre velocity, omega_W
    double m_norm = 1.0;                   // |n - (n.u) u|
    double r = 0.0;                        // effective radius
  };
  void recomputeOrder();
  // Multipass soil, contact and planar state of wheel k into its reading;
  // false if it has no contact frame (reading zeroed). With geo == nullptr it
  // also evaluates the model and maps the forces; otherwise it fills *geo and
  // leaves that to the caller.
  bool evaluateWheel(int k, const mbd::ForceInput& in, WheelSoilData& data, Geometry* geo) const;
  // The reading's reactions to force_W and torque_W (about the centre).
  void mapForces(WheelReading& rd, double r) const;

  std::shared_ptr<const terrain::Terrain> terrain_;
  terra::WheelModelOptions options_;
  bool lateral_ = false;  // a lateral model is selected
  std::vector<WheelSpec> wheels_;
  std::vector<Slot> slots_;
  std::vector<int> order_;  // leaders before followers
};

}  // namespace rover::wheelsoil
