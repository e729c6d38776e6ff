// Rover parameter files: the data files load; bad input names file, line, field.
#include <gtest/gtest.h>

#include <string>

#include "rover/core/Error.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace planar_rover_file_test {

using namespace rover;
using namespace rover::rovers;

namespace {

const char* kValid = R"(name = "t"
source = "test"
[body]
mass = 10.0
inertia = 1.0
[wheels]
per_axle = 2
mass = 1.5
inertia = 0.02
radius = 0.2
width = 0.1
[geometry]
b1 = 0.3
b2 = 0.4
h = 0.1
[predictive]
c_z = 100.0
)";

// Parses text expected to fail and returns the InputError.
InputError failure(const std::string& text) {
  try {
    parseRover(text, "bad.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("none");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

}  // namespace

TEST(PlanarRoverFile, ValidFileGivesAxleTotals) {
  const RoverDescription d = parseRover(kValid, "ok.toml");
  EXPECT_EQ(d.base.name, "t");
  EXPECT_EQ(d.base.wheels_per_axle, 2);
  EXPECT_DOUBLE_EQ(d.base.wheel_mass, 3.0);      // 2 x 1.5
  EXPECT_DOUBLE_EQ(d.base.wheel_inertia, 0.04);  // 2 x 0.02
  EXPECT_DOUBLE_EQ(d.base.gravity, 9.81);
  EXPECT_DOUBLE_EQ(d.predictive.c_z, 100.0);
  EXPECT_DOUBLE_EQ(d.payload.mass, 0.0);
  const SoilContact c = d.contact(terra::Soil{});
  EXPECT_DOUBLE_EQ(c.soil.c_z, 100.0);
}

TEST(PlanarRoverFile, DataFilesLoad) {
  for (const char* f : {"small_rover.toml", "juno.toml"}) {
    const RoverDescription d = loadRover(std::string(ROVER_SOURCE_DIR "/data/rovers/") + f);
    EXPECT_NO_THROW(validate(d.rover(), f));
    EXPECT_GT(d.predictive.c_z, 0.0);
  }
}

TEST(PlanarRoverFile, BadInputNamesFileLineAndField) {
  {
    const InputError e = failure(replaced(kValid, "mass = 10.0", "mass = -10.0"));
    EXPECT_EQ(e.file(), "bad.toml");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "body.mass");
  }
  {
    const InputError e = failure(replaced(kValid, "\nh = 0.1", "\nh = 0.1\nheight = 2"));
    EXPECT_EQ(e.line(), 16);
    EXPECT_EQ(e.field(), "geometry.height");
  }
  {
    const InputError e = failure(replaced(kValid, "radius = 0.2", "radius = \"big\""));
    EXPECT_EQ(e.field(), "wheels.radius");
    EXPECT_EQ(e.line(), 10);
  }
  {
    const InputError e = failure(replaced(kValid, "per_axle = 2", "per_axle = 1.5"));
    EXPECT_EQ(e.field(), "wheels.per_axle");
  }
  {
    const InputError e = failure(replaced(kValid, "[body]\nmass = 10.0\ninertia = 1.0\n", ""));
    EXPECT_EQ(e.field(), "body");
  }
  {
    const InputError e = failure(std::string(kValid) + "[payload]\nmass = 50.0\nx = -3.0\n");
    EXPECT_EQ(e.field(), "payload.x");  // G would leave the wheelbase
  }
  {
    const InputError e = failure("name = \"t\"\n[body\nmass = 1\n");
    EXPECT_EQ(e.line(), 2);  // TOML syntax error
  }
  EXPECT_THROW(loadRover("/nonexistent/rover.toml"), InputError);
}

// The field rules of the shared TOML reader (rover/core/TomlFields.hpp) as a
// rover file sees them.
TEST(PlanarRoverFile, FieldRulesOfTheSharedTomlReader) {
  // An integer is a number: "mass = 10" reads as 10.0 kg.
  EXPECT_DOUBLE_EQ(parseRover(replaced(kValid, "mass = 10.0", "mass = 10"), "ok.toml").base.body_mass, 10.0);
  {
    // inf is a TOML float but no mass: rejected at its line.
    const InputError e = failure(replaced(kValid, "inertia = 1.0", "inertia = inf"));
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.field(), "body.inertia");
    EXPECT_EQ(e.problem(), "must be finite");
  }
  {
    // A missing key of a table is reported at the table's line.
    const InputError e = failure(replaced(kValid, "b2 = 0.4\n", ""));
    EXPECT_EQ(e.line(), 12);
    EXPECT_EQ(e.field(), "geometry.b2");
    EXPECT_EQ(e.problem(), "missing (required)");
  }
  {
    // A value where a table belongs.
    const InputError e = failure("name = \"t\"\nbody = 3\n");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "body");
    EXPECT_EQ(e.problem(), "expected a table [body]");
  }
  {
    // A table where a string belongs, and an unknown key at the root.
    EXPECT_EQ(failure(replaced(kValid, "name = \"t\"", "name = 5")).problem(), "expected a string");
    const InputError e = failure(std::string("colour = \"red\"\n") + kValid);
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.field(), "colour");
    EXPECT_EQ(e.problem(), "unknown key");
  }
  {
    // The message names file, line and field.
    const InputError e = failure(replaced(kValid, "c_z = 100.0", "c_z = -1.0"));
    EXPECT_EQ(std::string(e.what()), "bad.toml:17: field 'predictive.c_z': must be >= 0");
  }
}

}  // namespace planar_rover_file_test
