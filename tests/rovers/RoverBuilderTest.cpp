// The engine builder of rover descriptions (RoverModel.hpp) against the
// independent static solver (StaticWheelLoads.hpp) and the description's own
// equation count: the engine's wheel normal forces at rest on flat rigid
// ground equal the statically determinate answer, port and starboard forces
// are equal, a mirrored description gives mirrored forces, and the assembled
// model has the equation counts of issue 14 item 3.
#include <gtest/gtest.h>

#include "DescriptionTestSupport.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/EquationCount.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"
#include "rover/terramechanics/SoilFile.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace rover_builder_test {

using namespace rover;
using namespace rover::description;

namespace {

RoverDescription file(const char* name) { return readRoverDescription(rover::test::source(std::string("data/rovers/") + name)); }

BuildOptions rigidAtRest(const RoverDescription& d) {
  BuildOptions o;
  o.ground = ContactModel::Rigid;
  o.gravity = d.scenario.gravity;
  o.at_rest = true;
  o.rigid_contact = BuildOptions::RigidContact::Frictionless;
  return o;
}

// Normal forces of the rigid contacts (multiplier of the no-penetration row)
// solved by the engine at the design pose at rest.
std::vector<double> rigidNormalForces(const RoverModel& m) {
  mbd::Simulator sim(*m.system);
  mbd::State s = m.system->initialState();
  sim.initialize(s);
  std::vector<double> N;
  for (mbd::ConstraintIndex c : m.contact) N.push_back(sim.lambda()[m.system->constraintRow(c)]);
  return N;
}

// Wheel k's partner across the x-y plane (same x, opposite z).
std::size_t partner(const RoverDescription& d, std::size_t k) {
  for (std::size_t j = 0; j < d.wheels.size(); ++j) {
    const Vec3 a = d.bodies[static_cast<std::size_t>(d.wheels[k].body)].com_W;
    const Vec3 b = d.bodies[static_cast<std::size_t>(d.wheels[j].body)].com_W;
    if (std::abs(a.x() - b.x()) < 1e-12 && std::abs(a.z() + b.z()) < 1e-12 && j != k) return j;
  }
  return k;
}

// The RCP with its movable mass 0.15 m to starboard: loads that are not
// port/starboard symmetric, so that mirroring is a real check.
RoverDescription rcpLoadedToStarboard() {
  RoverDescription d = file("rcp.toml");
  for (Payload& p : d.payloads)
    if (p.name == "movable") p.at.point_W.z() = 0.15;
  return d;
}

// Soft soil at rest (the rover_sim --at-rest defaults: Azimi damping
// 600 N s/m, v_eps 0.02 m/s): mean normal forces over the last 0.25 s of a
// 1.5 s run. Settle: from the design pose; QuasiStatic: from the
// quasi-static at-rest pose; both at the engine's default integrator options.
std::vector<double> softNormalForces(const RoverDescription& d,
                                     SimulationOptions::Start start = SimulationOptions::Start::Settle) {
  BuildOptions o;
  o.gravity = d.scenario.gravity;
  o.at_rest = true;
  o.soil = terra::loadSoil(d.scenario.soil);
  o.soil.c_z = 600.0;
  o.wheel_options.speed_regularization = 0.02;
  const RoverModel m = buildRoverModel(d, o);
  SimulationOptions so;
  so.start = start;
  so.duration = 1.5;
  so.integrator.absolute_tolerance = 1e-12;
  // The default integrator options for both starts. (The design-pose start
  // used to need the fixed point with inexact inner solves: with the
  // defaults the MER-class capped the corrector at >10 % of its settling
  // steps, because the multipass soil of its followers flipped with the sign
  // of the creeping leaders' slip; WheelForces::contact_slip.)
  so.window_s = 0.25;
  const SimulationResult r = simulateRover(d, m, so);
  EXPECT_EQ(r.stats.corrector_cap_hits, 0);
  std::vector<double> N(d.wheels.size(), 0.0);
  int n = 0;
  for (const Sample& x : r.history)
    if (x.t >= 1.25) {
      for (std::size_t k = 0; k < N.size(); ++k) N[k] += x.wheels[k].normal;
      ++n;
    }
  for (double& v : N) v /= n;
  return N;
}

}  // namespace

