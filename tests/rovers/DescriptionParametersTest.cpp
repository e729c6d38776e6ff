// Design parameters of rover descriptions: values reach every driven field,
// with the documented side effects (wheel scaling, raising the rover, points
// anchored to joints), configurations, and the --list-params lines.
#include <gtest/gtest.h>

#include <sstream>

#include "DescriptionTestSupport.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RimSpeed.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace description_parameters_test {

using namespace rover;
using namespace rover::description;

namespace {
RoverDescription rcp() { return readRoverDescription(rover::test::source("data/rovers/rcp.toml")); }
}  // namespace

TEST(DesignParameters, ValuesReachEveryDrivenField) {
  const RoverDescription d = rcp();
  const RoverDescription e = applyDesignParameters(
      d, {{"payload_x_m", 0.4}, {"payload_mass_kg", 45.0}, {"bogie_torque_Nm", 60.0}, {"wheel_omega_rad_s", 0.8}});
  EXPECT_DOUBLE_EQ(e.payloads[0].at.point_W.x(), 0.4);
  EXPECT_DOUBLE_EQ(e.payloads[0].mass, 45.0);
  for (const InternalTorque& t : e.internal_torques) EXPECT_DOUBLE_EQ(t.torque, 60.0);
  for (const Motor& m : e.motors) EXPECT_DOUBLE_EQ(m.omega, 0.8);
  EXPECT_DOUBLE_EQ(e.parameters[static_cast<std::size_t>(e.parameter("payload_x_m"))].value, 0.4);
  // The input is unchanged.
  EXPECT_DOUBLE_EQ(d.payloads[0].at.point_W.x(), 0.0);
  EXPECT_DOUBLE_EQ(d.motors[0].omega, 0.4);
}

TEST(DesignParameters, WheelRadiusScalesTheWheelAndRaisesTheRover) {
  const RoverDescription d = rcp();
  const double r = 0.21, s = r / 0.175, dy = r - 0.175;
  const RoverDescription e = applyDesignParameters(d, {{"wheel_radius_m", r}});
  for (std::size_t k = 0; k < e.wheels.size(); ++k) {
    const Body& b = e.bodies[static_cast<std::size_t>(e.wheels[k].body)];
    const Body& b0 = d.bodies[static_cast<std::size_t>(d.wheels[k].body)];
    EXPECT_DOUBLE_EQ(e.wheels[k].radius, r);
    EXPECT_NEAR(b.mass, 2.55 * s * s, 1e-12);
    // Inertia derived from the cylinder: recomputed exactly for the new wheel.
    EXPECT_NEAR(b.inertia_W(2, 2), 0.5 * b.mass * r * r, 1e-12);
    EXPECT_NEAR(b.inertia_W(0, 0), b.mass * (3 * r * r + 0.15 * 0.15) / 12.0, 1e-12);
    // Still on the ground plane y = 0.
    EXPECT_NEAR(b.com_W.y(), r, 1e-12);
    EXPECT_NEAR(b.com_W.y() - b0.com_W.y(), dy, 1e-12);
  }
  // Everything else moved up rigidly: bodies, joints, payloads, actuators.
  const int mb = d.body("main_body");
  EXPECT_NEAR(e.bodies[static_cast<std::size_t>(mb)].com_W.y() - d.bodies[static_cast<std::size_t>(mb)].com_W.y(), dy,
              1e-12);
  for (std::size_t j = 0; j < d.joints.size(); ++j)
    EXPECT_NEAR(e.joints[j].point_W.y() - d.joints[j].point_W.y(), dy, 1e-12);
  for (std::size_t p = 0; p < d.payloads.size(); ++p)
    EXPECT_NEAR(e.payloads[p].at.point_W.y() - d.payloads[p].at.point_W.y(), dy, 1e-12);
  for (std::size_t a = 0; a < d.actuators.size(); ++a)
    EXPECT_NEAR((e.actuators[a].p2.point_W - e.actuators[a].p1.point_W).norm(),
                (d.actuators[a].p2.point_W - d.actuators[a].p1.point_W).norm(), 1e-12);
}

