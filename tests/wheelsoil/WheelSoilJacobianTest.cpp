// WheelSoilForce::jacobian (df/dx, df/dv of ForceElement.hpp) against central
// differences of apply(): driving, braking, skidding and near rest, with and
// without the lateral model, a cambered wheel with its centre off the centre
// of mass on an inclined plane, and a multipass follower, whose soil depends
// on its leader's slip (the off-diagonal block).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rover/multibody/Rotation.hpp"
#include "rover/terramechanics/SoilFile.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace wheel_soil_jacobian_test {

using namespace rover;
using namespace rover::wheelsoil;
using mbd::Mat3;
using mbd::Mat6;
using mbd::Vec3;

namespace {

const terra::Wheel kWheel{0.175, 0.15, 0.01};

// Two wheel bodies, the second running in the rut of the first (pass 2).
struct Pair {
  std::unique_ptr<WheelSoilForce> el;
  std::vector<mbd::Body> bodies{2};
  std::vector<mbd::BodyKinematics> kin{2};
};

Pair makeSetup(terra::LateralModel lateral) {
  Pair s;
  terra::WheelModelOptions o;
  o.lateral = lateral;
  // An inclined plane, 0.2 rad about a skew axis: n is not a coordinate axis.
  const Mat3 R_WT = Eigen::AngleAxisd(0.2, Vec3(1, 2, 0).normalized()).toRotationMatrix();
  s.el = std::make_unique<WheelSoilForce>("soil", std::make_shared<terrain::FlatTerrain>(0.0, R_WT), o);
  terra::Soil soil = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/A.toml");
  soil.c_z = 400.0;
  for (int k = 0; k < 2; ++k) {
    WheelSpec ws;
    ws.name = k == 0 ? "lead" : "follow";
    ws.body = mbd::BodyIndex(k);
    ws.axis_B = Vec3(0.05, -0.1, 1.0).normalized();  // not a body axis
    ws.center_B = Vec3(0.01, -0.02, 0.03);           // centre off the CoM
    ws.wheel = kWheel;
    ws.soil = soil;
    s.el->addWheel(ws);
  }
  s.el->followIn(1, 0);
  return s;
}

// Places body k so that its wheel centre sinks z into the plane, heading
// along the plane, cambered by `camber` about the heading, with centre
// velocity v_t t + v_y u + v_n n and spin omega about the axis plus a roll
// and yaw rate.
void place(Pair& s, int k, double z, double v_t, double v_y, double omega, double camber) {
  const WheelSpec& ws = s.el->wheel(k);
  const Mat3 R_WT = Eigen::AngleAxisd(0.2, Vec3(1, 2, 0).normalized()).toRotationMatrix();
  const Vec3 n = R_WT.col(2);
  const Vec3 e = R_WT.col(0);
  // Wheel axis in W: n x e rotated by the camber about e.
  const Vec3 u = Eigen::AngleAxisd(camber, e) * n.cross(e);
  // Body rotation taking axis_B to u, plus a spin about it (a generic pose).
  const Mat3 R = Eigen::AngleAxisd(0.7 + k, u).toRotationMatrix() *
                 Eigen::Quaterniond::FromTwoVectors(ws.axis_B, u).toRotationMatrix();
  auto& kb = s.kin[static_cast<std::size_t>(k)];
  kb.R_WB = R;
  kb.q_WB = mbd::Quat(R);
  const Vec3 n_p = (n - n.dot(u) * u).normalized();
  const Vec3 t = u.cross(n_p);
  const double r = kWheel.radius + kWheel.grouser_height;
  // Contact point at depth z below the plane along n: P = G - r n_p.
  const Vec3 P = -z * n + 0.3 * k * t;
  const Vec3 G = P + r * n_p;
  kb.p_WG = G - R * ws.center_B;
  kb.omega_W = omega * u + 0.05 * t - 0.03 * n;
  const Vec3 vG = v_t * t + v_y * u + 0.004 * n;
  kb.v_WG = vG - kb.omega_W.cross(R * ws.center_B);
}

Eigen::VectorXd applyAt(const Pair& s, const std::vector<mbd::BodyKinematics>& kin, mbd::ForceElementData* d) {
  mbd::ForceInput in;
  in.bodies = s.bodies;
  in.kinematics = kin;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(12);
  mbd::WrenchSink sink(f, in.kinematics);
  s.el->apply(in, d, sink);
  return f;
}

// Perturbation j (0..11) of body b by h: [dp, dtheta | dv, domega].
std::vector<mbd::BodyKinematics> perturbed(const std::vector<mbd::BodyKinematics>& kin, int b, int j, double h) {
  auto k = kin;
  auto& kb = k[static_cast<std::size_t>(b)];
  if (j < 3) {
    kb.p_WG[j] += h;
  } else if (j < 6) {
    kb.R_WB = Eigen::AngleAxisd(h, Vec3::Unit(j - 3)).toRotationMatrix() * kb.R_WB;
    kb.q_WB = mbd::Quat(kb.R_WB);
  } else if (j < 9) {
    kb.v_WG[j - 6] += h;
  } else {
    kb.omega_W[j - 9] += h;
  }
  return k;
}

struct Case {
  const char* name;
  double v_t, r_omega, v_y;
  double h_v;  // velocity step for the differences
};

double g_worst = 0.0;  // largest relative block error seen

void checkJacobian(terra::LateralModel lateral, const Case& c, double camber) {
  Pair s = makeSetup(lateral);
  const double r = kWheel.radius + kWheel.grouser_height;
  place(s, 0, 0.02, c.v_t, c.v_y, c.r_omega / r, camber);
  place(s, 1, 0.025, 0.9 * c.v_t, -0.5 * c.v_y, 1.1 * c.r_omega / r, -camber);
  auto data = s.el->makeData();
  const std::vector<mbd::BodyIndex> bodies = s.el->bodies();
  std::vector<Mat6> dx(4, Mat6::Zero()), dv(4, Mat6::Zero());
  mbd::ForceJacobianSink sink(bodies, dx, dv);
  mbd::ForceInput in;
  in.bodies = s.bodies;
  in.kinematics = s.kin;
  ASSERT_TRUE(s.el->jacobian(in, data.get(), sink));
  // The data after jacobian() are those of apply() at the same state.
  auto data2 = s.el->makeData();
  const Eigen::VectorXd f0 = applyAt(s, s.kin, data2.get());
  const auto& r1 = static_cast<const WheelSoilData&>(*data).reading(1);
  const auto& r2 = static_cast<const WheelSoilData&>(*data2).reading(1);
  EXPECT_EQ(r1.force_W, r2.force_W);
  EXPECT_EQ(r1.torque_W, r2.torque_W);
  EXPECT_GT(std::abs(r2.forces.normal), 10.0);
  if (lateral != terra::LateralModel::None && c.v_y != 0.0) {
    EXPECT_GT(std::abs(r2.forces.lateral), 1e-3);
  }

  auto scratch = s.el->makeData();
  for (int row = 0; row < 2; ++row) {
    for (int col = 0; col < 2; ++col) {
      Mat6 fx, fv;
      for (int j = 0; j < 12; ++j) {
        const double h = j < 3 ? 1e-7 : j < 6 ? 1e-7 : c.h_v;
        const Eigen::VectorXd fp = applyAt(s, perturbed(s.kin, col, j, h), scratch.get());
        const Eigen::VectorXd fm = applyAt(s, perturbed(s.kin, col, j, -h), scratch.get());
        const Eigen::Matrix<double, 6, 1> dfd = (fp - fm).segment<6>(6 * row) / (2.0 * h);
        (j < 6 ? fx.col(j) : fv.col(j - 6)) = dfd;
      }
      const Mat6& Jx = dx[static_cast<std::size_t>(2 * row + col)];
      const Mat6& Jv = dv[static_cast<std::size_t>(2 * row + col)];
      const double sx = std::max(fx.norm(), 1.0), sv = std::max(fv.norm(), 1.0);
      g_worst = std::max({g_worst, (Jx - fx).norm() / sx, (Jv - fv).norm() / sv});
      EXPECT_LT((Jx - fx).norm(), 1e-5 * sx) << c.name << " block (" << row << "," << col << ") dx\n"
                                            << Jx << "\nvs\n" << fx;
      EXPECT_LT((Jv - fv).norm(), 1e-5 * sv) << c.name << " block (" << row << "," << col << ") dv\n"
                                            << Jv << "\nvs\n" << fv;
      if (row == 0 && col == 1) {
        EXPECT_EQ(Jx.norm() + Jv.norm(), 0.0);  // the leader does not see its follower
      }
      if (row == 1 && col == 0 && c.r_omega > c.v_t && c.v_t > 0.0) {
        EXPECT_GT(fv.norm(), 1.0) << c.name << ": the follower's soil depends on the leader's slip";
      }
    }
  }
}

const Case kCases[] = {
    {"driving", 0.10, 0.16, 0.02, 1e-7},
    {"driving in plane", 0.10, 0.16, 0.0, 1e-7},
    {"braking", 0.15, 0.09, -0.015, 1e-7},
    {"skidding", 0.12, -0.05, 0.01, 1e-7},
    {"backwards", -0.1, -0.14, 0.01, 1e-7},
    {"near rest", 4e-4, 2.5e-4, 1e-4, 1e-9},
};

}  // namespace

