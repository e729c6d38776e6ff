#pragma once
/// \file RoverRuns.hpp
/// Dynamic runs of a 3-D rover description for the Chapter 4 studies
/// (calibrate_rcp, max_slope_vs_nfd, ...): one run with the settings of the
/// `rover_sim` tool (README "rover_sim"), and the steepest slope a rover
/// climbs below a slip limit, found by bisection on the slope angle
/// (Section 4.5.2, L982: "the slope angle was increased until the rover was
/// unable to complete the manoeuvre without exceeding the maximum admissible
/// slip" of 90 %).
///
/// Settings copied from rover_sim so a study point and a `rover_sim` run of
/// the same description agree: 1 ms main step after a 0.2 s settling phase at
/// 0.1 ms (or, opt-in, the quasi-static at-rest start), corrector absolute
/// tolerance 1e-12, Azimi damping 600 N s/m when
/// the soil file gives none, speed regularization 1 mm/s (0.02 m/s at rest),
/// steady state by the 0.5 s window criterion of RoverSimulation.hpp.

#include <filesystem>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::study::chapter4 {

/// Speed regularization v_eps of the wheel-soil model in the driving runs
/// (rover_sim's value) and at rest [m/s] (README "rover_sim").
inline constexpr double kDrivingSpeedRegularization = 1e-3;
inline constexpr double kAtRestSpeedRegularization = 0.02;

/// Stall threshold, in units of the speed regularization v_eps (Climb::stalled,
/// RunCheck::stalled): the stalled state sits at 0.81-0.83 v_eps, the slowest
/// climbs below the thesis's 90 % slip limit at over 5 v_eps (0.1 x the RCP's
/// 70 mm/s rim speed).
inline constexpr double kStallSpeedFactor = 2.0;
/// Whether a steady state at `slip` is a stall (Climb::stalled) for a rover
/// of mean rim speed `rim_speed` [m/s] under speed regularization `v_eps` [m/s].
bool isStall(double slip, double rim_speed, double v_eps);
/// isStall() for a driving run of `desc` (runRover's v_eps,
/// kDrivingSpeedRegularization, and the description's mean rim speed).
bool isStall(double slip, const description::RoverDescription& desc);

struct RoverRunOptions {
  double duration_s = 4.0;    ///< simulated time of one run [s]
  double step_s = 1e-3;       ///< main step [s]
  /// Soft-soil start-up (RoverSimulation.hpp): the design pose with the
  /// settling phase (default, as rover_sim) or the quasi-static at-rest pose.
  description::SimulationOptions::Start start = description::SimulationOptions::Start::Settle;
  double settle_s = 0.2;      ///< settling phase [s] (Start::Settle or its fallback)
  double settle_step_s = 1e-4;
  double window_s = 0.5;      ///< steady-state window [s]
  /// Prescribed main-body speed along the travel [m/s] (the winch of the
  /// drawbar-pull tests, L1300; drawbar pull = its constraint force); NaN: free.
  double body_velocity = std::numeric_limits<double>::quiet_NaN();
};

/// A soil file for the wheels of `desc` (widths checked) with the rover_sim
/// default damping c_z = 600 N s/m when the file gives none.
terra::Soil loadRoverSoil(const std::filesystem::path& file, const description::RoverDescription& desc);
/// `soil` with rover_sim's start-up damping c_z = 600 N s/m when it gives
/// none (Eq. 3.9; it vanishes at steady state).
terra::Soil withRoverDamping(terra::Soil soil);

/// One run on soft soil. `at_rest`: the motors held at zero rate (the
/// default configuration standing on flat ground, L2074).
description::SimulationResult runRover(const description::RoverDescription& desc, const terra::Soil& soil,
                                       const description::TerrainSpec& terrain, bool at_rest,
                                       const RoverRunOptions& options);

/// What makes a run a steady state of the rover standing or driving on all of
/// its wheels (the calibration's validity constraint, calibrate_rcp). The
/// engine's RCP has no body-ground contact, and a lifted wheel's bogie can
/// turn at a constant rate: such a run can meet the window criterion while it
/// is not the thesis's six-wheeled rover.
struct RunValidity {
  /// Every wheel's steady mean normal force at least this fraction of the
  /// mean wheel load (the mean of the six steady normal forces) [-].
  double min_load_fraction = 0.10;
  /// The main body's mean pitch over the steady span at most this [deg]
  /// (relative to the terrain: a slope tilts gravity, not the ground).
  double max_pitch_deg = 10.0;
};

