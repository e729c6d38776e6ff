// The lateral wheel-soil force (Ishigami et al. 2007) applied by the spatial
// element WheelSoilForce: zero in the wheel plane, odd in the slip angle,
// continuous through rest, invariant under a rotation of the whole set-up, the
// saturated side shear in closed form through the 3-D element, and a wheel on
// a side slope held by it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "rover/multibody/Forces.hpp"
#include "rover/multibody/MultibodySystem.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/terramechanics/SoilFile.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

// The file's own namespace: its helpers and using-directives share names with
// other files of its unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace wheel_soil_lateral_test {

using namespace rover;
using namespace rover::wheelsoil;
using mbd::Mat3;
using mbd::Vec3;

namespace {

terra::Soil soilB() { return terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/B.toml"); }
const terra::Wheel kWheel{0.175, 0.15, 0.0};

terra::WheelModelOptions options(terra::LateralModel lateral,
                                 terra::StressModel stress = terra::StressModel::WongReece) {
  terra::WheelModelOptions o;
  o.lateral = lateral;
  o.stress = stress;
  return o;
}

// The frame of a wheel standing on a plane: heading e (in the plane), plane
// normal n, wheel axis u = n x e (a positive spin about u rolls towards +e).
// The body frame is [e, n, -u] with the wheel axis -z_B, as in the thesis.
struct Pose {
  Vec3 e, n, u;
  Mat3 R_WB() const {
    Mat3 R;
    R << e, n, -u;
    return R;
  }
  Mat3 R_WT() const {  // terrain frame: z_T = n
    Mat3 R;
    R << e, u, n;
    return R;
  }
};
Pose rotated(const Mat3& Q, const Pose& p) { return {Q * p.e, Q * p.n, Q * p.u}; }
Pose sideSlope(double slope) {
  // Heading along x, the slope rising across it: n = (0, cos a, sin a) (y up).
  const Vec3 e = Vec3::UnitX(), n(0.0, std::cos(slope), std::sin(slope));
  return {e, n, n.cross(e)};
}

// One wheel evaluated directly through the element (no simulation): centre at
// height r - z above the plane through the origin, centre velocity
// v_t e + v_n n + v_y u, spin omega about u plus a roll rate about e.
struct Eval {
  WheelReading rd;
  Vec3 F, T;  // wrench at the centre of mass (= the wheel centre)
};
Eval evaluate(const Pose& p, const terra::WheelModelOptions& o, double z, double v_t, double v_y, double omega,
              double v_n = 0.0, double roll = 0.0, const terra::Soil& soil = soilB()) {
  WheelSoilForce el("soil", std::make_shared<terrain::FlatTerrain>(0.0, p.R_WT()), o);
  WheelSpec ws;
  ws.name = "w";
  ws.body = mbd::BodyIndex(0);
  ws.axis_B = -Vec3::UnitZ();
  ws.wheel = kWheel;
  ws.soil = soil;
  el.addWheel(ws);
  auto data = el.makeData();
  mbd::Body body;
  mbd::BodyKinematics k;
  k.R_WB = p.R_WB();
  k.q_WB = mbd::Quat(k.R_WB);
  k.p_WG = (kWheel.radius - z) * p.n;
  k.v_WG = v_t * p.e + v_n * p.n + v_y * p.u;
  k.omega_W = omega * p.u + roll * p.e;
  mbd::ForceInput in;
  in.bodies = std::span<const mbd::Body>(&body, 1);
  in.kinematics = std::span<const mbd::BodyKinematics>(&k, 1);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6);
  mbd::WrenchSink sink(f, in.kinematics);
  el.apply(in, data.get(), sink);
  return {static_cast<WheelSoilData&>(*data).reading(0), f.head<3>(), f.tail<3>()};
}

constexpr double kZ = 0.02;  // sinkage [m]
const double kOmega = 1.0;   // [rad/s]

}  // namespace

