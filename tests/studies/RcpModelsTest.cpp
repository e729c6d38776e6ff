// The models of the issue-16 RCP design studies (RcpModels.hpp): the
// observative rigid-slope loads against the statically determinate loads and
// the rigid-ground quasi-static model (independent code paths), their force
// balance on a slope; the energy per metre against the spin balances and the
// force balance, and against the dynamic run; the torque split's zero
// drawbar pull, its shares, and a second path through internal torques.
#include <gtest/gtest.h>

#include <cmath>

#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/studies/chapter4/RcpModels.hpp"
#include "rover/studies/chapter4/RoverRuns.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;
using namespace rover::description;
namespace qs = rover::quasistatic;
namespace ch4 = rover::study::chapter4;

namespace {

const RoverDescription& rcpModelsRover() {
  static const RoverDescription d = readRoverDescription(ROVER_SOURCE_DIR "/data/rovers/rcp.toml");
  return d;
}

qs::QuasiStaticScenario rcpModelsScenario(double slope_deg) {
  qs::QuasiStaticScenario s;
  s.slope_deg = slope_deg;
  s.gravity = rcpModelsRover().scenario.gravity;
  s.soil = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/A.toml");
  return s;
}

constexpr double kRcpModelsDeg = 3.14159265358979323846 / 180.0;

}  // namespace

// At slope 0 the observative loads carry no tangential force: they are the
// statically determinate loads (StaticWheelLoads, its own assembly) and the
// quasi-static model's rigid-ground normal forces at rest (the multibody
// model's virtual work), for CoM positions across the deck.
TEST(RcpModels, ObservativeLoadsOnFlatGroundAreTheStaticallyDeterminateLoads) {
  for (double x : {-0.4, 0.0, 0.4}) {
    const RoverDescription d = applyDesignParameters(rcpModelsRover(), {{"payload_x_m", x}, {"bogie_torque_Nm", 15.0}});
    const double g = d.scenario.gravity;
    const ch4::ObservativeLoads o = ch4::observativeLoads(d, 0.0, g);
    const WheelLoads L = staticWheelLoads(d, g);
    qs::QuasiStaticScenario rigid = rcpModelsScenario(0.0);
    rigid.ground = ContactModel::Rigid;
    rigid.drive = qs::QuasiStaticScenario::Drive::Rates;  // at rest
    rigid.wheel_rates.assign(d.wheels.size(), 0.0);
    rigid.body_velocity = 0.0;
    const qs::QuasiStaticResult r = qs::solveQuasiStatic(d, rigid);
    ASSERT_EQ(o.normal_N.size(), L.normal_N.size());
    for (std::size_t k = 0; k < o.normal_N.size(); ++k) {
      EXPECT_NEAR(o.normal_N[k], L.normal_N[k], 1e-9 * L.weight_N) << x << ' ' << k;
      EXPECT_NEAR(o.normal_N[k], r.wheels[k].normal_N, 1e-6 * L.weight_N) << x << ' ' << k;
      EXPECT_EQ(o.tangential_N[k], 0.0);
    }
    EXPECT_NEAR(o.nfd_sample_N, sampleNfd(L), 1e-9 * L.weight_N);
  }
}

// On a slope: the contact forces hold the weight (sum N = W cos a, sum F =
// W sin a), the equal-friction view mobilizes tan a at every wheel, and the
// torque-share form fed with the equal-friction tangential forces gives back
// the same normal forces (the two ways of closing the statics agree).
TEST(RcpModels, ObservativeLoadsOnASlopeHoldTheWeight) {
  const RoverDescription& d = rcpModelsRover();
  const double a = 10.0, g = d.scenario.gravity, W = d.totalMass() * g;
  const ch4::ObservativeLoads o = ch4::observativeLoads(d, a, g);
  double sumN = 0.0, sumF = 0.0;
  for (std::size_t k = 0; k < o.normal_N.size(); ++k) {
    sumN += o.normal_N[k];
    sumF += o.tangential_N[k];
    EXPECT_NEAR(o.friction[k], std::tan(a * kRcpModelsDeg), 1e-12);
  }
  EXPECT_NEAR(sumN, W * std::cos(a * kRcpModelsDeg), 1e-9 * W);
  EXPECT_NEAR(sumF, W * std::sin(a * kRcpModelsDeg), 1e-9 * W);
  std::vector<double> shares;
  for (double F : o.tangential_N) shares.push_back(F / sumF);
  const ch4::ObservativeLoads s = ch4::observativeLoads(d, a, g, shares);
  for (std::size_t k = 0; k < o.normal_N.size(); ++k) EXPECT_NEAR(s.normal_N[k], o.normal_N[k], 1e-9 * W);
  // Climbing shifts load to the rear (the weight's component along the slope
  // acts at the CoM, above the contact plane).
  const WheelLoads flat = staticWheelLoads(d, g);
  EXPECT_GT(o.normal_N[4] / std::cos(a * kRcpModelsDeg), flat.normal_N[4]);  // wheel_rear_starboard
}

