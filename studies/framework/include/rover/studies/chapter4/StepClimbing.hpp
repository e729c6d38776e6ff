#pragma once
/// \file StepClimbing.hpp
/// The RCP climbing a step with velocity-controlled wheel motors and a
/// constant bogie torque (thesis Section 4.11, Figs. 4.37-4.43, Eq. 4.4), as
/// a QUASI-STATIC model on the rigid climb geometry of ActuatorDesign.hpp
/// (not a dynamic simulation: inertia and the impacts of the contact
/// switches are left out; README, "Chapter 4 reproduced", says why).
///
/// Kinematics (ActuatorDesign.hpp, climbAt): side view, both sides climbing
/// at once (L1403), so the rear bogie stays level and is rigid with the main
/// body in pitch; every wheel centre on its offset curve at r from the rigid
/// profile (ground, wall, corner arc, top), no slip. On the arc the wheel
/// turns about the corner with its rim point fixed there: the virtual pin of
/// Fig. 4.39 (L1381). One degree of freedom, the progress s. Phases of a
/// wheel (its centre's path coordinate): ground, wall (h > r only: climbing
/// the vertical face), corner (pinned at the corner), top.
///
/// Motors (Eq. 4.4, corrected sign THESIS_CH4 A10): front and middle
/// wheels T = min(T_lim, k (omega_ref - omega)), omega the wheel's rate
/// relative to its suspension frame (L1392); rear wheels unpowered (L1383).
/// Bogie torque T_g: constant, on each side bogie relative to the main body,
/// counted positive in the sense that turns the bogie front up (load from
/// the front to the middle wheels, L1394).
///
/// Quasi-static balance: with no inertia, the power of the motors and the
/// bogie torque equals the rate of potential energy, per side
///   sum_{front, middle} T_i(omega_i) rho_i + T_g rho_phi = dV/ds,
/// with omega_i = rho_i ds/dt, rho_i = d(theta_i)/ds the wheel's relative
/// rotation per progress, rho_phi = d(phi)/ds the bogie angle's and V the
/// potential energy of one side. The left side falls monotonically with
/// ds/dt, so ds/dt is unique; the motor torques follow from Eq. (4.4). If
/// even the stalled motors (omega = 0, T = min(T_lim, k omega_ref)) cannot
/// lift the pose, the rover stops there: the climb fails at this T_lim.
/// The rates are differences over consecutive poses of one march (interval
/// quantities, so the integrated balance is exact: the work of motors and
/// bogie torque equals the lift m g h).
///
/// T_max (L1394: "the maximum torque T_max that the motors of the wheels
/// must be able to provide in order to complete the manoeuvre"), two
/// readings, both computed:
///   required_torque  the smallest T_lim with which the climb completes:
///                    max over the climb of (dV/ds - T_g rho_phi) /
///                    (rho_front + rho_middle), both motors stalled at T_lim
///                    (a pose the rover holds at vanishing speed);
///   peak_torque      the largest front or middle motor torque of the
///                    history at the given T_lim (the figures' peaks).
///
/// Statics (independent check, climbStatics): the same pose and torques in
/// Newton-Euler form, the side bogie with its two wheels and the main part
/// with the rear wheel as two rigid parts joined at the pivot: unknowns the
/// three normal forces and the pivot force (5), equations the force and
/// moment balance of both parts (6), tractions F_i = T_i / r from the wheel
/// moment balance. The system is consistent exactly when the torques satisfy
/// the virtual-work balance above; the least-squares residual measures it.

#include <vector>

#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/studies/chapter4/ActuatorDesign.hpp"