// In the wheel plane (v_y = 0) the lateral model adds nothing: the wrench is
// the planar element's bit for bit, whatever the regime.
TEST(WheelSoilLateral, ZeroWhenTheWheelMovesInItsPlane) {
  const Pose p = sideSlope(0.0);
  for (double v_t : {0.0875, 0.175, 0.25, -0.1, 0.0, 5e-4}) {
    for (double omega : {kOmega, 0.0, -0.5, 2e-3}) {
      const Eval on = evaluate(p, options(terra::LateralModel::Ishigami2007), kZ, v_t, 0.0, omega, 0.003);
      const Eval off = evaluate(p, options(terra::LateralModel::None), kZ, v_t, 0.0, omega, 0.003);
      EXPECT_EQ(on.rd.forces.lateral, 0.0);
      EXPECT_EQ(on.rd.forces.slip_angle, 0.0);
      EXPECT_EQ(on.F, off.F) << v_t << " " << omega;
      EXPECT_EQ(on.T, off.T) << v_t << " " << omega;
      EXPECT_GT(on.F.norm(), 0.0);
    }
  }
}

// A wheel given the centre velocity V (cos beta e + sin beta u) and the same
// with -beta: the lateral force and the overturning moment change sign, the
// in-plane reactions do not (to 1e-12), driving, braking and skidding.
TEST(WheelSoilLateral, OddInTheSlipAngle) {
  const Pose p = sideSlope(0.0);
  const auto o = options(terra::LateralModel::Ishigami2007);
  for (double omega : {1.4, 0.8, -0.3}) {
    for (double beta_deg : {1.0, 10.0, 35.0}) {
      const double beta = beta_deg * M_PI / 180.0, V = 0.12;
      const Eval a = evaluate(p, o, kZ, V * std::cos(beta), V * std::sin(beta), omega);
      const Eval b = evaluate(p, o, kZ, V * std::cos(beta), -V * std::sin(beta), omega);
      const double scale = a.F.norm();
      EXPECT_GT(std::abs(a.rd.forces.lateral), 1e-3 * scale);
      EXPECT_LT(a.rd.forces.lateral, 0.0);  // opposes v_y > 0
      EXPECT_NEAR(a.rd.forces.slip_angle, beta, 1e-14);
      EXPECT_NEAR(a.F.dot(p.u), -b.F.dot(p.u), 1e-12 * scale) << omega << " " << beta_deg;
      EXPECT_NEAR(a.F.dot(p.e), b.F.dot(p.e), 1e-12 * scale);
      EXPECT_NEAR(a.F.dot(p.n), b.F.dot(p.n), 1e-12 * scale);
      EXPECT_NEAR(a.T.dot(p.e), -b.T.dot(p.e), 1e-12 * scale);  // overturning moment
      EXPECT_NEAR(a.T.dot(p.u), b.T.dot(p.u), 1e-12 * scale);
      // Applied at the contact point: F_y u at the centre and r F_y about e.
      EXPECT_NEAR(a.F.dot(p.u), a.rd.forces.lateral, 1e-12 * scale);
      EXPECT_NEAR(a.T.dot(p.e), kWheel.radius * a.rd.forces.lateral, 1e-12 * scale);
    }
  }
}

