#pragma once
/// \file Plot.hpp
/// Figures like the thesis's, drawn by gnuplot (Debian's gnuplot-nox) when it
/// is installed: one curve per series, axis labels with units, a legend.
/// writePlotScript() writes <dir>/<name>.dat (the data, gnuplot blocks) and
/// <name>.gp (the script, starting with `reset`, so that it runs on its own
/// with `gnuplot NAME.gp` and inherits nothing from a script run before it in
/// the same process); drawPlotScripts() draws any number of them with ONE
/// gnuplot process (`gnuplot a.gp b.gp ...`), producing <name>.png and
/// <name>.svg. A gnuplot start costs ~53 M instructions and the pngcairo
/// terminal's font set-up ~35 M more per process, of ~440 M for one of
/// rover_sim's figures (README, Conventions: Plots), so a tool or study
/// collects its figures and draws them once, at the end of the run.
/// writePlot() and writePlots() do both steps. Without gnuplot they print
/// one warning line and return false; callers carry on.
/// Images are atomic like every other output: gnuplot runs in a private
/// temporary directory inside `dir` (the .dat files linked in), and each
/// image is renamed into `dir` only after gnuplot exited successfully, so a
/// failed or interrupted drawing leaves no empty or half-written PNG/SVG. A
/// script that fails loses its figure only: the batch is then redrawn one
/// script per process, as if drawn one by one, and a failed figure's older
/// images are removed (they would not match the new data).
/// gnuplot is started with posix_spawnp and an argument vector (absolute
/// script paths), no shell: nothing in a path is interpreted. Titles, labels
/// and file names are written into the script as single-quoted gnuplot
/// strings, which gnuplot takes literally (double-quoted ones would run
/// `backquoted` commands); newlines in them become spaces.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rover {

struct PlotSeries {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  /// gnuplot style: "linespoints" (default), "lines", "points".
  std::string style = "linespoints";
  /// Dash type: 1 solid (default), 2 dashed, ...
  int dash = 1;
};

struct PlotSpec {
  std::string title;
  std::string xlabel;  ///< with units, e.g. "Normal force F_n [N]"
  std::string ylabel;
  std::vector<PlotSeries> series;
  std::string legend_position = "top left";
  /// Optional extra gnuplot commands (e.g. "set yrange [0:*]").
  std::vector<std::string> extra;
};

/// Path of the gnuplot program, or empty when it is not installed.
std::string gnuplotProgram();

/// Writes <dir>/<name>.dat and <name>.gp atomically (creating `dir`); draws
/// nothing. `name` may hold a subfolder ("sub/fig"); the script's paths are
/// relative to `dir` (run it there: `cd dir && gnuplot sub/fig.gp`).
/// Throws rover::Error for an empty or absolute name or one with "..".
void writePlotScript(const std::filesystem::path& dir, const std::string& name, const PlotSpec& spec);

/// Draws the scripts <dir>/<name>.gp written by writePlotScript() with one
/// gnuplot process; if it fails, once more one process per script, so that
/// one bad script costs only its own figure. Returns the names whose images
/// were not produced (every name when gnuplot is not installed), in order.
/// Prints nothing: the caller words the warning.
std::vector<std::string> drawPlotScripts(const std::filesystem::path& dir, const std::vector<std::string>& names);

/// writePlotScript() and drawPlotScripts() for one plot. Returns true when
/// the images were produced; otherwise prints one warning line (unless
/// quiet): gnuplot not found, or gnuplot failed on <dir>/<name>.gp.
bool writePlot(const std::filesystem::path& dir, const std::string& name, const PlotSpec& spec,
               bool quiet = false);

/// writePlot() for several plots in one folder with a single gnuplot
/// process. Returns true when every image was produced; otherwise one
/// warning line naming the first failed script (unless quiet).
bool writePlots(const std::filesystem::path& dir, const std::vector<std::pair<std::string, PlotSpec>>& plots,
                bool quiet = false);

}  // namespace rover
