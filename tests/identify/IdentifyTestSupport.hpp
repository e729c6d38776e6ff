#pragma once
// Shared helpers of the identify tests: soils from data/soils/ and synthetic
// data sets on the RCP wheel.
#include <string>
#include <vector>

#include "rover/identify/SoilFit.hpp"
#include "rover/identify/Synthetic.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace rover::ident::testing {

inline terra::Soil soilFile(const std::string& name) {
  return terra::loadSoil(std::string(ROVER_SOURCE_DIR) + "/data/soils/" + name);
}

/// Appendix A's design: 15 points, slips 0.05..0.9, loads 150/225/300 N, RCP wheel.
inline std::vector<TestPoint> appendixDesign(int points = 15, double width = 0.15) {
  return slipLoadDesign(points, 0.05, 0.9, {150.0, 225.0, 300.0}, 0.175, width);
}

inline ExperimentSet synthetic(const terra::Soil& soil, const std::vector<TestPoint>& design, double dbp_sd,
                               double sinkage_sd, bool with_sinkage, std::uint64_t seed) {
  NoiseModel noise;
  noise.drawbar_pull_sd = dbp_sd;
  noise.sinkage_sd = sinkage_sd;
  noise.with_sinkage = with_sinkage;
  noise.seed = seed;
  return synthesizeExperiments(soil, design, noise);
}

/// A prior that is the true soil with k_phi halved and K doubled: the fit has
/// to travel to find the truth.
inline terra::Soil offsetPrior(terra::Soil truth) {
  truth.k_phi *= 0.5;
  truth.K *= 2.0;
  truth.name = "offset prior";
  return truth;
}

inline const ParameterEstimate& estimateOf(const FitResult& r, SoilParameter p) {
  for (const auto& e : r.parameters)
    if (e.parameter == p) return e;
  throw std::runtime_error("parameter not in the fit");
}

}  // namespace rover::ident::testing
