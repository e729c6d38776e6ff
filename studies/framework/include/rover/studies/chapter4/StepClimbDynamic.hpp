#pragma once
/// \file StepClimbDynamic.hpp
/// The DYNAMIC 3-D step climb of thesis Section 4.11 (Figs. 4.37-4.43,
/// Eq. 4.4): the full rover description on rigid ground with a step across
/// the direction of travel, every wheel held by kinematic contact
/// constraints (no slip, no penetration, L1381) that are switched at run
/// time, the wheel turning about the step corner on the engine's virtual
/// PinJoint (Fig. 4.39).
///
/// Contact switching (RigidStepContacts), per wheel, checked after every
/// step on the wheel centre c (travel coordinate x, height y; the step's wall
/// at x = e, its top at y = h, the corner K = (e, h) at the wheel's lateral
/// position):
///   ground -> corner   h < r: when |c - K| <= r (the rim reaches the
///                      corner): ground contact released, pin placed at K;
///   ground -> wall     h >= r: when x + r >= e (the rim reaches the wall):
///                      ground contact released, a no-slip contact with the
///                      wall plane activated: the wheel rolls up the wall
///                      (the "climbing the vertical wall" of L1405, L1412);
///   wall -> corner     when y >= h (the wall contact point reaches the
///                      corner): wall contact released, pin placed at K;
///   corner -> top      when x >= e (the centre above the corner, the contact
///                      point passes from the corner onto the top face): pin
///                      released, a no-slip contact with the top plane
///                      activated.
/// A wheel that rolls back (a climb that stalls) switches back the same way
/// (wall -> ground below y = r, corner -> ground or wall, top -> corner
/// behind the edge), without event location: those runs have failed.
/// The thesis describes the pin (L1381) and rigid faces but not the wall
/// phase of the 0.3 m step (h > r = 0.175 m: the wheel meets the wall before
/// the corner); we keep it bilateral like every other contact (the
/// "kinematic specifications" of L1381: the required forces may pull), as
/// the quasi-static model does (README, `step_climbing`).
/// Each switch is an impact: the simulator's projection after a topology
/// change (Simulator::initialize) projects the velocities M-orthogonally
/// onto the new constraint set, a perfectly plastic impact whose impulse
/// acts through the new contacts (angular momentum about a fresh pin is
/// kept, tests/multibody ArchitectureTest). The kinetic energy it removes is
/// counted (impact_loss_J). The wall -> corner and corner -> top switches are
/// velocity-consistent (the rim point at the corner is at rest in both
/// sets) and lose nothing; ground -> wall and ground -> corner do lose.
/// Events are located (advance): a step that crosses an event (its
/// function, per wheel: r - |c - K|, x + r - e, y - h, x - e, changes sign)
/// is redone from the saved state with the fraction of the step that the
/// linear interpolation of the event function gives, so the switch happens
/// at the event to second order in the step (the pin then holds the rim
/// point at the corner, not a point up to one step's travel inside the rim,
/// which a later top contact would lift by that much: an energy error).
///
/// The rover (dynamicStepClimb): the description with every wheel on rigid
/// ground (RoverModel's no-tilt WheelGroundContact), the front and middle
/// wheel motors replaced by Eq. (4.4) velocity motors (k, omega_ref, T_lim;
/// no lower bound, THESIS_CH4 A10), the rear motors removed (unpowered,
/// L1383), the bogie torque as the description's internal torques. Front,
/// middle and rear wheels are told apart by their centre's coordinate along
/// the travel (largest, between, smallest). The run starts at the design
/// pose rolling at the commanded speed (every wheel at omega_ref, the rover
/// at omega_ref r: Eq. (4.4) asks for no torque on the flat), the wall
/// `approach` ahead of the front rims, and ends when the rear wheel centres
/// are `beyond` past the corner (completed) or when the driven wheels' mean
/// rate has stayed at or below 0.05 rad/s for 0.3 s (stalled or rolling
/// back) or the time runs out (not completed).
/// Integration: the engine's augmented Lagrangian with trapezoidal steps
/// (1 ms), the defaults of the engine otherwise.

#include <array>
#include <vector>

#include "rover/multibody/MultibodySystem.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/studies/chapter4/StepClimbing.hpp"

namespace rover::study::chapter4 {

/// Rigid ground (the plane through the origin normal to `up`) with a step of
/// `height` whose wall is the plane x . travel = edge.
struct RigidStep {
  double height = 0.1;  ///< [m]
  double edge = 0.0;    ///< travel coordinate of the wall [m]
  mbd::Vec3 travel = mbd::Vec3::UnitX();
  mbd::Vec3 up = mbd::Vec3::UnitY();
};

/// A wheel of the model: its body (CoM at the wheel centre), its axis at
/// the initial configuration, radius and its (active) ground-plane contact.
struct StepWheel {
  mbd::BodyIndex body;
  mbd::Vec3 axis_W = mbd::Vec3::UnitZ();
  double radius = 0.0;
  mbd::ConstraintIndex ground;
};

/// The per-wheel contact switching of the file comment.
class RigidStepContacts {
 public:
  /// Adds to `system` per wheel a wall contact, a top contact (both
  /// WheelGroundContact with the no-tilt row) and a virtual pin; the system
  /// must be finalized again afterwards.
  RigidStepContacts(mbd::MultibodySystem& system, const RigidStep& step, std::vector<StepWheel> wheels);
  /// Releases the wall and top contacts of a fresh data (the pins start
  /// released) and sets every wheel to the ground phase.
  void start(mbd::MultibodyData& data);
  /// Switches the wheels whose event function at `s` is >= -slack [m];
  /// returns the number of switches (the caller re-initializes the
  /// simulator, which projects).
  int update(const mbd::State& s, mbd::MultibodyData& data, double slack = 0.0);
  /// The event function of wheel k in its phase at s (switch when >= 0;
  /// -infinity on the top) [m].
  double event(const mbd::State& s, std::size_t wheel) const;

