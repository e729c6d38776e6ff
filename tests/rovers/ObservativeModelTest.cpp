// The observative model (Section 3.4.2): Eq. (3.19) through the engine
// against the closed forms Eqs. (3.23)-(3.26) and (3.42), against Eq.
// (3.41), against Eq. (3.14), and through the engine's forward dynamics.
#include <gtest/gtest.h>

#include <random>

#include "RoverTestSupport.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/ObservativeModel.hpp"

using namespace rover;
using namespace rover::rovers;
using rover::rovers::support::randomRover;
using rover::rovers::support::uniform;

namespace {

// Largest difference between two sets of reactions, relative to the weight
// (forces) and weight x radius (torque).
double difference(const ObservativeReactions& a, const ObservativeReactions& b, const PlanarRoverParameters& p) {
  const double W = p.totalMass() * p.gravity;
  double d = std::abs(a.drive_torque - b.drive_torque) / (W * p.wheel_radius);
  for (int i = 0; i < 2; ++i) {
    d = std::max(d, std::abs(a.tangential[i] - b.tangential[i]) / W);
    d = std::max(d, std::abs(a.normal[i] - b.normal[i]) / W);
  }
  return d;
}

}  // namespace

TEST(ObservativeModel, Eq319AgreesWithTheClosedFormsForRandomRovers) {
  std::mt19937 gen(101);
  for (int trial = 0; trial < 200; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    const double alpha = std::exp(uniform(gen, std::log(0.05), std::log(20.0)));
    const double a = uniform(gen, -3.0, 3.0);
    const double speed = uniform(gen, -2.0, 5.0);
    const ObservativeReactions engine = observativeReactions(p, alpha, a, speed);
    const ObservativeReactions closed = closedFormReactions(p, alpha, a);
    EXPECT_LT(difference(engine, closed, p), 1e-9) << "trial " << trial;
  }
}

TEST(ObservativeModel, Eq341AgreesWithEq319) {
  std::mt19937 gen(103);
  for (int trial = 0; trial < 100; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    const double alpha = uniform(gen, 0.1, 10.0), a = uniform(gen, -3.0, 3.0);
    EXPECT_LT(difference(virtualWorkReactions(p, alpha, a), observativeReactions(p, alpha, a), p), 1e-9);
  }
}

TEST(ObservativeModel, ReactionsBalanceTheRoverAndNormalsIgnoreAlpha) {
  std::mt19937 gen(107);
  for (int trial = 0; trial < 50; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    const double a = uniform(gen, -3.0, 3.0);
    const ObservativeReactions r1 = observativeReactions(p, 1.0, a);
    const double W = p.totalMass() * p.gravity;
    // Newton in x and y for the whole rover (no pitch, no vertical motion).
    EXPECT_NEAR(r1.tangential[0] + r1.tangential[1], p.totalMass() * a, 1e-9 * W);
    EXPECT_NEAR(r1.normal[0] + r1.normal[1], W, 1e-9 * W);
    // Section 3.4.3: the vertical equilibrium does not involve alpha.
    for (double alpha : {0.1, 0.5, 2.0, 7.0}) {
      const ObservativeReactions r = observativeReactions(p, alpha, a);
      EXPECT_NEAR(r.normal[0], r1.normal[0], 1e-9 * W);
      EXPECT_NEAR(r.normal[1], r1.normal[1], 1e-9 * W);
    }
  }
}

TEST(ObservativeModel, GivenTorqueEq314IsTheInverseOfGivenAcceleration) {
  std::mt19937 gen(109);
  for (int trial = 0; trial < 50; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    const double alpha = uniform(gen, 0.1, 10.0), T = uniform(gen, 1.0, 100.0);
    const ObservativeReactions byTorque = torqueDrivenReactions(p, alpha, T);
    // Eq. (3.42) inverted.
    const double a = T / (p.wheel_radius * (p.totalMass() + 2 * p.wheel_inertia / (p.wheel_radius * p.wheel_radius)));
    EXPECT_NEAR(byTorque.acceleration, a, 1e-9 * std::abs(a));
    const ObservativeReactions byAcc = observativeReactions(p, alpha, byTorque.acceleration);
    EXPECT_LT(difference(byTorque, byAcc, p), 1e-9);
    EXPECT_NEAR(byAcc.drive_torque, -T / (1 + alpha), 1e-9 * T);
  }
}

TEST(ObservativeModel, EngineFormulationsRunTheObservativeRoverAtTheSpecifiedAcceleration) {
  // The same specifications through the engine's forward dynamics: the
  // direct KKT formulation keeps x_G'' = a, psi = 0, and its multipliers stay
  // the closed-form reactions.
  std::mt19937 gen(113);
  const PlanarRoverParameters p = randomRover(gen);
  const double alpha = 1.7, a = 0.9;
  PlanarRover rover(p, observativeSpecifications(alpha, MotionLaw::linear(0.5, a)));
  mbd::FormulationOptions fo;
  fo.kind = mbd::Formulation::DirectKKT;
  mbd::Simulator sim(rover, fo);
  mbd::State s = rover.rollingState(0.5);
  sim.initialize(s);
  sim.advance(s, 1.0);
  EXPECT_NEAR(s.v[0], 0.5 + a * 1.0, 1e-6);
  EXPECT_NEAR(s.q[2], 0.0, 1e-9);
  EXPECT_NEAR(sim.acceleration()[0], a, 1e-9);
  const ObservativeReactions cf = closedFormReactions(p, alpha, a);
  const Eigen::VectorXd& lam = sim.lambda();
  const double W = p.totalMass() * p.gravity;
  EXPECT_NEAR(lam[0], cf.tangential[0], 1e-8 * W);
  EXPECT_NEAR(lam[1], cf.tangential[1], 1e-8 * W);
  EXPECT_NEAR(lam[2], cf.normal[0], 1e-8 * W);
  EXPECT_NEAR(lam[3], cf.normal[1], 1e-8 * W);
  EXPECT_NEAR(lam[4], cf.drive_torque, 1e-8 * W * p.wheel_radius);
}

TEST(ObservativeModel, VirtualFrictionIsTheLargestTangentialToNormalRatio) {
  ObservativeReactions r;
  r.tangential[0] = 3.0;
  r.tangential[1] = -8.0;
  r.normal[0] = 10.0;
  r.normal[1] = 20.0;
  EXPECT_DOUBLE_EQ(r.virtualFriction(), 0.4);
  r.normal[1] = 0.0;  // a wheel that lifts off needs infinite friction
  EXPECT_TRUE(std::isinf(r.virtualFriction()));
}
