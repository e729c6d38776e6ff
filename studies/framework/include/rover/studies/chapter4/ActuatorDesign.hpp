#pragma once
/// \file ActuatorDesign.hpp
/// The bogie-actuator sub-mechanism of thesis Section 4.6.5 (Figs. 4.21-4.26,
/// Tables 4.2-4.3) and the bogie rotations of the RCP climbing a step.
///
/// Sub-mechanism (Fig. 4.21a), in the bogie's plane (x forward, y up, angles
/// about +z): A the bogie pivot on the main body, C the actuator end on the
/// bogie (a, b of Table 4.2), B the end on the body column (d, c). The
/// cylinder turns about B on the body, the rod about C on the bogie, and the
/// rod slides in the cylinder: a loop (inverted slider-crank) with one degree
/// of freedom, the bogie angle theta relative to the body. It is solved with
/// the engine's position and velocity problems (Section B.10.1): three rigid
/// bodies, revolute joints at A, B, C, a prismatic joint between cylinder and
/// rod, and theta specified by a holonomic lock on A (the augmented form,
/// Eq. B.39). The actuator is the engine's LinearActuator between cylinder
/// and rod; the bogie torque it gives is the virtual power of its generalized
/// force on the velocity solution with theta_dot = 1 (constraint forces do
/// no work on admissible velocities): T = f_a . v = F dL/dtheta.
///
/// The closed form (used by the tests as the independent check):
///   C(theta) = Rot(theta) C,  L = |C(theta) - B|,
///   dL/dtheta = ((C(theta) x (C(theta) - B)) . z) / L   (the signed moment arm of the actuator line about A)
/// The transmission ratio dL/dtheta vanishes where A, B, C are collinear:
/// there the actuator can neither hold nor move the bogie (the singular
/// configuration of Fig. 4.22a) and L is at its extreme |AB| -/+ |AC|.
///
/// Step climb (Figs. 4.23-4.26): the RCP seen from the side, both sides
/// climbing a step across the full width at once (the thesis's symmetric
/// obstacle, L1403), so the rear bogie (rolling about x) does not roll and
/// is rigid with the body in pitch: a planar chain of two bodies (main body
/// with the rear wheel, side bogie with front and middle wheels) joined at
/// the side-bogie pivot, each wheel centre at distance r from the step
/// profile (rigid ground and step, Section 4.11: no penetration, contact
/// kept). One degree of freedom remains, the progress: the mean of the three
/// wheel centres' path coordinates along their offset curves (ground, wall,
/// arc round the corner, top). Quasi-static geometry only: no slip, no
/// dynamics, no bogie or body touching the step, wheels never lifting off.

#include <Eigen/Core>
#include <string>
#include <cmath>
#include <vector>

#include "rover/rovers/description/RoverDescription.hpp"

