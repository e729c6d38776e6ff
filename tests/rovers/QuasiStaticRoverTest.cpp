// The quasi-static 3-D rover model (QuasiStaticRover.hpp, issue 16 item 1):
// at rest on frictionless rigid ground it reproduces the statically
// determinate loads (StaticWheelLoads, an independent code path) to 1e-9; on
// a straight slope port and starboard are equal; a slope the rover cannot
// climb is a ComputationError; and its steady state agrees with the dynamic
// steady state of simulateRover (the same multibody model time-stepped) within
// 2 % on normal forces, NFD, slip and drawbar pull over random RCP designs
// (4 here; 20 in QuasiStaticRoverLongTest.cpp, label `long`).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <cmath>
#include <random>

#include "DescriptionTestSupport.hpp"
#include "QuasiStaticTestSupport.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace quasi_static_rover_test {

using namespace rover;
using namespace rover::description;
using namespace rover::quasistatic;
using namespace rover::quasistatic::support;

namespace {

QuasiStaticScenario rigidAtRest(const RoverDescription& d) {
  QuasiStaticScenario s;
  s.ground = ContactModel::Rigid;
  s.gravity = d.scenario.gravity;
  s.drive = QuasiStaticScenario::Drive::Rates;
  s.wheel_rates.assign(d.wheels.size(), 0.0);
  s.body_velocity = 0.0;
  return s;
}

}  // namespace

