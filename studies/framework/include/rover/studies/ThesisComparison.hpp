#pragma once
/// \file ThesisComparison.hpp
/// `thesis_comparison.csv`: one row per number or trend the thesis states,
/// beside ours. Columns: item,thesis_value,our_value,unit,relative_difference,note.
///
/// - A number: relative_difference = (our - thesis) / |thesis| (empty when the
///   thesis value is 0 or either value is not finite).
/// - A trend: thesis_value and our_value are 1 (holds) or 0 (does not); the
///   note begins with "trend:" and says what was compared (use trendRow()).
/// - A calibration target says "calibration target" in its note (use
///   calibrationRow()): it is reported for completeness, not as a prediction.

#include <filesystem>
#include <string>
#include <vector>

namespace rover::study {

struct ThesisComparisonRow {
  std::string item;     ///< what is compared, e.g. "max slope, CoM forward + 60 N m"
  double thesis_value;  ///< the thesis's number (SI or the unit named below)
  double our_value;     ///< ours, same unit
  std::string unit;     ///< "N", "deg", "1" (dimensionless), "-" (trend)
  std::string note;     ///< where the thesis states it (thesis L<line>) and what differs
};

/// A trend row: thesis 1 (the thesis states it holds), ours 1 if it holds in our run.
ThesisComparisonRow trendRow(std::string item, bool holds_in_ours, const std::string& what_was_compared);
/// A number the model was calibrated on: the note starts "calibration target".
ThesisComparisonRow calibrationRow(std::string item, double thesis_value, double our_value, std::string unit,
                                   const std::string& note);

/// (our - thesis) / |thesis|; NaN when undefined.
double relativeDifference(double thesis_value, double our_value);

/// Writes `file` atomically (temp + rename) with the columns above.
void writeThesisComparison(const std::filesystem::path& file, const std::vector<ThesisComparisonRow>& rows);

/// Reads a file written by writeThesisComparison: the one reader (the
/// Chapter 4 table and the study report use it). InputError (file, line,
/// column) when a column is missing or a value is neither a number nor "nan".
/// relative_difference is not read: it is recomputed from the two values
/// (relativeDifference), so there is one definition.
std::vector<ThesisComparisonRow> readThesisComparison(const std::filesystem::path& file);

/// x with 4 significant digits (printf %.4g; "nan", "inf" as printf gives
/// them): the precision of the Chapter 4 table, for numbers in notes.
std::string fourDigits(double x);

/// The one definition of a trend row: its note begins with "trend:" (trendRow).
bool isTrend(const ThesisComparisonRow& row);

}  // namespace rover::study