// Energy per metre = sum T omega / V. Each wheel's spin balance makes its
// motor torque the soil's resisting torque (another result field), and the
// power balance bounds it below by the force balance: E >= sum F_t >=
// W sin a + sum R_c (every slip in [0, 1), resisting torque >= r F_t).
TEST(RcpModels, EnergyPerMetreIsTheShaftPowerOverTheSpeedAndAtLeastTheResistances) {
  const RoverDescription& d = rcpModelsRover();
  for (double a : {0.0, 10.0}) {
    const qs::QuasiStaticResult r = qs::solveQuasiStatic(d, rcpModelsScenario(a));
    const double E = ch4::energyPerMetre(r);
    double P_motor = 0.0, P_soil = 0.0, sum_Ft = 0.0, sum_Rc = 0.0;
    for (const auto& w : r.wheels) {
      P_motor += w.motor_torque_Nm * w.omega_rad_s;
      P_soil += w.resisting_torque_Nm * w.omega_rad_s;
      sum_Ft += w.traction_N;
      sum_Rc += w.resistance_N;
      ASSERT_GE(w.slip, 0.0);
      ASSERT_LT(w.slip, 1.0);
    }
    EXPECT_NEAR(E, P_motor / r.body_speed_m_s, 1e-12 * E);
    EXPECT_NEAR(E, P_soil / r.body_speed_m_s, 1e-6 * E) << a;
    EXPECT_GE(E, sum_Ft) << a;
    EXPECT_GE(sum_Ft + 1e-6 * r.weight_N, r.weight_N * std::sin(a * kRcpModelsDeg) + sum_Rc) << a;
    EXPECT_NEAR(sum_Ft - sum_Rc, r.weight_N * std::sin(a * kRcpModelsDeg), 1e-3 * r.weight_N) << a;  // force balance along d
  }
}

// The dynamic run to steady state (RoverRuns, rover_sim's settings) gives
// the quasi-static energy per metre from its mean motor torques.
TEST(RcpModels, DynamicEnergyPerMetreMatchesTheQuasiStaticOne) {
  const RoverDescription d = applyDesignParameters(rcpModelsRover(), {{"payload_x_m", -0.2}});
  const double E_qs = ch4::energyPerMetre(qs::solveQuasiStatic(d, rcpModelsScenario(10.0)));
  TerrainSpec t;
  t.kind = TerrainSpec::Kind::Slope;
  t.slope_deg = 10.0;
  const SimulationResult sim =
      ch4::runRover(d, ch4::loadRoverSoil(ROVER_SOURCE_DIR "/data/soils/A.toml", d), t, false, ch4::RoverRunOptions{});
  ASSERT_TRUE(sim.steady.reached);
  EXPECT_NEAR(ch4::dynamicEnergyPerMetre(d, sim.steady), E_qs, 5e-3 * E_qs);
}

// Torque split: axles front (0) to rear (2), shares alpha^axle; the
// solution has zero drawbar pull and motor torques in the ratio alpha from
// axle to axle; the same torques applied as constant internal torques on
// free wheels (torqueDrivenDescription, the path of the dynamic runs) give
// the same steady state in the quasi-static model.
TEST(RcpModels, TorqueSplitClimbsWithZeroPullAndTheGivenRatio) {
  const RoverDescription d = applyDesignParameters(rcpModelsRover(), {{"bogie_torque_Nm", 60.0}});
  EXPECT_EQ(ch4::axleOf(d), (std::vector<int>{0, 1, 0, 1, 2, 2}));
  const double alpha = 1.25;
  const std::vector<double> s = ch4::torqueShares(d, alpha);
  EXPECT_NEAR(s[0] + s[1] + s[2] + s[3] + s[4] + s[5], 1.0, 1e-15);
  const ch4::TorqueSplitState st = ch4::solveTorqueSplit(d, rcpModelsScenario(5.0), alpha, 0.05);
  const qs::QuasiStaticResult& r = st.state;
  EXPECT_NEAR(r.drawbar_pull_N, 0.0, 1e-8 * r.weight_N);
  EXPECT_NEAR(r.wheels[1].motor_torque_Nm / r.wheels[0].motor_torque_Nm, alpha, 1e-6);  // middle / front
  EXPECT_NEAR(r.wheels[4].motor_torque_Nm / r.wheels[1].motor_torque_Nm, alpha, 1e-6);  // rear / middle
  EXPECT_NEAR(r.wheels[2].motor_torque_Nm, r.wheels[0].motor_torque_Nm, 1e-6 * st.total_torque_Nm);  // port = starboard
  qs::QuasiStaticScenario free = rcpModelsScenario(5.0);
  free.body_velocity = 0.05;
  const qs::QuasiStaticResult t = qs::solveQuasiStatic(ch4::torqueDrivenDescription(d, st.wheel_torques_Nm), free);
  for (std::size_t k = 0; k < r.wheels.size(); ++k) {
    EXPECT_NEAR(t.wheels[k].omega_rad_s, r.wheels[k].omega_rad_s, 1e-5 * std::abs(r.wheels[k].omega_rad_s)) << k;
    EXPECT_NEAR(t.wheels[k].normal_N, r.wheels[k].normal_N, 1e-5 * r.weight_N) << k;
  }
  EXPECT_NEAR(t.drawbar_pull_N, 0.0, 1e-5 * r.weight_N);
  EXPECT_THROW(ch4::torqueShares(d, 0.0), InputError);
}
