#pragma once
/// \file StagedRuns.hpp
/// Dynamic runs of a 3-D rover whose bogie torque changes in stages during the
/// motion (Sections 4.7-4.9: T = 0 -> 20 -> 50 N m on a slope, Table 4.5,
/// Figs. 4.28-4.29; 0 -> 16 -> 32 N m during a drawbar-pull test, Fig. 4.32,
/// Table 4.7), shared by the studies bogie_torque_slopes, online_actuation and
/// dbp_experiments.
///
/// Torque program. Stage k starts at start_s[k] (start_s[0] = 0); from there
/// the torque goes linearly, over ramp_s, from the previous stage's value to
/// torque_Nm[k] and is held until the next stage starts (stage 0 holds
/// torque_Nm[0] from t = 0). The thesis says only "increased gradually"
/// (L1218), so the ramp is a parameter of each study. It is applied to every
/// `[[internal_torques]]` of the description (the RCP's two side-bogie
/// torques, rcp.toml: > 0 moves load from the middle to the front wheels) as
/// magnitude max |T| times a piecewise-linear time shape.
///
/// Steady state per stage (documented criterion): RoverSimulation's window
/// criterion (consecutive windows of window_s, every wheel's mean normal force
/// within 2 % of the mean wheel load and the rover slip within 0.02 from each
/// window to the next, to the end) applied to the samples of the stage's hold
/// phase only, [start_s[k] + ramp_s, start_s[k+1]) (stage 0: from the end of
/// the settling phase); means from the first qualifying window to the end of
/// the stage, or over the stage's last window when none qualifies (steady =
/// false). A stage whose mean normal force of some wheel is below 2 % of the
/// mean wheel load has a wheel off the ground (wheels_loaded = 0): without
/// joint stops such a "steady" state can be a bogie turning at a constant rate
/// (README "Chapter 4 reproduced"); with the rcp.toml bogie stops the bogie
/// rests on its stop instead (columns stops_engaged: joints whose mean
/// penetration over the span is > 0, stop_torque_Nm: the largest |mean stop
/// torque|; history rows: at the sample). A stage is
/// `valid` (a steady state of the rover driving on its six wheels) when it is
/// steady, every wheel is loaded and the mean body pitch over the averaging
/// span is below 30 deg in magnitude (above, the body has tipped over: the
/// model has no body-ground contact); studies compare only valid stages in
/// their trends.
///
/// Quasi-static column (optional, cheap): rover::quasistatic::solveQuasiStatic
/// of the same description, terrain, soil and prescribed body velocity with
/// the time shapes read at the end of each stage; where the quasi-static model
/// has no steady state (a wheel lifts off, the rover cannot climb) qs_ok = 0
/// and the qs_* columns are NaN.
///
/// Results rows. Each scenario is run once (thread-safe, shared by its rows,
/// std::shared_future), and the sweep lists, for every scenario, one `stage`
/// row per stage (the steady means, the quasi-static values) and one
/// `history` row per history_interval (the sample nearest that time), all
/// with the same columns (stagedOutputs()); a column that does not apply to
/// a row kind is NaN. Rows are ordered stage rows first, stage-major, so the
/// first points start every scenario at once.

#include <memory>
#include <string>
#include <vector>

#include "rover/core/Csv.hpp"
#include "rover/core/Plot.hpp"
#include "rover/optimize/sweep/SweepRunner.hpp"
#include "rover/rovers/description/RoverDescription.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::study::chapter4 {

struct TorqueProgram {
  std::vector<double> start_s;    ///< stage starts [s], start_s[0] = 0, increasing
  std::vector<double> torque_Nm;  ///< torque held in each stage [N m]
  double ramp_s = 1.0;            ///< linear ramp at each stage start (k >= 1) [s]
  /// The torque at time t [N m].
  double torqueAt(double t) const;
  std::size_t stages() const { return start_s.size(); }
};