// Through rest the world-frame wrench is continuous in the lateral velocity and
// the forward velocity: on grids over v_t in [-3 v_eps, 3 v_eps] (the
// regularized band) and v_y in [-0.03 v_eps, 0.03 v_eps] (near rest the
// lateral force mobilizes within about 0.01 v_eps: j_y = r (t1 - t) v_y /
// (v_eps/2)), spin zero and slow, the largest neighbour difference halves with
// the step (Lipschitz, no jump), and at v_y = 0 the lateral force is zero.
TEST(WheelSoilLateral, ContinuousThroughRest) {
  const Pose p = rotated(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()).toRotationMatrix(), sideSlope(0.2));
  const auto o = options(terra::LateralModel::Ishigami2007);
  const double v_eps = o.speed_regularization;
  for (double omega : {0.0, 2e-3}) {
    double worst[2] = {0.0, 0.0};
    for (int level = 0; level < 2; ++level) {
      const int n = 24 << level;
      const double h = 6.0 * v_eps / n, hy = 0.01 * h;
      std::vector<Vec3> prev(n + 1);
      for (int i = 0; i <= n; ++i) {
        const double v_t = -3.0 * v_eps + i * h;
        Vec3 left = Vec3::Zero();
        for (int j = 0; j <= n; ++j) {
          const double v_y = -0.03 * v_eps + j * hy;
          const Vec3 F = evaluate(p, o, kZ, v_t, v_y, omega).F;
          ASSERT_TRUE(F.allFinite());
          if (j > 0) worst[level] = std::max(worst[level], (F - left).norm());
          if (i > 0) worst[level] = std::max(worst[level], (F - prev[j]).norm());
          left = F;
          prev[j] = F;
        }
      }
    }
    EXPECT_GT(worst[0], 0.0);
    EXPECT_LT(worst[1], 0.6 * worst[0]) << "omega " << omega;
    // Zero at v_y = 0, exactly, also at rest.
    EXPECT_EQ(evaluate(p, o, kZ, 0.0, 0.0, omega).rd.forces.lateral, 0.0);
  }
}

// Rotating terrain plane, wheel pose and velocities by a random rotation Q
// rotates the world-frame wrench by Q (to 1e-9) and leaves every scalar of the
// reading unchanged: a side-slipping, sinking, rolling, cambered-rate wheel
// on a side slope.
TEST(WheelSoilLateral, InvariantUnderARotationOfTheWholeSetUp) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const auto o = options(terra::LateralModel::Ishigami2007);
  const Pose p0 = sideSlope(0.25);
  const Eval a = evaluate(p0, o, kZ, 0.09, -0.03, 1.1, 0.004, 0.2);
  ASSERT_GT(std::abs(a.rd.forces.lateral), 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Vec3 axis = Vec3(U(rng), U(rng), U(rng)).normalized();
    const Mat3 Q = Eigen::AngleAxisd(M_PI * U(rng), axis).toRotationMatrix();
    const Eval b = evaluate(rotated(Q, p0), o, kZ, 0.09, -0.03, 1.1, 0.004, 0.2);
    const double scale = a.F.norm();
    EXPECT_LT((b.F - Q * a.F).norm(), 1e-9 * scale) << trial;
    EXPECT_LT((b.T - Q * a.T).norm(), 1e-9 * scale * kWheel.radius) << trial;
    EXPECT_NEAR(b.rd.forces.lateral, a.rd.forces.lateral, 1e-9 * scale);
    EXPECT_NEAR(b.rd.forces.side_shear, a.rd.forces.side_shear, 1e-9 * scale);
    EXPECT_NEAR(b.rd.forces.bulldozing, a.rd.forces.bulldozing, 1e-9 * scale);
    EXPECT_NEAR(b.rd.forces.slip_angle, a.rd.forces.slip_angle, 1e-12);
    EXPECT_NEAR(b.rd.state.z, a.rd.state.z, 1e-12);
    EXPECT_NEAR(b.rd.state.v_y, a.rd.state.v_y, 1e-12);
  }
}

