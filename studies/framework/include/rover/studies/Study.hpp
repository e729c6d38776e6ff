#pragma once
/// \file Study.hpp
/// What a study is: a name, a one-line purpose and the thesis figure/table it
/// reproduces; its parameters; a sweep with a thread-safe evaluation; and a
/// report (plots) drawn from the results. A study is one source file:
///
///     struct MyStudy : rover::study::Study {
///       StudyInfo info() const override;             // name, purpose, reproduces
///       void declare(Parameters& p) const override;  // parameters with defaults
///       Plan plan(const Parameters& p) const override;  // sweep + evaluation
///       void report(Report& r) const override;       // plots (optional)
///     };
///     ROVER_STUDY(MyStudy);
///
/// The framework (StudyRunner.hpp) supplies main(): command line, parameter
/// validation, parallel sweep, journal and resume, shards, MPI, results.csv,
/// meta.json and plots. See studies/examples/example_sinkage.cpp.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rover/core/Csv.hpp"
#include "rover/core/Plot.hpp"
#include "rover/optimize/sweep/SweepRunner.hpp"
#include "rover/studies/Parameters.hpp"

namespace rover::study {

struct StudyInfo {
  std::string name;        ///< the command bin/<name> (file studies/<name>.cpp), default output results/<name>
  std::string purpose;     ///< one line
  std::string reproduces;  ///< thesis figure or table, e.g. "Figs. 4.3 and 4.4"; "-" if none
};

/// What plan() returns: the points, the output columns and the evaluation.
struct Plan {
  opt::Sweep sweep;
  std::vector<std::string> outputs;  ///< output column names, with units (drawbar_pull_N)
  /// Thread-safe; throws to fail a point (see opt::Evaluator).
  opt::Evaluator evaluate;
  /// Files the study read (soil files, ...), recorded in meta.json with their hash.
  std::vector<std::filesystem::path> inputs = {};
};

/// Which rows and columns make a set of curves.
struct CurveSelection {
  std::string x;       ///< column for the abscissa
  std::string y;       ///< column for the ordinate
  std::string series;  ///< one curve per distinct value of this column (empty: one curve)
  /// Only rows whose column equals the value (e.g. {"soil", "A"}).
  std::vector<std::pair<std::string, std::string>> where = {};
  /// Curve title from the series value (default: "<series> = <value>").
  std::function<std::string(const std::string&)> label = nullptr;
};

/// Curves from the results: rows with status "ok" and matching `where`, one
/// series per distinct value of `series` (in the order of first appearance),
/// points sorted by x. Throws rover::Error on a missing column.
std::vector<PlotSeries> curves(const CsvTable& results, const CurveSelection& selection);

/// What report() gets: the parameters, the results (results.csv read back,
/// failed points included: filter on the status column) and where to write.
class Report {
 public:
  Report(const Parameters& params, const CsvTable& results, std::filesystem::path dir, bool plots_available,
         bool quiet = false)
      : params_(params), results_(results), dir_(std::move(dir)), plots_available_(plots_available), quiet_(quiet) {}

  const Parameters& params() const { return params_; }
  const CsvTable& results() const { return results_; }
  const std::filesystem::path& dir() const { return dir_; }
  /// True under --quiet: a study prints no summary of its own then.
  bool quiet() const { return quiet_; }
  /// Writes <dir>/<name>.{dat,gp} (rover::writePlotScript). The images
  /// (.png, .svg) follow when report() has returned: the runner draws every
  /// plot of the report with one gnuplot process (drawPlots()). The one
  /// missing-gnuplot warning is the framework's, not repeated per plot.
  void plot(const std::string& name, const PlotSpec& spec);
  /// plot() of study::curves(results(), selection) with a title and axis
  /// labels (with units).
  void plotCurves(const std::string& name, const CurveSelection& selection, std::string title, std::string xlabel,
                  std::string ylabel);
  /// Names of the plots written so far (recorded in meta.json).
  const std::vector<std::string>& plots() const { return plots_; }
  /// Draws every plot written so far with one gnuplot process
  /// (rover::drawPlotScripts); warns on stderr for each failed script when
  /// gnuplot is installed. Returns the names without images.
  std::vector<std::string> drawPlots() const;

 private:
  const Parameters& params_;
  const CsvTable& results_;
  std::filesystem::path dir_;
  bool plots_available_;
  bool quiet_;
  std::vector<std::string> plots_;
};

/// A study. Implementations are stateless (const methods); plan() may load
/// files and must throw InputError for bad parameters or inputs, before
/// anything is written.
class Study {
 public:
  virtual ~Study() = default;
  virtual StudyInfo info() const = 0;
  /// Declares the parameters with their defaults (the framework adds `seed`).
  virtual void declare(Parameters& params) const = 0;
  /// The sweep and its evaluation for validated parameter values.
  virtual Plan plan(const Parameters& params) const = 0;
  /// Plots and other derived files, from the complete results.
  virtual void report(Report& report) const { (void)report; }
};

/// Adds a study to the registry of this executable; returns true.
bool registerStudy(std::unique_ptr<Study> study);
/// Every study linked into this executable, in registration order.
const std::vector<std::unique_ptr<Study>>& registeredStudies();
/// The registered study called `name`, or nullptr.
const Study* findStudy(std::string_view name);

/// Registers a study type (put it once at namespace scope in the study's file).
#define ROVER_STUDY(Type) \
  [[maybe_unused]] static const bool rover_study_##Type##_ = ::rover::study::registerStudy(std::make_unique<Type>())

/// The journal of the run in progress (DIR/results.journal.csv, or the
/// shard's), set by the runner before it calls plan(); empty outside a run
/// (a test calling plan() directly). For a study whose points depend on
/// earlier points (calibrate_rcp replays a deterministic optimizer): its
/// evaluator may read the rows already journaled, which by the time any
/// point is evaluated are this run's or those of the run it resumes (the
/// runner has checked their fingerprint or deleted them).
const std::filesystem::path& runJournal();
namespace detail {
/// Called by the runner (StudyRunner.cpp) only.
void setRunJournal(std::filesystem::path journal);
}  // namespace detail

/// The data directory: $ROVER_DATA_DIR if set, else the source tree's data/.
std::filesystem::path dataDirectory();

/// Resolves a data file given by name or path: a `name` containing '/' or
/// ending in `extension` is a path (as given); otherwise it is
/// dataDirectory()/<subdir>/<name><extension> (e.g. soil "A" ->
/// data/soils/A.toml). InputError when the path is a directory.
std::filesystem::path dataFile(std::string_view subdir, std::string_view name, std::string_view extension);

}  // namespace rover::study