namespace rover::study::chapter4 {

using Vec2 = Eigen::Vector2d;

/// Planar actuator geometry relative to the bogie pivot A, at theta = 0.
struct ActuatorGeometry {
  Vec2 C = Vec2::Zero();     ///< C - A on the bogie [m]
  Vec2 B = Vec2::Zero();     ///< B - A on the body [m]
  double min_length = 0.0;   ///< stroke ends (Table 4.3) [m]
  double max_length = 0.0;
};

/// The actuator `name` of a rover description, its ends taken relative to
/// the pivot of the revolute joint between body_1 and body_2 (which must be
/// about +-z: the planar sub-mechanism). InputError naming the field if the
/// actuator, its bodies or the joint are missing or the joint is not about z.
ActuatorGeometry actuatorFromDescription(const description::RoverDescription& rover, const std::string& name);

/// The same geometry with the body end moved to horizontal distance d from
/// the column through A (B = (sign(C.x) d, B.y): B on C's side, Fig. 4.21a).
ActuatorGeometry withColumnOffset(const ActuatorGeometry& g, double d);

/// Closed form: actuator length at bogie angle theta [rad] (positive about +z).
double closedFormLength(const ActuatorGeometry& g, double theta);
/// Closed form: dL/dtheta [m/rad], the signed moment arm about A.
double closedFormTransmission(const ActuatorGeometry& g, double theta);
/// Closed-form bogie angles where dL/dtheta = 0 nearest to 0: {shortening
/// side, lengthening side} (L = |AB| - |AC| and |AB| + |AC|), in (-pi, pi].
std::pair<double, double> closedFormSingularAngles(const ActuatorGeometry& g);

/// One engine solution of the sub-mechanism.
struct MechanismPose {
  double theta = 0.0;             ///< bogie angle [rad]
  double length = 0.0;            ///< |BC| from the prismatic joint's slide [m]
  double transmission = 0.0;      ///< dL/dtheta from the velocity problem [m/rad]
  double torque = 0.0;            ///< virtual power of the actuator force with theta_dot = 1 [N m]
  double moment_about_D = 0.0;    ///< moment of the actuator force about D (top of the column over A) [N m]
  double cylinder_angle = 0.0;    ///< actuator direction B->C from +x [rad]
  double residual = 0.0;          ///< final ||phi||_inf of the position problem
  double velocity_residual = 0.0; ///< ||A v + b||_inf of the velocity problem
  int equations = 0, rank = 0, unknowns = 0;  ///< of the last position problem
  int continuation_steps = 0;
};

/// Builds the sub-mechanism in the engine at theta = 0, turns the bogie to
/// `theta` in steps of at most `max_step` [rad] (each a position problem
/// started from the last), then solves the velocity problem and evaluates
/// the actuator force `force` [N] (> 0 extending). ComputationError if a
/// position problem fails (e.g. at L = 0).
MechanismPose solveMechanism(const ActuatorGeometry& g, double theta, double force, double max_step = 0.035);

/// Bogie angles {shortest, longest} at which the engine's sub-mechanism
/// reaches the stroke ends L = min_length and L = max_length (bisection on
/// solveMechanism between 0 and the singular angles, where L is monotonic);
/// NaN for an end the mechanism cannot reach. The stroke limits the bogie's
/// rotation relative to the body to the interval between them.
std::pair<double, double> strokeLimitedAngles(const ActuatorGeometry& g, double tolerance = 1e-10);

/// Side view of the RCP for the step climb (world x forward, y up; design pose).
struct ClimbGeometry {
  Vec2 front = Vec2::Zero(), middle = Vec2::Zero(), rear = Vec2::Zero();  ///< wheel centres [m]
  Vec2 pivot = Vec2::Zero();  ///< side-bogie pivot [m]
  double radius = 0.175;      ///< wheel radius [m]
  double step_height = 0.3;   ///< [m]
  double step_x = 0.0;        ///< x of the step's wall [m]
};

/// Where a wheel centre's offset curve (ground, wall, corner arc, top)
/// changes piece, for one wheel of radius g.radius and the step of g.
struct PathLayout {
  double x_ground_end = 0.0;  ///< centre x where a centre on the ground first touches the step [m]
  double wall = 0.0;          ///< length of the vertical part (h - r, or 0 when h <= r) [m]
  double alpha_start = 0.0;   ///< angle of the centre about the corner where the arc starts [rad]
  double top_start = 0.0;     ///< path coordinate where the top begins [m]
};
PathLayout pathLayout(const ClimbGeometry& g);

/// Planar helpers of the side view: z component of a x b, and v turned by a [rad].
inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
inline Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// The RCP's side view from its description: the starboard front, middle
/// and rear wheels and the starboard side-bogie pivot (names of rcp.toml);
/// the step `approach` [m] ahead of the front wheel's contact with the wall.
ClimbGeometry climbFromDescription(const description::RoverDescription& rover, double step_height, double approach);

struct ClimbPose {
  double progress = 0.0;      ///< mean path coordinate of the wheel centres from the start [m]
  Vec2 front, middle, rear, pivot;
  double body_pitch = 0.0;    ///< main body, positive nose up [rad]
  double bogie_angle = 0.0;   ///< side bogie relative to the body, positive front up (about +z) [rad]
  int iterations = 0;
};

/// Path coordinate of a wheel centre along its offset curve (0 where a
/// centre on the ground first touches the step) and its distance from the
/// step profile minus r (0 on the curve).
struct ProfileContact {
  double path = 0.0;
  double gap = 0.0;
};
ProfileContact profileContact(const ClimbGeometry& g, const Vec2& centre);

/// Progress at which every wheel is on top of the step, `beyond` [m] past the corner arc.
double climbEndProgress(const ClimbGeometry& g, double beyond);

/// The pose at `progress`, reached from the design pose (progress 0) in
/// steps of at most `max_step` [m]. ComputationError if Newton fails.
ClimbPose climbAt(const ClimbGeometry& g, double progress, double max_step = 0.002);

/// Every pose of one march from the design pose to `progress` in `steps`
/// equal steps (steps + 1 poses, the design pose first): what climbAt does
/// once per call, for callers that need the whole path (the step_climbing
/// study's rates by differences). ComputationError if Newton fails.
std::vector<ClimbPose> climbPath(const ClimbGeometry& g, double progress, int steps);

}  // namespace rover::study::chapter4
