#pragma once
/// \file Csv.hpp
/// CSV conventions of the project: a header row whose names carry units
/// (`drawbar_pull_N`), numbers written with round-trip precision, comment lines
/// starting with '#', and reading that reports file, line and column of a fault.

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace rover {

/// Shortest text that reads back to exactly `x` ("nan", "inf", "-inf" for the
/// non-finite values).
std::string formatNumber(double x);

/// Quotes a field when it contains a comma, a quote or leading/trailing space.
/// Newlines are replaced by spaces (a CSV row is one line).
std::string csvField(std::string_view text);

/// Writes one row of already-formatted fields, joined by commas, plus '\n'.
void writeCsvRow(std::ostream& out, const std::vector<std::string>& fields);

/// Splits one CSV line into fields (double-quoted fields with "" escapes).
/// Throws InputError(file, line) on an unterminated quote.
std::vector<std::string> splitCsvLine(std::string_view line, const std::string& file, int line_no);

/// Parses a number from a whole field (surrounding spaces allowed). Returns
/// false if the field is not exactly one finite number.
bool parseNumber(std::string_view text, double& value);

/// One data row with the 1-based line it came from.
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

/// A CSV file read into memory: header, rows, and typed access that throws
/// InputError(file, line, column, ...) on a bad field.
class CsvTable {
 public:
  /// Reads a file. Blank lines and lines whose first non-space character is
  /// '#' are skipped; the first remaining line is the header; every row must
  /// have as many fields as the header.
  static CsvTable read(const std::filesystem::path& path);
  /// Same, from text (`source` names it in error messages).
  static CsvTable parse(std::string_view text, std::string source);

  const std::string& source() const { return source_; }
  int headerLine() const { return header_line_; }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<CsvRow>& rows() const { return rows_; }

  bool hasColumn(std::string_view name) const;
  /// Index of a column; throws InputError "missing column" at the header line.
  std::size_t column(std::string_view name) const;
  /// The number in `row` at column `col`; throws InputError naming the line
  /// and the column when it is not a finite number.
  double number(const CsvRow& row, std::size_t col) const;
  /// Like number(), but an empty, "nan" or "-nan" cell is NaN: a results
  /// file's quantity that was not computed (no steady state, no dynamic run).
  double numberOrNaN(const CsvRow& row, std::size_t col) const;
  /// Like number(), for an integer value.
  long integer(const CsvRow& row, std::size_t col) const;

 private:
  std::string source_;
  int header_line_ = 0;
  std::vector<std::string> columns_;
  std::vector<CsvRow> rows_;
};

/// Parses a comma-separated list of numbers given on the command line.
/// Throws InputError naming `what` (e.g. "--slip") on an empty list or a bad
/// entry ("must be finite" for inf and nan).
std::vector<double> parseNumberList(std::string_view text, std::string_view what);

}  // namespace rover
