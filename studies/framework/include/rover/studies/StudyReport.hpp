#pragma once
/// \file StudyReport.hpp
/// A browsable report of a results folder: `RESULTS/index.html` and one
/// `RESULTS/<study>/report.html` per study folder, generated from the result
/// files alone (meta.json, thesis_comparison.csv, the other small CSVs, the
/// plots' SVGs), so a folder copied to another machine renders the same.
///
/// Pages are static HTML5 written as well-formed XML (every element closed,
/// attributes quoted), with the CSS and the SVGs inline: no server, no script,
/// no network at view time. Rendering goes through Mustache templates
/// (kainjow/mustache, Debian libkainjow-mustache-dev), one per page kind, kept
/// together in StudyReport.cpp; no HTML is concatenated in the studies.

#include <filesystem>
#include <string>
#include <vector>

namespace rover::study {

/// Differences coloured by size in the comparison tables: |relative
/// difference| below `close` is "close", below `far` "fair", else "far".
struct ReportThresholds {
  double close = 0.05;
  double far = 0.20;
};

/// Writes DIR/<study>/report.html for every sub-folder of `results_dir` that
/// holds result files (a meta.json, a CSV or a plot), then DIR/index.html
/// listing them. Returns the pages written, the index first. Throws
/// InputError when `results_dir` is not a directory or a meta.json or CSV in
/// it cannot be read (file, line and field named); every page is written
/// atomically (temp + rename).
std::vector<std::filesystem::path> writeResultsReport(const std::filesystem::path& results_dir,
                                                      const ReportThresholds& thresholds = {});

/// The class of a relative difference: "close", "fair", "far" (or "na" when
/// not finite).
std::string differenceClass(double relative_difference, const ReportThresholds& thresholds = {});

/// Prefixes every id in an SVG document (and the references to it: href="#x",
/// xlink:href="#x", url(#x)) with `prefix`, and drops the XML prolog and any
/// DOCTYPE, so several SVGs can be inlined in one HTML page without clashing
/// ids. Pure text transformation, exposed for its test.
std::string inlineSvg(const std::string& svg, const std::string& prefix);

}  // namespace rover::study
