#pragma once
/// \file RoverDescription.hpp
/// A rover as data: the value type read from a rover description file
/// (data/rovers/<name>.toml, format in the README section "Rover description
/// files"). It describes the bodies, joints, locks, motors, differentials,
/// wheels, attachment points, payload mass elements, internal torques,
/// linear actuators, named design parameters and scenario defaults of a
/// 3-D rover. It knows nothing of the multibody engine: an engine builder
/// turns it into a system; the static solver (StaticWheelLoads.hpp) and the
/// equation count (EquationCount.hpp) read it directly.
///
/// Frames and the design pose. Every position and direction is in the world
/// frame W of the thesis library (x forward, y up, z lateral to starboard,
/// z = x cross y; gravity along -y) at the design pose: the rover at rest with
/// every joint at zero angle and its wheels touching the ground plane y = 0.
/// Every body frame is parallel to W at the design pose, with its origin at
/// the body's centre of mass; inertias are about the CoM in those axes.
/// Units: SI (m, kg, kg m^2, s, N, N m, rad/s).
///
/// Indices: element references are indices into the vectors of the
/// description (kGround = -1 for the fixed world as a joint's parent).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rover::description {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Index of the fixed world where a body index is expected (a joint's parent).
inline constexpr int kGround = -1;

/// A dimensionless time shape s(t) that multiplies a magnitude (a lock rate,
/// a motor's omega_ref, an internal torque, an actuator force):
///   constant          s = 1
///   ramp              s = 0 for t <= t0, linear to 1 at t1, 1 after
///   steps             s = levels[k] on [times[k], times[k+1]), 0 before times[0]
///   piecewise_linear  linear interpolation of (times, levels), held outside
/// (the Section 4.7 bogie torque 0 -> 20 -> 50 Nm is `steps` with levels
/// 0.4, 1 on a 50 Nm magnitude; the Section 3.4 torque trapezoid is
/// `piecewise_linear`).
struct TimeShape {
  enum class Kind { Constant, Ramp, Steps, PiecewiseLinear };
  Kind kind = Kind::Constant;
  double t0 = 0.0, t1 = 0.0;          ///< ramp start and end [s]
  std::vector<double> times, levels;  ///< steps / piecewise_linear [s], [-]

  double value(double t) const;
  /// ds/dt [1/s] (0 at and between steps; the ramp's slope inside it).
  double rate(double t) const;
};
const char* toString(TimeShape::Kind kind);

/// Plot geometry of a body, centred at `center_W` (the CoM unless given).
struct BodyShape {
  enum class Kind { None, Box, Cylinder };
  Kind kind = Kind::None;
  Vec3 size = Vec3::Zero();     ///< box edge lengths along W x, y, z [m]
  double radius = 0.0;          ///< cylinder [m]
  double length = 0.0;          ///< cylinder [m]
  Vec3 axis_W = Vec3::UnitZ();  ///< cylinder axis (unit)
  Vec3 center_W = Vec3::Zero();
  /// Central inertia of a uniform solid of this shape and `mass` [kg m^2].
  Mat3 solidInertia(double mass) const;
};

struct Body {
  std::string name;
  double mass = 0.0;                  ///< [kg] > 0
  Vec3 com_W = Vec3::Zero();          ///< CoM at the design pose [m]
  Mat3 inertia_W = Mat3::Zero();      ///< about the CoM, W axes [kg m^2], SPD, triangle inequality
  bool inertia_from_shape = false;    ///< computed as a uniform solid of `shape`
  BodyShape shape;
  int wheel = -1;                     ///< index in wheels when the body is a wheel
  int line = 0;                       ///< line of its entry in the file
};

enum class JointType { Free, Fixed, Revolute, Prismatic, Spherical, Planar };
const char* toString(JointType type);

