// The RCP's bogie stops (rcp.toml limits_deg, mbd::RevoluteStop): the
// builder puts one on each limited joint; on Table 4.4 case 2 at T = 0 (12
// deg, where the stop-less model's side bogies turned away and the body
// pitched over) the bogies come to rest on their upper stops with a bounded
// body pitch, and the stop torque balances the moment of every other force on
// the bogie's subtree about its pivot; the quasi-static model sees the stop
// like the dynamic one (at rest with narrowed stops, both engaged, same loads).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "QuasiStaticTestSupport.hpp"
#include "rover/multibody/RevoluteStop.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace joint_stop_rcp_test {

using namespace rover;
using namespace rover::description;
using namespace rover::quasistatic;
using namespace rover::quasistatic::support;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::size_t jointNamed(const RoverDescription& d, const std::string& name) {
  for (std::size_t j = 0; j < d.joints.size(); ++j)
    if (d.joints[j].name == name) return j;
  ADD_FAILURE() << "no joint " << name;
  return 0;
}

// Description bodies below joint j (the child and everything hanging from it).
std::vector<int> subtreeOf(const RoverDescription& d, std::size_t j) {
  std::vector<int> parent_joint(d.bodies.size(), -1);
  for (std::size_t k = 0; k < d.joints.size(); ++k) parent_joint[static_cast<std::size_t>(d.joints[k].child)] = static_cast<int>(k);
  std::vector<int> out;
  for (std::size_t b = 0; b < d.bodies.size(); ++b)
    for (int k = parent_joint[b]; k >= 0;) {
      if (k == static_cast<int>(j)) {
        out.push_back(static_cast<int>(b));
        break;
      }
      const int p = d.joints[static_cast<std::size_t>(k)].parent;
      k = p < 0 ? -1 : parent_joint[static_cast<std::size_t>(p)];
    }
  return out;
}

}  // namespace

TEST(RcpJointStops, TheBuilderAddsOneStopPerLimitedJoint) {
  const RoverDescription d = rcp();
  BuildOptions o;
  o.soil = terra::loadSoil(d.scenario.soil);
  const RoverModel m = buildRoverModel(d, o);
  ASSERT_EQ(m.joint_stop.size(), d.joints.size());
  int stops = 0;
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    EXPECT_EQ(m.joint_stop[j].has_value(), d.joints[j].stop.has_value()) << d.joints[j].name;
    if (!m.joint_stop[j]) continue;
    ++stops;
    const auto& e = m.system->forceAs<mbd::RevoluteStop>(*m.joint_stop[j]);
    EXPECT_EQ(e.lowerLimit(), d.joints[j].stop->lower);
    EXPECT_EQ(e.upperLimit(), d.joints[j].stop->upper);
    EXPECT_EQ(e.stiffness(), d.joints[j].stop->stiffness);
  }
  EXPECT_EQ(stops, 3);  // the two side bogies and the rear bogie
  EXPECT_EQ(d.joints[jointNamed(d, "bogie_joint_starboard")].stop->upper, 40.0 * kDeg);
}

