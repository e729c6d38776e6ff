#pragma once
/// \file Experiment.hpp
/// Drawbar-pull / slip measurements from a single-wheel test bed or a rover,
/// one steady state per row, in the project's CSV conventions (Csv.hpp):
///
///     # comment lines start with '#'; units are in the column names
///     slip,drawbar_pull_N,normal_load_N,sinkage_m,wheel_radius_m,wheel_width_m,weight
///     0.05,-8.9,150,0.0147,0.175,0.15,1
///
/// Columns (any order; names exact):
///   slip            required  i of Eq. (3.12), in [-1, 1] (negative: braking)
///   drawbar_pull_N  required  F_D = F_t - R_c of Eq. (4.1) per wheel [N], any sign
///   normal_load_N   required  vertical load W on the wheel [N], > 0
///   sinkage_m       optional  measured sinkage z [m], 0 <= z < radius; an empty
///                             cell means "not measured" for that row
///   wheel_radius_m  optional  r [m] > 0; default from the caller (--radius)
///   wheel_width_m   optional  b [m] > 0; default from the caller (--width)
///   weight          optional  relative weight w > 0 of the row: its squared
///                             residuals are multiplied by w (e.g. 1/variance ratio)
///   pass            optional  integer >= 1: the wheel ran in the rut of pass - 1
///                             wheels at the same slip (the multipass soil of
///                             Multipass.hpp, as single_wheel --passes); default 1
/// Any other column is rejected (a misspelt optional column would otherwise be
/// silently ignored). Every fault is an InputError "file:line: field 'col': problem".

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rover::ident {

/// One steady-state measurement (SI).
struct Measurement {
  int line = 0;              ///< 1-based line in the source (0 when synthesized)
  double slip = 0.0;         ///< [-]
  double drawbar_pull = 0.0; ///< [N]
  double normal_load = 0.0;  ///< [N]
  std::optional<double> sinkage;  ///< [m], when measured
  double radius = 0.0;       ///< [m]
  double width = 0.0;        ///< [m]
  double weight = 1.0;       ///< [-]
  int pass = 1;              ///< [-]
};

/// A data set: where it came from and its rows.
struct ExperimentSet {
  std::string source;  ///< file name, for messages
  std::vector<Measurement> rows;

  /// Number of rows with a measured sinkage.
  int sinkageCount() const;
  /// Number of distinct wheel widths (the k_c / k_phi split needs at least 2).
  int distinctWidths() const;
};

/// Wheel geometry used for rows of a file without the geometry columns.
struct GeometryDefaults {
  std::optional<double> radius;  ///< [m]
  std::optional<double> width;   ///< [m]
};

/// Parses and validates experiment CSV text (`source` names it in messages).
/// Throws InputError with file, line and column for: a missing required
/// column, a missing geometry column without a default, an unknown or repeated
/// column, a field that is not a finite number (or not an integer for pass), a
/// slip outside [-1, 1], a load <= 0, a sinkage < 0 or >= the radius, a radius
/// or width <= 0, a weight <= 0, a pass < 1, and a file without data rows.
ExperimentSet parseExperiments(std::string_view text, const std::string& source, const GeometryDefaults& defaults = {});

/// Reads and validates a file (see parseExperiments()).
ExperimentSet readExperiments(const std::filesystem::path& path, const GeometryDefaults& defaults = {});

/// The set in the format above: slip, drawbar_pull_N, normal_load_N, then
/// sinkage_m when any row has one, wheel_radius_m, wheel_width_m, and weight /
/// pass when any row differs from 1. Numbers with round-trip precision;
/// `comment` (may be multi-line) is written first as '#' lines.
std::string formatExperiments(const ExperimentSet& set, std::string_view comment = "");

}  // namespace rover::ident
