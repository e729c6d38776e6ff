#pragma once
/// \file Chapter3Study.hpp
/// What the Chapter 3 studies share (studies/alpha_sweep, radius_sweep,
/// com_sweep, juno_configurations, alpha_optimum, com_optimum): the soil
/// variants of a base soil (Section 3.4.3, Fig. 3.4), the run options of the
/// torque-driven run (Section 3.4.3) and of the coupled drawbar-pull run
/// (Section 3.5) from the study parameters, the rover files, the per-soil
/// curves of a results table, the trend-agreement and key-number files, and
/// the check of an NLopt optimum against a fine sweep.
///
/// Why here and not in optimize/design: these helpers read study parameters
/// (Parameters) and write into a study's output directory (Report), so they
/// sit on the study framework; the models they call (ModelComparison,
/// TrendAgreement, the optimizers) stay in optimize/design, testable without
/// the framework.
///
/// Parameters are declared in the order the studies list them: the order is
/// part of a study's fingerprint (meta.json) and of its --list-params table.

#include <array>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rover/core/Csv.hpp"
#include "rover/core/Plot.hpp"
#include "rover/optimize/design/TrendAgreement.hpp"
#include "rover/optimize/sweep/ResultFile.hpp"
#include "rover/optimize/sweep/Sweep.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"
#include "rover/rovers/PredictiveModel.hpp"
#include "rover/studies/Parameters.hpp"
#include "rover/studies/Study.hpp"

namespace rover::study::chapter3 {

// ---------------------------------------------------------------- parameters

/// Declares "soil" (text, default "table3_1" = Table 3.1, described by
/// `soil_meaning`), then "kc_factors" and "kphi_factors" (paired factors of
/// the soil variants; defaults (1, 1), (20, 1), (1, 0.5), (1, 2), (20, 0.5):
/// k_c/b is ~1 % of k_phi for Table 3.1, so k_c must change a lot to matter).
void declareSoilVariants(Parameters& p, const std::string& soil_meaning);

/// Declares the torque trapezoid of Section 3.4.3: "torque_peak" (11 N m),
/// "torque_times" (1, 2, 12, 13 s), "window" (2.5, 12 s), "step" (1 ms).
void declareTorqueRun(Parameters& p);

/// The options of simulateTorqueDriven from those parameters (alpha left at
/// 1; the run ends at the end of the window). InputError when torque_times
/// is not 4 increasing times or the window is not inside the torque.
rovers::TorqueRunOptions torqueRunOptions(const Parameters& p);

/// Declares the timing of the drawbar-pull run of Section 3.5: "t_end"
/// (5 s), "window" (1 s, at the end of the run), "step" (1 ms).
void declareDrawbarRun(Parameters& p);

/// The options of simulateCoupledDrawbarPull from "omega" (declared by the
/// study) and the timing parameters; the slip is left to the caller.
/// InputError when t_end is shorter than the ramp plus the window.
rovers::DrawbarRunOptions drawbarRunOptions(const Parameters& p);

// --------------------------------------------------------- rovers and soils

/// One rover file on the soil variants of one base soil.
struct RoverOnSoils {
  std::filesystem::path rover_file;
  std::filesystem::path soil_file;
  rovers::RoverDescription rover;
  std::vector<std::string> soils;  ///< variant labels, in the order of the factor pairs
  /// The predictive model's contact of the rover with each variant (c_z and
  /// v_eps from the rover file), by label.
  std::map<std::string, rovers::SoilContact> contacts;