TEST(RoverBuilder, RigidAtRestMatchesStaticLoads) {
  for (const char* name : {"rcp.toml", "mer_class.toml"}) {
    SCOPED_TRACE(name);
    const RoverDescription d = file(name);
    const RoverModel m = buildRoverModel(d, rigidAtRest(d));
    const WheelLoads ref = staticWheelLoads(d, d.scenario.gravity);
    const std::vector<double> N = rigidNormalForces(m);
    ASSERT_EQ(N.size(), ref.normal_N.size());
    for (std::size_t k = 0; k < N.size(); ++k) {
      EXPECT_NEAR(N[k], ref.normal_N[k], 1e-6 * std::abs(ref.normal_N[k])) << ref.wheels[k];
    }
  }
}

TEST(RoverBuilder, EquationCounts) {
  const RoverDescription d = file("rcp.toml");
  BuildOptions rigid = rigidAtRest(d);
  rigid.rigid_contact = BuildOptions::RigidContact::NoSlip;
  EXPECT_EQ(buildRoverModel(d, rigid).equations(), 183);
  BuildOptions soft;
  soft.soil = terra::loadSoil(rover::test::source("data/soils/A.toml"));
  const RoverModel m = buildRoverModel(d, soft);
  EXPECT_EQ(m.equations(), countEquations(d, ContactModel::Soil).total());
  EXPECT_EQ(m.equations(), 159);
}

// Juno3D (four wheels on a rigid chassis) is statically indeterminate: the
// engine's forces need only balance the weight and its moments.
TEST(RoverBuilder, Juno3dRigidAtRestBalancesWeightAndMoments) {
  const RoverDescription d = file("juno3d.toml");
  const RoverModel m = buildRoverModel(d, rigidAtRest(d));
  const std::vector<double> N = rigidNormalForces(m);
  const double W = d.totalMass() * d.scenario.gravity;
  const Vec3 G = d.centreOfMass();
  double sum = 0, mx = 0, mz = 0;
  for (std::size_t k = 0; k < N.size(); ++k) {
    const Vec3 c = d.contactPoint(static_cast<int>(k));
    sum += N[k];
    mx += N[k] * c.x();
    mz += N[k] * c.z();
  }
  EXPECT_NEAR(sum, W, 1e-6 * W);
  EXPECT_NEAR(mx, W * G.x(), 1e-6 * W);
  EXPECT_NEAR(mz, W * G.z(), 1e-6 * W);
}

// The 4-equation no-slip contact: indeterminate, but the normal forces still
// carry the weight.
TEST(RoverBuilder, NoSlipRigidAtRestCarriesTheWeight) {
  const RoverDescription d = file("rcp.toml");
  BuildOptions o = rigidAtRest(d);
  o.rigid_contact = BuildOptions::RigidContact::NoSlip;
  const std::vector<double> N = rigidNormalForces(buildRoverModel(d, o));
  double sum = 0;
  for (double v : N) sum += v;
  const double W = d.totalMass() * d.scenario.gravity;
  EXPECT_NEAR(sum, W, 1e-6 * W);
}

TEST(RoverBuilder, PortStarboardEqualAndMirroredDescriptionGivesMirroredForces) {
  const RoverDescription d = file("rcp.toml");
  const std::vector<double> N = rigidNormalForces(buildRoverModel(d, rigidAtRest(d)));
  for (std::size_t k = 0; k < N.size(); ++k) EXPECT_NEAR(N[k], N[partner(d, k)], 1e-9 * N[k]) << d.wheels[k].name;

  const RoverDescription a = rcpLoadedToStarboard();
  const RoverDescription b = rover::test::mirrored(a);
  const std::vector<double> Na = rigidNormalForces(buildRoverModel(a, rigidAtRest(a)));
  const std::vector<double> Nb = rigidNormalForces(buildRoverModel(b, rigidAtRest(b)));
  const WheelLoads ref = staticWheelLoads(a, a.scenario.gravity);
  bool asymmetric = false;
  for (std::size_t k = 0; k < Na.size(); ++k) {
    EXPECT_NEAR(Nb[k], Na[k], 1e-9 * Na[k]) << a.wheels[k].name;  // same wheel, reflected place
    EXPECT_NEAR(Na[k], ref.normal_N[k], 1e-6 * ref.normal_N[k]) << a.wheels[k].name;
    asymmetric = asymmetric || std::abs(Na[k] - Na[partner(a, k)]) > 1.0;
  }
  EXPECT_TRUE(asymmetric);
}

