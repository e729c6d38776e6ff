// The predictive model (Section 3.4.1): static equilibrium on the soil, the
// torque-driven run of Section 3.4.3 (steady acceleration, Newton's law,
// insensitivity of the normal reactions to alpha), and the coupled-wheel
// drawbar-pull run, cross-checked against the quasi-static wheel of
// QuasiStaticWheel.hpp (an independent code path).
#include <gtest/gtest.h>

#include <map>

#include "rover/rovers/ObservativeModel.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"
#include "rover/rovers/PredictiveModel.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

// The file's own namespace: its using-directives would leak into the files
// after it in a unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace predictive_model_test {

using namespace rover;
using namespace rover::rovers;

namespace {

const RoverDescription& smallRover() {
  static const RoverDescription d = loadRover(ROVER_SOURCE_DIR "/data/rovers/small_rover.toml");
  return d;
}
const RoverDescription& juno() {
  static const RoverDescription d = loadRover(ROVER_SOURCE_DIR "/data/rovers/juno.toml");
  return d;
}
const terra::Soil& table31() {
  static const terra::Soil s = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/table3_1.toml");
  return s;
}

// The three runs of the alpha tests, shared (each ~0.05 s).
const TorqueRunResult& torqueRun(double alpha) {
  static std::map<double, TorqueRunResult> cache;
  auto it = cache.find(alpha);
  if (it == cache.end()) {
    TorqueRunOptions o;
    o.alpha = alpha;
    it = cache.emplace(alpha, simulateTorqueDriven(smallRover().rover(), smallRover().contact(table31()), o)).first;
  }
  return it->second;
}

}  // namespace

TEST(PredictiveModel, StaticEquilibriumCarriesTheRoverOnPureNormalForces) {
  for (const RoverDescription* d : {&smallRover(), &juno()}) {
    const PlanarRoverParameters p = d->rover();
    PlanarRover rover(p, {}, d->contact(table31()));
    const auto data = rover.makeData();
    const mbd::State s = staticEquilibrium(rover, *data);
    const double W = p.totalMass() * p.gravity;
    // At rest the soil reaction is purely normal and passes through the wheel
    // centres: the lever rule about G with the lever arms of the settled
    // (slightly pitched) rover, d_i = x_i - x_G.
    const double d1 = rover.wheelKinematics(0, s.q, s.v).x - s.q[0];
    const double d2 = rover.wheelKinematics(1, s.q, s.v).x - s.q[0];
    const double mwg = p.wheel_mass * p.gravity;
    const double N1 = (mwg * (d1 + d2) - W * d2) / (d1 - d2);
    EXPECT_NEAR(rover.reading(*data, 0).normal, N1, 1e-8 * W) << p.name;
    EXPECT_NEAR(rover.reading(*data, 1).normal, W - N1, 1e-8 * W) << p.name;
    // Close to the flat lever rule of Eqs. (3.25)-(3.26) at a = 0 (the pitch is small).
    const ObservativeReactions obs = closedFormReactions(p, 1.0, 0.0);
    EXPECT_NEAR(rover.reading(*data, 0).normal, obs.normal[0], 0.005 * W);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(rover.reading(*data, i).tangential, 0.0, 1e-9 * W);
      EXPECT_NEAR(rover.reading(*data, i).torque, 0.0, 1e-9 * W);
      // The sinkage is where the wheel at rest carries its load (bisection on
      // WongReeceWheel::evaluate at rest, per physical wheel).
      const terra::WongReeceWheel wheel({p.wheel_radius, p.wheel_width, 0.0}, table31());
      const double load = rover.reading(*data, i).normal / p.wheels_per_axle;
      double lo = 0.0, hi = p.wheel_radius;
      for (int it = 0; it < 200; ++it) {
        const double z = 0.5 * (lo + hi);
        (wheel.evaluate({z, 0.0, 0.0, 0.0}).normal < load ? lo : hi) = z;
      }
      EXPECT_NEAR(rover.reading(*data, i).state.z, 0.5 * (lo + hi), 1e-9);
    }
    EXPECT_EQ(s.v.norm(), 0.0);
  }
}