// Saturated limit (K_y -> 0: m(j_y) = +-1 at every node) of a wheel sliding
// sideways while driving, through the 3-D element: for n = 1 the lateral force
// is -(F_s + F_u) with the closed forms of the terramechanics test
//   F_s = r b (c t1 + tan phi int sigma),  int sigma = k r (sin t1 - t1 cos t1)
//   (literal stress), F_u = D1 int (c h + D2 gamma h^2/2)(r - h cos t) dt,
// applied along u at the contact point.
TEST(WheelSoilLateral, SaturatedSideForceMatchesTheClosedForm) {
  terra::Soil s = soilB();
  ASSERT_EQ(s.n, 1.0);
  s.K_y = 1e-12;
  const auto o = options(terra::LateralModel::Ishigami2007, terra::StressModel::Literal);
  const double r = kWheel.radius, b = kWheel.width;
  const double gamma = s.density_kg_m3 * o.gravity, tphi = std::tan(s.phi);
  double D1 = 0.0, D2 = 0.0;
  terra::bulldozingCoefficients(tphi, D1, D2);
  const Pose p = rotated(Eigen::AngleAxisd(1.1, Vec3(0.2, -1, 0.5).normalized()).toRotationMatrix(), sideSlope(0.1));
  for (double z : {0.005, 0.03}) {
    for (double v_y : {0.05, -0.02}) {
      const Eval e = evaluate(p, o, z, 0.1, v_y, 1.0, 0.0, 0.0, s);
      const double t1 = std::acos(1.0 - z / r), C = std::cos(t1), S = std::sin(t1);
      const double k = s.k_c / b + s.k_phi;
      const double Fs = r * b * (s.c * t1 + tphi * k * r * (S - t1 * C));
      const double I0 = t1, I1 = S, I2 = 0.5 * t1 + 0.25 * std::sin(2 * t1), I3 = S - S * S * S / 3.0;
      const double I4 = 3.0 * t1 / 8.0 + std::sin(2 * t1) / 4.0 + std::sin(4 * t1) / 32.0;
      const double Ih = r * (I1 - C * I0), Ih2 = r * r * (I2 - 2 * C * I1 + C * C * I0);
      const double Ih2c = r * r * (I3 - 2 * C * I2 + C * C * I1);
      const double Ih3c = r * r * r * (I4 - 3 * C * I3 + 3 * C * C * I2 - C * C * C * I1);
      const double Fu = D1 * (s.c * (r * Ih - Ih2c) + 0.5 * D2 * gamma * (r * Ih2 - Ih3c));
      const double Fy = -std::copysign(Fs + Fu, v_y);
      EXPECT_NEAR(e.rd.state.z, z, 1e-12);
      EXPECT_NEAR(e.F.dot(p.u), Fy, 1e-9 * std::abs(Fy)) << z << " " << v_y;
      EXPECT_NEAR(e.rd.forces.side_shear, -std::copysign(Fs, v_y), 1e-9 * Fs);
      EXPECT_NEAR(e.T.dot(p.e), r * Fy, 1e-9 * r * std::abs(Fy));
    }
  }
}

namespace {
// A side-slip test bed: prescribed e . v (forward speed) and u . omega (spin),
// e . omega = n . omega = 0 (no roll, no yaw); the motion along the plane
// normal n and along the axis u is free. Velocity level, constant directions.
class SideSlipGuide final : public mbd::Constraint {
 public:
  SideSlipGuide(mbd::BodyIndex b, const Pose& p, double v, double omega)
      : Constraint("guide", {b}), p_(p), v_(v), w_(omega) {}
  int size() const override { return 4; }
  bool holonomic(int) const override { return false; }
  void evaluate(const mbd::ConstraintInput&, mbd::ConstraintOutput& out) const override {
    const Vec3 z = Vec3::Zero();
    out.setRow(0, 0, p_.e, z);
    out.setRow(0, 1, z, p_.e);
    out.setRow(0, 2, z, p_.n);
    out.setRow(0, 3, z, p_.u);
    for (int r = 0; r < 4; ++r) out.phi[r] = out.b[r] = out.gamma[r] = 0.0;
    out.b[0] = -v_;
    out.b[3] = -w_;
  }

