// Rover parameter files: the data files load; bad input names file, line, field.
#include <gtest/gtest.h>

#include <string>

#include "rover/core/Error.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"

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