/// The validity measures of one run (over its steady span, or the last
/// window when no steady state was reached).
struct RunCheck {
  bool steady = false;
  double min_normal_N = 0.0;   ///< smallest steady mean normal force [N]
  double mean_normal_N = 0.0;  ///< mean of the steady mean normal forces [N]
  double pitch_deg = 0.0;      ///< mean body pitch, nose up > 0 [deg]
  /// A driving run's steady state is a stall (isStall, docs/dig_in.md): the
  /// wheels spin at full rate while the rover stands at ~0.8 v_eps. Not the
  /// thesis's climb at 99 % slip, so not a valid run (a calibration that
  /// took it for one fitted the 87 % slip of Table 4.5 case 2 with it).
  bool stalled = false;
  bool loaded(const RunValidity& v) const { return min_normal_N >= v.min_load_fraction * mean_normal_N; }
  bool level(const RunValidity& v) const { return std::abs(pitch_deg) <= v.max_pitch_deg; }
  bool valid(const RunValidity& v) const { return steady && !stalled && loaded(v) && level(v); }
  /// 0 for a valid run, > 0 otherwise, continuous in the loads and the pitch
  /// (a penalty an optimizer can descend): (1 - min / (fraction x mean))^+ +
  /// (|pitch| / max - 1)^+ + (1 if not steady) + (1 if stalled).
  double violation(const RunValidity& v) const;
};
RunCheck checkRun(const description::SimulationResult& result);

/// Body pitch about the lateral axis z (x forward, y up) [deg]: the angle of
/// the body's x axis above the terrain's x-z plane.
double pitchDeg(const mbd::Quat& orientation);
/// Mean pitchDeg of the samples with from_s <= t <= to_s (1e-9 s slack);
/// NaN when there are none.
double meanPitchDeg(const std::vector<description::Sample>& history, double from_s, double to_s);

/// Steady-state rover slip and sample NFD of one uphill run at `slope_deg`.
struct SlopeRun {
  double slope_deg = 0.0;
  double slip = 0.0;         ///< steady-state rover slip [-]
  double nfd_sample_N = 0.0;  ///< 1/(p-1) std of the steady mean normal forces [N]
  bool steady = false;
  RunCheck check;             ///< validity measures
  std::vector<double> normal_N;  ///< steady mean normal force per wheel [N]
};
SlopeRun runSlope(const description::RoverDescription& desc, const terra::Soil& soil, double slope_deg,
                  const RoverRunOptions& options);

struct SlopeSearch {
  /// Failure: steady slip >= this (L982), or below -1 (the body faster than
  /// twice its rims: the rover tipped over or tumbled, no climb).
  double slip_limit = 0.9;
  double lo_deg = 6.0;          ///< bracket [deg]
  double hi_deg = 19.5;
  double tolerance_deg = 0.6;   ///< stop when the bracket is this narrow
  int parallel = 2;             ///< slopes run at once per round (threads)
  /// When set, a run climbs only if it is also valid (RunValidity: steady,
  /// every wheel loaded, body level): a rover that lifts a wheel or tips on
  /// the slope has not climbed it (calibrate_rcp). Unset (the default): the
  /// slip criterion alone, as max_slope_vs_nfd uses it.
  std::optional<RunValidity> require_valid;
};

struct SlopeLimit {
  /// Steepest slope with slip < limit [deg]: inside the final bracket, the
  /// slope where the line through its two (slope, slip) ends crosses the
  /// limit (a continuous function of the design, which bisection's bracket
  /// end alone is not: an optimizer needs that). At a bracket end of the
  /// search interval when not bracketed.
  double max_slope_deg = 0.0;
  double lo_deg = 0.0, hi_deg = 0.0;  ///< final bracket: slip(lo) < limit <= slip(hi)
  double slip_lo = 0.0, slip_hi = 0.0;
  bool bracketed = false;  ///< false: even lo_deg fails, or hi_deg is climbed
  std::vector<SlopeRun> runs;  ///< every run, in order
};

/// Bisection (with `parallel` interior probes per round: the bracket shrinks
/// by parallel + 1 per round) on the slope angle with dynamic runs. Assumes
/// the slip rises with the slope; if the probes are not monotone, the new
/// bracket is the lowest failing probe and the highest passing one below it.
SlopeLimit maxClimbableSlope(const description::RoverDescription& desc, const terra::Soil& soil,
                             const SlopeSearch& search, const RoverRunOptions& options);

}  // namespace rover::study::chapter4