 private:
  Pose p_;
  double v_, w_;
};

struct SlopeRun {
  double F_y, v_y, a_y, z;
};
// The RCP wheel driven at 20 % slip along the contour of a side slope, total
// vertical load W (gravity plus a vertical force W - m g at the centre).
SlopeRun runSideSlope(const Mat3& Q, double slope, terra::LateralModel lateral, double T) {
  const double m = 2.55, g = 9.81, W = 300.0, omega = 1.0;
  const double v = kWheel.radius * omega * 0.8;
  const Pose p = rotated(Q, sideSlope(slope));
  const Vec3 up = Q * Vec3::UnitY();
  mbd::MultibodySystem sys;
  mbd::Body body;
  body.name = "wheel";
  body.mass = m;
  body.inertia_B = Vec3(0.03, 0.03, 0.04).asDiagonal();
  const auto b = sys.addBody(body, kWheel.radius * p.n, p.R_WB(), v * p.e, omega * p.u);
  sys.addConstraint(std::make_unique<SideSlipGuide>(b, p, v, omega));
  sys.addForce(std::make_unique<mbd::Gravity>(-g * up));
  sys.addForce(std::make_unique<mbd::PointForce>("load", b, -(W - m * g) * up, mbd::Frame::World));
  terra::Soil s = soilB();
  s.c_z = 600.0;  // settles the vertical motion quickly
  auto el = std::make_unique<WheelSoilForce>("soil", std::make_shared<terrain::FlatTerrain>(0.0, p.R_WT()),
                                             options(lateral));
  WheelSpec ws;
  ws.name = "w";
  ws.body = b;
  ws.axis_B = -Vec3::UnitZ();
  ws.wheel = kWheel;
  ws.soil = s;
  el->addWheel(ws);
  const auto fi = sys.addForce(std::move(el));
  sys.finalize();
  mbd::IntegratorOptions io;
  io.step = 2e-4;  // the lateral reaction is stiff (time constant below 1 ms)
  mbd::Simulator sim(sys, {}, io);
  auto st = sys.initialState();
  sim.advance(st, T);
  const auto& rd = sim.multibodyData().forceData<WheelSoilData>(fi).reading(0);
  return {rd.forces.lateral, st.v.segment<3>(0).dot(p.u), sim.acceleration().segment<3>(0).dot(p.u), rd.state.z};
}
}  // namespace

// On a side slope of 10 deg the lateral force holds the wheel: at steady state
// the wheel creeps downhill at a constant v_y and F_y balances the downhill
// component W sin(a) of the load within 1 %. Without a lateral model nothing
// resists it and it slides with a = W sin(a)/m.
TEST(WheelSoilLateral, SideSlopeHeldByTheLateralForce) {
  const double slope = 10.0 * M_PI / 180.0, W = 300.0, m = 2.55;
  const Mat3 Q = Eigen::AngleAxisd(0.6, Vec3(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  const SlopeRun on = runSideSlope(Q, slope, terra::LateralModel::Ishigami2007, 1.0);
  std::printf("side slope 10 deg: F_y = %.4f N, W sin(a) = %.4f N, v_y = %.5f m/s, z = %.5f m\n", on.F_y,
              W * std::sin(slope), on.v_y, on.z);
  EXPECT_NEAR(on.F_y, W * std::sin(slope), 0.01 * W * std::sin(slope));
  EXPECT_LT(on.v_y, 0.0);                  // creeps downhill (u . g > 0 uphill)
  EXPECT_GT(on.v_y, -0.05);                // slowly
  EXPECT_LT(std::abs(on.a_y), 0.01 * W * std::sin(slope) / m);  // steady
  const double T = 0.3;
  const SlopeRun off = runSideSlope(Q, slope, terra::LateralModel::None, T);
  EXPECT_EQ(off.F_y, 0.0);
  EXPECT_NEAR(off.v_y, -W * std::sin(slope) / m * T, 1e-6 * W * std::sin(slope) / m * T);
}

}  // namespace wheel_soil_lateral_test