TEST(PredictiveModel, TorqueRunReachesASteadyAccelerationThatObeysNewtonsLaw) {
  const TorqueRunResult& r = torqueRun(1.0);
  const PlanarRoverParameters p = smallRover().rover();
  EXPECT_GT(r.acceleration, 0.1);
  EXPECT_EQ(r.corrector_cap_hits, 0);
  // Steady over 2.5-12 s (Section 3.4.3): the spread is tiny, and the slope of
  // the speed is the mean acceleration.
  EXPECT_LT(r.acceleration_std, 1e-3 * r.acceleration);
  EXPECT_NEAR(r.speed_fit_acceleration, r.acceleration, 1e-4 * r.acceleration);
  // Newton in x for the whole rover (no pitching at steady state).
  EXPECT_NEAR(r.axles[0].tangential + r.axles[1].tangential, p.totalMass() * r.acceleration,
              1e-4 * p.totalMass() * r.acceleration);
  // Each wheel: drive torque = soil torque T_r + I_w omega', with
  // omega = v / (r (1 - i)) at the constant slip i.
  const double tau = 11.0 / 2.0;
  for (int i = 0; i < 2; ++i) {
    const double slip = r.axles[i].slip;
    const double omegadot = r.acceleration / (p.wheel_radius * (1.0 - slip));
    EXPECT_NEAR(r.axles[i].torque + p.wheel_inertia * omegadot, tau, 1e-3 * tau) << "axle " << i;
    EXPECT_GT(slip, 0.05);
    EXPECT_LT(slip, 0.5);
  }
}

TEST(PredictiveModel, SteadyWheelStateIsTheQuasiStaticWheelAtThatLoadAndSlip) {
  const TorqueRunResult& r = torqueRun(1.0);
  const PlanarRoverParameters p = smallRover().rover();
  const terra::WongReeceWheel wheel({p.wheel_radius, p.wheel_width, 0.0}, table31());
  for (int i = 0; i < 2; ++i) {
    const auto qs = terra::solveQuasiStatic(wheel, r.axles[i].normal, r.axles[i].slip);
    EXPECT_NEAR(qs.sinkage, r.axles[i].sinkage, 1e-4 * qs.sinkage);
    EXPECT_NEAR(qs.forces.drawbar_pull, r.axles[i].tangential, 1e-4 * r.axles[i].normal);
    EXPECT_NEAR(qs.forces.resisting_torque, r.axles[i].torque, 1e-4 * r.axles[i].torque);
  }
}

TEST(PredictiveModel, NormalReactionsAreInsensitiveToAlphaInBothModels) {
  // Section 3.4.3: "changes in alpha had no significant effect on the normal
  // forces" -- the vertical equilibrium does not involve alpha.
  const PlanarRoverParameters p = smallRover().rover();
  const double W = p.totalMass() * p.gravity;
  const TorqueRunResult& ref = torqueRun(1.0);
  const ObservativeReactions obs_ref = observativeReactions(p, 1.0, ref.acceleration);
  for (double alpha : {0.25, 4.0}) {
    const TorqueRunResult& r = torqueRun(alpha);
    const ObservativeReactions obs = observativeReactions(p, alpha, r.acceleration);
    for (int i = 0; i < 2; ++i) {
      // Predictive: within 1 % of the weight over alpha in [0.25, 4] (measured 0.3 %).
      EXPECT_NEAR(r.axles[i].normal, ref.axles[i].normal, 0.01 * W) << "alpha " << alpha;
      // Observative: only through the acceleration a(alpha) of the predictive run.
      EXPECT_NEAR(obs.normal[i], obs_ref.normal[i], 0.01 * W);
      EXPECT_NEAR(observativeReactions(p, alpha, ref.acceleration).normal[i], obs_ref.normal[i], 1e-9 * W);
    }
    // The tangential reactions do depend on alpha (the contrast).
    EXPECT_GT(std::abs(r.axles[0].tangential - ref.axles[0].tangential), 0.02 * W);
  }
}

TEST(PredictiveModel, CoupledDrawbarPullIsTheNetTangentialForceOfTheSoil) {
  const RoverDescription& d = juno();
  const PlanarRoverParameters p = d.rover();
  DrawbarRunOptions o;
  o.slip = 0.2;
  const DrawbarRunResult r = simulateCoupledDrawbarPull(p, d.contact(table31()), o);
  EXPECT_EQ(r.corrector_cap_hits, 0);
  EXPECT_LT(r.drawbar_pull_std, 1e-3 * std::abs(r.drawbar_pull));
  // At constant speed the load the rover carries is the soil's net pull.
  EXPECT_NEAR(r.drawbar_pull, r.net_tangential, 1e-6 * std::abs(r.drawbar_pull));
  const terra::WongReeceWheel wheel({p.wheel_radius, p.wheel_width, 0.0}, table31());
  double total = 0.0;
  for (int i = 0; i < 2; ++i) {
    // Coupled wheels on flat ground: the same slip (Section 3.5).
    EXPECT_NEAR(r.axles[i].slip, 0.2, 1e-9);
    // Per wheel: the quasi-static wheel at the run's load and slip.
    const auto qs = terra::solveQuasiStatic(wheel, r.axles[i].normal / 2.0, 0.2);
    EXPECT_NEAR(2.0 * qs.forces.drawbar_pull, r.axles[i].tangential, 1e-4 * std::abs(r.axles[i].tangential));
    total += r.axles[i].normal;
  }
  EXPECT_NEAR(total, p.totalMass() * p.gravity, 1e-6 * total);
}

}  // namespace predictive_model_test