  /// The files read, for Plan::inputs.
  std::vector<std::filesystem::path> inputs() const { return {rover_file, soil_file}; }
  /// The sweep dimension "soil" over the variant labels.
  opt::Dimension soilDimension() const { return opt::texts("soil", soils); }
  /// The contact for the point's "soil".
  const rovers::SoilContact& contact(const opt::Point& x) const { return contacts.at(x.text("soil")); }
};

/// Loads parameter "rover" (data/rovers/ name or path), then "soil"
/// (data/soils/) and its variants (opt::soilVariants, labelled from the soil
/// file's stem). InputError for bad files or factors.
RoverOnSoils loadRoverOnSoils(const Parameters& p);

/// The rover files of parameter "rovers" (data/rovers/ names or paths) by the
/// name given, each appended to `inputs`. InputError when a name is given
/// twice or a file is bad.
std::map<std::string, rovers::RoverDescription> loadRovers(const Parameters& p,
                                                           std::vector<std::filesystem::path>& inputs);

/// The planar rover of the rover file `name` (data/rovers/ name or path).
rovers::PlanarRoverParameters loadRoverParameters(const std::string& name);

// ------------------------------------------------------------------ reports

/// The curves of a results table per soil against one column `x`: the ok
/// rows of each soil, sorted by x (opt::seriesOf with group "soil").
class SoilCurves {
 public:
  SoilCurves(const CsvTable& results, std::string x);
  /// The soils with at least one ok row, in order of first appearance.
  const std::vector<std::string>& soils() const { return soils_; }
  opt::XY xy(const std::string& soil, const std::string& y) const;
  /// The curve of column y for `soil`, with a legend title and a dash type.
  PlotSeries operator()(const std::string& soil, const std::string& y, std::string title, int dash) const;

 private:
  const CsvTable& results_;
  std::string x_;
  std::vector<std::string> soils_;
};

/// "front" (wheel 1) or "rear" (wheel 2).
const char* wheelName(int wheel);

/// Figs. 3.4 and 3.5: the tangential force of wheel 1 or 2 of every soil,
/// predictive F_u (Eq. 3.21, solid) and observative lambda_u at the
/// predictive acceleration (Eq. 3.19, dashed), and lambda_u at the applied
/// torque (Eq. 3.14, dotted; one curve: it needs no soil), against the
/// curves' x. ylabel "Tangential force [N]"; the caller sets extra and the
/// legend.
PlotSpec tangentialForcePlot(const SoilCurves& curves, int wheel, std::string title, std::string xlabel);

/// The indicator-quantity pairs of the torque-driven comparison: lambda_u
/// at the predictive acceleration (Eq. 3.19) and at the applied torque
/// (Eq. 3.14) against F_u and against the slip, front and rear.
std::vector<opt::TrendPair> torqueTrendPairs();

/// Writes <dir>/trend_agreement.csv: the rank correlation per soil of each
/// pair over the ok rows (opt::trendAgreement, group "soil").
void writeTrendAgreement(const Report& r, const std::vector<opt::TrendPair>& pairs);

/// The rows of key_numbers.csv: soil, quantity, value.
class KeyNumbers {
 public:
  KeyNumbers();
  void add(const std::string& soil, const std::string& quantity, double value);
  /// Writes <dir>/key_numbers.csv atomically.
  void write(const Report& r) const;

 private:
  std::ostringstream csv_;
};

// ------------------------------------------------------------------- optima

/// An NLopt optimum next to the best point of a fine sweep of the same
/// variable: they agree when they are within one grid step.
struct SweepCheck {
  double optimum = 0.0;
  double optimum_objective = 0.0;
  double grid = 0.0;            ///< best grid point
  double grid_objective = 0.0;
  double step = 0.0;            ///< grid step, in the variable in which the grid is even
  double difference = 0.0;      ///< |optimum - grid| in that same variable
};

/// Column names of the six fields of SweepCheck, in their order.
using SweepCheckNames = std::array<const char*, 6>;

/// The six names, then "within_resolution".
std::vector<std::string> sweepCheckColumns(const SweepCheckNames& names);
/// The six values, then within_resolution = 1 when difference <= step, else 0.
opt::Outputs sweepCheckOutputs(const SweepCheckNames& names, const SweepCheck& check);

}  // namespace rover::study::chapter3
