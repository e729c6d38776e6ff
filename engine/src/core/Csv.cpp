#include "rover/core/Csv.hpp"

#include <limits>

#include <cctype>
#include <charconv>
#include <cmath>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Error.hpp"

namespace rover {

std::string formatNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string csvField(std::string_view text) {
  std::string s(text);
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  bool quote = s.find_first_of(",\"") != std::string::npos ||
               (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

void writeCsvRow(std::ostream& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out << ',';
    out << fields[i];
  }
  out << '\n';
}

std::vector<std::string> splitCsvLine(std::string_view line, const std::string& file, int line_no) {
  std::vector<std::string> fields;
  std::string cur;
  std::size_t i = 0;
  bool in_quotes = false;
  while (i < line.size()) {
    char c = line[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"' && cur.find_first_not_of(' ') == std::string::npos) {
      cur.clear();
      in_quotes = true;
    } else if (c == ',') {
      fields.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
    ++i;
  }
  if (in_quotes) throw InputError(file, line_no, "", "unterminated quoted field");
  fields.push_back(cur);
  return fields;
}

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace

bool parseNumber(std::string_view text, double& value) {
  std::string_view t = trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  double v = 0;
  auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec != std::errc() || res.ptr != t.data() + t.size() || !std::isfinite(v)) return false;
  value = v;
  return true;
}

CsvTable CsvTable::read(const std::filesystem::path& path) {
  return parse(readTextFile(path), path.string());
}

CsvTable CsvTable::parse(std::string_view text, std::string source) {
  CsvTable t;
  t.source_ = std::move(source);
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    std::string_view tl = trim(line);
    if (tl.empty() || tl.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    auto fields = splitCsvLine(line, t.source_, line_no);
    if (t.columns_.empty()) {
      for (auto& f : fields) t.columns_.emplace_back(trim(f));
      t.header_line_ = line_no;
    } else {
      if (fields.size() != t.columns_.size())
        throw InputError(t.source_, line_no, "",
                         "expected " + std::to_string(t.columns_.size()) + " fields (as in the header), found " +
                             std::to_string(fields.size()));
      t.rows_.push_back({line_no, std::move(fields)});
    }
    if (end == text.size()) break;
  }
  if (t.columns_.empty()) throw InputError(t.source_, 0, "", "no header row");
  return t;
}

bool CsvTable::hasColumn(std::string_view name) const {
  for (auto& c : columns_)
    if (c == name) return true;
  return false;
}

std::size_t CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw InputError(source_, header_line_, std::string(name), "missing column");
}

double CsvTable::number(const CsvRow& row, std::size_t col) const {
  double v = 0;
  if (!parseNumber(row.fields.at(col), v))
    throw InputError(source_, row.line, columns_.at(col), "not a finite number: '" + row.fields[col] + "'");
  return v;
}

double CsvTable::numberOrNaN(const CsvRow& row, std::size_t col) const {
  const std::string_view f = trim(row.fields.at(col));
  if (f.empty() || f == "nan" || f == "-nan") return std::numeric_limits<double>::quiet_NaN();
  return number(row, col);
}

long CsvTable::integer(const CsvRow& row, std::size_t col) const {
  std::string_view t = trim(row.fields.at(col));
  long v = 0;
  auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
    throw InputError(source_, row.line, columns_.at(col), "not an integer: '" + row.fields[col] + "'");
  return v;
}

std::vector<double> parseNumberList(std::string_view text, std::string_view what) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (true) {
    std::size_t end = text.find(',', pos);
    std::string_view item = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    double v = 0;
    if (!parseNumber(item, v)) {
      // Name the fault: inf and nan parse as numbers but are refused.
      std::string t(trim(item));
      std::string lower = t.substr(!t.empty() && (t[0] == '+' || t[0] == '-') ? 1 : 0);
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      const bool non_finite = lower == "inf" || lower == "infinity" || lower == "nan";
      throw InputError(std::string(what) + ": '" + t + (non_finite ? "': must be finite" : "' is not a finite number"));
    }
    out.push_back(v);
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return out;
}

}  // namespace rover
