#include "rover/studies/ThesisComparison.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::study {

ThesisComparisonRow trendRow(std::string item, bool holds_in_ours, const std::string& what_was_compared) {
  return {std::move(item), 1.0, holds_in_ours ? 1.0 : 0.0, "-", "trend: " + what_was_compared};
}

ThesisComparisonRow calibrationRow(std::string item, double thesis_value, double our_value, std::string unit,
                                   const std::string& note) {
  return {std::move(item), thesis_value, our_value, std::move(unit),
          note.empty() ? std::string("calibration target") : "calibration target; " + note};
}

double relativeDifference(double thesis_value, double our_value) {
  if (!std::isfinite(thesis_value) || !std::isfinite(our_value) || thesis_value == 0.0) return std::nan("");
  return (our_value - thesis_value) / std::abs(thesis_value);
}

void writeThesisComparison(const std::filesystem::path& file, const std::vector<ThesisComparisonRow>& rows) {
  std::ostringstream out;
  writeCsvRow(out, {"item", "thesis_value", "our_value", "unit", "relative_difference", "note"});
  for (const auto& r : rows) {
    const double rel = relativeDifference(r.thesis_value, r.our_value);
    writeCsvRow(out, {csvField(r.item), formatNumber(r.thesis_value), formatNumber(r.our_value), csvField(r.unit),
                      std::isfinite(rel) ? formatNumber(rel) : std::string(), csvField(r.note)});
  }
  writeFileAtomic(file, out.str());
}

std::vector<ThesisComparisonRow> readThesisComparison(const std::filesystem::path& file) {
  const CsvTable t = CsvTable::read(file);
  const std::size_t item = t.column("item"), thesis = t.column("thesis_value"), ours = t.column("our_value"),
                    unit = t.column("unit"), note = t.column("note");
  (void)t.column("relative_difference");  // required, but recomputed from the two values
  const auto numberOrNan = [&t](const CsvRow& row, std::size_t col) {
    const std::string& f = row.fields[col];
    return f == "nan" || f == "-nan" ? std::nan("") : t.number(row, col);
  };
  std::vector<ThesisComparisonRow> rows;
  for (const CsvRow& r : t.rows())
    rows.push_back({r.fields[item], numberOrNan(r, thesis), numberOrNan(r, ours), r.fields[unit], r.fields[note]});
  return rows;
}

std::string fourDigits(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

bool isTrend(const ThesisComparisonRow& row) { return row.note.rfind("trend:", 0) == 0; }

}  // namespace rover::study
