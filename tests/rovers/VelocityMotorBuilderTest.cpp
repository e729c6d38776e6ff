// Torque-limited velocity motors (Eq. 4.4) built from rover descriptions
// (RoverModel.hpp): an unloaded wheel follows the first-order response
// J omega' = k (omega_ref - omega) to omega_ref; a rover whose motors cannot
// hold it on a slope rolls back with every motor at exactly T_lim and the
// acceleration of rigid rolling; the history and the summary report the
// law's torque.
#include <gtest/gtest.h>

#include <cmath>

#include "DescriptionTestSupport.hpp"
#include "rover/multibody/Motors.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/description/RoverSimulation.hpp"
#include "rover/terramechanics/SoilFile.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace velocity_motor_builder_test {

using namespace rover;
using namespace rover::description;

namespace {

// One wheel on an axle welded to the ground, its lowest point on the soil
// surface: the axle cannot sink, so the soil carries nothing and the motor
// drives the bare wheel (J = m r^2 / 2 = 0.02 kg m^2 about its axis).
const char* kSpinner = R"(name = "spinner"
[[bodies]]
name = "axle"
mass = 5.0
com = [0.0, 0.2, 0.0]
inertia = [0.1, 0.1, 0.1]

[[wheels]]
name = "w"
center = [0.0, 0.2, 0.0]
axis = [0.0, 0.0, 1.0]
radius = 0.2
width = 0.1
mass = 1.0

[[joints]]
name = "weld"
type = "fixed"
parent = "ground"
child = "axle"
point = [0.0, 0.2, 0.0]

[[joints]]
name = "spin"
type = "revolute"
parent = "axle"
child = "w"
point = [0.0, 0.2, 0.0]
axis = [0.0, 0.0, 1.0]

[[motors]]
name = "drive"
type = "velocity"
joint = "spin"
omega_ref = 2.0
k = 0.5
T_lim = 10.0
)";

}  // namespace

TEST(VelocityMotorBuilder, UnloadedWheelReachesOmegaRefWithTheFirstOrderResponse) {
  const RoverDescription d = parseRoverDescription(kSpinner, "spinner.toml");
  BuildOptions bo;
  bo.soil = terra::loadSoil(rover::test::source("data/soils/A.toml"), std::vector<double>{0.1});
  const RoverModel m = buildRoverModel(d, bo);
  EXPECT_TRUE(m.notes.empty());
  ASSERT_EQ(m.motor.size(), 1u);
  EXPECT_FALSE(m.motor[0].has_value());
  ASSERT_TRUE(m.motor_force[0].has_value());
  const auto& motor = m.system->forceAs<mbd::VelocityMotor>(*m.motor_force[0]);
  EXPECT_EQ(motor.gain(), 0.5);
  EXPECT_EQ(motor.torqueLimit(), 10.0);
  EXPECT_EQ(motor.lowerTorqueLimit(), -std::numeric_limits<double>::infinity());  // THESIS_CH4 A10

  mbd::Simulator sim(*m.system);
  mbd::State s = m.system->initialState();
  const double J = 0.5 * 1.0 * 0.2 * 0.2, k = 0.5, w_ref = 2.0, tau = J / k;  // tau = 0.04 s
  const mbd::BodyIndex wheel = m.body[static_cast<std::size_t>(d.wheels[0].body)];
  auto rate = [&]() {
    // The wheel's spin about the file's axis from its kinematics (not from the motor).
    const auto& kin = sim.multibodyData().kinematics(wheel);
    return kin.omega_W.dot(kin.toWorld(m.wheel_axis_B[0]));
  };
  bool checked_tau = false;
  while (s.t < 1.0 - 1e-9) {
    sim.step(s);
    if (!checked_tau && s.t >= tau - 1e-12) {
      // omega(t) = omega_ref (1 - exp(-t / tau)); trapezoidal at h = tau / 40: 5e-5 relative.
      EXPECT_NEAR(rate(), w_ref * (1.0 - std::exp(-1.0)), 2e-4 * w_ref);
      EXPECT_NEAR(motorTorque(m, sim, 0), k * (w_ref - rate()), 1e-9);
      checked_tau = true;
    }
  }
  EXPECT_TRUE(checked_tau);
  // After 25 time constants: at omega_ref, no torque left, nothing from the soil.
  EXPECT_NEAR(rate(), w_ref, 1e-8);
  EXPECT_NEAR(motorTorque(m, sim, 0), 0.0, 1e-8);
  EXPECT_NEAR(sim.multibodyData().forceData<wheelsoil::WheelSoilData>(*m.soil).reading(0).forces.normal, 0.0, 1e-12);
  EXPECT_EQ(sim.stats().corrector_cap_hits, 0);
}