/// InputError naming `field` unless: same number of starts and torques (>= 1),
/// start_s[0] = 0, start_s[k] + ramp_s <= start_s[k+1], the last hold phase
/// at least `min_hold_s` long before `duration_s`, ramp_s >= 0.
void checkTorqueProgram(const TorqueProgram& program, double duration_s, double min_hold_s, const std::string& field);

/// `desc` with every internal torque following the program.
description::RoverDescription withTorqueProgram(const description::RoverDescription& desc,
                                                const TorqueProgram& program);

/// One scenario of a staged study.
struct StagedScenario {
  std::string name;                       ///< the results' `scenario` column
  description::RoverDescription desc;     ///< configuration and torque program applied
  terra::Soil soil;                       ///< loadRoverSoil (damping for the start-up)
  description::TerrainSpec terrain;       ///< flat or slope
  TorqueProgram program;
  RoverRunOptions run;                    ///< duration, steps, window, body velocity
  bool quasi_static = true;               ///< add the qs_* columns
};

struct StageState {
  double hold_from_s = 0.0, hold_to_s = 0.0;  ///< the stage's hold phase
  description::SteadyState mean;              ///< steady means (or the last window's)
  bool wheels_loaded = false;                 ///< every wheel's mean normal >= 2 % of the mean load
  bool qs_ok = false;
  std::string qs_error;
  std::vector<double> qs_normal_N;            ///< per wheel
  double qs_nfd_N = 0, qs_slip = 0, qs_drawbar_pull_N = 0;
};

struct StagedRun {
  description::SimulationResult sim;
  std::vector<StageState> stages;
  double weight_N = 0.0;
};

/// Runs the scenario (chapter4::runRover) and evaluates every stage.
StagedRun runStaged(const StagedScenario& scenario);

/// The output columns of every row (stage and history).
std::vector<std::string> stagedOutputs();

/// The sweep of rows described above (texts `row`, `scenario`; numbers
/// `stage`, `t_s`: a stage row's t_s is the end of its hold phase).
opt::Sweep stagedSweep(const std::vector<StagedScenario>& scenarios, double history_interval_s);

/// The evaluator of stagedSweep's points.
opt::Evaluator stagedEvaluator(std::shared_ptr<const std::vector<StagedScenario>> scenarios);

/// A staged study's sweep, outputs and evaluator in `plan` (the three above).
void setStagedPlan(study::Plan& plan, std::shared_ptr<const std::vector<StagedScenario>> scenarios,
                   double history_interval_s);

/// Mean of `values` over the wheels whose name contains `axle` ("front",
/// "middle", "rear"); NaN if none.
double axleMean(const std::vector<std::string>& wheel_names, const std::vector<double>& values,
                const std::string& axle);

/// The `history` rows of `scenario` (status ok) as a plot series of `column`
/// vs t_s, NaN cells left out.
PlotSeries historySeries(const CsvTable& results, const std::string& scenario, const std::string& column,
                         std::string title, int dash = 1);

/// The `stage` rows (status ok) of `scenario`, in stage order.
std::vector<const CsvRow*> stageRows(const CsvTable& results, const std::string& scenario);

/// A trend of a staged study judged over valid stages (or pairs of them) only;
/// its note counts what was left out.
struct ValidTrend {
  int pairs = 0, skipped = 0;
  bool all = true;
  std::string detail;
  void add(bool valid, bool ok, const std::string& d) {
    if (!valid) {
      ++skipped;
      return;
    }
    ++pairs;
    all = all && ok;
    detail += d;
  }
  bool holds() const { return pairs > 0 && all; }
  /// "over N <what> (M left out: <why>);" and the details.
  std::string note(const std::string& what,
                   const std::string& why = "not steady, stalled, a wheel off the ground or the body tipped") const {
    return "over " + std::to_string(pairs) + " " + what + " (" + std::to_string(skipped) + " left out: " + why +
           ");" + detail;
  }
};

/// A number of a results.csv cell, NaN for "nan" or an empty cell.
double cellNumber(const CsvTable& t, const CsvRow& row, const std::string& column);

}  // namespace rover::study::chapter4