TEST(QuasiStaticRover, AtRestOnRigidGroundEqualsTheStaticLoads) {
  struct Case {
    const char* file;
    std::vector<std::pair<std::string, double>> set;
  };
  // Internal torques and actuator forces across the passive joints included.
  const std::vector<Case> cases = {{"rcp.toml", {}},
                                   {"rcp.toml", {{"payload_x_m", 0.4}, {"bogie_torque_Nm", 30.0}}},
                                   {"rcp.toml", {{"actuator_force_N", 300.0}, {"front_mass_kg", 20.0}}},
                                   {"mer_class.toml", {}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const RoverDescription d =
        applyDesignParameters(readRoverDescription(rover::test::source(std::string("data/rovers/") + c.file)), c.set);
    const WheelLoads ref = staticWheelLoads(d, d.scenario.gravity);
    const QuasiStaticResult r = solveQuasiStatic(d, rigidAtRest(d));
    ASSERT_EQ(r.wheels.size(), ref.normal_N.size());
    for (std::size_t k = 0; k < ref.normal_N.size(); ++k)
      EXPECT_NEAR(r.wheels[k].normal_N, ref.normal_N[k], 1e-9 * std::abs(ref.normal_N[k])) << r.wheels[k].name;
    EXPECT_NEAR(r.nfd_sample_N, sampleNfd(ref), 1e-9 * ref.weight_N);
    EXPECT_NEAR(r.lateral_force_N, 0.0, 1e-9 * ref.weight_N);
  }
}

TEST(QuasiStaticRover, RigidFourWheeledChassisIsNotStaticallyDeterminate) {
  const RoverDescription d = readRoverDescription(rover::test::source("data/rovers/juno3d.toml"));
  EXPECT_THROW(solveQuasiStatic(d, rigidAtRest(d)), ComputationError);
}

// At rest on soft soil the heavily loaded wheels sink deeper than the others
// and the bogies pitch, so the loads are not those of the design pose
// (staticWheelLoads) but of the sunk-in pose. The independent reference at
// the same physics is the dynamic model settled at rest (simulateRover with
// the engine's default corrector; Azimi damping 600 N s/m, which vanishes at
// rest; v_eps 0.02 m/s in both): its steady-state means. They agree to what
// 2 s of damped settling leaves (measured 5e-6 on the normal forces, 7e-6 on
// the sinkages, calibrated rcp.toml), and the weight is carried exactly. The
// calibrated split is far from even (middle wheels about 2.8 x the front),
// so this compares unequal numbers.
TEST(QuasiStaticRover, AtRestOnSoftSoilCarriesTheWeightAsTheSettledDynamicModel) {
  const RoverDescription d = rcp();
  const QuasiStaticResult r = atRestQuasiStatic(d);
  const SimulationResult dyn = settledAtRest(d, 2.0);
  ASSERT_TRUE(dyn.steady.reached);
  ASSERT_EQ(dyn.steady.wheels.size(), r.wheels.size());
  const WheelLoads ref = staticWheelLoads(d, d.scenario.gravity);
  double sum = 0.0;
  for (std::size_t k = 0; k < r.wheels.size(); ++k) {
    const auto& w = dyn.steady.wheels[k];
    sum += r.wheels[k].normal_N;
    std::printf("%s: quasi-static %.4f N, dynamic at rest %.4f N, design-pose static %.3f N\n",
                r.wheels[k].name.c_str(), r.wheels[k].normal_N, w.normal, ref.normal_N[k]);
    EXPECT_NEAR(r.wheels[k].normal_N, w.normal, 1e-4 * w.normal) << r.wheels[k].name;
    EXPECT_NEAR(r.wheels[k].sinkage_m, w.sinkage, 1e-4 * w.sinkage) << r.wheels[k].name;
  }
  EXPECT_NEAR(r.nfd_sample_N, dyn.steady.nfd_sample, 1e-4 * dyn.steady.nfd_sample);
  EXPECT_GT(r.wheels[1].normal_N, 2.5 * r.wheels[0].normal_N);
  EXPECT_NEAR(sum, ref.weight_N, 1e-8 * ref.weight_N);
}

TEST(QuasiStaticRover, PortAndStarboardAreEqualOnAStraightSlope) {
  const RoverDescription d = applyDesignParameters(rcp(), {{"payload_x_m", 0.3}, {"bogie_torque_Nm", 20.0}});
  for (bool with_velocity : {false, true}) {
    QuasiStaticScenario s = scenarioOf(d, 10.0);
    if (with_velocity) s.body_velocity = 0.04;
    const QuasiStaticResult r = solveQuasiStatic(d, s);
    for (std::size_t k = 0; k < r.wheels.size(); ++k) {
      const std::size_t p = partnerWheel(d, k);
      ASSERT_NE(p, k);
      EXPECT_NEAR(r.wheels[k].normal_N, r.wheels[p].normal_N, 1e-7 * r.weight_N) << r.wheels[k].name;
      EXPECT_NEAR(r.wheels[k].slip, r.wheels[p].slip, 1e-9) << r.wheels[k].name;
      EXPECT_NEAR(r.wheels[k].sinkage_m, r.wheels[p].sinkage_m, 1e-9) << r.wheels[k].name;
    }
    EXPECT_NEAR(r.yaw_moment_Nm, 0.0, 1e-7 * r.weight_N);
    EXPECT_NEAR(r.lateral_force_N, 0.0, 1e-7 * r.weight_N);
    EXPECT_LE(r.iterations, 20);
    EXPECT_LE(r.residual, 1e-10);
  }
}

TEST(QuasiStaticRover, TooSteepASlopeIsAComputationError) {
  const RoverDescription d = rcp();
  try {
    solveQuasiStatic(d, scenarioOf(d, 40.0));
    FAIL() << "expected a NoSteadyStateError";
  } catch (const NoSteadyStateError& e) {
    EXPECT_EQ(e.reason(), NoSteadyState::SlidesBack) << e.what();
    const std::string what = e.what();
    EXPECT_TRUE(what.find("slides back") != std::string::npos || what.find("cannot climb") != std::string::npos)
        << what;
  }
}

TEST(QuasiStaticRover, BadScenariosAreInputErrors) {
  const RoverDescription d = rcp();
  QuasiStaticScenario s = scenarioOf(d, 10.0);
  s.heading_deg = 30.0;  // across the slope without a lateral wheel model
  EXPECT_THROW(solveQuasiStatic(d, s), InputError);
  s = scenarioOf(d, 10.0);
  s.drive = QuasiStaticScenario::Drive::Rates;
  s.wheel_rates = {0.4, 0.4};
  EXPECT_THROW(solveQuasiStatic(d, s), InputError);
  s = scenarioOf(d, 70.0);
  EXPECT_THROW(solveQuasiStatic(d, s), InputError);
}

// Four random designs (a subset of the long test's 20, same generator).
TEST(QuasiStaticRover, AgreesWithTheDynamicSteadyStateOnFourRandomDesigns) {
  const Agreement a = compareRandomDesigns(4, 20161217u);
  EXPECT_LE(a.normal, 0.02);
  EXPECT_LE(a.nfd, 0.02);
  EXPECT_LE(a.slip, 0.02);
  EXPECT_LE(a.drawbar, 0.02);
  EXPECT_LE(a.motor_torque, 0.02);
}

// Torque control against velocity control at a prescribed body velocity
// (drawbar-pull scenario): the motor torques of the velocity-controlled
// steady state, prescribed, give back its wheel rates, loads and drawbar pull
// (the spin equations and their Jacobian columns, another path). Without a
// prescribed velocity constant torques leave the speed undetermined: an
// InputError.
TEST(QuasiStaticRover, TorqueControlAtTheVelocityControlTorquesGivesTheSameState) {
  // A bogie torque of +10 N m keeps the light front wheels of the calibrated
  // RCP on the ground (dynamic run: 34 N each; at -10 N m they lift off, and
  // there is no steady state with every wheel in contact).
  const RoverDescription d = applyDesignParameters(rcp(), {{"payload_x_m", 0.25}, {"bogie_torque_Nm", 10.0}});
  QuasiStaticScenario sv = scenarioOf(d, 8.0);
  sv.body_velocity = 0.05;
  const QuasiStaticResult v = solveQuasiStatic(d, sv);
  QuasiStaticScenario s = sv;
  s.drive = QuasiStaticScenario::Drive::Torques;
  for (const QuasiStaticWheel& w : v.wheels) s.wheel_torques.push_back(w.motor_torque_Nm);
  const QuasiStaticResult t = solveQuasiStatic(d, s);
  for (std::size_t k = 0; k < v.wheels.size(); ++k) {
    EXPECT_NEAR(t.wheels[k].omega_rad_s, 0.4, 1e-7) << v.wheels[k].name;
    EXPECT_NEAR(t.wheels[k].normal_N, v.wheels[k].normal_N, 1e-6 * v.weight_N) << v.wheels[k].name;
    EXPECT_NEAR(t.wheels[k].slip, v.wheels[k].slip, 1e-7) << v.wheels[k].name;
  }
  EXPECT_NEAR(t.drawbar_pull_N, v.drawbar_pull_N, 1e-6 * v.weight_N);
  s.body_velocity = std::nan("");
  EXPECT_THROW(solveQuasiStatic(d, s), InputError);
}

namespace {
int runTool(const std::string& args, const rover::test::TestTempDir& dir) {
  const std::string cmd = std::string(ROVER_BIN_DIR "/rover_sim ") + args + " >" + (dir.path() / "out.txt").string() +
                          " 2>" + (dir.path() / "err.txt").string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return nlohmann::json::parse(s.str());
}
}  // namespace

// rover_sim --quasi-static: every summary.json key of a dynamic run, the
// library's numbers, criterion "quasi-static"; exit 1 and nothing written on
// a slope the rover cannot climb, exit 2 on a terrain that is not a plane.
TEST(QuasiStaticRover, RoverSimQuasiStaticWritesTheSummaryKeys) {
  const rover::test::TestTempDir dir("rover_sim_quasi_static");
  const std::string rover = "--rover " + rover::test::source("data/rovers/rcp.toml");
  ASSERT_EQ(runTool(rover + " --terrain slope:10 --duration 0.3 --window 0.1 --out " + (dir.path() / "dyn").string(), dir), 0);
  ASSERT_EQ(runTool(rover + " --terrain slope:10 --quasi-static --out " + (dir.path() / "qs").string(), dir), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "qs" / "history.csv"));
  const auto dyn = readJson(dir.path() / "dyn" / "summary.json"), qs = readJson(dir.path() / "qs" / "summary.json");
  for (const auto& [key, value] : dyn.items()) EXPECT_TRUE(qs.contains(key)) << key;
  for (const auto& [key, value] : dyn["wheels"][0].items()) EXPECT_TRUE(qs["wheels"][0].contains(key)) << key;
  EXPECT_EQ(qs["steady_state"]["criterion"], "quasi-static");
  EXPECT_TRUE(qs["realtime_factor"].is_null());
  EXPECT_TRUE(qs["drawbar_pull_N"].is_null());
  const RoverDescription d = rcp();
  const QuasiStaticResult r = solveQuasiStatic(d, scenarioOf(d, 10.0));
  EXPECT_DOUBLE_EQ(qs["slip"].get<double>(), r.rover_slip);
  EXPECT_DOUBLE_EQ(qs["nfd_sample_N"].get<double>(), r.nfd_sample_N);
  for (std::size_t k = 0; k < r.wheels.size(); ++k)
    EXPECT_DOUBLE_EQ(qs["wheels"][k]["normal_force_N"].get<double>(), r.wheels[k].normal_N);
  EXPECT_EQ(runTool(rover + " --terrain slope:45 --quasi-static --out " + (dir.path() / "steep").string(), dir), 1);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "steep"));
  EXPECT_EQ(runTool(rover + " --terrain step:0.1 --quasi-static --out " + (dir.path() / "step").string(), dir), 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "step"));
}