// Table 4.4 case 2 (12 deg, soil table4_4_case2) with a side-bogie torque of
// -100 N m (the bound of bogie_torque_Nm, moving load from the front to the
// middle wheels: more than the ~150 N a front wheel carries at rest times the
// 0.5 m lever, so the front wheels lift whatever the calibration; at the
// earlier calibration T = 0 already did, and without stops the side bogies
// turned away, front wheel 0.28 m up). With the stops each side bogie sits
// on its upper stop (front up, +40 deg), the body pitch
// stays bounded, and in the last second the stop torque balances the
// moment about the pivot axis of every other applied force on the
// bogie's subtree (wheel-soil forces, gravity, motors are internal to it;
// the joint's reaction has no moment about its own axis): at every step
// their sum is the moment of the subtree's M vdot about the axis (not zero:
// the rover is not steady, its slip oscillates), and the stop carries most.
TEST(RcpJointStops, Case2WithTheFrontWheelsLiftedRestsOnTheStopsWithABoundedPitch) {
  const RoverDescription d = applyDesignParameters(rcp(), {{"bogie_torque_Nm", -100.0}});
  BuildOptions o;
  o.gravity = d.scenario.gravity;
  o.soil = terra::loadSoil(rover::test::source("data/soils/table4_4_case2.toml"));
  if (o.soil.c_z == 0.0) o.soil.c_z = 600.0;
  o.terrain.kind = TerrainSpec::Kind::Slope;
  o.terrain.slope_deg = 12.0;
  const RoverModel m = buildRoverModel(d, o);
  const mbd::MultibodySystem& sys = *m.system;
  mbd::IntegratorOptions io;
  io.absolute_tolerance = 1e-12;
  io.step = 1e-4;
  mbd::Simulator sim(sys, mbd::FormulationOptions{}, io);
  mbd::State s = sys.initialState();
  const std::size_t jb = jointNamed(d, "bogie_joint_starboard");
  const auto stop = *m.joint_stop[jb];
  const std::vector<int> subtree = subtreeOf(d, jb);
  ASSERT_EQ(subtree.size(), 9u);  // bogie, 2 x (steering, walking, traction, wheel)
  const mbd::BodyIndex main = m.body[static_cast<std::size_t>(m.main_body)];
  // From the model body's CoM (the payload merged into the main body moves it).
  const mbd::Vec3 pivot_rel = d.joints[jb].point_W - sys.initialKinematics()[main.slot()].p_WG;
  const mbd::Vec3 axis_file = d.joints[jb].axis_W;
  double sum_T = 0.0, sum_other = 0.0, sum_inertial = 0.0, max_residual = 0.0, max_pitch = 0.0, min_pen = 1e9;
  int n = 0;
  const double t_end = 5.0;
  while (s.t < t_end - 1e-9) {
    if (s.t >= 0.2 - 1e-9) sim.integratorOptions().step = 1e-3;
    sim.step(s);
    ASSERT_TRUE(s.q.allFinite());
    const mbd::MultibodyData& data = sim.multibodyData();
    const mbd::BodyKinematics& km = data.kinematics(main);
    const double pitch = std::asin(std::clamp(km.R_WB.col(0).y(), -1.0, 1.0));
    max_pitch = std::max(max_pitch, std::abs(pitch));
    if (s.t < t_end - 1.0) continue;
    const auto& sd = data.forceData<mbd::RevoluteStop::Data>(stop);
    const mbd::Vec3 P = km.p_WG + km.R_WB * pivot_rel;
    const mbd::Vec3 u = km.R_WB * axis_file;
    const mbd::Terms& t = sim.terms();
    const Eigen::VectorXd& a = sim.acceleration();
    double M = 0.0, inertial = 0.0;
    for (int b : subtree) {
      const int e = m.body[static_cast<std::size_t>(b)].value();
      const mbd::Vec3 F = t.f.segment<3>(6 * e) - t.c.segment<3>(6 * e);
      const mbd::Vec3 N = t.f.segment<3>(6 * e + 3) - t.c.segment<3>(6 * e + 3);
      const mbd::Vec3 r = data.kinematics(mbd::BodyIndex(e)).p_WG - P;
      M += u.dot(N + r.cross(F));
      // M_b vdot_b (the body's 6 x 6 mass block, column-major in Terms::M).
      const Eigen::Map<const Eigen::Matrix<double, 6, 6>> Mb(t.M.data() + 36 * e);
      const mbd::Vec6 Ma = Mb * a.segment<6>(6 * e);
      inertial += u.dot(Ma.tail<3>() + r.cross(Ma.head<3>()));
    }
    // Every step: stop torque + other applied moments = rate of the
    // subtree's angular momentum about the axis (M vdot of its bodies).
    max_residual = std::max(max_residual, std::abs(M - inertial));
    sum_inertial += inertial;
    sum_T += sd.torque;
    sum_other += M - sd.torque;
    min_pen = std::min(min_pen, sd.penetration);
    ++n;
  }
  const auto& sd = sim.multibodyData().forceData<mbd::RevoluteStop::Data>(stop);
  const double T = sum_T / n, other = sum_other / n, inertial = sum_inertial / n;
  std::printf("case 2, T = -100 N m: bogie angle %.3f deg, penetration %.4f deg (min over the last second %.4f), mean stop "
              "torque %.2f N m, other applied moments %.2f N m, inertial %.2f N m, largest residual %.3g N m, max "
              "|pitch| %.2f deg\n",
              sd.angle / kDeg, sd.penetration / kDeg, min_pen / kDeg, T, other, inertial, max_residual,
              max_pitch / kDeg);
  EXPECT_GT(sd.angle, d.joints[jb].stop->upper);  // on the upper stop (front up)
  EXPECT_GT(min_pen, 0.0);                         // and stays there through the last second
  EXPECT_LT(sd.penetration, 1.0 * kDeg);           // the stiffness keeps it small
  EXPECT_LT(T, -10.0);                             // pushing the bogie front down
  // On average over the last second (single steps are off by up to ~15 %:
  // the terms are the corrector's last evaluation, the kinematics the
  // projection's).
  EXPECT_NEAR(T, inertial - other, 3e-3 * std::abs(T));
  EXPECT_LT(std::abs(inertial), 0.5 * std::abs(T));  // and the stop, not inertia, carries the moment
  EXPECT_LT(max_pitch, 30.0 * kDeg);  // bounded (the stop-less run reached -81 deg by its third stage)
}

