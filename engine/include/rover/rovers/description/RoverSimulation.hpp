#pragma once
/// \file RoverSimulation.hpp
/// A run of a rover model (RoverModel.hpp): time stepping with a settling
/// phase, sampled history of the wheel quantities, and steady-state means
/// (the engine side of the `rover_sim` tool).
///
/// Start-up on soft soil (SimulationOptions::start).
/// QuasiStatic (opt-in): the rover starts in the pose of the quasi-static
/// at-rest state (QuasiStaticRover.hpp with every wheel held and the body
/// still, time shapes read at t = 0, the model's own soil, slope, gravity and
/// wheel options): the wheels already sunk in to carry the weight, the bogies
/// pitched, every body at rest except what the motors prescribe. The
/// sinkage transient of a design-pose start is gone, so the run steps at
/// `step` from t = 0 with no settling phase. What is left of the start-up is
/// the spin-up of the wheels (the motors run at their rate from t = 0 while
/// the body is still). At the sunk-in pose the Auto corrector's contraction
/// estimate (Simulator.hpp, rule (a)) is far above its threshold (RCP on soil
/// A at 10 deg: 39 at t = 0 and still 2.6 in the steady climb, where the
/// fixed point converges in about one iteration: the diagonal-block bound
/// ignores the constraints), so this start sets the opt-in
/// IntegratorOptions::auto_return_steps (40, when the caller left it at 0;
/// a caller's positive value is kept): Newton through the start-up,
/// the fixed point once Newton has converged in one iteration for 40 steps
/// in a row, Newton again (the step redone) if the fixed point fails. When
/// the quasi-static solve fails (no equilibrium at rest, a terrain that is
/// not a plane, a description it cannot represent) the run falls back to
/// Settle and says so in SimulationResult::notes. Not the default: near the model's second,
/// dug-in steady state the two starts can end in different states
/// (payload_effect's staged 45 kg run: slip 0.987 from this pose, 0.224 from
/// the design pose, 0.227 quasi-static; README rover_sim), and the Chapter 4
/// studies were run with Settle. (The drift out of port-starboard symmetry
/// once seen from this pose at rest, 0.8 N of 276 N, came from the inexact
/// inner solves, inner_tolerance 0.1, of the test it was seen in; at the
/// default options the pose stays symmetric to 1e-12 relative.)
/// Settle (default): the rover starts at the design pose with its wheels touching the
/// undisturbed surface, so it first sinks in. The trapezoidal fixed-point
/// corrector can diverge at 1 ms while the stiff, velocity-dependent soil
/// forces build up (README, Known limits), so the first `settle_s` seconds
/// run at the smaller `settle_step` (as the Chapter 3 model's start-up step
/// does), then the run continues at `step`.
/// Both: all integrator options stay reachable (IntegratorOptions).
///
/// Steady state (documented criterion, not a fixed time): the history is cut
/// into consecutive windows of `window_s`; the run is steady from the start
/// of the first window k (k >= 1, not before settle_s) such that, between
/// window k-1 and window k and between every later pair of consecutive
/// windows, the means of every wheel's normal force change by less than
/// `tolerance` x the mean wheel load (weight / wheels) and the mean rover
/// slip by less than `tolerance` (absolute). Steady-state means are taken
/// from that window's start to the end of the run. If no window qualifies
/// the means are those of the last window and `steady` is false.
///
/// Rover slip: s = 1 - v / (omega r), v the speed of the main body (the body
/// of the free root joint) along the direction of travel, omega r the mean of
/// the wheels' spin times radius (0 when |omega r| < 0.1 mm/s: standing still).

#include <functional>
#include <string>
#include <vector>

#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/RoverModel.hpp"