// The other shipped rovers: the MER-class rocker-bogie (its differential is
// one coordinate, +beta left and -beta right) and Juno3D (a rigid chassis on
// four wheels, statically indeterminate on rigid ground but not on soil)
// against their dynamic steady states on a 10 degree slope of soil A.
TEST(QuasiStaticRover, MerClassAndJuno3dAgreeWithTheDynamicSteadyState) {
  for (const char* name : {"mer_class.toml", "juno3d.toml"}) {
    SCOPED_TRACE(name);
    RoverDescription d = readRoverDescription(rover::test::source(std::string("data/rovers/") + name));
    d.scenario.soil = rover::test::source("data/soils/A.toml");
    const auto dyn = dynamicRun(d, 10.0, std::nan(""), 4.0);
    ASSERT_TRUE(dyn.steady.reached);
    const QuasiStaticResult q = solveQuasiStatic(d, scenarioOf(d, 10.0));
    for (std::size_t k = 0; k < q.wheels.size(); ++k)
      EXPECT_NEAR(q.wheels[k].normal_N, dyn.steady.wheels[k].normal, 0.02 * dyn.steady.wheels[k].normal)
          << q.wheels[k].name;
    EXPECT_NEAR(q.rover_slip, dyn.steady.rover_slip, 0.02 * dyn.steady.rover_slip);
    EXPECT_NEAR(q.nfd_sample_N, dyn.steady.nfd_sample, 0.02 * dyn.steady.nfd_sample);
  }
}