  /// One step of `sim` with the events located and the switches made (the
  /// simulator re-initialized, i.e. the velocities projected: the impact).
  struct Advance {
    double dt = 0.0;            ///< time advanced (shorter than the step when an event was located) [s]
    int switches = 0;
    double kinetic_loss = 0.0;  ///< kinetic energy the impact projection removed [J]
  };
  Advance advance(mbd::Simulator& sim, mbd::State& s);

  std::size_t size() const { return wheels_.size(); }
  WheelPhase phase(std::size_t wheel) const { return phase_.at(wheel); }
  /// The constraint holding the wheel now (ground, wall, pin or top).
  mbd::ConstraintIndex active(std::size_t wheel) const;
  const RigidStep& step() const { return step_; }
  /// Wheel centre (its body's CoM) at `s`.
  mbd::Vec3 centre(const mbd::State& s, std::size_t wheel) const;
  /// The corner point at the wheel's lateral position.
  mbd::Vec3 corner(const mbd::Vec3& centre) const;

 private:
  const mbd::MultibodySystem* system_;
  RigidStep step_;
  std::vector<StepWheel> wheels_;
  mbd::State saved_;
  std::vector<double> g0_;
  std::vector<mbd::ConstraintIndex> wall_, top_, pin_;
  std::vector<WheelPhase> phase_;
};

struct DynamicClimbOptions {
  double step_s = 1e-3;       ///< integration step [s]
  double approach = 0.05;     ///< wall ahead of the front rims at the start [m]
  double beyond = 0.05;       ///< end: rear wheel centres this far past the corner [m]
  double max_time_s = 30.0;   ///< give up after this [s]
  double sample_s = 0.01;     ///< history sampling interval [s] (peaks use every step)
  /// Completed when: the rear wheels are `beyond` past the corner (the
  /// whole climb), or the front wheels are on the top (their climb alone,
  /// the phase of L1412).
  enum class Goal { WholeClimb, FrontClimb };
  Goal goal = Goal::WholeClimb;
};

struct DynamicClimbSample {
  double t = 0.0;             ///< [s]
  double progress = 0.0;      ///< main-body CoM travel since the start [m]
  double speed = 0.0;         ///< main-body CoM speed along the travel [m/s]
  double torque_front = 0.0, torque_middle = 0.0;  ///< starboard motors, Eq. (4.4) [N m]
  double omega_front = 0.0, omega_middle = 0.0;    ///< their rates relative to the suspension [rad/s]
  WheelPhase front = WheelPhase::Ground, middle = WheelPhase::Ground, rear = WheelPhase::Ground;  ///< starboard
  double force_front = 0.0, force_middle = 0.0;  ///< magnitude of the active contact's force on the wheel [N]
};

struct DynamicClimbResult {
  std::vector<DynamicClimbSample> samples;
  bool completed = false;
  double duration = 0.0;  ///< to the end or the stop [s]
  /// Largest and smallest starboard front / middle torques over every step [N m].
  double peak_front = 0.0, peak_middle = 0.0, min_front = 0.0, min_middle = 0.0;
  bool peak_on_front = true;
  WheelPhase peak_front_phase = WheelPhase::Ground;  ///< front wheel's phase at the larger peak
  /// Largest front or middle torque while a front wheel is on the wall or
  /// pinned at the corner (the phase the thesis singles out, L1412) [N m].
  double peak_front_climb = 0.0;
  double peak_front_climb_front = 0.0;  ///< the front motor's share of it (largest front torque then) [N m]
  int impacts = 0;                      ///< contact switches
  /// Whole rover: work of the four motors and of the bogie torques, lift
  /// (potential energy gained), kinetic energy at the start and end, kinetic
  /// energy removed by the impact projections [J].
  double motor_work = 0.0, bogie_work = 0.0, lift_energy = 0.0, kinetic_start = 0.0, kinetic_end = 0.0,
         impact_loss = 0.0;
  /// motor_work + bogie_work - lift - (kinetic_end - kinetic_start) - impact_loss:
  /// what the integrator and the per-step projections dissipated [J].
  double energy_residual = 0.0;
  /// Largest constraint violations after a step (not the impact steps) [m, m/s].
  double max_position_violation = 0.0, max_velocity_violation = 0.0;
  double weight = 0.0;  ///< of the rover [N]
  /// First front-pin sample: pin force on the starboard front wheel along
  /// the up direction and along the travel [N] (Fig. 4.39's F_n, F_tau at the corner).
  double pin_up_N = 0.0, pin_travel_N = 0.0;
};

/// Kinetic energy 1/2 v^T M v of a multibody state [J].
double kineticEnergy(const mbd::MultibodySystem& system, const mbd::State& s);

/// One climb of `rover` (with its bogie torques as given) over a step of
/// `height` with the front and middle motors under `law`.
DynamicClimbResult dynamicStepClimb(const description::RoverDescription& rover, double height, const MotorLaw& law,
                                    const DynamicClimbOptions& options);

/// Smallest T_lim (within `tolerance`) in [lo, hi] with which the dynamic
/// climb completes, by bisection (assumes completion is monotone in T_lim);
/// NaN if even `hi` fails. `runs` counts the climbs. A climb that stops with a
/// ComputationError (a stalled wheel breaking the solver) did not complete.
double dynamicRequiredTorque(const description::RoverDescription& rover, double height, MotorLaw law,
                             const DynamicClimbOptions& options, double lo, double hi,
                             double tolerance, int* runs = nullptr);

}  // namespace rover::study::chapter4
