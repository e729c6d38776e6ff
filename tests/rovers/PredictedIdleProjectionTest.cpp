// The end-of-step projection skipped where the corrector's last evaluation
// predicts it idle (IntegratorOptions::predict_idle_projection, on by
// default; ForwardDynamics::projectionIdle) must leave the trajectory as it
// is without the prediction: a skipped projection is one that would have
// corrected nothing. An independent path: the same run with every projection
// evaluated and measured. Any wrong prediction (a step whose drift was above
// the tolerance, predicted below half of it) would correct in one run and not
// in the other, and the wheel loads, computed from the state, would part.
#include <gtest/gtest.h>

#include <cmath>

#include "QuasiStaticTestSupport.hpp"

namespace rover::quasistatic::support {
namespace {

description::SimulationResult climbWithPrediction(bool predict, double slope_deg, bool at_rest) {
  using namespace description;
  const RoverDescription d = rcp();
  BuildOptions o = at_rest ? atRestBuildOptions(d) : BuildOptions{};
  if (!at_rest) {
    o.gravity = d.scenario.gravity;
    o.soil = terra::loadSoil(d.scenario.soil);
    o.soil.c_z = 600.0;  // rover_sim's Azimi damping
    o.terrain.kind = TerrainSpec::Kind::Slope;
    o.terrain.slope_deg = slope_deg;
  }
  const RoverModel m = buildRoverModel(d, o);
  SimulationOptions so;
  so.duration = 2.0;
  so.integrator.absolute_tolerance = 1e-12;  // rover_sim's corrector tolerance
  so.integrator.predict_idle_projection = predict;
  return simulateRover(d, m, so);
}

void expectSameTrajectory(const description::SimulationResult& on, const description::SimulationResult& off) {
  ASSERT_EQ(on.history.size(), off.history.size());
  // The skipped projections would have corrected nothing, so both runs
  // corrected in the same steps, as often.
  EXPECT_EQ(on.stats.projection_corrections, off.stats.projection_corrections);
  EXPECT_EQ(on.stats.factorizations, off.stats.factorizations);
  EXPECT_EQ(on.stats.evaluations, off.stats.evaluations);
  double pose = 0.0;
  for (std::size_t i = 0; i < on.history.size(); ++i) {
    const auto& a = on.history[i];
    const auto& b = off.history[i];
    ASSERT_EQ(a.wheels.size(), b.wheels.size());
    for (std::size_t k = 0; k < a.wheels.size(); ++k) {
      // The wheel readings come from the corrector's evaluations: bit for bit.
      ASSERT_EQ(a.wheels[k].normal, b.wheels[k].normal) << "t = " << a.t << " wheel " << k;
      ASSERT_EQ(a.wheels[k].slip, b.wheels[k].slip) << "t = " << a.t << " wheel " << k;
      ASSERT_EQ(a.wheels[k].sinkage, b.wheels[k].sinkage) << "t = " << a.t << " wheel " << k;
    }
    // The recorded body pose is read from the last evaluation's kinematics:
    // the corrector's last iterate when the projection was skipped, within
    // the corrector tolerance of the new state.
    pose = std::max(pose, (a.position - b.position).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(pose, 1e-9);  // [m]
}

TEST(PredictedIdleProjection, RcpClimbIsTheSameWithAndWithoutThePrediction) {
  const auto on = climbWithPrediction(true, 10.0, false);
  const auto off = climbWithPrediction(false, 10.0, false);
  // The prediction pays only if most steps need no projection (when
  // written: 70 % of the 3800 steps of these 2 s, the 2000 settling steps of
  // 0.1 ms included; 90 % of the 11800 steps of rover_sim's 10 s run).
  EXPECT_GT(on.stats.projections_skipped, 0.6 * static_cast<double>(on.stats.steps));
  EXPECT_EQ(off.stats.projections_skipped, 0);
  expectSameTrajectory(on, off);
}

TEST(PredictedIdleProjection, RcpAtRestIsTheSameWithAndWithoutThePrediction) {
  const auto on = climbWithPrediction(true, 0.0, true);
  const auto off = climbWithPrediction(false, 0.0, true);
  EXPECT_GT(on.stats.projections_skipped, 0.5 * static_cast<double>(on.stats.steps));
  expectSameTrajectory(on, off);
}

}  // namespace
}  // namespace rover::quasistatic::support