// The RCP with its six wheel motors as velocity motors limited to 3 N m on a
// 10 degree slope of rigid ground (no slip): holding it would need
// m g sin(10 deg) r / 6 = 7.2 N m per wheel, so it rolls back, every motor
// saturated at T_lim (the wheels turn backwards, k (omega_ref - omega) > T_lim).
// Rigid rolling of a rover that translates: (m + sum J_w / r^2) a =
// 6 T_lim / r - m g sin(a), the acceleration measured from the body speed.
TEST(VelocityMotorBuilder, MotorsTooWeakForTheSlopeSaturateAtTLimAndTheRoverRollsBack) {
  RoverDescription d = readRoverDescription(rover::test::source("data/rovers/rcp.toml"));
  const double T_lim = 3.0, k = 1000.0;
  int driven = 0;
  for (Motor& mo : d.motors) {
    ASSERT_EQ(mo.kind, Motor::Kind::Lock);  // the shipped RCP keeps its lock motors
    mo.kind = Motor::Kind::Velocity;
    mo.k = k;
    mo.T_lim = T_lim;
    ++driven;
  }
  ASSERT_EQ(driven, 6);
  BuildOptions bo;
  bo.ground = ContactModel::Rigid;
  bo.gravity = d.scenario.gravity;
  bo.terrain.kind = TerrainSpec::Kind::Slope;
  bo.terrain.slope_deg = 10.0;
  const RoverModel m = buildRoverModel(d, bo);
  SimulationOptions so;
  so.duration = 1.0;
  so.integrator.absolute_tolerance = 1e-12;
  const SimulationResult r = simulateRover(d, m, so);
  ASSERT_GT(r.history.size(), 50u);
  for (std::size_t i = 5; i < r.history.size(); ++i)
    for (const auto& w : r.history[i].wheels) ASSERT_NEAR(w.motor_torque, T_lim, 1e-9) << "t = " << r.history[i].t;
  for (const auto& w : r.steady.wheels) EXPECT_NEAR(w.motor_torque, T_lim, 1e-9);

  // Speed of the main body along the travel at two samples.
  auto speedAt = [&](double t) {
    const Sample* a = nullptr;
    const Sample* b = nullptr;
    for (std::size_t i = 1; i < r.history.size(); ++i)
      if (std::abs(r.history[i].t - t) < 1e-6) {
        a = &r.history[i - 1];
        b = &r.history[i];
      }
    EXPECT_TRUE(a && b);
    return (b->position - a->position).dot(m.travel_W) / (b->t - a->t);
  };
  const Sample& last = r.history.back();
  EXPECT_LT((last.position - r.history.front().position).dot(m.travel_W), -0.1);  // rolled back
  double mass = d.totalMass(), inertia = 0.0, radius = d.wheels[0].radius;
  for (const Wheel& w : d.wheels) {
    const Vec3 u = w.axis_W;
    inertia += u.dot(d.bodies[static_cast<std::size_t>(w.body)].inertia_W * u);
  }
  const double g = d.scenario.gravity, slope = 10.0 * M_PI / 180.0;
  const double a_expected = (6.0 * T_lim / radius - mass * g * std::sin(slope)) / (mass + inertia / (radius * radius));
  const double a_measured = (speedAt(0.9) - speedAt(0.4)) / 0.5;
  EXPECT_LT(a_expected, -0.5);
  EXPECT_NEAR(a_measured, a_expected, 2e-3 * std::abs(a_expected));
}

}  // namespace velocity_motor_builder_test
