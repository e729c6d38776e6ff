#include "rover/identify/Synthetic.hpp"

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/identify/MeasurementModel.hpp"
#include "rover/identify/SeededRandom.hpp"

namespace rover::ident {

std::vector<TestPoint> slipLoadDesign(int points, double slip_lo, double slip_hi, const std::vector<double>& loads,
                                      double radius, double width) {
  if (points < 1) throw InputError("--points: must be at least 1");
  if (loads.empty()) throw InputError("--loads: at least one load is needed");
  std::vector<TestPoint> out;
  for (int k = 0; k < points; ++k) {
    TestPoint t;
    t.slip = points == 1 ? slip_lo : slip_lo + (slip_hi - slip_lo) * k / (points - 1);
    t.normal_load = loads[static_cast<std::size_t>(k) % loads.size()];
    t.radius = radius;
    t.width = width;
    out.push_back(t);
  }
  return out;
}

ExperimentSet synthesizeExperiments(const terra::Soil& soil, const std::vector<TestPoint>& points,
                                    const NoiseModel& noise, const std::string& source) {
  SeededRandom rng(noise.seed);
  ExperimentSet set;
  set.source = source;
  for (const auto& t : points) {
    Measurement m;
    m.slip = t.slip;
    m.normal_load = t.normal_load;
    m.radius = t.radius;
    m.width = t.width;
    m.pass = t.pass;
    const Prediction p = predictMeasurement(soil, m);
    m.drawbar_pull = p.drawbar_pull + noise.drawbar_pull_sd * rng.normal();
    if (noise.with_sinkage) {
      const double z = p.sinkage + noise.sinkage_sd * rng.normal();
      if (z < 0.0)
        throw InputError("synthetic data: noise made the sinkage negative (" + formatNumber(z) +
                         " m); lower the sinkage noise");
      m.sinkage = z;
    }
    set.rows.push_back(m);
  }
  return set;
}

}  // namespace rover::ident
