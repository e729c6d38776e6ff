#include "rover/optimize/sweep/ResultFile.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::opt {

namespace {
const char* const kFixed[] = {"id", "seed", "status", "error", "eval_time_s"};

std::string formatSeconds(double s) {
  // Microsecond resolution is all a wall-clock timing carries; it keeps the column short.
  return formatNumber(std::round(s * 1e6) / 1e6);
}

void appendValue(std::string& out, const Value& v) {
  if (const double* x = std::get_if<double>(&v))
    out += formatNumber(*x);
  else
    out += csvField(std::get<std::string>(v));
}

bool parseIndex(std::string_view text, std::size_t& value) {
  if (text.empty()) return false;
  auto res = std::from_chars(text.data(), text.data() + text.size(), value);
  return res.ec == std::errc() && res.ptr == text.data() + text.size();
}
}  // namespace

ResultLayout::ResultLayout(std::vector<std::string> parameters, std::vector<std::string> outputs)
    : parameters_(std::move(parameters)), outputs_(std::move(outputs)) {
  std::set<std::string> seen(std::begin(kFixed), std::end(kFixed));
  for (const auto* names : {&parameters_, &outputs_})
    for (const auto& n : *names) {
      if (n.empty()) throw Error("results layout: empty column name");
      if (std::find(std::begin(kFixed), std::end(kFixed), n) != std::end(kFixed))
        throw Error("results layout: '" + n + "' is a reserved column name");
      if (!seen.insert(n).second) throw Error("results layout: column '" + n + "' appears twice");
    }
}

std::vector<std::string> ResultLayout::columns() const {
  std::vector<std::string> c{"id", "seed"};
  c.insert(c.end(), parameters_.begin(), parameters_.end());
  c.push_back("status");
  c.insert(c.end(), outputs_.begin(), outputs_.end());
  c.push_back("error");
  c.push_back("eval_time_s");
  return c;
}

std::string ResultLayout::header() const {
  std::string h;
  for (const auto& c : columns()) {
    if (!h.empty()) h += ',';
    h += csvField(c);
  }
  h += '\n';
  return h;
}

std::string ResultLayout::prefix(const Point& point) const {
  std::string row = std::to_string(point.id());
  row += ',';
  row += std::to_string(point.seed());
  for (std::size_t k = 0; k < parameters_.size(); ++k) {
    row += ',';
    appendValue(row, point.value(k));
  }
  return row;
}

PointResult ResultLayout::okRow(const Point& point, const Outputs& outputs, double seconds) const {
  // Map the named outputs onto the declared columns; the common case (same
  // order) costs one string comparison per output.
  std::vector<const double*> slot(outputs_.size(), nullptr);
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    std::size_t k = j < outputs_.size() && outputs[j].first == outputs_[j] ? j : outputs_.size();
    if (k == outputs_.size())
      k = static_cast<std::size_t>(std::find(outputs_.begin(), outputs_.end(), outputs[j].first) - outputs_.begin());
    if (k == outputs_.size()) return failedRow(point, "undeclared output '" + outputs[j].first + "'", seconds);
    if (slot[k]) return failedRow(point, "output '" + outputs[j].first + "' given twice", seconds);
    slot[k] = &outputs[j].second;
  }
  for (std::size_t k = 0; k < slot.size(); ++k)
    if (!slot[k]) return failedRow(point, "output '" + outputs_[k] + "' missing", seconds);

  PointResult r{point.id(), false, prefix(point)};
  r.row += ",ok";
  for (const double* x : slot) {
    r.row += ',';
    r.row += formatNumber(*x);
  }
  r.row += ",,";
  r.row += formatSeconds(seconds);
  r.row += '\n';
  return r;
}

PointResult ResultLayout::failedRow(const Point& point, std::string_view error, double seconds) const {
  PointResult r{point.id(), true, prefix(point)};
  r.row += ",failed";
  r.row.append(outputs_.size(), ',');
  r.row += ',';
  r.row += csvField(error.empty() ? std::string_view("failed without a message") : error);
  r.row += ',';
  r.row += formatSeconds(seconds);
  r.row += '\n';
  return r;
}

bool parseResultRow(std::string_view line, std::size_t columns, std::size_t status_column, PointResult& out) {
  std::vector<std::string> fields;
  try {
    fields = splitCsvLine(line, "", 0);
  } catch (const InputError&) {
    return false;
  }
  if (fields.size() != columns || status_column >= columns) return false;
  std::size_t id = 0;
  if (!parseIndex(fields[0], id)) return false;
  const std::string& status = fields[status_column];
  if (status != "ok" && status != "failed") return false;
  out.id = id;
  out.failed = status == "failed";
  out.row.assign(line);
  out.row += '\n';
  return true;
}

