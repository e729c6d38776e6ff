#pragma once
// Shared pieces of the quasi-static rover tests: the RCP on its scenario soil,
// a quasi-static scenario matching rover_sim's defaults, and the comparison
// of random RCP designs with the dynamic steady state of simulateRover.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "DescriptionTestSupport.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace rover::quasistatic::support {

inline description::RoverDescription rcp() {
  return description::readRoverDescription(rover::test::source("data/rovers/rcp.toml"));
}

/// The description's soil and wheel options as rover_sim uses them (v_eps 1
/// mm/s); slope along the travel.
inline QuasiStaticScenario scenarioOf(const description::RoverDescription& d, double slope_deg) {
  QuasiStaticScenario s;
  s.slope_deg = slope_deg;
  s.gravity = d.scenario.gravity;
  s.soil = terra::loadSoil(d.scenario.soil);
  return s;
}

/// At rest on the description's soil as rover_sim --at-rest runs it (v_eps
/// 0.02 m/s), quasi-statically: wheel rates and body velocity zero.
inline QuasiStaticResult atRestQuasiStatic(const description::RoverDescription& d) {
  QuasiStaticScenario s = scenarioOf(d, 0.0);
  s.drive = QuasiStaticScenario::Drive::Rates;
  s.wheel_rates.assign(d.wheels.size(), 0.0);
  s.body_velocity = 0.0;
  s.wheel_options.speed_regularization = 0.02;
  return solveQuasiStatic(d, s);
}

/// The rover_sim --at-rest build options: Azimi damping 600 N s/m, v_eps
/// 0.02 m/s.
inline description::BuildOptions atRestBuildOptions(const description::RoverDescription& d) {
  description::BuildOptions o;
  o.gravity = d.scenario.gravity;
  o.at_rest = true;
  o.soil = terra::loadSoil(d.scenario.soil);
  o.soil.c_z = 600.0;
  o.wheel_options.speed_regularization = 0.02;
  return o;
}

/// The dynamic model settled at rest for `duration` s (tight absolute
/// tolerance, steady window 0.25 s).
inline description::SimulationResult settledAtRest(const description::RoverDescription& d, double duration) {
  const description::RoverModel m = description::buildRoverModel(d, atRestBuildOptions(d));
  description::SimulationOptions so;
  // From the design pose: the independent reference (the quasi-static start
  // would begin at the very pose it is compared with).
  so.start = description::SimulationOptions::Start::Settle;
  so.duration = duration;
  so.integrator.absolute_tolerance = 1e-12;
  so.window_s = 0.25;
  return description::simulateRover(d, m, so);
}

/// Wheel k's partner across the x-y plane (same x, opposite z), or k.
inline std::size_t partnerWheel(const description::RoverDescription& d, std::size_t k) {
  for (std::size_t j = 0; j < d.wheels.size(); ++j) {
    const auto a = d.bodies[static_cast<std::size_t>(d.wheels[k].body)].com_W;
    const auto b = d.bodies[static_cast<std::size_t>(d.wheels[j].body)].com_W;
    if (j != k && std::abs(a.x() - b.x()) < 1e-12 && std::abs(a.z() + b.z()) < 1e-12) return j;
  }
  return k;
}

/// The dynamic run as rover_sim runs it (Azimi damping 600 N s/m to settle,
/// which vanishes at steady state; v_eps 1 mm/s; corrector tolerance 1e-12).
inline description::SimulationResult dynamicRun(const description::RoverDescription& d, double slope_deg,
                                                double body_velocity, double duration) {
  using namespace description;
  BuildOptions o;
  o.gravity = d.scenario.gravity;
  o.soil = terra::loadSoil(d.scenario.soil);
  o.soil.c_z = 600.0;
  o.terrain.kind = TerrainSpec::Kind::Slope;
  o.terrain.slope_deg = slope_deg;
  o.body_velocity = body_velocity;
  const RoverModel m = buildRoverModel(d, o);
  SimulationOptions so;
  so.duration = duration;
  so.integrator.absolute_tolerance = 1e-12;
  return simulateRover(d, m, so);
}

struct Agreement {
  double normal = 0.0, nfd = 0.0, slip = 0.0, drawbar = 0.0;  ///< max relative differences
  double motor_torque = 0.0;  ///< max relative difference of the wheel motor torques (the lock multipliers)
  double dynamic_s = 0.0, quasi_static_s = 0.0;               ///< total wall time of each
  int designs = 0;
};

inline double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

