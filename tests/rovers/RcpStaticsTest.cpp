// Statically determinate wheel loads from a description (StaticWheelLoads):
// hand-computed answers for small synthetic rovers, force and moment balance
// of the RCP checked by equations written here against the file's names,
// port/starboard symmetry, mirrored descriptions, actuator vs torque.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "DescriptionTestSupport.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace rcp_statics_test {

using namespace rover;
using namespace rover::description;

namespace {

constexpr double kG = 9.81;

std::map<std::string, double> byName(const WheelLoads& l) {
  std::map<std::string, double> m;
  for (std::size_t k = 0; k < l.wheels.size(); ++k) m[l.wheels[k]] = l.normal_N[k];
  return m;
}

RoverDescription rcp() { return readRoverDescription(rover::test::source("data/rovers/rcp.toml")); }

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Moment about the axis u through p of gravity on the named bodies (and the
// payloads on them) and of the wheel loads of the named wheels; written here
// from the lever picture, not from the solver's tree walk.
double leverMoment(const RoverDescription& d, const std::map<std::string, double>& N,
                   const std::vector<std::string>& leg_suffixes, const std::string& bogie, const Vec3& p,
                   const Vec3& u) {
  auto belongs = [&](const std::string& name) {
    if (name == bogie) return true;
    for (const std::string& s : leg_suffixes)
      if (endsWith(name, s)) return true;
    return false;
  };
  double M = 0.0;
  for (const Body& b : d.bodies)
    if (belongs(b.name)) M += u.dot((b.com_W - p).cross(-b.mass * kG * Vec3::UnitY()));
  for (const Payload& pl : d.payloads)
    if (belongs(d.bodies[static_cast<std::size_t>(pl.at.body)].name))
      M += u.dot((pl.at.point_W - p).cross(-pl.mass * kG * Vec3::UnitY()));
  for (std::size_t k = 0; k < d.wheels.size(); ++k)
    if (belongs(d.wheels[k].name))
      M += u.dot((d.contactPoint(static_cast<int>(k)) - p).cross(N.at(d.wheels[k].name) * Vec3::UnitY()));
  return M;
}

}  // namespace

TEST(StaticWheelLoads, TinyRoverMatchesTheHandComputation) {
  const RoverDescription d = parseRoverDescription(rover::test::kTinyRover, "tiny.toml");
  const auto N = byName(staticWheelLoads(d, 10.0));
  // DescriptionTestSupport.hpp: W = 180 N; front 96 N, rear 84 N; the rear
  // bogie splits equally; the CoM 0.5/18 m to starboard loads w_fr more.
  EXPECT_NEAR(N.at("w_fl"), 41.75, 1e-12);
  EXPECT_NEAR(N.at("w_fr"), 54.25, 1e-12);
  EXPECT_NEAR(N.at("w_rl"), 42.0, 1e-12);
  EXPECT_NEAR(N.at("w_rr"), 42.0, 1e-12);
}

TEST(StaticWheelLoads, InternalTorqueFollowsItsTimeShape) {
  const RoverDescription d = applyDesignParameters(parseRoverDescription(rover::test::kTinyRover, "tiny.toml"),
                                                   {{"roll_Nm", 2.0}});
  // Ramp from t = 1 s to 2 s: nothing at t = 0.
  const auto N0 = byName(staticWheelLoads(d, 10.0, 0.0));
  EXPECT_NEAR(N0.at("w_rr"), 42.0, 1e-12);
  // Full torque: +2 N m about +x on the bogie presses its +z wheel:
  // 0.4 (N_rr - N_rl) = 2, and the chassis' roll balance takes the rest:
  // 0.4 (N_fr - N_fl) = 0.5 g - 2 = 3.
  const auto N = byName(staticWheelLoads(d, 10.0, 3.0));
  EXPECT_NEAR(N.at("w_rl"), 39.5, 1e-12);
  EXPECT_NEAR(N.at("w_rr"), 44.5, 1e-12);
  EXPECT_NEAR(N.at("w_fl"), 44.25, 1e-12);
  EXPECT_NEAR(N.at("w_fr"), 51.75, 1e-12);
  // Half-way up the ramp: half the transfer.
  const auto Nh = byName(staticWheelLoads(d, 10.0, 1.5));
  EXPECT_NEAR(Nh.at("w_rr") - Nh.at("w_rl"), 2.5, 1e-12);
}

// A three-bogie rover like the RCP, small enough to solve by hand: chassis
// 20 kg at x = 0.1, side bogies (1 kg at their pivots, x = 0.2) carry front
// (x = 0.6) and middle (x = 0) wheels, the rear bogie (1 kg at its pivot)
// rolls about x and carries the rear wheels (x = -0.6); wheels 1 kg; g = 10.
// Per side: lever 0.4 N_f - 0.2 N_m - g (1 x 0.4 - 1 x 0.2) = 0; whole rover:
// 2 (N_f + N_m + R) = 290 and 2 (0.6 N_f - 0.6 R) = g sum m x = 18. Hence
// N_f = 42.5, N_m = 75, R = 27.5 N.
TEST(StaticWheelLoads, ThreeBogieRoverMatchesTheHandComputation) {
  std::ostringstream t;
  t << "name = \"mini\"\n"
       "[[bodies]]\nname = \"chassis\"\nmass = 20.0\ncom = [0.1, 0.6, 0.0]\ninertia = [1.0, 1.0, 1.0]\n";
  for (const char* side : {"s", "p"}) {
    const double z = side[0] == 's' ? 0.4 : -0.4;
    t << "[[bodies]]\nname = \"bogie_" << side << "\"\nmass = 1.0\ncom = [0.2, 0.4, " << z
      << "]\ninertia = [0.1, 0.1, 0.1]\n";
  }
  t << "[[bodies]]\nname = \"bogie_r\"\nmass = 1.0\ncom = [-0.6, 0.4, 0.0]\ninertia = [0.1, 0.1, 0.1]\n";
  struct W {
    const char* name;
    double x, z;
    const char* parent;
  };
  const W wheels[] = {{"f_s", 0.6, 0.4, "bogie_s"},   {"m_s", 0.0, 0.4, "bogie_s"},   {"f_p", 0.6, -0.4, "bogie_p"},
                      {"m_p", 0.0, -0.4, "bogie_p"}, {"r_s", -0.6, 0.4, "bogie_r"}, {"r_p", -0.6, -0.4, "bogie_r"}};
  for (const W& w : wheels)
    t << "[[wheels]]\nname = \"" << w.name << "\"\ncenter = [" << w.x << ", 0.1, " << w.z
      << "]\naxis = [0.0, 0.0, 1.0]\nradius = 0.1\nwidth = 0.05\nmass = 1.0\n";
  t << "[[joints]]\nname = \"root\"\ntype = \"free\"\nparent = \"ground\"\nchild = \"chassis\"\n";
  for (const char* side : {"s", "p"})
    t << "[[joints]]\nname = \"pivot_" << side << "\"\ntype = \"revolute\"\nparent = \"chassis\"\nchild = \"bogie_"
      << side << "\"\npoint = [0.2, 0.4, " << (side[0] == 's' ? 0.4 : -0.4) << "]\naxis = [0.0, 0.0, 1.0]\n";
  t << "[[joints]]\nname = \"pivot_r\"\ntype = \"revolute\"\nparent = \"chassis\"\nchild = \"bogie_r\"\n"
       "point = [-0.6, 0.4, 0.0]\naxis = [1.0, 0.0, 0.0]\n";
  for (const W& w : wheels)
    t << "[[joints]]\nname = \"axle_" << w.name << "\"\ntype = \"revolute\"\nparent = \"" << w.parent
      << "\"\nchild = \"" << w.name << "\"\npoint = [" << w.x << ", 0.1, " << w.z << "]\naxis = [0.0, 0.0, 1.0]\n";
  const RoverDescription d = parseRoverDescription(t.str(), "mini.toml");
  const auto N = byName(staticWheelLoads(d, 10.0));
  for (const char* s : {"s", "p"}) {
    EXPECT_NEAR(N.at(std::string("f_") + s), 42.5, 1e-12);
    EXPECT_NEAR(N.at(std::string("m_") + s), 75.0, 1e-12);
    EXPECT_NEAR(N.at(std::string("r_") + s), 27.5, 1e-12);
  }
}

TEST(StaticWheelLoads, RcpBalancesForcesAndMoments) {
  const RoverDescription d = rcp();
  const WheelLoads L = staticWheelLoads(d, kG);
  const auto N = byName(L);
  ASSERT_EQ(N.size(), 6u);
  const double W = d.totalMass() * kG;
  EXPECT_NEAR(L.weight_N, W, 1e-9);
  double sum = 0.0, mx = 0.0, mz = 0.0;
  for (std::size_t k = 0; k < d.wheels.size(); ++k) {
    const Vec3 c = d.contactPoint(static_cast<int>(k));
    sum += L.normal_N[k];
    mx += L.normal_N[k] * c.z();
    mz += L.normal_N[k] * c.x();
    EXPECT_GT(L.normal_N[k], 0.0) << L.wheels[k];
  }
  const Vec3 G = d.centreOfMass();
  EXPECT_NEAR(sum, W, 1e-9 * W);
  EXPECT_NEAR(mx, W * G.z(), 1e-9 * W);
  EXPECT_NEAR(mz, W * G.x(), 1e-9 * W);
  // Each bogie a lever about its own pivot.
  const Joint& js = d.joints[static_cast<std::size_t>(d.joint("bogie_joint_starboard"))];
  const Joint& jp = d.joints[static_cast<std::size_t>(d.joint("bogie_joint_port"))];
  const Joint& jr = d.joints[static_cast<std::size_t>(d.joint("bogie_joint_rear"))];
  EXPECT_NEAR(leverMoment(d, N, {"front_starboard", "middle_starboard"}, "bogie_starboard", js.point_W, Vec3::UnitZ()),
              0.0, 1e-9 * W);
  EXPECT_NEAR(leverMoment(d, N, {"front_port", "middle_port"}, "bogie_port", jp.point_W, Vec3::UnitZ()), 0.0,
              1e-9 * W);
  EXPECT_NEAR(leverMoment(d, N, {"rear_starboard", "rear_port"}, "bogie_rear", jr.point_W, Vec3::UnitX()), 0.0,
              1e-9 * W);
  // Port and starboard carry the same on flat ground (a symmetric rover).
  for (const char* w : {"front", "middle", "rear"})
    EXPECT_NEAR(N.at(std::string("wheel_") + w + "_starboard"), N.at(std::string("wheel_") + w + "_port"), 1e-9 * W)
        << w;
  ::testing::Test::RecordProperty("rcp_default_nfd_N", std::to_string(sampleNfd(L)));
}

TEST(StaticWheelLoads, MirroredDescriptionGivesMirroredLoads) {
  // Break the symmetry first: payload off the centreline, a torque on one
  // side bogie and a force in one actuator only.
  RoverDescription d = rcp();
  d.payloads[0].at.point_W.z() = 0.12;
  d.internal_torques[0].torque = 30.0;  // starboard
  d.actuators[1].force = 200.0;        // port
  const auto N = byName(staticWheelLoads(d, kG));
  EXPECT_GT(std::abs(N.at("wheel_front_starboard") - N.at("wheel_front_port")), 10.0);
  EXPECT_GT(std::abs(N.at("wheel_middle_starboard") - N.at("wheel_middle_port")), 10.0);
  // The rear bogie rolls freely about x through its centre: it splits its load
  // equally whatever the rest does.
  EXPECT_NEAR(N.at("wheel_rear_starboard"), N.at("wheel_rear_port"), 1e-9 * N.at("wheel_rear_port"));
  const auto Nm = byName(staticWheelLoads(rover::test::mirrored(d), kG));
  for (const auto& [name, value] : N) EXPECT_NEAR(Nm.at(name), value, 1e-9 * value) << name;
  // The same for the MER-class rover (differential and nested bogies).
  RoverDescription mer = readRoverDescription(rover::test::source("data/rovers/mer_class.toml"));
  mer.bodies[0].com_W.z() = 0.07;
  mer.bodies[0].com_W.x() = 0.1;
  const auto M = byName(staticWheelLoads(mer, 3.711));
  const auto Mm = byName(staticWheelLoads(rover::test::mirrored(mer), 3.711));
  EXPECT_GT(std::abs(M.at("wheel_front_starboard") - M.at("wheel_front_port")), 1.0);
  for (const auto& [name, value] : M) EXPECT_NEAR(Mm.at(name), value, 1e-9 * value) << name;
}

TEST(StaticWheelLoads, ActuatorForceActsAsItsMomentAboutThePivot) {
  const RoverDescription d = rcp();
  const double F = 400.0;  // the step-climb force, L1157
  const auto Na = byName(staticWheelLoads(applyDesignParameters(d, {{"actuator_force_N", F}}), kG));
  // Moment of the actuator force on the bogie about the pivot A (along +z):
  // force F along C - B at C.
  const Actuator& a = d.actuators[0];
  const Vec3 A = d.joints[static_cast<std::size_t>(a.p2.joint)].point_W;
  const Vec3 e = (a.p2.point_W - a.p1.point_W).normalized();
  const double Mz = Vec3::UnitZ().dot((a.p2.point_W - A).cross(F * e));
  EXPECT_NEAR(std::abs(Mz), F * 0.1996, 0.01 * F);  // moment arm ~0.2 m at the design pose
  // The file's bogie torques act about -z.
  const auto Nt = byName(staticWheelLoads(applyDesignParameters(d, {{"bogie_torque_Nm", -Mz}}), kG));
  // (At the calibrated geometry 400 N lifts the rear wheels: negative loads, so the tolerance takes |value|.)
  for (const auto& [name, value] : Na) EXPECT_NEAR(Nt.at(name), value, 1e-9 * std::abs(value)) << name;
}

TEST(StaticWheelLoads, PositiveBogieTorqueMovesLoadFromMiddleToFront) {
  const RoverDescription d = rcp();
  const auto N0 = byName(staticWheelLoads(d, kG));
  const auto N1 = byName(staticWheelLoads(applyDesignParameters(d, {{"bogie_torque_Nm", 20.0}}), kG));
  EXPECT_GT(N1.at("wheel_front_starboard"), N0.at("wheel_front_starboard"));
  EXPECT_LT(N1.at("wheel_middle_starboard"), N0.at("wheel_middle_starboard"));
  double s0 = 0.0, s1 = 0.0;
  for (const auto& [n, v] : N0) s0 += v;
  for (const auto& [n, v] : N1) s1 += v;
  EXPECT_NEAR(s1, s0, 1e-9 * s0);  // internal: the weight is unchanged
}

TEST(StaticWheelLoads, MerDifferentialBalancesTheRockers) {
  const RoverDescription d = readRoverDescription(rover::test::source("data/rovers/mer_class.toml"));
  const double g = d.scenario.gravity;
  const WheelLoads L = staticWheelLoads(d, g);
  const auto N = byName(L);
  double sum = 0.0;
  for (double f : L.normal_N) sum += f;
  EXPECT_NEAR(sum, d.totalMass() * g, 1e-9 * sum);
  // The differential puts the same moment on both rockers (about their pivots).
  auto rockerMoment = [&](const std::string& side) {
    const Joint& j = d.joints[static_cast<std::size_t>(d.joint("rocker_joint_" + side))];
    double M = 0.0;
    for (const Body& b : d.bodies)
      if (endsWith(b.name, side) && b.name != "body")
        M += Vec3::UnitZ().dot((b.com_W - j.point_W).cross(-b.mass * g * Vec3::UnitY()));
    for (std::size_t k = 0; k < d.wheels.size(); ++k)
      if (endsWith(d.wheels[k].name, side))
        M += Vec3::UnitZ().dot((d.contactPoint(static_cast<int>(k)) - j.point_W).cross(N.at(d.wheels[k].name) *
                                                                                       Vec3::UnitY()));
    return M;
  };
  EXPECT_NEAR(rockerMoment("starboard"), rockerMoment("port"), 1e-9 * sum);
}

TEST(StaticWheelLoads, JunoIsIndeterminateButItsAxleSplitMatchesTheThesis) {
  const RoverDescription d = readRoverDescription(rover::test::source("data/rovers/juno3d.toml"));
  EXPECT_THROW(staticWheelLoads(d, 9.81), ComputationError);
  // Front-minus-rear axle normal force from moment balance about the rear
  // axle: the thesis's 1571.6 N (A, L789) and 812.3 N (B, L791).
  for (const auto& [config, expected] : {std::pair{"A", 1571.6}, std::pair{"B", 812.3}}) {
    const RoverDescription c = applyConfiguration(d, config);
    const double W = c.totalMass() * 9.81;
    const double xf = c.contactPoint(0).x(), xr = c.contactPoint(1).x();
    const double front = W * (c.centreOfMass().x() - xr) / (xf - xr);
    EXPECT_NEAR(front - (W - front), expected, 0.1) << config;
  }
}

TEST(StaticWheelLoads, SampleNfdUsesOneOverPMinusOne) {
  WheelLoads l;
  // Table 4.12's optimum (front, middle, rear per side): 43.7 N (L1586, THESIS_CH4 A1).
  l.normal_N = {181.5, 259.1, 271.8, 181.5, 259.1, 271.8};
  EXPECT_NEAR(sampleNfd(l), 43.72, 0.005);
}

}  // namespace rcp_statics_test
