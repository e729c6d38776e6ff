#include "rover/identify/Experiment.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"

namespace rover::ident {

int ExperimentSet::sinkageCount() const {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const Measurement& m) { return m.sinkage.has_value(); }));
}

int ExperimentSet::distinctWidths() const {
  std::set<double> widths;
  for (const auto& m : rows) widths.insert(m.width);
  return static_cast<int>(widths.size());
}

namespace {
constexpr const char* kSlip = "slip";
constexpr const char* kDbp = "drawbar_pull_N";
constexpr const char* kLoad = "normal_load_N";
constexpr const char* kSinkage = "sinkage_m";
constexpr const char* kRadius = "wheel_radius_m";
constexpr const char* kWidth = "wheel_width_m";
constexpr const char* kWeight = "weight";
constexpr const char* kPass = "pass";
const std::vector<std::string> kKnownColumns = {kSlip, kDbp, kLoad, kSinkage, kRadius, kWidth, kWeight, kPass};

bool blank(const std::string& field) { return field.find_first_not_of(" \t\r") == std::string::npos; }
}  // namespace

ExperimentSet parseExperiments(std::string_view text, const std::string& source, const GeometryDefaults& defaults) {
  const CsvTable table = CsvTable::parse(text, source);
  const int header = table.headerLine();
  std::set<std::string> seen;
  for (const auto& col : table.columns()) {
    if (std::find(kKnownColumns.begin(), kKnownColumns.end(), col) == kKnownColumns.end())
      throw InputError(source, header, col,
                       "unknown column (expected slip, drawbar_pull_N, normal_load_N and optionally sinkage_m, "
                       "wheel_radius_m, wheel_width_m, weight, pass)");
    if (!seen.insert(col).second) throw InputError(source, header, col, "column given twice");
  }
  const std::size_t c_slip = table.column(kSlip);
  const std::size_t c_dbp = table.column(kDbp);
  const std::size_t c_load = table.column(kLoad);
  auto optional = [&](const char* name) -> std::optional<std::size_t> {
    if (table.hasColumn(name)) return table.column(name);
    return std::nullopt;
  };
  const auto c_sink = optional(kSinkage);
  const auto c_radius = optional(kRadius);
  const auto c_width = optional(kWidth);
  const auto c_weight = optional(kWeight);
  const auto c_pass = optional(kPass);
  if (!c_radius && !defaults.radius)
    throw InputError(source, header, kRadius, "missing column and no default wheel radius given (--radius)");
  if (!c_width && !defaults.width)
    throw InputError(source, header, kWidth, "missing column and no default wheel width given (--width)");
  if (defaults.radius && !(*defaults.radius > 0.0)) throw InputError("--radius: must be positive");
  if (defaults.width && !(*defaults.width > 0.0)) throw InputError("--width: must be positive");
  if (table.rows().empty()) throw InputError(source, header, "", "no measurements after the header");

  ExperimentSet set;
  set.source = source;
  for (const CsvRow& row : table.rows()) {
    Measurement m;
    m.line = row.line;
    auto fail = [&](std::size_t col, const std::string& problem) {
      throw InputError(source, row.line, table.columns()[col], problem);
    };
    m.slip = table.number(row, c_slip);
    if (m.slip < -1.0 || m.slip > 1.0) fail(c_slip, "slip " + formatNumber(m.slip) + " is outside [-1, 1]");
    m.drawbar_pull = table.number(row, c_dbp);
    m.normal_load = table.number(row, c_load);
    if (!(m.normal_load > 0.0))
      fail(c_load, "load " + formatNumber(m.normal_load) + " N is not positive (the wheel must press on the soil)");
    if (c_radius) {
      m.radius = table.number(row, *c_radius);
      if (!(m.radius > 0.0)) fail(*c_radius, "radius " + formatNumber(m.radius) + " m is not positive");
    } else {
      m.radius = *defaults.radius;
    }
    if (c_width) {
      m.width = table.number(row, *c_width);
      if (!(m.width > 0.0)) fail(*c_width, "width " + formatNumber(m.width) + " m is not positive");
    } else {
      m.width = *defaults.width;
    }
    if (c_sink && !blank(row.fields[*c_sink])) {
      const double z = table.number(row, *c_sink);
      if (z < 0.0) fail(*c_sink, "sinkage " + formatNumber(z) + " m is negative");
      if (!(z < m.radius))
        fail(*c_sink, "sinkage " + formatNumber(z) + " m is not below the wheel radius " + formatNumber(m.radius) + " m");
      m.sinkage = z;
    }
    if (c_weight) {
      m.weight = table.number(row, *c_weight);
      if (!(m.weight > 0.0)) fail(*c_weight, "weight " + formatNumber(m.weight) + " is not positive");
    }
    if (c_pass) {
      const long p = table.integer(row, *c_pass);
      if (p < 1 || p > 1000) fail(*c_pass, "pass " + std::to_string(p) + " is not in [1, 1000]");
      m.pass = static_cast<int>(p);
    }
    set.rows.push_back(m);
  }
  return set;
}

ExperimentSet readExperiments(const std::filesystem::path& path, const GeometryDefaults& defaults) {
  return parseExperiments(readTextFile(path), path.string(), defaults);
}

std::string formatExperiments(const ExperimentSet& set, std::string_view comment) {
  std::ostringstream o;
  std::istringstream lines{std::string(comment)};
  for (std::string l; std::getline(lines, l);) o << "# " << l << '\n';
  const bool sinkage = set.sinkageCount() > 0;
  const bool weight = std::any_of(set.rows.begin(), set.rows.end(), [](const Measurement& m) { return m.weight != 1.0; });
  const bool pass = std::any_of(set.rows.begin(), set.rows.end(), [](const Measurement& m) { return m.pass != 1; });
  std::vector<std::string> head = {kSlip, kDbp, kLoad};
  if (sinkage) head.push_back(kSinkage);
  head.push_back(kRadius);
  head.push_back(kWidth);
  if (weight) head.push_back(kWeight);
  if (pass) head.push_back(kPass);
  writeCsvRow(o, head);
  for (const auto& m : set.rows) {
    std::vector<std::string> f = {formatNumber(m.slip), formatNumber(m.drawbar_pull), formatNumber(m.normal_load)};
    if (sinkage) f.push_back(m.sinkage ? formatNumber(*m.sinkage) : "");
    f.push_back(formatNumber(m.radius));
    f.push_back(formatNumber(m.width));
    if (weight) f.push_back(formatNumber(m.weight));
    if (pass) f.push_back(std::to_string(m.pass));
    writeCsvRow(o, f);
  }
  return o.str();
}

}  // namespace rover::ident
