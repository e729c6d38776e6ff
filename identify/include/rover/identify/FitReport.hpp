#pragma once
/// \file FitReport.hpp
/// The outputs of a soil identification, as identify_soil writes them:
///   soil.toml      the identified soil (the prior with the estimates; same
///                  format as data/soils/, usable by every tool);
///   fit.json       {"parameters": {"k_phi": {"estimate", "std_error", "ci95",
///                  "ci95_truncated", "ci95_linearized", ...}, ...}, "rmse_N", "r2", "iterations", "termination",
///                  "confounded", ...} in SI units (phi in rad);
///   residuals.csv  per measurement: measured and modelled drawbar pull and sinkage;
///   dbp_slip.*     the data against the fitted drawbar pull-slip curves
///                  (thesis Fig. A.1), via rover::writePlot.
/// Every file is written atomically.

#include <filesystem>
#include <nlohmann/json_fwd.hpp>  // the full header only where JSON is built or read (build time, issue 18)
#include <string>

#include "rover/core/Plot.hpp"
#include "rover/identify/Experiment.hpp"
#include "rover/identify/SoilFit.hpp"

namespace rover::ident {

/// Where the inputs came from, for the records.
struct FitInputs {
  std::string csv;    ///< experiment file
  std::string prior;  ///< prior soil file
};

/// fit.json. Confounded parameters (and all of them when the covariance could
/// not be computed) have "std_error": null and "ci95": null. NaN is null.
/// "ci95" is cut to the parameter's bounds; "ci95_truncated" is true when
/// that changed it, and "ci95_linearized" is the uncut estimate -+ t s.e.
/// Keys in the order of the example, then the details.
nlohmann::ordered_json fitJson(const FitResult& result, const FitOptions& options, const ExperimentSet& data,
                               const FitInputs& inputs);

/// residuals.csv: line,slip,normal_load_N,wheel_radius_m,wheel_width_m,pass,
/// drawbar_pull_N,model_drawbar_pull_N,residual_N,sinkage_m,model_sinkage_m.
std::string residualsCsv(const ExperimentSet& data, const FitResult& result);

/// Fig. A.1: measured points and the fitted F_D(i) curve for each distinct
/// test condition (load, wheel, pass), at most 6 curves; with more conditions,
/// the curve at the median load and the model at every measured condition.
PlotSpec drawbarPullPlot(const ExperimentSet& data, const FitResult& result, terra::StressModel model);

/// The header comment of soil.toml (estimates, intervals, inputs).
std::string identifiedSoilComment(const FitResult& result, const FitInputs& inputs);

/// Writes soil.toml, fit.json, residuals.csv and the plot into `dir`
/// (created if needed). Returns false when gnuplot produced no image.
bool writeFitOutputs(const std::filesystem::path& dir, const FitResult& result, const FitOptions& options,
                     const ExperimentSet& data, const FitInputs& inputs, bool quiet = false);

}  // namespace rover::ident