/// A tree joint between `parent` (kGround allowed) and `child`. The joint
/// angle (slide) is zero at the design pose.
///   free       6 dof, parent must be ground, no point or axis (0 equations)
///   fixed      weld (6 equations)
///   revolute   about axis_W through point_W (5)
///   prismatic  along axis_W (5)
///   spherical  about point_W (3)
///   planar     child moves in the plane through point_W normal to axis_W and
///              turns about axis_W (3)
/// Unilateral angle stops on a revolute joint (mbd::RevoluteStop): zero
/// torque for a joint angle in [lower, upper] (the angle of the child
/// relative to the parent about axis_W, zero at the design pose), past it
/// T = k delta + c delta delta_dot pushing back (Hunt-Crossley, never pulling).
struct JointStop {
  double lower = 0.0;      ///< [rad], file: limits_deg[0]
  double upper = 0.0;      ///< [rad], file: limits_deg[1]
  double stiffness = 0.0;  ///< k [N m/rad] > 0
  double damping = 0.0;    ///< c [N m s/rad^2] >= 0
};

struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  int parent = kGround;
  int child = 0;
  Vec3 point_W = Vec3::Zero();
  Vec3 axis_W = Vec3::UnitZ();  ///< unit (revolute, prismatic, planar)
  std::optional<JointStop> stop;  ///< revolute only
  int line = 0;
};

/// Lock constraint on a revolute or prismatic joint: joint rate =
/// rate * shape(t) [rad/s or m/s] (the "rigid" bogie-arm connections and
/// the disabled walking joints of the RCP are locks at zero rate).
struct Lock {
  std::string name;
  int joint = 0;
  double rate = 0.0;
  TimeShape shape;
  int line = 0;
};

/// A motor on a revolute joint.
///   lock      rheonomic lock: joint rate = omega * shape(t) (the RCP wheel
///             motors of L960; 1 equation; its multiplier is the motor torque)
///   velocity  torque-limited velocity motor of Eq. (4.4) as corrected in
///             THESIS_CH4 A10: T = min(T_lim, k (omega_ref shape(t) - omega))
///             on the child about the axis (no lower bound; a force, 0 equations)
struct Motor {
  enum class Kind { Lock, Velocity };
  std::string name;
  Kind kind = Kind::Lock;
  int joint = 0;
  double omega = 0.0;  ///< lock: the rate; velocity: omega_ref [rad/s]
  double k = 0.0;      ///< velocity gain [N m s]
  double T_lim = 0.0;  ///< velocity: torque upper bound [N m] > 0
  TimeShape shape;
  int line = 0;
};
const char* toString(Motor::Kind kind);

/// Three-body differential (thesis Fig. B.1, Section B.4.2): `left` and
/// `right` turn about axis_W relative to `body` through revolute joints, and
/// the differential makes body's angle their mean: beta_left + beta_right = 0
/// (1 equation).
struct Differential {
  std::string name;
  int body = 0, left = 0, right = 0;
  Vec3 axis_W = Vec3::UnitZ();
  int left_joint = 0, right_joint = 0;  ///< the revolute joints (body - left, body - right)
  int line = 0;
};

enum class ContactModel { Soil, Rigid };
const char* toString(ContactModel model);

/// A wheel: a body (in bodies, index `body`, CoM at the wheel centre) with a
/// cylinder of `radius` and `width` about axis_W, turning on the revolute
/// joint `joint` (whose child it is).
struct Wheel {
  std::string name;
  int body = 0;
  int joint = -1;
  double radius = 0.0;  ///< [m]
  double width = 0.0;   ///< [m]
  Vec3 axis_W = Vec3::UnitZ();
  ContactModel contact = ContactModel::Soil;
  int line = 0;
};

/// A point fixed to a body: given in W (`joint` = -1), or as an offset from a
/// joint's point (follows the joint when a design parameter moves it).
struct BodyPoint {
  int body = 0;
  int joint = -1;               ///< anchor joint, -1 for none
  Vec3 offset = Vec3::Zero();   ///< point_W - joint point (anchored) [m]
  Vec3 point_W = Vec3::Zero();  ///< resolved position at the design pose [m]
};

/// A named point where payloads attach (the RCP's front tip of the main body
/// and the rear-bogie joint, L1057).
struct Attachment {
  std::string name;
  BodyPoint at;
  int line = 0;
};

/// A mass element rigidly fixed to a body (its mass may be 0: an empty slot).
struct Payload {
  std::string name;
  double mass = 0.0;           ///< [kg] >= 0
  BodyPoint at;                ///< its CoM
  int attachment = -1;         ///< the attachment it sits at, or -1
  Mat3 inertia_W = Mat3::Zero();  ///< about its CoM [kg m^2], PSD
  int line = 0;
};