TEST(WheelSoilJacobian, MatchesCentralDifferencesPlanar) {
  for (const Case& c : kCases) checkJacobian(terra::LateralModel::None, c, 0.0);
  for (const Case& c : kCases) checkJacobian(terra::LateralModel::None, c, 0.15);
}

TEST(WheelSoilJacobian, MatchesCentralDifferencesWithTheLateralModel) {
  for (const Case& c : kCases) checkJacobian(terra::LateralModel::Ishigami2007, c, 0.0);
  for (const Case& c : kCases) checkJacobian(terra::LateralModel::Ishigami2007, c, 0.15);
  std::printf("worst relative block difference so far: %.2e\n", g_worst);
}

// Out of contact the blocks are zero (and the element says it has a Jacobian).
TEST(WheelSoilJacobian, ZeroOutOfContact) {
  Pair s = makeSetup(terra::LateralModel::Ishigami2007);
  place(s, 0, -0.01, 0.1, 0.0, 1.0, 0.0);
  place(s, 1, -0.02, 0.1, 0.0, 1.0, 0.0);
  auto data = s.el->makeData();
  const std::vector<mbd::BodyIndex> bodies = s.el->bodies();
  std::vector<Mat6> dx(4, Mat6::Zero()), dv(4, Mat6::Zero());
  mbd::ForceJacobianSink sink(bodies, dx, dv);
  mbd::ForceInput in;
  in.bodies = s.bodies;
  in.kinematics = s.kin;
  ASSERT_TRUE(s.el->jacobian(in, data.get(), sink));
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(dx[static_cast<std::size_t>(k)].norm(), 0.0);
    EXPECT_EQ(dv[static_cast<std::size_t>(k)].norm(), 0.0);
  }
}

}  // namespace wheel_soil_jacobian_test
