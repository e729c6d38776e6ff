#include "rover/optimize/loads/MultipassCurves.hpp"

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"

namespace rover::opt {

std::vector<PassSamples> samplePassCurves(const terra::Wheel& wheel, const terra::Soil& untouched, double slip,
                                          int passes, const std::vector<double>& loads,
                                          const terra::WheelModelOptions& options) {
  if (passes < 1) throw InputError("multipass curves: need at least one pass, got " + std::to_string(passes));
  std::vector<PassSamples> out;
  for (int k = 1; k <= passes; ++k) {
    const terra::WongReeceWheel w = passWheel(wheel, untouched, k, slip, options);
    PassSamples s;
    s.pass = k;
    for (double load : loads) {
      terra::QuasiStaticResult r;
      try {
        r = terra::solveQuasiStatic(w, load, slip);
      } catch (const ComputationError& e) {
        throw ComputationError("pass " + std::to_string(k) + ": " + e.what());
      }
      s.normal_loads.push_back(r.forces.normal);
      s.drawbar_pulls.push_back(r.forces.drawbar_pull);
      s.sinkages.push_back(r.sinkage);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<terra::PolynomialFit> fitPassCurves(const std::vector<PassSamples>& samples, int degree) {
  std::vector<terra::PolynomialFit> fits;
  for (const auto& s : samples) fits.push_back(terra::fitPolynomial(s.normal_loads, s.drawbar_pulls, degree));
  return fits;
}

std::string passGroupName(int pass, int passes) {
  if (passes == 3) return pass == 1 ? "front" : pass == 2 ? "middle" : "rear";
  if (passes == 2) return pass == 1 ? "front" : "rear";
  return "pass" + std::to_string(pass);
}

LoadProblem trainProblem(const std::vector<std::shared_ptr<const DrawbarPullCurve>>& curves, int multiplicity,
                         double total_load, double max_load) {
  LoadProblem p;
  p.total_load = total_load;
  const int n = static_cast<int>(curves.size());
  for (int k = 0; k < n; ++k) p.wheels.push_back({passGroupName(k + 1, n), curves[k], multiplicity, 0.0, max_load});
  return p;
}

}  // namespace rover::opt
