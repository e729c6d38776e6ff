#pragma once
/// \file Synthetic.hpp
/// Synthetic drawbar-pull / slip data from a known soil, for tests, benchmarks
/// and the labelled data set of data/experiments/: the quasi-static wheel of
/// MeasurementModel.hpp (predictMeasurement) plus independent Gaussian noise
/// of stated standard deviations from SeededRandom(seed).

#include <cstdint>
#include <vector>

#include "rover/identify/Experiment.hpp"
#include "rover/terramechanics/Soil.hpp"

namespace rover::ident {

/// One test condition.
struct TestPoint {
  double slip = 0.0;         ///< [-]
  double normal_load = 0.0;  ///< [N]
  double radius = 0.175;     ///< [m] (RCP wheel)
  double width = 0.15;       ///< [m]
  int pass = 1;
};

struct NoiseModel {
  double drawbar_pull_sd = 0.0;  ///< [N]
  double sinkage_sd = 0.0;       ///< [m]
  bool with_sinkage = false;     ///< write the sinkage column
  std::uint64_t seed = 1;
};

/// A design of `points` test conditions for one wheel: slips evenly spaced on
/// [slip_lo, slip_hi] and loads cycled through `loads`, so that every load
/// sees slips across the whole range (points = 15 and 3 loads: 5 slips each).
std::vector<TestPoint> slipLoadDesign(int points, double slip_lo, double slip_hi, const std::vector<double>& loads,
                                      double radius, double width);

/// Measurements of `soil` at the test points: the model's drawbar pull (and
/// sinkage when asked) plus noise, drawn in row order (drawbar pull, then
/// sinkage). Throws ComputationError when the soil cannot carry a load and
/// InputError when noise makes a sinkage negative.
ExperimentSet synthesizeExperiments(const terra::Soil& soil, const std::vector<TestPoint>& points,
                                    const NoiseModel& noise, const std::string& source = "synthetic");

}  // namespace rover::ident
