#include "rover/studies/Study.hpp"

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <numeric>

#include "rover/core/Error.hpp"

#ifndef ROVER_DATA_DIR
#error "ROVER_DATA_DIR must name the data directory (set by studies/CMakeLists.txt)"
#endif

namespace rover::study {

namespace {
std::vector<std::unique_ptr<Study>>& registry() {
  static std::vector<std::unique_ptr<Study>> studies;  // function-local: safe during static initialization
  return studies;
}
}  // namespace

bool registerStudy(std::unique_ptr<Study> study) {
  registry().push_back(std::move(study));
  return true;
}

const std::vector<std::unique_ptr<Study>>& registeredStudies() { return registry(); }

const Study* findStudy(std::string_view name) {
  for (const auto& s : registry())
    if (s->info().name == name) return s.get();
  return nullptr;
}

namespace {
std::filesystem::path& runJournalPath() {
  static std::filesystem::path path;
  return path;
}
}  // namespace

const std::filesystem::path& runJournal() { return runJournalPath(); }
void detail::setRunJournal(std::filesystem::path journal) { runJournalPath() = std::move(journal); }

std::filesystem::path dataDirectory() {
  if (const char* env = std::getenv("ROVER_DATA_DIR"); env && *env) return env;
  return ROVER_DATA_DIR;
}

std::filesystem::path dataFile(std::string_view subdir, std::string_view name, std::string_view extension) {
  const bool is_path = name.find('/') != std::string_view::npos ||
                       (name.size() >= extension.size() && name.substr(name.size() - extension.size()) == extension);
  const std::filesystem::path path =
      is_path ? std::filesystem::path(name) : dataDirectory() / subdir / (std::string(name) + std::string(extension));
  // A directory opens and reads as empty: it would fail as a file without
  // its first field, naming the wrong fault.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string(), 0, "", "is a directory, not a " + std::string(extension) + " file");
  return path;
}

void Report::plot(const std::string& name, const PlotSpec& spec) {
  writePlotScript(dir_, name, spec);
  plots_.push_back(name);
}

std::vector<std::string> Report::drawPlots() const {
  const std::vector<std::string> failed = drawPlotScripts(dir_, plots_);
  if (plots_available_)
    for (const std::string& name : failed)
      std::cerr << "warning: gnuplot failed on " << (dir_ / (name + ".gp")).string() << '\n';
  return failed;
}

void Report::plotCurves(const std::string& name, const CurveSelection& selection, std::string title, std::string xlabel,
                        std::string ylabel) {
  PlotSpec spec;
  spec.title = std::move(title);
  spec.xlabel = std::move(xlabel);
  spec.ylabel = std::move(ylabel);
  spec.series = curves(results_, selection);
  plot(name, spec);
}

std::vector<PlotSeries> curves(const CsvTable& results, const CurveSelection& sel) {
  const std::size_t cx = results.column(sel.x), cy = results.column(sel.y), cstatus = results.column("status");
  const std::size_t cs = sel.series.empty() ? 0 : results.column(sel.series);
  std::vector<std::pair<std::size_t, std::string>> where;
  for (const auto& [col, value] : sel.where) where.emplace_back(results.column(col), value);

  std::vector<std::string> keys;
  std::vector<std::vector<std::pair<double, double>>> points;
  for (const auto& row : results.rows()) {
    if (row.fields[cstatus] != "ok") continue;
    if (!std::all_of(where.begin(), where.end(), [&](const auto& w) { return row.fields[w.first] == w.second; }))
      continue;
    const std::string key = sel.series.empty() ? std::string() : row.fields[cs];
    auto it = std::find(keys.begin(), keys.end(), key);
    if (it == keys.end()) {
      keys.push_back(key);
      points.emplace_back();
      it = keys.end() - 1;
    }
    points[static_cast<std::size_t>(it - keys.begin())].emplace_back(results.number(row, cx), results.number(row, cy));
  }
  std::vector<PlotSeries> series;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    auto& p = points[k];
    std::stable_sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    PlotSeries s;
    s.dash = 1 + static_cast<int>(k / 8);  // gnuplot cycles 8 colours: dash the next 8
    s.title = sel.label ? sel.label(keys[k]) : (sel.series.empty() ? sel.y : sel.series + " = " + keys[k]);
    for (const auto& [x, y] : p) {
      s.x.push_back(x);
      s.y.push_back(y);
    }
    series.push_back(std::move(s));
  }
  return series;
}

}  // namespace rover::study
