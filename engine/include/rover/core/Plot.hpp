#pragma once
/// \file Plot.hpp
/// Figures like the thesis's, drawn by gnuplot (Debian's gnuplot-nox) when it
/// is installed: one curve per series, axis labels with units, a legend.
/// writePlot() writes <dir>/<name>.dat (the data, gnuplot blocks), <name>.gp
/// (the script) and, when gnuplot runs, <name>.png and <name>.svg. Without
/// gnuplot it prints one warning line and returns false; callers carry on.
/// gnuplot is started with posix_spawnp and an argument vector in `dir`, no
/// shell: nothing in a path is interpreted. Titles, labels and file names are
/// written into the script as single-quoted gnuplot strings, which gnuplot
/// takes literally (double-quoted ones would run `backquoted` commands);
/// newlines in them become spaces.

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

/// Writes the data, the script and (if gnuplot is available) PNG and SVG.
/// Files are written atomically. Returns true when the images were produced.
/// Set quiet to suppress the missing-gnuplot warning.
bool writePlot(const std::filesystem::path& dir, const std::string& name, const PlotSpec& spec,
               bool quiet = false);

/// writePlot() for several plots in one folder with a single gnuplot process
/// (`gnuplot a.gp b.gp`: one start-up, which costs about as much as drawing a
/// plot). Each <name>.gp still runs on its own. Returns true when every image
/// was produced.
bool writePlots(const std::filesystem::path& dir, const std::vector<std::pair<std::string, PlotSpec>>& plots,
                bool quiet = false);

}  // namespace rover