// With the lateral wheel model (Ishigami et al. 2007): on a straight slope
// nothing pushes sideways, so v_y = 0 and the state is the planar one; across
// the slope the rover crabs downhill (v_y along the downhill side) at the
// speed whose side forces balance the side component of gravity.
TEST(QuasiStaticRover, LateralModelStraightIsPlanarAndAcrossTheSlopeTheRoverCrabsDownhill) {
  const RoverDescription d = rcp();
  const QuasiStaticResult planar = solveQuasiStatic(d, scenarioOf(d, 10.0));
  QuasiStaticScenario s = scenarioOf(d, 10.0);
  s.wheel_options.lateral = terra::LateralModel::Ishigami2007;
  const QuasiStaticResult straight = solveQuasiStatic(d, s);
  EXPECT_NEAR(straight.lateral_speed_m_s, 0.0, 1e-12);
  for (std::size_t k = 0; k < planar.wheels.size(); ++k)
    EXPECT_NEAR(straight.wheels[k].normal_N, planar.wheels[k].normal_N, 1e-9 * planar.weight_N);
  EXPECT_NEAR(straight.rover_slip, planar.rover_slip, 1e-9);
  s.heading_deg = 20.0;  // uphill = cos(20) d + sin(20) l: downhill side is -l
  const QuasiStaticResult across = solveQuasiStatic(d, s);
  EXPECT_LT(across.lateral_speed_m_s, 0.0);
  // The side forces (along each wheel axis u) hold the rover up the slope:
  // along l they carry W sin(a) sin(psi) and the part of the wheels' in-plane
  // forces (normal stress resultant) that the rover's downhill roll tilts
  // along -l: each wheel plane tilts by the main body's roll (the bogies turn
  // about l), so that part is at most sum N_k sin(roll). Measured on the
  // calibrated RCP (CoM 0.695 m high): 90.1 N against 84.6 N, roll 0.27 deg,
  // sum N sin(roll) 6.7 N.
  const Vec3 l = across.travel_W.cross(Vec3::UnitY());
  double side = 0.0, normal_sum = 0.0, roll = std::nan("");
  for (std::size_t k = 0; k < across.wheels.size(); ++k) {
    side += across.wheels[k].lateral_N * d.wheels[k].axis_W.dot(l);
    normal_sum += across.wheels[k].normal_N;
  }
  for (const auto& [name, value] : across.unknowns)
    if (name == "roll_rad") roll = value;
  const double pull = across.weight_N * std::sin(10.0 * M_PI / 180.0) * std::sin(20.0 * M_PI / 180.0);
  EXPECT_GT(side, pull);
  EXPECT_LE(side - pull, normal_sum * std::abs(std::sin(roll)));
  EXPECT_LE(across.residual, 1e-10);
}