TEST(RoverBuilder, SoftSoilAtRestMatchesStaticLoadsWithinOnePercent) {
  for (const char* name : {"rcp.toml", "mer_class.toml"}) {
    SCOPED_TRACE(name);
    RoverDescription d = file(name);
    // The RCP at the geometry this check was validated with (the uncalibrated
    // guesses; 0.6 % off). At the calibrated geometry (rcp.toml) the middle
    // wheels carry 2.7 times the front ones, sink deeper and pitch the side
    // bogies, so the sunk-in contact points are a few % off the design pose's:
    // physics the static solver (design pose) does not have, not an engine error;
    // QuasiStaticRover.AtRestOnSoftSoil... checks the calibrated geometry against
    // the quasi-static model at rest, which has the sunk-in pose (1e-4).
    if (std::string(name) == "rcp.toml")
      d = applyDesignParameters(d, {{"main_com_x_m", 0.0},
                                    {"side_bogie_pivot_x_m", 0.20},
                                    {"main_com_y_m", 0.60},
                                    {"side_bogie_pivot_y_m", 0.46}});
    const WheelLoads ref = staticWheelLoads(d, d.scenario.gravity);
    for (const auto start : {SimulationOptions::Start::Settle, SimulationOptions::Start::QuasiStatic}) {
      SCOPED_TRACE(start == SimulationOptions::Start::Settle ? "settle start" : "quasi-static start");
      const std::vector<double> N = softNormalForces(d, start);
      for (std::size_t k = 0; k < N.size(); ++k) {
        EXPECT_NEAR(N[k], ref.normal_N[k], 0.01 * ref.normal_N[k]) << d.wheels[k].name;
        EXPECT_NEAR(N[k], N[partner(d, k)], 1e-6 * N[k]) << d.wheels[k].name;
      }
    }
  }
}

TEST(RoverBuilder, PayloadMergedByParallelAxisTheorem) {
  // Two point-like pieces: the body's central inertia plus m d^2 terms.
  const RoverDescription d = file("rcp.toml");
  BuildOptions o = rigidAtRest(d);
  const RoverModel m = buildRoverModel(d, o);
  const int b = d.body("main_body");
  const mbd::Body& merged = m.system->body(m.body[static_cast<std::size_t>(b)]);
  const Payload* p = nullptr;
  for (const Payload& x : d.payloads)
    if (x.name == "movable") p = &x;
  ASSERT_NE(p, nullptr);
  const double mb = d.bodies[static_cast<std::size_t>(b)].mass, mp = p->mass;
  EXPECT_NEAR(merged.mass, mb + mp, 1e-12);
  const Vec3 G = (mb * d.bodies[static_cast<std::size_t>(b)].com_W + mp * p->at.point_W) / (mb + mp);
  EXPECT_LT((m.system->initialKinematics()[static_cast<std::size_t>(b)].p_WG - G).norm(), 1e-12);
  // About the lateral axis: J_zz = J_b,zz + mb (dx_b^2 + dy_b^2) + mp (dx_p^2 + dy_p^2).
  const Vec3 db = d.bodies[static_cast<std::size_t>(b)].com_W - G, dp = p->at.point_W - G;
  const double Jzz = d.bodies[static_cast<std::size_t>(b)].inertia_W(2, 2) + p->inertia_W(2, 2) +
                     mb * (db.x() * db.x() + db.y() * db.y()) + mp * (dp.x() * dp.x() + dp.y() * dp.y());
  EXPECT_NEAR(merged.inertia_B(2, 2), Jzz, 1e-12 * Jzz);
}

}  // namespace rover_builder_test
