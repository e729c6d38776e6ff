// simulateRover's quasi-static start (RoverSimulation.hpp, Start::QuasiStatic):
// the run starts in the quasi-static at-rest pose (the wheels already sunk in
// by what carries the weight, as solveQuasiStatic computes it: an independent
// code path) with no settling phase, and reaches the same steady state as the
// design-pose start with its 0.2 s settling phase; a terrain that is
// not a plane falls back to the settling phase and says so; held at rest it
// stays in the equilibrium the design-pose start settles to.
#include <gtest/gtest.h>

#include <cmath>

#include "QuasiStaticTestSupport.hpp"


using namespace rover::description;
using namespace rover::quasistatic;
using namespace rover::quasistatic::support;

namespace {

RoverModel qsStartModel(const rover::description::RoverDescription& d, const TerrainSpec& terrain) {
  BuildOptions o;
  o.gravity = d.scenario.gravity;
  o.soil = rover::terra::loadSoil(d.scenario.soil);
  o.soil.c_z = 600.0;
  o.terrain = terrain;
  return buildRoverModel(d, o);
}

SimulationResult qsStartRun(const rover::description::RoverDescription& d, const RoverModel& m, SimulationOptions::Start start,
                            double duration) {
  SimulationOptions so;
  so.start = start;
  so.duration = duration;
  so.integrator.absolute_tolerance = 1e-12;
  return simulateRover(d, m, so);
}

}  // namespace

TEST(QuasiStaticStart, StartsSunkInAndReachesTheSettledSteadyState) {
  const rover::description::RoverDescription d = rcp();
  TerrainSpec slope;
  slope.kind = TerrainSpec::Kind::Slope;
  slope.slope_deg = 10.0;
  const RoverModel m = qsStartModel(d, slope);
  const SimulationResult qs = qsStartRun(d, m, SimulationOptions::Start::QuasiStatic, 6.0);
  const SimulationResult st = qsStartRun(d, m, SimulationOptions::Start::Settle, 6.0);
  EXPECT_EQ(qs.start, "quasi-static");
  EXPECT_EQ(qs.settle_s, 0.0);
  EXPECT_TRUE(qs.notes.empty());
  EXPECT_EQ(st.start, "settle");
  EXPECT_EQ(st.settle_s, 0.2);
  // No settling phase: every step at h = 1 ms (6000), where the settled run
  // takes 2000 steps of 0.1 ms first.
  EXPECT_EQ(qs.stats.steps, 6000);
  EXPECT_EQ(st.stats.steps, 2000 + 5800);

  // The first sample (t = 1 ms): the wheels are already in at the
  // quasi-static at-rest sinkage, where the design-pose start has barely
  // touched the soil.
  QuasiStaticScenario rest = scenarioOf(d, 10.0);
  rest.drive = QuasiStaticScenario::Drive::Rates;
  rest.wheel_rates.assign(d.wheels.size(), 0.0);
  rest.body_velocity = 0.0;
  rest.time_s = 0.0;
  const QuasiStaticResult at_rest = solveQuasiStatic(d, rest);
  ASSERT_FALSE(qs.history.empty());
  ASSERT_EQ(qs.history.front().wheels.size(), at_rest.wheels.size());
  for (std::size_t k = 0; k < at_rest.wheels.size(); ++k) {
    EXPECT_NEAR(qs.history.front().wheels[k].sinkage, at_rest.wheels[k].sinkage_m, 0.05 * at_rest.wheels[k].sinkage_m)
        << at_rest.wheels[k].name;
    EXPECT_LT(st.history.front().wheels[k].sinkage, 0.5 * at_rest.wheels[k].sinkage_m) << at_rest.wheels[k].name;
  }

  // Same steady state as the settled start (measured: normal forces within
  // 0.13 N of 16.5-533 N, slip within 2e-5 over 10 s; 6 s here: sinkage of
  // the lightly loaded front wheels 0.6 % apart, the others < 0.1 %).
  ASSERT_TRUE(qs.steady.reached);
  ASSERT_TRUE(st.steady.reached);
  const double load = d.totalMass() * d.scenario.gravity / static_cast<double>(d.wheels.size());
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    EXPECT_NEAR(qs.steady.wheels[k].normal, st.steady.wheels[k].normal, 2e-3 * load) << d.wheels[k].name;
    EXPECT_NEAR(qs.steady.wheels[k].sinkage, st.steady.wheels[k].sinkage, 1e-2 * st.steady.wheels[k].sinkage)
        << d.wheels[k].name;
  }
  EXPECT_NEAR(qs.steady.rover_slip, st.steady.rover_slip, 1e-3);
  EXPECT_NEAR(qs.steady.nfd_sample, st.steady.nfd_sample, 2e-3 * load);
}

TEST(QuasiStaticStart, ATerrainThatIsNotAPlaneFallsBackToTheSettlingPhase) {
  const rover::description::RoverDescription d = rcp();
  TerrainSpec step;
  step.kind = TerrainSpec::Kind::Step;
  step.step_height = 0.05;
  const RoverModel m = qsStartModel(d, step);
  const SimulationResult r = qsStartRun(d, m, SimulationOptions::Start::QuasiStatic, 0.3);
  EXPECT_EQ(r.start, "settle");
  EXPECT_EQ(r.settle_s, 0.2);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("quasi-static start not available"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("not a plane"), std::string::npos) << r.notes[0];
  EXPECT_EQ(r.stats.steps, 2000 + 100);
}

// Held at rest (every wheel locked at zero rate) the quasi-static pose is the
// model's own equilibrium: the run stays there (no corrector cap: it runs the
// fixed point, RoverSimulation.cpp) and its means equal those the design-pose
// start settles to, an independent path (measured: normal forces within
// 1e-5 N of 145-414 N).
TEST(QuasiStaticStart, AtRestStaysInTheSettledEquilibriumWithoutCorrectorCaps) {
  const rover::description::RoverDescription d = rcp();
  const RoverModel m = buildRoverModel(d, atRestBuildOptions(d));
  SimulationOptions so;
  so.start = SimulationOptions::Start::QuasiStatic;
  so.duration = 2.0;
  so.integrator.absolute_tolerance = 1e-12;
  so.window_s = 0.25;
  const SimulationResult qs = simulateRover(d, m, so);
  const SimulationResult st = settledAtRest(d, 2.0);
  EXPECT_EQ(qs.start, "quasi-static");
  EXPECT_EQ(qs.stats.corrector_cap_hits, 0);
  ASSERT_TRUE(qs.steady.reached);
  ASSERT_TRUE(st.steady.reached);
  EXPECT_EQ(qs.steady.from_s, 0.25);  // steady from the first window pair
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    EXPECT_NEAR(qs.steady.wheels[k].normal, st.steady.wheels[k].normal, 1e-4 * st.steady.wheels[k].normal)
        << d.wheels[k].name;
    EXPECT_NEAR(qs.steady.wheels[k].sinkage, st.steady.wheels[k].sinkage, 1e-4 * st.steady.wheels[k].sinkage)
        << d.wheels[k].name;
    EXPECT_NEAR(qs.steady.wheels[k].normal, qs.steady.wheels[partnerWheel(d, k)].normal,
                1e-9 * qs.steady.wheels[k].normal)
        << d.wheels[k].name;
  }
}
