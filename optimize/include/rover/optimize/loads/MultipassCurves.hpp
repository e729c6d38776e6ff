#pragma once
/// \file MultipassCurves.hpp
/// Steps 1 and 2 of the thesis's three-step method (Section 4.12.2): the
/// F_D-vs-F_n curve of every pass of a wheel train from single-wheel
/// simulations (the quasi-static test bed of Section 4.3.1 on the multipass
/// soil of Eqs. 4.8-4.10), and their polynomial fits (Fig. 4.48 a and b). Step
/// 3, the maximization, is LoadProblem.hpp with a solver.
///
/// Choice (the thesis is silent): every wheel of the train runs at the same
/// slip, so the previous pass of pass k >= 2 was at that slip too (the
/// thesis's "special case ... all the wheels have the same slip ratio").

#include <memory>
#include <string>
#include <vector>

#include "rover/optimize/loads/LoadProblem.hpp"
#include "rover/terramechanics/PolynomialFit.hpp"
#include "rover/terramechanics/Soil.hpp"
#include "rover/terramechanics/WongReeceWheel.hpp"

namespace rover::opt {

/// Samples of one pass's curve.
struct PassSamples {
  int pass = 1;                       ///< 1 = the front wheel, on untouched soil
  std::vector<double> normal_loads;   ///< F_n = W [N]
  std::vector<double> drawbar_pulls;  ///< F_D [N]
  std::vector<double> sinkages;       ///< z [m]
};

/// F_D at every load of `loads` for passes 1..passes of the wheel `wheel` at
/// slip `slip` (passWheel() in QuasiStaticCurve.hpp). Throws InputError for
/// passes < 1 or a bad load/slip, ComputationError when the soil cannot carry
/// a load (the message names the pass and the load). Cost: passes x loads
/// quasi-static solves (~10 us each).
std::vector<PassSamples> samplePassCurves(const terra::Wheel& wheel, const terra::Soil& untouched, double slip,
                                          int passes, const std::vector<double>& loads,
                                          const terra::WheelModelOptions& options = {});

/// Least-squares polynomial of degree `degree` through each pass's samples
/// (rover::terra::fitPolynomial).
std::vector<terra::PolynomialFit> fitPassCurves(const std::vector<PassSamples>& samples, int degree);

/// Name of the wheel group of pass k of `passes`: "front", "middle", "rear"
/// for a three-axle train, "front"/"rear" for two, "pass<k>" otherwise.
std::string passGroupName(int pass, int passes);

/// The train as a load problem: one group per curve (pass 1 first), each of
/// multiplicity `multiplicity` (2 for the RCP's two sides), loads in
/// [0, max_load] per wheel.
LoadProblem trainProblem(const std::vector<std::shared_ptr<const DrawbarPullCurve>>& curves, int multiplicity,
                         double total_load, double max_load);

}  // namespace rover::opt
