#pragma once
/// \file RoverModel.hpp
/// The engine builder of a rover description: a finalized MultibodySystem
/// assembled from a RoverDescription (the rover_sim tool and the engine
/// checks of issue 14). The mapping, element by element:
///   body        mbd::Body at its CoM, inertia about the CoM in W axes (body
///               frames are parallel to W at the design pose); payloads are
///               merged into the carrying body: m = m_b + m_p, CoM the mass-
///               weighted mean, inertia J_b + J_p plus both parallel-axis
///               terms m (|d|^2 I - d d^T) about the merged CoM (massless
///               payloads are skipped);
///   joint       free: nothing (6 dof); revolute, prismatic, spherical by
///               their world point and axis (the child as body i with the
///               axis reversed, so that joint angle and rate are those of the
///               child relative to the parent about axis_W and a spinning
///               wheel is body i, see RevoluteJoint); fixed: revolute + zero-
///               rate lock (6 equations); planar: not yet in the engine
///               (InputError naming the joint);
///   lock/motor  RevoluteLock, rate = rate * shape(t): holonomic (angle =
///               rate t) for a constant shape, velocity level otherwise; a
///               lock on a prismatic joint is not yet in the engine
///               (InputError); a `velocity` motor is the force element
///               mbd::VelocityMotor on its joint, Eq. (4.4) as the format
///               reads it: T = min(T_lim, k (omega_ref shape(t) - omega)),
///               no lower bound (THESIS_CH4 A10), omega the child's rate
///               relative to the parent about the file's axis, +T on the
///               child about that axis (0 equations);
///   differential  mbd Differential about its axis;
///   wheel       soft: one WheelSoilForce wheel each (ruts by position along
///               the direction of travel); rigid: WheelGroundContact with
///               the no-tilt row (4 equations, the RCP's 183 of L960);
///   gravity     Gravity; internal torques: ShapedTorquePair (+T s(t) u on
///               body_2, -T s(t) u on body_1, u fixed in body_1); actuators:
///               LinearActuator with the law F s(t), clamped to force_max
///               (stroke ends are not enforced); joint limits
///               (`limits_deg`): mbd::RevoluteStop on the revolute joint,
///               whose angle and signed torque are the child's relative to
///               the parent about the file's axis (0 equations).
/// Terrain. Flat ground is y = 0. A slope of angle a is modelled in the slope
/// frame: the ground stays y = 0 and gravity is tilted,
/// g_W = g (-sin a d - cos a y) with d the direction of travel, so the rover
/// drives uphill (body poses are then in the slope frame). A step is a
/// StepTerrain of height H whose edge is `step_distance` ahead of the
/// foremost wheel along d; a height field is read from its CSV file. Rigid
/// ground supports flat and slope only (InputError otherwise).
/// Direction of travel d = sign(omega) (u x y) of the first wheel motor with a
/// non-zero rate (the direction a positive spin rolls towards, as in
/// WheelSoilForce); +x if none.
/// Cost: building the RCP takes well under a millisecond (the soil wheel
/// models are built once per wheel).

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rover/multibody/Forces.hpp"
#include "rover/multibody/MultibodySystem.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/terrain/Terrain.hpp"
#include "rover/terramechanics/Soil.hpp"
#include "rover/terramechanics/WongReeceWheel.hpp"

namespace rover::description {

struct TerrainSpec {
  enum class Kind { Flat, Slope, Step, HeightField };
  Kind kind = Kind::Flat;
  double slope_deg = 0.0;            ///< Slope [deg], uphill along the direction of travel
  double step_height = 0.0;          ///< Step [m]
  double step_distance = 0.3;        ///< Step: edge ahead of the foremost wheel's centre [m]
  std::filesystem::path height_field;  ///< HeightField: CSV file (Terrain.hpp format)
};
/// Parses flat | slope:DEG | step:H | heightfield:FILE (InputError naming --terrain).
TerrainSpec parseTerrain(const std::string& text);

struct BuildOptions {
  ContactModel ground = ContactModel::Soil;  ///< every wheel on this ground
  terra::Soil soil;                          ///< untouched soil (soft ground)
  double gravity = 9.81;                     ///< [m/s^2]
  TerrainSpec terrain;
  /// Every wheel motor and every lock on a steering joint held at zero rate
  /// (the rover standing still, settling into the soil).
  bool at_rest = false;
  terra::WheelModelOptions wheel_options;
  /// Rigid ground: NoSlip is the 4-equation WheelGroundContact (no
  /// penetration, two no-slip rows, no tilt; the RCP's 183 equations, L960);
  /// Frictionless keeps the no-penetration row only (1 equation). With no
  /// slip the RCP on rigid ground is statically indeterminate (183 equations
  /// on 168 velocities: the tangential forces and tilt torques of the
  /// wheels can squeeze the rover internally and shift load between the
  /// wheels, and the solver picks one of these distributions), so the
  /// engine's check against the statically determinate answer uses the
  /// frictionless contact, whose normal forces are unique.
  /// Prescribed speed of the main body (the child of the free root joint)
  /// along the direction of travel [m/s] (a PrescribedVelocity, velocity
  /// level; its multiplier is the force needed, the rover's drawbar pull
  /// with the sign of a resistance). NaN: none.
  double body_velocity = std::numeric_limits<double>::quiet_NaN();
  enum class RigidContact { NoSlip, Frictionless };
  RigidContact rigid_contact = RigidContact::NoSlip;
};

/// Frictionless rigid wheel-ground contact: the no-penetration row of
/// WheelGroundContact alone (n . v_P = 0 at the lowest rim point P of a thin
/// disk, phi = n . (P - p0)); lambda is the normal force along n [N].
class WheelNormalContact final : public mbd::Constraint {
 public:
  WheelNormalContact(std::string name, mbd::BodyIndex wheel, const mbd::Vec3& axis_B, double radius,
                     const mbd::Vec3& plane_point_W, const mbd::Vec3& plane_normal_W);
  int size() const override { return 1; }
  bool holonomic(int) const override { return true; }
  void evaluate(const mbd::ConstraintInput& in, mbd::ConstraintOutput& out) const override;