void sortResults(std::vector<PointResult>& rows) {
  std::sort(rows.begin(), rows.end(), [](const PointResult& a, const PointResult& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (rows[k].id == rows[k - 1].id) throw Error("results: point id " + std::to_string(rows[k].id) + " appears twice");
}

void writeResultFile(const std::filesystem::path& path, const std::string& header, std::vector<PointResult> rows) {
  sortResults(rows);
  AtomicFile f(path);
  f.stream() << header;
  for (const auto& r : rows) f.stream() << r.row;
  f.commit();
}

std::string Shard::str() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard parseShard(std::string_view text, std::string_view what) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string_view::npos || !parseIndex(text.substr(0, slash), s.index) ||
      !parseIndex(text.substr(slash + 1), s.count) || s.count == 0 || s.index >= s.count)
    throw InputError(std::string(what) + ": expected K/M with 0 <= K < M (e.g. 0/4), got '" + std::string(text) + "'");
  return s;
}

MergedResults mergeShardFiles(const std::vector<ShardFile>& files, std::size_t total) {
  if (files.empty()) throw InputError("merge: no shard files");
  const std::size_t m = files.front().shard.count;
  std::map<std::size_t, std::string> by_index;
  for (const auto& f : files) {
    if (f.shard.count != m)
      throw InputError(f.path.string(), 0, "",
                       "holds shard " + f.shard.str() + " but another file is of " + std::to_string(m) + " shards");
    if (!by_index.emplace(f.shard.index, f.path.string()).second)
      throw InputError(f.path.string(), 0, "",
                       "shard " + f.shard.str() + " given twice (also " + by_index[f.shard.index] + ")");
  }
  for (std::size_t k = 0; k < m; ++k)
    if (!by_index.count(k))
      throw InputError("merge: the result file of shard " + Shard{k, m}.str() + " is missing (run it with --shard " +
                       Shard{k, m}.str() + ")");

  MergedResults merged;
  std::vector<std::string> where(total);  // file:line of each id seen
  std::size_t columns = 0, status_column = 0;
  for (const auto& f : files) {
    const std::string text = readTextFile(f.path);
    std::size_t pos = 0;
    int line_no = 0;
    bool have_header = false;
    while (pos < text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string::npos)
        throw InputError(f.path.string(), line_no + 1, "", "last line is incomplete (no newline)");
      const std::string_view line(text.data() + pos, end - pos);
      pos = end + 1;
      ++line_no;
      if (line.empty()) continue;
      if (!have_header) {
        const std::string header = std::string(line) + '\n';
        if (merged.header.empty()) {
          merged.header = header;
          const auto cols = splitCsvLine(line, f.path.string(), line_no);
          columns = cols.size();
          const auto it = std::find(cols.begin(), cols.end(), "status");
          if (it == cols.end() || cols.front() != "id")
            throw InputError(f.path.string(), line_no, "", "not a sweep results header (needs id and status)");
          status_column = static_cast<std::size_t>(it - cols.begin());
        } else if (header != merged.header) {
          throw InputError(f.path.string(), line_no, "", "header differs from the one of the other shard files");
        }
        have_header = true;
        continue;
      }
      PointResult r;
      if (!parseResultRow(line, columns, status_column, r))
        throw InputError(f.path.string(), line_no, "", "malformed results row");
      const std::string here = f.path.string() + ":" + std::to_string(line_no);
      if (r.id >= total)
        throw InputError(f.path.string(), line_no, "id",
                         std::to_string(r.id) + " is outside the sweep's " + std::to_string(total) + " points");
      if (!f.shard.contains(r.id))
        throw InputError(f.path.string(), line_no, "id",
                         std::to_string(r.id) + " does not belong to shard " + f.shard.str());
      if (!where[r.id].empty())
        throw InputError(f.path.string(), line_no, "id",
                         std::to_string(r.id) + " appears twice (also at " + where[r.id] + ")");
      where[r.id] = here;
      merged.failed += r.failed ? 1 : 0;
      merged.rows.push_back(std::move(r));
    }
    if (!have_header) throw InputError(f.path.string(), 0, "", "empty results file");
  }
  for (std::size_t id = 0; id < total; ++id)
    if (where[id].empty())
      throw InputError("merge: point id " + std::to_string(id) + " is missing (shard " + Shard{id % m, m}.str() +
                       " is incomplete)");
  sortResults(merged.rows);
  return merged;
}

}  // namespace rover::opt