// Newton converges quadratically (the mark of an exact Jacobian: a wrong or
// finite-difference-poor one gives linear convergence): once the scaled
// residual is below 1e-2, each iteration squares it (within a factor 100).
TEST(QuasiStaticRover, NewtonConvergesQuadratically) {
  const RoverDescription d = applyDesignParameters(rcp(), {{"payload_x_m", 0.2}, {"bogie_torque_Nm", 15.0}});
  for (double V : {std::nan(""), 0.03}) {
    QuasiStaticScenario s = scenarioOf(d, 6.0);
    s.body_velocity = V;
    const QuasiStaticResult r = solveQuasiStatic(d, s);
    const auto& h = r.residual_history;
    for (double x : h) std::printf("%.3e ", x);
    std::printf("\n");
    int checked = 0;
    for (std::size_t k = 0; k + 1 < h.size(); ++k)
      if (h[k] < 1e-2 && h[k + 1] > 1e-12) {  // above the round-off floor
        EXPECT_LE(h[k + 1], 100.0 * h[k] * h[k]) << "iteration " << k + 1;
        ++checked;
      }
    EXPECT_GE(checked, 1);
  }
}

// Velocity motors (Eq. 4.4, T = min(T_lim, k (omega_ref - omega))) in the
// description: unsaturated, the steady spin obeys the law, and a stiff gain
// approaches the rheonomic lock at omega_ref (the same loads within 0.1 %).
// On the calibrated RCP at 8 deg the front wheels carry only 31 N, so a gain
// of 1e4 N m s/rad (rate deficit T/k ~ 1e-3 rad/s) still moves them 1.7 %:
// the stiff gain is 1e6.
TEST(QuasiStaticRover, VelocityMotorsObeyTheirLawAndAStiffGainApproachesTheLock) {
  const RoverDescription d = rcp();
  const QuasiStaticResult lock = solveQuasiStatic(d, scenarioOf(d, 8.0));
  for (double k : {50.0, 1e6}) {
    SCOPED_TRACE(k);
    RoverDescription v = d;
    for (Motor& m : v.motors) {
      m.kind = Motor::Kind::Velocity;
      m.k = k;
      m.T_lim = 100.0;
    }
    const QuasiStaticResult r = solveQuasiStatic(v, scenarioOf(v, 8.0));
    for (const QuasiStaticWheel& w : r.wheels) {
      EXPECT_NEAR(w.motor_torque_Nm, k * (0.4 - w.omega_rad_s), 1e-9 * std::abs(w.motor_torque_Nm)) << w.name;
      EXPECT_LT(w.omega_rad_s, 0.4) << w.name;  // driving uphill takes a positive torque
    }
    if (k > 1e3) {
      for (std::size_t i = 0; i < r.wheels.size(); ++i)
        EXPECT_NEAR(r.wheels[i].normal_N, lock.wheels[i].normal_N, 1e-3 * lock.wheels[i].normal_N);
    }
  }
}

}  // namespace quasi_static_rover_test