// At rest on soil A the middle wheels sink deeper than the front ones and
// the side bogies pitch (front up) by a fraction of a degree; with the stops
// narrowed to +-0.02 deg they engage. The quasi-static model (which sums the
// applied forces of the same engine model generically) and the settled
// dynamic model then agree on every load, and the loads differ from the
// stop-less quasi-static state (the stop carries part of the bogie moment).
TEST(RcpJointStops, QuasiStaticAndSettledDynamicAgreeWithAStopEngaged) {
  RoverDescription d = rcp();
  RoverDescription free = d;
  for (auto& j : free.joints) j.stop.reset();
  for (auto& j : d.joints)
    if (j.stop && j.name != "bogie_joint_rear") j.stop->lower = -0.02 * kDeg, j.stop->upper = 0.02 * kDeg;
  const QuasiStaticResult r = atRestQuasiStatic(d), r_free = atRestQuasiStatic(free);
  const double duration = 4.0;
  const SimulationResult dyn = settledAtRest(d, duration);
  // Each wheel's load is the median over the last 2 s of samples. (Before
  // the multipass compaction read the leader's contact slip, which fades to
  // 0 at rest, the raw slip of a leader at rest flipped between -1 and +1
  // with the sign of its creep, and with it the follower's soil: load blips,
  // 0.6 % off the quasi-static loads, and 911 corrector cap hits in 4 s.)
  std::vector<double> median(r.wheels.size());
  for (std::size_t k = 0; k < r.wheels.size(); ++k) {
    std::vector<double> v;
    for (const auto& x : dyn.history)
      if (x.t >= duration - 2.0) v.push_back(x.wheels[k].normal);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    median[k] = v[v.size() / 2];
  }
  const auto& last = dyn.history.back();
  ASSERT_EQ(last.stops.size(), 3u);
  EXPECT_GT(last.stops[0].penetration, 0.0);  // starboard side bogie on a stop
  EXPECT_GT(last.stops[1].penetration, 0.0);  // port
  double worst = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < r.wheels.size(); ++k) {
    std::printf("%s: quasi-static %.4f N (without stops %.4f N), dynamic %.4f N\n", r.wheels[k].name.c_str(),
                r.wheels[k].normal_N, r_free.wheels[k].normal_N, median[k]);
    worst = std::max(worst, std::abs(r.wheels[k].normal_N - median[k]) / median[k]);
    moved = std::max(moved, std::abs(r.wheels[k].normal_N - r_free.wheels[k].normal_N));
  }
  std::printf("largest relative difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-6);  // settled onto the quasi-static equilibrium (2e-14 when written)
  EXPECT_EQ(dyn.stats.corrector_cap_hits, 0);
  EXPECT_GT(moved, 1.0);  // [N]: the stop changed the equilibrium
  // The quasi-static bogie angle is past the narrowed stop too.
  bool found = false;
  for (const auto& [name, value] : r.unknowns)
    if (name.find("bogie_joint_starboard") != std::string::npos) {
      found = true;
      EXPECT_GT(std::abs(value), 0.02 * kDeg) << name;
      EXPECT_NEAR(std::abs(value), 0.02 * kDeg + std::abs(last.stops[0].penetration), 0.2 * last.stops[0].penetration)
          << name;
    }
  EXPECT_TRUE(found);
}

}  // namespace joint_stop_rcp_test
