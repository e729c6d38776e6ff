// The NLopt design/operation optimizers of Chapter 3 against their closed
// forms and against fine sweeps (the optimizers' answers must match the
// sweeps' best points within the sweep resolution).
#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/CentreOfMassOptimizer.hpp"
#include "rover/optimize/design/TorqueSplitOptimizer.hpp"

using namespace rover;
using namespace rover::opt;

namespace {
rovers::RoverDescription load(const char* name) {
  return rovers::loadRover(std::string(ROVER_SOURCE_DIR "/data/rovers/") + name);
}
}  // namespace

TEST(DesignTorqueSplit, OptimumMatchesClosedFormAndFineSweep) {
  for (const char* file : {"small_rover.toml", "juno.toml"}) {
    const rovers::PlanarRoverParameters p = load(file).rover();
    for (double a : {0.25, 1.0, 2.0}) {
      const TorqueSplitOptions o;
      const TorqueSplitOptimum opt = minimizeVirtualFriction(p, a, o);
      const double alpha_star = equalFrictionAlpha(p, a);
      EXPECT_NEAR(opt.alpha, alpha_star, 1e-6 * alpha_star) << file << " a = " << a;
      // At the optimum both wheels need the same friction, which is then the
      // total traction over the weight: (m_b + 2 m_w) a / W = a / g whatever the rover.
      EXPECT_NEAR(opt.virtual_friction, a / p.gravity, 1e-8);
      // At the optimum both wheels need the same friction.
      const auto& r = opt.reactions;
      EXPECT_NEAR(r.tangential[0] / r.normal[0], r.tangential[1] / r.normal[1], 1e-8);
      const TorqueSplitGridBest grid = sweepVirtualFriction(p, a, o, 4001);
      EXPECT_LE(std::abs(std::log(opt.alpha) - std::log(grid.alpha)), grid.spacing) << file << " a = " << a;
      EXPECT_LE(opt.virtual_friction, grid.virtual_friction + 1e-12);
      // Without wheel inertia the optimum splits the torque as the load
      // (alpha* - N2/N1 = O(I_w / (m r^2)) = 1e-7 here).
      rovers::PlanarRoverParameters q = p;
      q.wheel_inertia = 1e-7 * p.totalMass() * p.wheel_radius * p.wheel_radius;
      const rovers::ObservativeReactions n = rovers::closedFormReactions(q, 1.0, a);
      EXPECT_NEAR(minimizeVirtualFriction(q, a, o).alpha, n.normal[1] / n.normal[0], 1e-5);
    }
  }
  EXPECT_THROW(minimizeVirtualFriction(load("small_rover.toml").rover(), 0.0), InputError);
}

TEST(DesignCentreOfMass, OffsetOptimumMatchesClosedFormAndFineSweep) {
  for (const char* file : {"small_rover.toml", "juno.toml"}) {
    const rovers::RoverDescription d = load(file);
    for (double a : {0.0, 0.5, 1.5}) {
      const BalanceOptions o = defaultBalanceBounds(d, BalanceVariable::Offset);
      const BalanceOptimum opt = equalizeNormalReactions(d, BalanceVariable::Offset, a, o);
      EXPECT_NEAR(opt.value, balancingOffset(d.rover(), a), 1e-9) << file << " a = " << a;
      EXPECT_NEAR(opt.normal_difference, 0.0, 1e-6);
      const BalanceGridBest grid = sweepNormalBalance(d, BalanceVariable::Offset, a, o, 2001);
      EXPECT_LE(std::abs(opt.value - grid.value), grid.spacing) << file << " a = " << a;
    }
  }
}

TEST(DesignCentreOfMass, PayloadPositionThatEqualizesJuno) {
  const rovers::RoverDescription d = load("juno.toml");
  const BalanceOptions o = defaultBalanceBounds(d, BalanceVariable::PayloadPosition);
  const BalanceOptimum opt = equalizeNormalReactions(d, BalanceVariable::PayloadPosition, 0.0, o);
  // At constant speed the normal reactions are equal when the main body's G
  // is over the axles' midpoint: m_base d_base + m_p (d_base + x_p) = 0, x_p
  // measured from the base body's G.
  const double expected = -(d.base.body_mass + d.payload.mass) * d.base.centreOfMassOffset() / d.payload.mass;
  EXPECT_NEAR(opt.value, expected, 1e-9);
  EXPECT_NEAR(opt.rover.centreOfMassOffset(), 0.0, 1e-9);
  const BalanceGridBest grid = sweepNormalBalance(d, BalanceVariable::PayloadPosition, 0.0, o, 2001);
  EXPECT_LE(std::abs(opt.value - grid.value), grid.spacing);
  // The small rover has no payload to move.
  EXPECT_THROW(defaultBalanceBounds(load("small_rover.toml"), BalanceVariable::PayloadPosition), InputError);
}