/// n random RCP designs (payload_x_m in [-0.3, 0.2] m, bogie_torque_Nm in
/// [10, 20], slope in [0, 10] deg), seeded. The ranges are those of the
/// calibrated rcp.toml (calibrate_rcp): its side bogies carry their front
/// wheels lightly (162 N of 444 N on the middle ones at rest), and on a
/// slope a bogie torque below about +10 N m or the payload far forward
/// lifts them (dynamic runs, e.g. payload 0.25 m, torque 0 N m, 12 deg: front
/// 0 N, no steady state), so these designs keep every wheel loaded
/// (dynamic: >= 13 N at the worst corner of the box at 12 deg). Each
/// design is run twice: free (velocity control at the file's 0.4 rad/s:
/// normal forces, NFD, rover slip) and at a prescribed body velocity of 60 %
/// of the rim speed (drawbar-pull scenario: normal forces, NFD, drawbar
/// pull). The dynamic runs last `duration` s; their steady state must be
/// reached (rover_sim's criterion).
inline Agreement compareRandomDesigns(int n, unsigned seed, double duration = 4.0) {
  Agreement a;
  std::mt19937 g(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(g); };
  const description::RoverDescription base = rcp();
  const double rim = 0.4 * 0.175;
  for (int i = 0; i < n; ++i) {
    const double x = uniform(-0.3, 0.2), T = uniform(10.0, 20.0), slope = uniform(0.0, 10.0);
    const auto d = description::applyDesignParameters(base, {{"payload_x_m", x}, {"bogie_torque_Nm", T}});
    for (bool drawbar : {false, true}) {
      SCOPED_TRACE("design " + std::to_string(i) + (drawbar ? " drawbar" : " free"));
      const double V = drawbar ? 0.4 * rim : std::nan("");
      auto t0 = std::chrono::steady_clock::now();
      const auto dyn = dynamicRun(d, slope, V, duration);
      auto t1 = std::chrono::steady_clock::now();
      QuasiStaticScenario s = scenarioOf(d, slope);
      s.body_velocity = V;
      const QuasiStaticResult q = solveQuasiStatic(d, s);
      auto t2 = std::chrono::steady_clock::now();
      a.dynamic_s += std::chrono::duration<double>(t1 - t0).count();
      a.quasi_static_s += std::chrono::duration<double>(t2 - t1).count();
      EXPECT_TRUE(dyn.steady.reached);
      double dn = 0.0, dT = 0.0;
      for (std::size_t k = 0; k < q.wheels.size(); ++k) {
        dn = std::max(dn, relative(q.wheels[k].normal_N, dyn.steady.wheels[k].normal));
        dT = std::max(dT, relative(q.wheels[k].motor_torque_Nm, dyn.steady.wheels[k].motor_torque));
      }
      a.motor_torque = std::max(a.motor_torque, dT);
      const double dnfd = relative(q.nfd_sample_N, dyn.steady.nfd_sample);
      a.normal = std::max(a.normal, dn);
      a.nfd = std::max(a.nfd, dnfd);
      double dother = 0.0;
      if (drawbar) {
        dother = relative(q.drawbar_pull_N, dyn.steady.drawbar_pull);
        a.drawbar = std::max(a.drawbar, dother);
      } else {
        dother = relative(q.rover_slip, dyn.steady.rover_slip);
        a.slip = std::max(a.slip, dother);
      }
      std::printf("design %2d %s x=%+.3f T=%+6.2f slope=%5.2f: N %.2e NFD %.2e (%.2f vs %.2f N) %s %.2e "
                  "(%.5g vs %.5g), %d iterations\n",
                  i, drawbar ? "dbp " : "free", x, T, slope, dn, dnfd, q.nfd_sample_N, dyn.steady.nfd_sample,
                  drawbar ? "DBP" : "slip", dother, drawbar ? q.drawbar_pull_N : q.rover_slip,
                  drawbar ? dyn.steady.drawbar_pull : dyn.steady.rover_slip, q.iterations);
    }
    ++a.designs;
  }
  std::printf("max relative differences over %d designs: normal %.3e, NFD %.3e, slip %.3e, DBP %.3e, motor torque %.3e; wall time "
              "dynamic %.2f s, quasi-static %.4f s (ratio %.0f)\n",
              a.designs, a.normal, a.nfd, a.slip, a.drawbar, a.motor_torque, a.dynamic_s, a.quasi_static_s,
              a.dynamic_s / std::max(a.quasi_static_s, 1e-9));
  return a;
}

}  // namespace rover::quasistatic::support
