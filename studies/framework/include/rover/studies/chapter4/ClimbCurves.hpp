#pragma once
/// \file ClimbCurves.hpp
/// Slip-vs-NFD curves of a 3-D rover climbing a plane slope, for the
/// Section 4.10 studies (kphi_effect: Table 4.8 / Fig. 4.35; payload_effect:
/// Fig. 4.36): one climb of a description either with the dynamic model
/// (chapter4::runRover, rover_sim's settings: the reference, the model the
/// thesis used) or with the quasi-static model (quasistatic::solveQuasiStatic,
/// same wheel-soil element, multipass ruts and motors: about 350 times faster,
/// for dense curves), and where a curve first crosses a slip level.
///
/// A climb that fails is a result, not an error: the dynamic rover slides back
/// (steady slip >= 1) or tips (slip < -1); the quasi-static model has no
/// steady state ("cannot climb" / "slides back"). Both are reported as
/// climbed = false with slid_back set for the slide; a quasi-static failure
/// has no NFD (NaN). A dynamic run whose loaded wheels' slip keeps swinging
/// (slipOscillation() >= the limit: a bogie limit cycle or a tumble) is no
/// steady climb either, and a dynamic run that stops with a ComputationError
/// is a failed climb (run_failed). Any other quasi-static ComputationError
/// (a wheel lifting off, Newton) propagates.

#include <limits>
#include <string>
#include <vector>

#include "rover/core/Csv.hpp"
#include "rover/core/Plot.hpp"
#include "rover/optimize/sweep/ResultFile.hpp"
#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/studies/Parameters.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::study::chapter4 {

enum class ClimbModel { Dynamic, QuasiStatic };

/// "dynamic" | "quasi_static" (InputError naming `parameter` otherwise).
ClimbModel parseClimbModel(const std::string& text, const std::string& parameter);
/// The name parseClimbModel() reads.
std::string climbModelName(ClimbModel m);

/// Mean normal force per axle (mean of the wheels whose name contains
/// "front", "middle" or "rear"; NaN for an axle without a wheel).
struct AxleLoads {
  double front = std::numeric_limits<double>::quiet_NaN();
  double middle = std::numeric_limits<double>::quiet_NaN();
  double rear = std::numeric_limits<double>::quiet_NaN();
};
AxleLoads axleMeans(const std::vector<std::string>& wheel_names, const std::vector<double>& values);

struct Climb {
  double slip = std::numeric_limits<double>::quiet_NaN();          ///< steady rover slip [-]
  double nfd_sample_N = std::numeric_limits<double>::quiet_NaN();  ///< 1/(p-1) std (THESIS_CH4 A1) [N]
  /// Steady climb: steady state reached, 0 <= slip < 1, not stalled and
  /// (dynamic) the loaded wheels' slip swinging by less than the oscillation
  /// limit.
  bool climbed = false;
  /// A stall, not a climb: a steady state whose speed along the travel,
  /// (1 - slip) x the mean rim speed, is below kStallSpeedFactor x v_eps of
  /// the wheel-soil model. The model holds a rover whose wheels spin at
  /// full rate on a slope it cannot climb at V ~ 0.8 v_eps (slip 0.9885 on
  /// the RCP at v_eps = 1 mm/s), a state of the low-speed blend, not a climb
  /// at 99 % slip (docs/dig_in.md).
  bool stalled = false;
  /// Dynamic: the run stopped with a ComputationError (the state stopped
  /// being finite while the rover tumbled): a failed climb, slip and NFD NaN.
  bool run_failed = false;
  bool slid_back = false;  ///< no climb: the rover slides back down (slip >= 1, or no quasi-static steady state)
  AxleLoads normal;        ///< steady mean normal forces per axle [N]
  /// Dynamic: slipOscillation() of the run; NaN for the quasi-static model.
  double slip_oscillation = std::numeric_limits<double>::quiet_NaN();
};

// kStallSpeedFactor and isStall(): RoverRuns.hpp.

/// Largest swing (max - min) of a loaded wheel's slip (steady mean normal
/// force at least 5 % of the mean wheel load: an unloaded wheel's slip means
/// nothing) from the start of the steady window to the end of the run: a
/// bogie limit cycle that the window means do not show [-].
double slipOscillation(const description::SimulationResult& run);

/// One uphill climb at `slope_deg` (wheels at the description's motor rates).
Climb climbDynamic(const description::RoverDescription& desc, const terra::Soil& soil, double slope_deg,
                   const RoverRunOptions& options, double oscillation_limit = 0.1);
Climb climbQuasiStatic(const description::RoverDescription& desc, const terra::Soil& soil, double slope_deg);

/// The NFD at which the curve (points sorted by NFD; NaN points dropped)
/// first reaches `level`: linear interpolation between the last point below
/// and the first point at or above it. NaN when no point reaches the level
/// or the first point already does (no crossing inside the range).
double firstCrossing(std::vector<double> nfd, std::vector<double> slip, double level);

/// Least-squares slope of y on x: the slip's sensitivity to the NFD that the
/// Section 4.10 trends compare (NaN with fewer than two distinct x).
double leastSquaresSlope(const std::vector<double>& x, const std::vector<double>& y);

// ---------------------------------------------------------------- the
// slip-vs-NFD curve studies (kphi_effect, payload_effect) share their way of
// varying the NFD, their models and their per-point outputs.

/// Declares `omega`, `payload_x`, `bogie_torques`, `model`, `duration` and
/// `oscillation_limit`. `bogie_torque_why` ends the bogie_torques
/// description: why the study varies the NFD a second way.
void declareClimbCurveParameters(Parameters& p, const std::string& bogie_torque_why);

/// What each point of a curve study runs.
struct ClimbCurveSettings {
  ClimbModel model = ClimbModel::Dynamic;  ///< the primary model
  RoverRunOptions options;                 ///< dynamic runs
  double oscillation_limit = 0.1;          ///< see climbDynamic
};
/// From the parameters declareClimbCurveParameters() declared.
ClimbCurveSettings climbCurveSettings(const Parameters& p);

/// The columns climbOutputs() writes, in order.
std::vector<std::string> climbOutputColumns();
/// One point: the primary model's climb and, beside it, the quasi-static
/// steady state (qs_* columns; NaN with climbed 0 where the quasi-static model
/// has no steady state with every wheel on the ground).
opt::Outputs climbOutputs(const description::RoverDescription& desc, const terra::Soil& soil, double slope_deg,
                          const ClimbCurveSettings& settings);

/// A slip-vs-NFD curve read back from results.csv: the steady climbs of the
/// primary model and of the quasi-static one. A failed climb (slid back,
/// tipped, no steady state) has no meaningful NFD-slip pair: it is counted
/// and plotted at slip 1.
struct ClimbCurve {
  std::vector<double> nfd, slip;        ///< primary model, steady climbs
  std::vector<double> qs_nfd, qs_slip;  ///< quasi-static, steady climbs
  std::vector<double> fail_nfd;         ///< primary model, failed climbs with a finite NFD
  int failed = 0;                       ///< primary model, failed climbs

  /// Adds one row of a table with climbOutputColumns(); returns whether the
  /// primary model's climb is steady (its slip then is slip.back()).
  bool add(const CsvTable& t, const CsvRow& row);
  /// The primary points, the failed climbs at 1 and the quasi-static curve
  /// as a line in NFD order, titled `name` + the model.
  void appendSeries(std::vector<PlotSeries>& series, const std::string& name, const std::string& model) const;
};


}  // namespace rover::study::chapter4
