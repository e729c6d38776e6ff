#pragma once
/// \file Chapter4Table.hpp
/// The README's "Chapter 4 reproduced" table, generated from the studies'
/// results: every <results>/<study>/thesis_comparison.csv (written by
/// writeThesisComparison, ThesisComparison.hpp) becomes rows of one Markdown
/// table with the columns study, item, thesis, ours, unit, relative
/// difference, note. The tool `chapter4_table` prints it and
/// scripts/update_chapter4_table.sh puts it between the README's
/// `<!-- chapter4-table -->` and `<!-- /chapter4-table -->` lines.
///
/// Formatting (so the table reads the same on every machine):
/// - numbers with 4 significant digits (printf %.4g); "n/a" for a value that
///   is not a finite number (a study could not compute it);
/// - trend rows (isTrend: the note begins "trend:"): thesis and ours "yes" or "no",
///   no relative difference;
/// - relative difference in percent with one decimal and a sign ("+0.9 %"),
///   empty when the file leaves it empty (thesis value 0 or not finite);
/// - "|" in a text is escaped as "\|"; studies in name order, rows in file order.

#include <filesystem>
#include <string>
#include <vector>

#include "rover/studies/ThesisComparison.hpp"

namespace rover::study {

/// The rows of one study's thesis_comparison.csv.
struct StudyComparison {
  std::string study;
  std::vector<ThesisComparisonRow> rows;
};

/// Every <results_dir>/<study>/thesis_comparison.csv, in study-name order.
/// InputError when results_dir is not a directory or holds none.
std::vector<StudyComparison> readChapter4Results(const std::filesystem::path& results_dir);

/// The Markdown table (header, separator, one line per row, final newline).
std::string chapter4Table(const std::vector<StudyComparison>& studies);

}  // namespace rover::study