/// Internal torque between two bodies: +torque shape(t) axis_W on body_2,
/// the opposite on body_1 (the thesis's bogie torque T, T_g).
struct InternalTorque {
  std::string name;
  int body_1 = 0, body_2 = 0;
  Vec3 axis_W = Vec3::UnitZ();
  double torque = 0.0;  ///< [N m]
  TimeShape shape;
  int line = 0;
};

/// Linear actuator between point p1 on body_1 and p2 on body_2 (Section
/// 4.6.5's pneumatic cylinders): force * shape(t) along the line, positive
/// extending (pushes p2 away from p1). Length limits are the stroke ends.
struct Actuator {
  std::string name;
  BodyPoint p1, p2;
  double force = 0.0;          ///< commanded force [N]
  double force_max = 0.0;      ///< |force| <= force_max [N] (0: no limit given)
  double min_length = 0.0;     ///< [m]
  double max_length = 0.0;     ///< [m]
  double bore = 0.0;           ///< [m], informational (0: not given)
  TimeShape shape;
  int line = 0;
};

/// A named design parameter: `value` (the default when read) drives the
/// numeric fields listed in `drives` ("section.element.field", element "*"
/// for every element of the section). Fields that can be driven:
///   bodies.<b>.mass | com_x | com_y | com_z
///   wheels.*.radius (all wheels; scaling rule in DesignParameters.hpp) | wheels.<w>.width | mass
///   joints.<j>.x | y | z          (moves the joint point and points anchored to it)
///   payloads.<p>.mass | x | y | z
///   internal_torques.<t>.torque
///   actuators.<a>.force
///   locks.<l>.rate
///   motors.<m>.omega | k | T_lim
struct DesignParameter {
  std::string name;
  std::string unit;
  std::string description;
  double default_value = 0.0;
  double value = 0.0;
  double min = 0.0, max = 0.0;
  std::vector<std::string> drives;
  int line = 0;
};

/// A named set of parameter values (Juno's configurations A and B, the RCP's
/// Front_Config, Rear_Config, Middle_Config).
struct Configuration {
  std::string name;
  std::string description;
  std::vector<std::pair<std::string, double>> values;
  int line = 0;
};

/// Scenario defaults (a tool may override them).
struct Scenario {
  double gravity = 9.81;                 ///< magnitude along -y [m/s^2]
  ContactModel ground = ContactModel::Soil;
  std::string soil;                      ///< soil file, resolved against the description's folder ("" none)
};

struct RoverDescription {
  std::string file;    ///< where it was read from (for messages)
  std::string name;
  std::string origin;  ///< its `source` field
  std::vector<Body> bodies;  ///< [[bodies]] in file order, then the wheels' bodies
  std::vector<Joint> joints;
  std::vector<Lock> locks;
  std::vector<Motor> motors;
  std::vector<Differential> differentials;
  std::vector<Wheel> wheels;
  std::vector<Attachment> attachments;
  std::vector<Payload> payloads;
  std::vector<InternalTorque> internal_torques;
  std::vector<Actuator> actuators;
  std::vector<DesignParameter> parameters;
  std::vector<Configuration> configurations;
  Scenario scenario;

  /// Index by name, or -1.
  int body(const std::string& name) const;
  int joint(const std::string& name) const;
  int parameter(const std::string& name) const;
  int configuration(const std::string& name) const;

  /// Bodies plus payloads [kg].
  double totalMass() const;
  /// Mass-weighted centre of bodies plus payloads at the design pose [m].
  Vec3 centreOfMass() const;
  /// Contact point of wheel w on the ground plane y = 0 at the design pose.
  Vec3 contactPoint(int w) const;
  /// Recomputes every anchored point (BodyPoint::point_W) from its joint.
  void resolvePoints();
  /// Subtree membership of the joint tree: [a][b] is true when body b is a
  /// or lies below it (the virtual-work rows of the static and observative
  /// models sum the forces on a joint's subtree).
  std::vector<std::vector<bool>> subtrees() const;
};

}  // namespace rover::description
