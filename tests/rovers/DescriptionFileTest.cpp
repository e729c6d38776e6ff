// Rover description files: every shipped file reads; each kind of bad input
// is an InputError naming the file, the line and the field (written to a temp
// dir and read with readRoverDescription, as a tool would).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

#include "DescriptionTestSupport.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/EquationCount.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace description_file_test {

using namespace rover;
using namespace rover::description;
using rover::test::lineOf;
using rover::test::replaced;

namespace {

struct Failure {
  std::string file, field, what;
  int line = 0;
};

// Writes `text` to a temp file, reads it expecting an InputError.
Failure failure(const std::string& text) {
  const rover::test::TestTempDir dir("desc");
  const auto path = rover::test::writeFile(dir, "bad.toml", text);
  try {
    readRoverDescription(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    return {e.file(), e.field(), e.what(), e.line()};
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

// Asserts the failure of `text` is at the line of `marker` with `field`, and
// that the message contains `words`.
void expectFailure(const std::string& text, const std::string& marker, const std::string& field,
                   const std::string& words) {
  const Failure f = failure(text);
  EXPECT_EQ(f.field, field) << f.what;
  EXPECT_EQ(f.line, lineOf(text, marker)) << f.what;
  EXPECT_NE(f.what.find(words), std::string::npos) << f.what;
  EXPECT_NE(f.what.find(":" + std::to_string(f.line) + ": field '" + field + "'"), std::string::npos) << f.what;
}

const std::string kTiny = rover::test::kTinyRover;

}  // namespace

TEST(DescriptionFiles, TheTinyRoverReads) {
  const RoverDescription d = parseRoverDescription(kTiny, "tiny.toml");
  EXPECT_EQ(d.bodies.size(), 6u);  // two bodies and four wheels
  EXPECT_EQ(d.wheels.size(), 4u);
  EXPECT_EQ(d.bodies[static_cast<std::size_t>(d.wheels[2].body)].name, "w_rl");
  EXPECT_EQ(d.joints[static_cast<std::size_t>(d.wheels[2].joint)].name, "j_rl");
  EXPECT_EQ(d.motors[1].kind, Motor::Kind::Velocity);
  EXPECT_DOUBLE_EQ(d.motors[1].T_lim, 24.0);
  EXPECT_DOUBLE_EQ(d.totalMass(), 18.0);
  // Inertia from the shape: a uniform 2 kg box 0.1 x 0.1 x 0.8 m.
  const Mat3& J = d.bodies[1].inertia_W;
  EXPECT_NEAR(J(0, 0), 2.0 * (0.01 + 0.64) / 12.0, 1e-15);
  EXPECT_NEAR(J(2, 2), 2.0 * (0.01 + 0.01) / 12.0, 1e-15);
  // A wheel without inertia: a solid cylinder r = 0.2, b = 0.1 about z.
  const Mat3& Jw = d.bodies[static_cast<std::size_t>(d.wheels[0].body)].inertia_W;
  EXPECT_NEAR(Jw(2, 2), 0.5 * 1.0 * 0.04, 1e-15);
  EXPECT_NEAR(Jw(0, 0), 1.0 * (3 * 0.04 + 0.01) / 12.0, 1e-15);
  // The ramp shape of the internal torque.
  EXPECT_DOUBLE_EQ(d.internal_torques[0].shape.value(1.5), 0.5);
  EXPECT_DOUBLE_EQ(d.internal_torques[0].shape.rate(1.5), 1.0);
  EXPECT_DOUBLE_EQ(d.internal_torques[0].shape.value(3.0), 1.0);
}

TEST(DescriptionFiles, EveryShippedRoverReads) {
  for (const char* f : {"data/rovers/rcp.toml", "data/rovers/juno3d.toml", "data/rovers/mer_class.toml"}) {
    SCOPED_TRACE(f);
    const RoverDescription d = readRoverDescription(rover::test::source(f));
    EXPECT_FALSE(d.bodies.empty());
    EXPECT_FALSE(d.parameters.empty());
    // Every configuration applies.
    for (const Configuration& c : d.configurations) EXPECT_NO_THROW(applyConfiguration(d, c.name)) << c.name;
    // Every shipped number carries its source: a comment on the line of each
    // numeric value (the convention of these files).
    std::ifstream in(rover::test::source(f));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.rfind("#", 0) == 0) continue;
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      // The value without its comment and without quoted strings.
      std::string value;
      bool quoted = false;
      for (std::size_t i = eq + 1; i < line.size() && (quoted || line[i] != '#'); ++i) {
        if (line[i] == '"') quoted = !quoted;
        else if (!quoted) value += line[i];
      }
      const bool numeric = value.find_first_of("0123456789") != std::string::npos;
      if (numeric) {
        EXPECT_NE(line.find('#'), std::string::npos) << f << ":" << n << ": a number without a source comment";
      }
    }
  }
}

TEST(DescriptionFiles, TheRcpHasTheThesisTopology) {
  const RoverDescription d = readRoverDescription(rover::test::source("data/rovers/rcp.toml"));
  EXPECT_EQ(d.bodies.size(), 28u);  // L958
  int revolute = 0, free = 0;
  for (const Joint& j : d.joints) {
    revolute += j.type == JointType::Revolute;
    free += j.type == JointType::Free;
  }
  EXPECT_EQ(revolute, 27);  // L958
  EXPECT_EQ(free, 1);
  ASSERT_EQ(d.wheels.size(), 6u);
  double bare = 0.0;
  for (const Body& b : d.bodies) bare += b.mass;
  EXPECT_NEAR(bare, 1424.7 / 9.81 - 22.5, 1e-3);        // THESIS_CH4 1.4: 122.7 kg
  EXPECT_NEAR(d.totalMass() * 9.81, 1424.7, 0.01);        // w_t of L1584 with the 22.5 kg element
  // Overall size (L951): wheels' outer extent 1.4 m x 1.0 m.
  double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9;
  for (const Wheel& w : d.wheels) {
    const Vec3 c = d.bodies[static_cast<std::size_t>(w.body)].com_W;
    EXPECT_DOUBLE_EQ(w.radius, 0.175);  // L951
    EXPECT_DOUBLE_EQ(w.width, 0.15);    // L868
    EXPECT_DOUBLE_EQ(d.bodies[static_cast<std::size_t>(w.body)].mass, 2.55);  // L868
    xmin = std::min(xmin, c.x() - w.radius);
    xmax = std::max(xmax, c.x() + w.radius);
    zmin = std::min(zmin, c.z() - w.width / 2);
    zmax = std::max(zmax, c.z() + w.width / 2);
  }
  EXPECT_NEAR(xmax - xmin, 1.4, 1e-12);
  EXPECT_NEAR(zmax - zmin, 1.0, 1e-12);
  // Actuators: Table 4.2 geometry, nominal length 0.389 m (THESIS_CH4 A7),
  // inside the Table 4.3 stroke.
  ASSERT_EQ(d.actuators.size(), 2u);
  for (const Actuator& a : d.actuators) {
    const Vec3 A = d.joints[static_cast<std::size_t>(a.p2.joint)].point_W;
    EXPECT_NEAR(std::abs(a.p2.point_W.x() - A.x()), 0.189, 1e-12);
    EXPECT_NEAR(a.p2.point_W.y() - A.y(), 0.070, 1e-12);
    EXPECT_NEAR(std::abs(a.p1.point_W.x() - A.x()), 0.106, 1e-12);
    EXPECT_NEAR(a.p1.point_W.y() - A.y(), 0.450, 1e-12);
    EXPECT_NEAR((a.p2.point_W - a.p1.point_W).norm(), std::hypot(0.189 - 0.106, 0.450 - 0.070), 1e-12);
    EXPECT_NEAR((a.p2.point_W - a.p1.point_W).norm(), 0.389, 5e-4);
    EXPECT_DOUBLE_EQ(a.min_length, 0.274);
    EXPECT_DOUBLE_EQ(a.max_length, 0.425);
  }
}

TEST(EquationCount, RcpRigidGroundIs183AndSoftSoil159) {
  const RoverDescription d = readRoverDescription(rover::test::source("data/rovers/rcp.toml"));
  const EquationCount rigid = countEquations(d, ContactModel::Rigid);
  EXPECT_EQ(rigid.joints, 27 * 5);
  EXPECT_EQ(rigid.locks, 24);  // 6 bogie-arm + 6 steering + 6 walking + 6 wheel motors
  EXPECT_EQ(rigid.contacts, 6 * 4);
  EXPECT_EQ(rigid.total(), 183);  // L960
  EXPECT_EQ(rigid.coordinates, 196);  // L2074
  EXPECT_EQ(rigid.velocities, 168);   // L2074
  EXPECT_EQ(countEquations(d, ContactModel::Soil).total(), 159);
  EXPECT_EQ(countEquations(d).total(), 159);  // the file's wheels are on soil
}

TEST(EquationCount, CountsFollowTheDescription) {
  RoverDescription d = parseRoverDescription(kTiny, "tiny.toml");
  // 5 revolute x 5 + 1 lock motor (the velocity motor is a force) + 4 x 4.
  EXPECT_EQ(countEquations(d, ContactModel::Rigid).total(), 25 + 1 + 16);
  EXPECT_EQ(countEquations(d, ContactModel::Soil).total(), 26);
  d.wheels[0].contact = ContactModel::Rigid;  // mixed: per-wheel models
  EXPECT_EQ(countEquations(d).total(), 30);
  const RoverDescription mer = readRoverDescription(rover::test::source("data/rovers/mer_class.toml"));
  // 10 revolute + 6 lock motors + 1 differential + 6 contacts.
  EXPECT_EQ(countEquations(mer, ContactModel::Rigid).total(), 50 + 6 + 1 + 24);
  const RoverDescription juno = readRoverDescription(rover::test::source("data/rovers/juno3d.toml"));
  EXPECT_EQ(countEquations(juno, ContactModel::Rigid).total(), 20 + 4 + 16);
}

// ---------------------------------------------------------------- bad input

TEST(DescriptionFiles, UnknownFieldIsRejected) {
  const std::string t = replaced(kTiny, "mass = 10.0\n", "mass = 10.0\ncolour = \"red\"\n");
  expectFailure(t, "colour", "bodies.chassis.colour", "unknown key");
  const std::string top = replaced(kTiny, "source = \"test\"\n", "source = \"test\"\nwheel_base = 1.0\n");
  expectFailure(top, "wheel_base", "wheel_base", "unknown key");
}

TEST(DescriptionFiles, JointNamingAMissingBody) {
  const std::string t = replaced(kTiny, "child = \"rear_bogie\"", "child = \"rear_bogey\"");
  expectFailure(t, "child = \"rear_bogey\"", "joints.bogie.child", "no body named 'rear_bogey'");
}

TEST(DescriptionFiles, DisconnectedBody) {
  const std::string t = replaced(kTiny, "[[wheels]]", "[[bodies]]\nname = \"loose\"\nmass = 1.0\ncom = [0.0, 1.0, 0.0]\n"
                                                      "inertia = [0.1, 0.1, 0.1]\n\n[[wheels]]");
  const Failure f = failure(t);
  EXPECT_EQ(f.field, "bodies.loose") << f.what;
  EXPECT_EQ(f.line, lineOf(t, "name = \"loose\"") - 1) << f.what;  // its [[bodies]] header
  EXPECT_NE(f.what.find("disconnected"), std::string::npos) << f.what;
  // A cycle of two bodies (each the other's child) is disconnected from the ground too.
  const std::string cyc =
      replaced(kTiny, "parent = \"chassis\"\nchild = \"rear_bogie\"", "parent = \"w_rl\"\nchild = \"rear_bogie\"");
  const Failure fc = failure(cyc);
  EXPECT_EQ(fc.field, "bodies.rear_bogie") << fc.what;
  EXPECT_NE(fc.what.find("does not reach the ground"), std::string::npos) << fc.what;
}

TEST(DescriptionFiles, NonPositiveMass) {
  expectFailure(replaced(kTiny, "mass = 10.0", "mass = 0.0"), "mass = 0.0", "bodies.chassis.mass", "must be > 0");
  expectFailure(replaced(kTiny, "mass = 10.0", "mass = -3"), "mass = -3", "bodies.chassis.mass", "must be > 0");
  const std::string w = replaced(kTiny, "mass = 1.0\n", "mass = 0.0\n");
  expectFailure(w, "mass = 0.0", "wheels.w_fl.mass", "must be > 0");
  expectFailure(replaced(kTiny, "mass = 2.0\nbody", "mass = -1.0\nbody"), "mass = -1.0", "payloads.p.mass",
                "must be >= 0");
}

TEST(DescriptionFiles, NonFiniteNumbers) {
  expectFailure(replaced(kTiny, "mass = 10.0", "mass = nan"), "mass = nan", "bodies.chassis.mass", "finite");
  expectFailure(replaced(kTiny, "com = [0.1, 0.5, 0.05]", "com = [0.1, inf, 0.05]"), "inf", "bodies.chassis.com",
                "finite");
}

TEST(DescriptionFiles, InertiaNotPositiveDefinite) {
  expectFailure(replaced(kTiny, "inertia = [1.0, 1.2, 1.5]", "inertia = [1.0, -1.2, 1.5]"), "inertia = [1.0, -1.2",
                "bodies.chassis.inertia", "positive definite");
  // Products that make an otherwise positive diagonal indefinite.
  expectFailure(replaced(kTiny, "inertia = [1.0, 1.2, 1.5]",
                         "inertia = [1.0, 1.2, 1.5]\ninertia_products = [1.5, 0.0, 0.0]"),
                "inertia = [1.0, 1.2, 1.5]", "bodies.chassis.inertia", "positive definite");
}

TEST(DescriptionFiles, InertiaViolatingTheTriangleInequality) {
  expectFailure(replaced(kTiny, "inertia = [1.0, 1.2, 1.5]", "inertia = [1.0, 1.2, 2.3]"), "inertia = [1.0, 1.2, 2.3]",
                "bodies.chassis.inertia", "triangle inequality");
}

TEST(DescriptionFiles, DesignParameterDrivingAFieldThatDoesNotExist) {
  expectFailure(replaced(kTiny, "drives = [\"payloads.p.x\"]", "drives = [\"payloads.q.x\"]"), "payloads.q.x",
                "parameters.px.drives", "no element 'q' in payloads");
  expectFailure(replaced(kTiny, "drives = [\"payloads.p.x\"]", "drives = [\"payloads.p.colour\"]"), "payloads.p.colour",
                "parameters.px.drives", "no field 'colour'");
  expectFailure(replaced(kTiny, "drives = [\"payloads.p.x\"]", "drives = [\"gearboxes.p.x\"]"), "gearboxes.p.x",
                "parameters.px.drives", "no section 'gearboxes'");
}

TEST(DescriptionFiles, DesignParameterDefaultOutsideItsRangeOrDisagreeing) {
  expectFailure(replaced(kTiny, "default = 0.3", "default = 0.7"), "default = 0.7", "parameters.px.default",
                "outside [min, max]");
  expectFailure(replaced(kTiny, "default = 0.3", "default = 0.2"), "default = 0.2", "parameters.px.default",
                "differs from the value 0.3 written for 'payloads.p.x'");
  // A range the driven field cannot take (a mass must be >= 0).
  const std::string m = replaced(replaced(kTiny, "drives = [\"payloads.p.x\"]", "drives = [\"payloads.p.mass\"]"),
                                 "default = 0.3", "default = 2.0");
  expectFailure(replaced(m, "max = 0.5", "max = 5.0"), "min = -0.5", "parameters.px.min", "must be >= 0");
}

TEST(DescriptionFiles, ApplyingAnUnknownOrOutOfRangeParameter) {
  const RoverDescription d = parseRoverDescription(kTiny, "tiny.toml");
  try {
    applyDesignParameters(d, {{"py", 0.1}});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "py");
    EXPECT_EQ(e.file(), "tiny.toml");
    EXPECT_NE(std::string(e.what()).find("known: px, roll_Nm"), std::string::npos) << e.what();
  }
  try {
    applyDesignParameters(d, {{"px", 0.9}});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "px");
    EXPECT_EQ(e.line(), lineOf(kTiny, "name = \"px\"") - 1);  // the parameter's [[parameters]]
    EXPECT_NE(std::string(e.what()).find("0.9 m is outside [-0.5, 0.5]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseAssignments({"px"}), InputError);
  EXPECT_THROW(parseAssignments({"px=abc"}), InputError);
  EXPECT_THROW(parseAssignments({"px=1e999"}), InputError);
  EXPECT_EQ(parseAssignments({"px=0.25"}).at(0).second, 0.25);
}

TEST(DescriptionFiles, AxesMustBeUnitAndNonZero) {
  expectFailure(replaced(kTiny, "axis = [1.0, 0.0, 0.0]", "axis = [0.0, 0.0, 0.0]"), "axis = [0.0, 0.0, 0.0]",
                "joints.bogie.axis", "zero vector");
  expectFailure(replaced(kTiny, "axis = [1.0, 0.0, 0.0]", "axis = [1.0, 0.1, 0.0]"), "axis = [1.0, 0.1, 0.0]",
                "joints.bogie.axis", "unit vector");
}

TEST(DescriptionFiles, NamesAreUniqueAndWellFormed) {
  expectFailure(replaced(kTiny, "name = \"rear_bogie\"", "name = \"chassis\""), "name = \"chassis\"\nmass = 2.0",
                "bodies[1].name", "duplicate name 'chassis'");
  expectFailure(replaced(kTiny, "name = \"w_fl\"", "name = \"chassis\""), "name = \"chassis\"\ncenter",
                "wheels[0].name", "duplicate name 'chassis'");
  expectFailure(replaced(kTiny, "name = \"rear_bogie\"", "name = \"rear.bogie\""), "rear.bogie", "bodies[1].name",
                "not a valid name");
}

TEST(DescriptionFiles, ExactlyOneRootAndATree) {
  // A second body on the ground.
  const std::string two = replaced(kTiny, "parent = \"chassis\"\nchild = \"rear_bogie\"",
                                   "parent = \"ground\"\nchild = \"rear_bogie\"");
  expectFailure(two, "parent = \"ground\"\nchild = \"rear_bogie\"", "joints.bogie.parent", "exactly one root");
  // A body that is the child of two joints (a closed loop).
  const std::string loop = replaced(kTiny, "[[motors]]",
                                    "[[joints]]\nname = \"extra\"\ntype = \"spherical\"\nparent = \"chassis\"\n"
                                    "child = \"w_rr\"\npoint = [0.0, 0.0, 0.0]\n\n[[motors]]");
  expectFailure(loop, "child = \"w_rr\"\npoint = [0.0", "joints.extra.child", "already the child of joint 'j_rr'");
  // No root at all.
  const std::string none = replaced(kTiny, "type = \"free\"\nparent = \"ground\"",
                                    "type = \"revolute\"\nparent = \"w_fl\"\npoint = [0.0, 0.0, 0.0]\n"
                                    "axis = [0.0, 0.0, 1.0]");
  const Failure f = failure(none);
  EXPECT_NE(f.what.find("ground"), std::string::npos) << f.what;
}

TEST(DescriptionFiles, WheelsSitOnTheGroundOnTheirJoint) {
  expectFailure(replaced(kTiny, "center = [0.5, 0.2, -0.4]", "center = [0.5, 0.25, -0.4]"), "center = [0.5, 0.25",
                "wheels.w_fl.center", "touch the ground plane");
  // Joint point off the wheel axis.
  const std::string off = replaced(kTiny, "point = [0.5, 0.2, -0.4]", "point = [0.5, 0.3, -0.4]");
  const Failure f = failure(off);
  EXPECT_EQ(f.field, "wheels.w_fl.center") << f.what;
  EXPECT_NE(f.what.find("must lie on the wheel's axis"), std::string::npos) << f.what;
}

TEST(DescriptionFiles, LocksAndMotorsOnTheRightJoints) {
  const std::string twice = replaced(kTiny, "joint = \"j_fr\"", "joint = \"j_fl\"");
  expectFailure(twice, "joint = \"j_fl\"\nomega_ref", "motors.m_fr.joint", "at most one lock or motor");
  expectFailure(replaced(kTiny, "T_lim = 24.0", "T_lim = 0.0"), "T_lim = 0.0", "motors.m_fr.T_lim", "must be > 0");
  // The velocity motor's gain and limit (Eq. 4.4): positive and finite.
  expectFailure(replaced(kTiny, "T_lim = 24.0", "T_lim = -5.0"), "T_lim = -5.0", "motors.m_fr.T_lim", "must be > 0");
  expectFailure(replaced(kTiny, "k = 100.0", "k = 0.0"), "k = 0.0", "motors.m_fr.k", "must be > 0");
  expectFailure(replaced(kTiny, "k = 100.0", "k = -100.0"), "k = -100.0", "motors.m_fr.k", "must be > 0");
  expectFailure(replaced(kTiny, "k = 100.0", "k = nan"), "k = nan", "motors.m_fr.k", "finite");
  expectFailure(replaced(kTiny, "k = 100.0", "k = \"stiff\""), "k = \"stiff\"", "motors.m_fr.k", "number");
  expectFailure(replaced(kTiny, "k = 100.0\n", ""), "[[motors]]\nname = \"m_fr\"", "motors.m_fr.k", "missing");
  expectFailure(replaced(kTiny, "type = \"velocity\"", "type = \"servo\""), "\"servo\"", "motors.m_fr.type",
                "not one of: lock, velocity");
}

TEST(DescriptionFiles, ShapesAndProfiles) {
  expectFailure(replaced(kTiny, "t0 = 1.0, t1 = 2.0", "t0 = 1.0, t1 = 1.0"), "t0 = 1.0, t1 = 1.0",
                "internal_torques.roll_torque.shape.t1", "must be > t0");
  expectFailure(replaced(kTiny, "size = [0.1, 0.1, 0.8]", "size = [0.1, 0.0, 0.8]"), "size = [0.1, 0.0",
                "bodies.rear_bogie.shape.size", "every edge must be > 0");
}

TEST(DescriptionFiles, TomlSyntaxError) {
  const std::string t = replaced(kTiny, "mass = 10.0", "mass = = 10.0");
  const Failure f = failure(t);
  EXPECT_EQ(f.line, lineOf(t, "mass = = 10.0")) << f.what;
  EXPECT_NE(f.what.find("TOML syntax error"), std::string::npos) << f.what;
}

TEST(DescriptionFiles, MissingSoilFile) {
  const std::string t = replaced(kTiny, "source = \"test\"", "source = \"test\"\n[scenario]\nsoil = \"nope.toml\"");
  expectFailure(t, "soil = \"nope.toml\"", "scenario.soil", "no soil file");
}

// The tool: a bad file is exit 2 with one line on stderr and nothing on stdout.
TEST(DescriptionFiles, RoverDescribeExitsTwoOnBadInput) {
  const rover::test::TestTempDir dir("desc_tool");
  const auto bad = rover::test::writeFile(dir, "bad.toml", replaced(kTiny, "mass = 10.0", "mass = 0.0"));
  const auto out = dir / "out.txt", err = dir / "err.txt";
  const std::string cmd = std::string(ROVER_BIN_DIR "/rover_describe ") + bad.string() + " >" + out.string() + " 2>" +
                          err.string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream e(err);
  std::stringstream ess;
  ess << e.rdbuf();
  const std::string es = ess.str();
  EXPECT_NE(es.find(bad.string() + ":" + std::to_string(lineOf(kTiny, "mass = 10.0")) +
                          ": field 'bodies.chassis.mass'"),
            std::string::npos)
      << es;
  EXPECT_EQ(std::count(es.begin(), es.end(), '\n'), 1);
  EXPECT_EQ(std::filesystem::file_size(out), 0u);
  // A parameter that does not exist: exit 2 too.
  const std::string cmd2 = std::string(ROVER_BIN_DIR "/rover_describe ") + rover::test::source("data/rovers/rcp.toml") +
                           " --set no_such_param=1 >" + out.string() + " 2>" + err.string();
  const int status2 = std::system(cmd2.c_str());
  ASSERT_TRUE(WIFEXITED(status2));
  EXPECT_EQ(WEXITSTATUS(status2), 2);
}

// Joint limits on a revolute joint: read in radians; every fault names the
// field and its line (lo >= hi, non-finite, a non-revolute joint, the design
// pose outside the limits, a non-positive stiffness, a negative damping).
TEST(DescriptionFiles, JointLimitsReadAndRefuseBadValues) {
  const std::string axis = "axis = [1.0, 0.0, 0.0]\n";
  auto withStop = [&](const std::string& fields) { return replaced(kTiny, axis, axis + fields); };
  const RoverDescription d = parseRoverDescription(
      withStop("limits_deg = [-20.0, 10.0]\nstop_stiffness = 5000.0\nstop_damping = 300.0\n"), "tiny.toml");
  const Joint& bogie = d.joints[1];
  ASSERT_EQ(bogie.name, "bogie");
  ASSERT_TRUE(bogie.stop.has_value());
  EXPECT_NEAR(bogie.stop->lower, -20.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(bogie.stop->upper, 10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(bogie.stop->stiffness, 5000.0);
  EXPECT_EQ(bogie.stop->damping, 300.0);
  EXPECT_FALSE(d.joints[0].stop.has_value());
  const RoverDescription undamped =
      parseRoverDescription(withStop("limits_deg = [0.0, 10.0]\nstop_stiffness = 5000.0\n"), "tiny.toml");
  EXPECT_EQ(undamped.joints[1].stop->damping, 0.0);  // optional, design pose at a limit allowed

  const std::string k = "stop_stiffness = 5000.0\n";
  expectFailure(withStop("limits_deg = [10.0, -10.0]\n" + k), "limits_deg", "joints.bogie.limits_deg", "lower limit");
  expectFailure(withStop("limits_deg = [5.0, 5.0]\n" + k), "limits_deg", "joints.bogie.limits_deg", "lower limit");
  expectFailure(withStop("limits_deg = [nan, 10.0]\n" + k), "limits_deg", "joints.bogie.limits_deg", "finite");
  expectFailure(withStop("limits_deg = [-10.0, inf]\n" + k), "limits_deg", "joints.bogie.limits_deg", "finite");
  expectFailure(withStop("limits_deg = [5.0, 10.0]\n" + k), "limits_deg", "joints.bogie.limits_deg", "design pose");
  expectFailure(withStop("limits_deg = [-200.0, 10.0]\n" + k), "limits_deg", "joints.bogie.limits_deg", "180");
  expectFailure(withStop("limits_deg = [-10.0]\n" + k), "limits_deg", "joints.bogie.limits_deg", "2 numbers");
  expectFailure(withStop("limits_deg = [-10.0, 10.0]\nstop_stiffness = 0.0\n"), "stop_stiffness",
                "joints.bogie.stop_stiffness", "> 0");
  expectFailure(withStop("limits_deg = [-10.0, 10.0]\nstop_stiffness = -3.0\n"), "stop_stiffness",
                "joints.bogie.stop_stiffness", "> 0");
  expectFailure(withStop("limits_deg = [-10.0, 10.0]\nstop_stiffness = nan\n"), "stop_stiffness",
                "joints.bogie.stop_stiffness", "finite");
  expectFailure(withStop("limits_deg = [-10.0, 10.0]\n" + k + "stop_damping = -1.0\n"), "stop_damping",
                "joints.bogie.stop_damping", ">= 0");
  const std::string free = "type = \"free\"\n";
  expectFailure(replaced(kTiny, free, free + "limits_deg = [-10.0, 10.0]\n" + k), "limits_deg",
                "joints.root.limits_deg", "revolute");
}

}  // namespace description_file_test