TEST(DesignParameters, ExplicitWheelInertiaScalesWithTheFourthPower) {
  const std::string t = rover::test::replaced(rover::test::kTinyRover, "mass = 1.0\n",
                                              "mass = 1.0\ninertia = [0.02, 0.02, 0.03]\n") +
                        "\n[[parameters]]\nname = \"r\"\nunit = \"m\"\ndefault = 0.2\nmin = 0.1\nmax = 0.4\n"
                        "description = \"radius\"\ndrives = [\"wheels.*.radius\"]\n";
  const RoverDescription d = parseRoverDescription(t, "tiny.toml");
  const RoverDescription e = applyDesignParameters(d, {{"r", 0.3}});
  const double s = 1.5;
  const Body& w0 = e.bodies[static_cast<std::size_t>(e.wheels[0].body)];
  EXPECT_NEAR(w0.mass, s * s, 1e-12);
  EXPECT_NEAR(w0.inertia_W(2, 2), 0.03 * s * s * s * s, 1e-12);
  // The other wheels (inertia from the cylinder) are recomputed.
  const Body& w1 = e.bodies[static_cast<std::size_t>(e.wheels[1].body)];
  EXPECT_NEAR(w1.inertia_W(2, 2), 0.5 * w1.mass * 0.09, 1e-12);
}

TEST(DesignParameters, MovingAPivotCarriesTheAnchoredActuatorPoints) {
  const RoverDescription d = rcp();
  const RoverDescription e = applyDesignParameters(d, {{"side_bogie_pivot_x_m", 0.3}});
  for (const char* j : {"bogie_joint_starboard", "bogie_joint_port"})
    EXPECT_DOUBLE_EQ(e.joints[static_cast<std::size_t>(e.joint(j))].point_W.x(), 0.3);
  // The actuator ends move with the pivot, by as much as it moved from the file's value.
  const double moved = 0.3 - d.joints[static_cast<std::size_t>(d.joint("bogie_joint_starboard"))].point_W.x();
  for (std::size_t a = 0; a < d.actuators.size(); ++a) {
    EXPECT_NEAR(e.actuators[a].p1.point_W.x() - d.actuators[a].p1.point_W.x(), moved, 1e-12);
    EXPECT_NEAR(e.actuators[a].p2.point_W.x() - d.actuators[a].p2.point_W.x(), moved, 1e-12);
  }
}

TEST(DesignParameters, RaisingAPivotCarriesTheAnchoredActuatorPointsUp) {
  const RoverDescription d = rcp();
  const RoverDescription e = applyDesignParameters(d, {{"side_bogie_pivot_y_m", 0.5}});
  for (const char* j : {"bogie_joint_starboard", "bogie_joint_port"}) {
    EXPECT_DOUBLE_EQ(e.joints[static_cast<std::size_t>(e.joint(j))].point_W.y(), 0.5);
    // Only the height moves.
    EXPECT_DOUBLE_EQ(e.joints[static_cast<std::size_t>(e.joint(j))].point_W.x(),
                     d.joints[static_cast<std::size_t>(d.joint(j))].point_W.x());
  }
  // Table 4.2's offsets from the pivot A are kept: the actuator ends move up with it.
  const double moved = 0.5 - d.joints[static_cast<std::size_t>(d.joint("bogie_joint_starboard"))].point_W.y();
  for (std::size_t a = 0; a < d.actuators.size(); ++a) {
    EXPECT_NEAR(e.actuators[a].p1.point_W.y() - d.actuators[a].p1.point_W.y(), moved, 1e-12);
    EXPECT_NEAR(e.actuators[a].p2.point_W.y() - d.actuators[a].p2.point_W.y(), moved, 1e-12);
  }
}

