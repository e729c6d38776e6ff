// LoadRealization (issue 17 item 1): a split that some design produces is
// found again (residual ~0, the design recovered); a split no design of the
// box can give is reported as not reached with the bounds that bind; axles
// and targets are read off the description.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/LoadRealization.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

namespace {

description::RoverDescription realizationRcp() {
  return description::readRoverDescription(std::string(ROVER_SOURCE_DIR) + "/data/rovers/rcp.toml");
}
terra::Soil realizationSoil(const char* name) {
  return terra::loadSoil(std::string(ROVER_SOURCE_DIR) + "/data/soils/" + name + ".toml");
}

}  // namespace

TEST(LoadRealization, RcpHasThreeAxlesOfTwoWheelsFrontFirst) {
  const auto d = realizationRcp();
  const auto axles = opt::axlesOf(d);
  ASSERT_EQ(axles.size(), 3u);
  for (const auto& a : axles) EXPECT_EQ(a.size(), 2u);
  for (int k : axles[0]) EXPECT_NE(d.wheels[static_cast<std::size_t>(k)].name.find("front"), std::string::npos);
  for (int k : axles[2]) EXPECT_NE(d.wheels[static_cast<std::size_t>(k)].name.find("rear"), std::string::npos);
  const auto t = opt::targetPerWheel(d, {100, 200, 300});
  for (int k : axles[1]) EXPECT_EQ(t[static_cast<std::size_t>(k)], 200.0);
  EXPECT_THROW(opt::targetPerWheel(d, {100, 200}), InputError);
  EXPECT_THROW(opt::targetPerWheel(d, {100, -1, 300}), InputError);
  EXPECT_THROW(opt::parseRealizationVariables(d, {"no_such_parameter"}), InputError);
  EXPECT_THROW(opt::parseRealizationVariables(d, {"bogie_torque_Nm:-200:0"}), InputError);  // outside +-100 N m
}

// The split of a known design (soil A, 60 % slip: the Table 4.13 case) is a
// target the least squares must reach from the default design, and with
// three variables for three axle loads (the total moves with the payload
// mass) the design itself is recovered.
TEST(LoadRealization, RecoversTheDesignThatProducedASplit) {
  const auto d = realizationRcp();
  const terra::Soil soil = realizationSoil("A");
  opt::RealizationOptions o;
  o.slip = 0.6;
  o.starts = 2;
  o.evaluations_per_start = 150;
  o.tolerance_N = 0.05;
  const description::Assignments known{{"payload_x_m", 0.35}, {"payload_mass_kg", 30.0}, {"bogie_torque_Nm", 40.0}};
  const opt::RealizedState truth = opt::realizedState(description::applyDesignParameters(d, known), soil, {}, o);
  ASSERT_TRUE(truth.steady) << truth.error;
  // Loads sum to the weight (flat ground: no slope component).
  double sum = 0.0;
  for (double f : truth.normal_N) sum += f;
  const auto vars = opt::parseRealizationVariables(d, {"payload_x_m", "payload_mass_kg", "bogie_torque_Nm"});
  const opt::Realization r = opt::realizeLoads(d, soil, truth.axle_normal_N, vars, o);
  EXPECT_TRUE(r.reachable) << r.reached.residual_rms_N;
  EXPECT_LT(r.reached.residual_rms_N, 0.05);
  EXPECT_TRUE(r.binding.empty());
  EXPECT_NEAR(r.design[0], 0.35, 0.01);
  EXPECT_NEAR(r.design[1], 30.0, 0.2);
  EXPECT_NEAR(r.design[2], 40.0, 1.0);
  double reached_sum = 0.0;
  for (double f : r.reached.normal_N) reached_sum += f;
  EXPECT_NEAR(reached_sum, sum, 0.5);
}

// A split far outside what the box can give (almost all the weight on the
// front axle) is not reached; what binds is a design parameter at a bound of
// the box (payload at the front tip, bogie torque at its limit) or a lift-off.
TEST(LoadRealization, UnreachableSplitNamesTheBindingBounds) {
  const auto d = realizationRcp();
  const terra::Soil soil = realizationSoil("A");
  opt::RealizationOptions o;
  o.slip = 0.6;
  o.starts = 1;
  o.evaluations_per_start = 80;
  const auto vars = opt::parseRealizationVariables(d, {"payload_x_m", "bogie_torque_Nm"});
  const opt::Realization r = opt::realizeLoads(d, soil, {500.0, 110.0, 102.0}, vars, o);
  EXPECT_FALSE(r.reachable);
  EXPECT_GT(r.reached.residual_rms_N, 10.0);
  ASSERT_FALSE(r.binding.empty());
  bool at_bound = false;
  for (const auto& b : r.binding) at_bound = at_bound || b.find("at upper bound") != std::string::npos ||
                                             b.find("lift-off") != std::string::npos;
  EXPECT_TRUE(at_bound) << r.binding.front();
  // Moving load forward: the reached front axle carries more than the default's.
  ASSERT_TRUE(r.at_default.steady) << r.at_default.error;
  EXPECT_GT(r.reached.axle_normal_N[0], r.at_default.axle_normal_N[0]);
}

// The realize_loads tool on optimize_loads's answer for the thesis's soil-B
// polynomials: exit 0 with the target read back from the file and a reached
// split printed; a target of the wrong length is bad input (exit 2, one line,
// nothing on stdout).
TEST(LoadRealization, ToolReadsOptimizeLoadsOutput) {
  const std::string bin = ROVER_BIN_DIR, src = ROVER_SOURCE_DIR;
  const std::string dir = testing::TempDir() + "realize_loads_tool_" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  ASSERT_EQ(std::system(("cd '" + src + "' && '" + bin + "/optimize_loads' --curves data/curves/thesis_soilB_slip50.csv " +
                         "--total-load 1424.7 > '" + dir + "/loads.csv'").c_str()),
            0);
  auto runTool = [&](const std::string& args, std::string& out, std::string& err) {
    const int raw = std::system(("cd '" + src + "' && '" + bin + "/realize_loads' " + args + " > '" + dir + "/out' 2> '" +
                                 dir + "/err'").c_str());
    std::ifstream o(dir + "/out"), e(dir + "/err");
    out.assign(std::istreambuf_iterator<char>(o), {});
    err.assign(std::istreambuf_iterator<char>(e), {});
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  std::string out, err;
  const std::string common = "--rover data/rovers/rcp.toml --soil data/soils/B.toml --slip 0.5 --dynamic-duration 0 --starts 1 ";
  ASSERT_EQ(runTool(common + "--target-file '" + dir + "/loads.csv'", out, err), 0) << err;
  EXPECT_NE(out.find("target:           184 / 257.7 / 270.7 N"), std::string::npos) << out;  // KKT of the printed polynomials
  EXPECT_NE(out.find("reached per axle:"), std::string::npos) << out;
  EXPECT_NE(out.find("--set payload_x_m="), std::string::npos) << out;
  EXPECT_EQ(runTool(common + "--target 100,200", out, err), 2);
  EXPECT_TRUE(out.empty()) << out;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("target"), std::string::npos) << err;
  std::system(("rm -rf '" + dir + "'").c_str());
}