namespace rover::description {

/// ALF stopping tolerance of the rover runs (FormulationOptions::tolerance;
/// the engine's default, 1e-12, serves its reference solutions: Andrews,
/// Bricard, the order tests). The stopping rule is on the last change of
/// vdot, |dvdot|_inf <= tol (|vdot|_inf + 1 m/s^2): at 1e-9 a step moves q by
/// beta h^2 tol ~ 2.5e-16 m per unit of vdot at h = 1 ms, four orders below
/// the corrector's tolerance (1e-12 m). Measured on the RCP, soil A, 10 deg,
/// 10 s (rover_sim, callgrind): 1e-12 / 1e-10 / 1e-9 / 1e-8 take 3.67 /
/// 3.36 / 3.21 / 3.07 G instructions with 45169 / 36815 / 32333 / 27967 ALF
/// solves, and the same 1146 projections but at 1e-8 (1298: the looser
/// solves start to leave drift); the wheel loads agree to 1e-12 N, the slip
/// to 1e-14. The iterations saved were at round-off, where the contraction
/// safeguard also refactored L for nothing (1213 / 989 / 916 / 859
/// factorizations).
inline constexpr double kRoverAlfTolerance = 1e-9;

inline mbd::FormulationOptions roverFormulationOptions() {
  mbd::FormulationOptions f;
  f.tolerance = kRoverAlfTolerance;
  return f;
}

struct SimulationOptions {
  enum class Start { QuasiStatic, Settle };  ///< soft-soil start-up (file comment)
  Start start = Start::Settle;
  double duration = 10.0;        ///< [s]
  mbd::IntegratorOptions integrator;  ///< step = the main step h [s]
  mbd::FormulationOptions formulation = roverFormulationOptions();
  double settle_s = 0.2;         ///< soft soil, Start::Settle: start-up phase [s]
  double settle_step = 1e-4;     ///< its step [s]
  double sample_interval = 0.01; ///< history sampling [s]
  double window_s = 0.5;         ///< steady-state window [s]
  double tolerance = 0.02;       ///< steady-state tolerance [-]
  /// Called every simulated second with the time (progress).
  std::function<void(double)> progress;
};

/// One sample of the history.
struct Sample {
  double t = 0.0;
  struct Wheel {
    double normal = 0, traction = 0, resistance = 0, torque = 0, slip = 0, sinkage = 0, drawbar = 0;
    int pass = 1;
    double motor_torque = 0;
  };
  std::vector<Wheel> wheels;
  mbd::Vec3 position = mbd::Vec3::Zero();  ///< main body CoM [m]
  mbd::Quat orientation = mbd::Quat::Identity();
  double rover_slip = 0.0;
  double drawbar_pull = 0.0;  ///< of the prescribed body velocity [N] (0 without)
  double nfd_sample = 0.0;    ///< sample std of the normal forces [N]
  /// Joint limits (mbd::RevoluteStop), one per joint with `limits_deg`, in
  /// joint order: the child's angle relative to the parent about the file's
  /// axis [rad], the penetration past a limit [rad] (0 inside), the signed
  /// stop torque on the child about that axis [N m].
  struct Stop {
    double angle = 0, penetration = 0, torque = 0;
  };
  std::vector<Stop> stops;
};

struct SteadyState {
  bool reached = false;
  double from_s = 0.0, to_s = 0.0;
  std::vector<Sample::Wheel> wheels;  ///< means
  double rover_slip = 0.0, drawbar_pull = 0.0;
  double nfd_sample = 0.0, nfd_population = 0.0;  ///< of the mean normal forces [N]
  std::string criterion;
};

struct SimulationResult {
  std::vector<std::string> wheel_names;
  std::vector<Sample> history;
  SteadyState steady;
  int equations = 0;
  /// The start taken: "quasi-static", "settle" (soft soil) or "design pose"
  /// (rigid ground); a fallback from QuasiStatic to Settle is in notes.
  std::string start;
  double settle_s = 0.0;         ///< the settling phase actually run [s] (0 without)
  std::vector<std::string> notes;
  double simulated_s = 0.0;
  mbd::SimulatorStats stats;
};

/// Runs the model. `desc` is the description it was built from (wheel
/// names, radii, the main body). ComputationError if the state stops being
/// finite.
SimulationResult simulateRover(const RoverDescription& desc, const RoverModel& model, const SimulationOptions& options);

/// Steady-state detection on a history (criterion above).
SteadyState steadyState(const std::vector<Sample>& history, double weight_N, const SimulationOptions& options);

}  // namespace rover::description