TEST(DesignParameters, ConfigurationsSetTheThesisMassElements) {
  const RoverDescription d = rcp();
  const double bare = d.totalMass() - 22.5;
  const RoverDescription f = applyConfiguration(d, "Front_Config");
  EXPECT_DOUBLE_EQ(f.payloads[0].mass, 0.0);
  EXPECT_DOUBLE_EQ(f.payloads[1].mass, 22.5);  // two 11.25 kg elements at the front tip (L1057)
  EXPECT_NEAR(f.totalMass(), bare + 22.5, 1e-12);
  EXPECT_DOUBLE_EQ(f.payloads[1].at.point_W.x(), 0.55);
  const RoverDescription r = applyConfiguration(d, "Rear_Config");
  EXPECT_DOUBLE_EQ(r.payloads[2].mass, 22.5);
  // The rear attachment is the rear-bogie joint (L1057).
  EXPECT_TRUE(r.payloads[2].at.point_W.isApprox(d.joints[static_cast<std::size_t>(d.joint("bogie_joint_rear"))].point_W));
  const RoverDescription m = applyConfiguration(d, "Middle_Config");
  EXPECT_DOUBLE_EQ(m.payloads[1].mass, 11.25);
  EXPECT_DOUBLE_EQ(m.payloads[2].mass, 11.25);
  EXPECT_THROW(applyConfiguration(d, "Side_Config"), InputError);
}

TEST(DesignParameters, ListHasOneLinePerParameter) {
  const RoverDescription d = rcp();
  std::istringstream in(listDesignParameters(d));
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string name, unit;
    double def, lo, hi;
    ASSERT_TRUE(f >> name >> unit >> def >> lo >> hi) << line;
    const DesignParameter& p = d.parameters.at(n);
    EXPECT_EQ(name, p.name);
    EXPECT_EQ(unit, p.unit);
    EXPECT_EQ(def, p.default_value);  // round-trip precision
    EXPECT_EQ(lo, p.min);
    EXPECT_EQ(hi, p.max);
    ++n;
  }
  EXPECT_EQ(n, d.parameters.size());
  EXPECT_EQ(listDesignParameters(d).substr(0, 28), "payload_x_m m 0 -0.525 0.55 ");
}

TEST(DesignParameters, BadTargetsAreRejectedAtReadTime) {
  auto field = [](const std::string& drives) {
    const std::string t =
        rover::test::replaced(rover::test::kTinyRover, "drives = [\"payloads.p.x\"]", "drives = [\"" + drives + "\"]");
    try {
      parseRoverDescription(t, "tiny.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(field("wheels.w_fl.radius").find("every wheel at once"), std::string::npos);
  EXPECT_NE(field("bodies.w_fl.mass").find("is a wheel"), std::string::npos);
  EXPECT_NE(field("joints.j_fl.x").find("wheel joint"), std::string::npos);
  EXPECT_NE(field("motors.m_fl.k").find("lock motor"), std::string::npos);
  EXPECT_NE(field("payloads.p").find("section.element.field"), std::string::npos);
}

// The no-slip speed the drawbar-pull studies slip against: omega r of the
// RCP's six 0.4 rad/s lock motors on 0.175 m wheels (Section 4.9: 0.027 m/s
// is then 1 - 0.027 / 0.07 = 61 % slip); it follows the rate and the radius
// parameters, and a rover without wheel motors has none.
TEST(DesignParameters, MeanRimSpeedIsOmegaTimesRadius) {
  const RoverDescription d = rcp();
  EXPECT_NEAR(meanRimSpeed(d), 0.4 * 0.175, 1e-15);
  EXPECT_NEAR(meanRimSpeed(applyDesignParameters(d, {{"wheel_omega_rad_s", -0.8}, {"wheel_radius_m", 0.2}})),
              0.8 * 0.2, 1e-15);
  RoverDescription none = d;
  none.motors.clear();
  EXPECT_THROW(meanRimSpeed(none), InputError);
}

}  // namespace description_parameters_test