namespace rover::study::chapter4 {

/// One side of the rover as the two rigid parts of the planar climb.
struct ClimbMasses {
  double main_kg = 0.0;               ///< half of every body not under a side-bogie joint, payloads included
  Vec2 main_com = Vec2::Zero();       ///< its CoM at the design pose (x, y) [m]
  double bogie_kg = 0.0;              ///< the starboard side bogie with its legs and wheels
  Vec2 bogie_com = Vec2::Zero();
  double gravity = 9.81;              ///< [m/s^2]
  double weight() const { return (main_kg + bogie_kg) * gravity; }  ///< of one side [N]
};

/// Masses of `d` (payloads merged into their bodies); the side-bogie
/// subtrees are those of the joints `bogie_joint_starboard` and
/// `bogie_joint_port` (the RCP's names; InputError if missing).
ClimbMasses climbMassesFromDescription(const description::RoverDescription& d);

/// The description's internal torques between main_body and bogie_starboard
/// as a torque on the bogie about +z, positive front up (the T_g sense).
double frontUpBogieTorque(const description::RoverDescription& d);

enum class WheelPhase { Ground = 0, Wall = 1, Corner = 2, Top = 3 };
const char* toString(WheelPhase phase);
/// Phase of a wheel whose centre is on its offset curve.
WheelPhase wheelPhase(const ClimbGeometry& g, const Vec2& centre);

/// Contact point of a wheel on the profile and the unit normal from the
/// profile towards the centre.
struct ProfilePoint {
  Vec2 point = Vec2::Zero();
  Vec2 normal = Vec2::UnitY();
};
ProfilePoint profilePoint(const ClimbGeometry& g, const Vec2& centre);

/// CoMs of the two parts at a pose, and the potential energy of one side [J].
Vec2 mainCom(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& p);
Vec2 bogieCom(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& p);
double potentialEnergy(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& p);

/// Eq. (4.4) with the stabilizing sign and no lower bound (THESIS_CH4 A10).
struct MotorLaw {
  double omega_ref = 1.2;  ///< [rad/s] L1392
  double k = 100.0;        ///< [N m s] L1392
  double T_lim = 120.0;    ///< [N m] not given (A10)
  double torque(double omega) const;
};

struct ClimbSample {
  double progress = 0.0;   ///< at the middle of the interval [m]
  double t = 0.0;          ///< time at the middle of the interval [s]
  double speed = 0.0;      ///< ds/dt [m/s] (0: stalled)
  double rho_front = 0.0, rho_middle = 0.0, rho_rear = 0.0;  ///< wheel rotation relative to the suspension per progress [rad/m]
  double rho_bogie = 0.0;  ///< bogie angle per progress [rad/m]
  double lift = 0.0;       ///< dV/ds of one side [N]
  double omega_front = 0.0, omega_middle = 0.0, omega_rear = 0.0;  ///< [rad/s]
  double torque_front = 0.0, torque_middle = 0.0;                  ///< Eq. (4.4) [N m]
  double stall_torque = 0.0;  ///< equal torque of both stalled motors that holds the pose [N m]
  WheelPhase front = WheelPhase::Ground, middle = WheelPhase::Ground, rear = WheelPhase::Ground;
  bool phase_change = false;  ///< a wheel changes phase within the interval
  ClimbPose pose;             ///< at the middle of the interval
};

struct StepClimbResult {
  std::vector<ClimbSample> samples;  ///< up to the stall, if any
  bool completed = false;
  double stall_progress = 0.0;       ///< where it stopped (NaN if completed) [m]
  double required_torque = 0.0;      ///< smallest T_lim that completes [N m]
  double required_progress = 0.0;    ///< where that is needed [m]
  WheelPhase required_front_phase = WheelPhase::Ground;
  /// The same two measures restricted to the front wheels' climb (front
  /// wheel on the wall or pinned at the corner): the part of the manoeuvre
  /// the thesis singles out (L1412: "climbing the vertical wall ... the
  /// front wheels require the maximum torque").
  double required_front_climb = 0.0;  ///< [N m]
  double peak_front_climb = 0.0;      ///< largest front or middle torque then [N m] (NaN if stalled before)
  double peak_front = 0.0, peak_middle = 0.0;  ///< largest torques of the history [N m]
  double min_front = 0.0, min_middle = 0.0;    ///< smallest (negative: braking, L1405) [N m]
  double peak_progress = 0.0;                  ///< where the larger peak is [m]
  bool peak_on_front = true;
  WheelPhase peak_front_phase = WheelPhase::Ground;  ///< front wheel's phase at the peak
  double duration = 0.0;             ///< [s] (to the stall if not completed)
  double min_speed = 0.0;            ///< [m/s]
  double lift_energy = 0.0;          ///< V(end) - V(start), one side [J]
  double motor_work = 0.0, bogie_work = 0.0;  ///< one side [J]
};

/// The quasi-static climb from the design pose to `end_progress` in
/// intervals of at most `ds` [m]; T_g per side bogie, front-up sense [N m].
StepClimbResult quasiStaticStepClimb(const ClimbGeometry& g, const ClimbMasses& m, const MotorLaw& law, double T_g,
                                     double end_progress, double ds);

struct ClimbStatics {
  double normal_front = 0.0, normal_middle = 0.0, normal_rear = 0.0;  ///< along the profile normals [N]
  double traction_front = 0.0, traction_middle = 0.0;                 ///< T / r along the tangents [N]
  Vec2 pivot_force = Vec2::Zero();  ///< of the main part on the bogie [N]
  double residual_force = 0.0;      ///< largest force residual of the least-squares solution [N]
  double residual_moment = 0.0;     ///< largest moment residual [N m]
};
/// Newton-Euler statics of one side at `pose` with the given motor torques
/// (rear unpowered) and bogie torque (front-up sense).
ClimbStatics climbStatics(const ClimbGeometry& g, const ClimbMasses& m, const ClimbPose& pose, double T_front,
                          double T_middle, double T_g);

}  // namespace rover::study::chapter4