 private:
  mbd::Vec3 u_B_;
  double r_;
  mbd::Vec3 p0_, n_;
};

/// Internal torque with a time shape: +T s(t) u on body_2, -T s(t) u on
/// body_1, u fixed in body_1 (Section 4.7's bogie torque between the main
/// body and a bogie).
class ShapedTorquePair final : public mbd::ForceElement {
 public:
  ShapedTorquePair(std::string name, mbd::BodyIndex body_1, mbd::BodyIndex body_2, const mbd::Vec3& axis_B1,
                   double torque, TimeShape shape);
  void apply(const mbd::ForceInput& in, mbd::ForceElementData* data, mbd::WrenchSink& out) const override;
  std::vector<mbd::BodyIndex> bodies() const override { return {b1_, b2_}; }

 private:
  mbd::BodyIndex b1_, b2_;
  mbd::Vec3 u_;
  double T_;
  TimeShape shape_;
};

struct RoverModel {
  std::unique_ptr<mbd::MultibodySystem> system;   ///< finalized
  std::vector<mbd::BodyIndex> body;               ///< per description body
  std::vector<std::optional<mbd::ConstraintIndex>> joint;  ///< per description joint (none for free)
  std::vector<mbd::ConstraintIndex> lock;         ///< per description lock
  /// Per description joint: its mbd::RevoluteStop, if the joint has limits.
  std::vector<std::optional<mbd::ForceIndex>> joint_stop;
  /// Per description motor: the RevoluteLock of a `lock` motor, none for a
  /// `velocity` motor (then motor_force).
  std::vector<std::optional<mbd::ConstraintIndex>> motor;
  /// Per description motor: the mbd::VelocityMotor of a `velocity` motor.
  std::vector<std::optional<mbd::ForceIndex>> motor_force;
  std::vector<mbd::ConstraintIndex> contact;      ///< per wheel, rigid ground
  std::optional<mbd::ForceIndex> soil;            ///< the wheel-soil element, soft ground
  std::optional<mbd::ConstraintIndex> drive;      ///< the prescribed body velocity, if any
  int main_body = 0;                              ///< description index of the root joint's child
  std::vector<mbd::Vec3> wheel_axis_B;            ///< per wheel, in its body frame
  std::vector<mbd::Vec3> wheel_centre_B;          ///< per wheel, offset from its body's CoM
  mbd::Vec3 gravity_W = mbd::Vec3(0.0, -9.81, 0.0);
  mbd::Vec3 travel_W = mbd::Vec3::UnitX();        ///< direction of travel d (unit, in the ground plane)
  std::shared_ptr<const terrain::Terrain> terrain;  ///< soft ground only
  ContactModel ground = ContactModel::Soil;
  std::vector<std::string> notes;                 ///< mappings the user should know of
  BuildOptions options;                           ///< what it was built with (simulateRover's quasi-static start)
  /// Constraint equations of the assembled model (rows of A).
  int equations() const;
};

/// Builds the model; InputError (file, line, field) for what the engine
/// cannot represent.
RoverModel buildRoverModel(const RoverDescription& desc, const BuildOptions& options);

/// Torque of description motor `motor` at the simulator's last evaluation
/// [N m], on the child about the joint's file axis: the multiplier of a lock
/// motor's RevoluteLock, the law's value of a velocity motor.
double motorTorque(const RoverModel& model, const mbd::Simulator& sim, std::size_t motor);

}  // namespace rover::description
