// The planar rover of Fig. 3.2 against the printed Eqs. (3.28)-(3.32) and
// against an independent derivation from its geometry (kinetic and potential
// energy of the main body and the two wheels, Lagrange's equations, contact
// point kinematics), and through the engine's integrators.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "RoverTestSupport.hpp"
#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/PlanarRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"

// The file's own namespace: its using-directives would leak into the files
// after it in a unity batch (tests/CMakeLists.txt, ROVER_UNITY_TESTS).
namespace planar_rover_test {

using namespace rover;
using namespace rover::rovers;
using rover::rovers::support::randomRover;
using rover::rovers::support::randomVector;

namespace {

struct Evaluated {
  Eigen::Matrix<double, 5, 5> M;
  Eigen::VectorXd c, f;
  mbd::Terms terms;
  std::unique_ptr<mbd::SystemData> data;  // holds the readings
};

Evaluated evaluateAt(const PlanarRover& rover, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  Evaluated e;
  e.terms.resize(rover.layout());
  e.data = rover.makeData();
  rover.evaluate(t, q, v, mbd::eval::kAll, e.terms, *e.data);
  e.M = Eigen::Map<const Eigen::Matrix<double, 5, 5>>(e.terms.M.data());
  e.c = e.terms.c;
  e.f = e.terms.f;
  return e;
}

// Eqs. (3.28)-(3.29) as printed, theta read as psi.
Eigen::Matrix<double, 5, 5> printedMassMatrix(const PlanarRoverParameters& p, double psi) {
  const double mb = p.body_mass, mw = p.wheel_mass, Ib = p.body_inertia, Iw = p.wheel_inertia;
  const double b1 = p.b1, b2 = p.b2, h = p.h, s = std::sin(psi), c = std::cos(psi);
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  M(0, 0) = M(1, 1) = mb + 2 * mw;
  M(0, 2) = M(2, 0) = mw * ((b2 - b1) * s + 2 * h * c);
  M(1, 2) = M(2, 1) = mw * ((b1 - b2) * c + 2 * h * s);
  M(2, 2) = mw * (b1 * b1 + b2 * b2 + 2 * h * h) + Ib + 2 * Iw;
  M(2, 3) = M(3, 2) = M(2, 4) = M(4, 2) = Iw;
  M(3, 3) = M(4, 4) = Iw;
  return M;
}

// Eq. (3.30) as printed, theta read as psi.
Eigen::VectorXd printedCoriolis(const PlanarRoverParameters& p, double psi, double psid) {
  const double mw = p.wheel_mass, b1 = p.b1, b2 = p.b2, h = p.h, s = std::sin(psi), c = std::cos(psi);
  Eigen::VectorXd cv = Eigen::VectorXd::Zero(5);
  cv[0] = psid * psid * mw * ((b2 - b1) * c - 2 * h * s);
  cv[1] = psid * psid * mw * ((b2 - b1) * s + 2 * h * c);
  return cv;
}

// Eqs. (3.31)-(3.32) as printed, with the thesis's g = signed vertical
// component of gravity (-9.81 m/s^2 on Earth) and T_1 its torque.
Eigen::VectorXd printedForces(const PlanarRoverParameters& p, double psi, double T1, double alpha) {
  const double g = -p.gravity, mb = p.body_mass, mw = p.wheel_mass;
  Eigen::VectorXd f(5);
  f << 0.0, mb * g + 2 * mw * g, mw * g * (p.b1 * std::cos(psi) - p.b2 * std::cos(psi) + 2 * p.h * std::sin(psi)),
      T1, alpha * T1;
  return f;
}

}  // namespace

TEST(PlanarRover, MassCoriolisAndForcesMatchThePrintedEquations) {
  std::mt19937 gen(31);
  for (int trial = 0; trial < 50; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    PlanarRover rover(p);
    const double alpha = support::uniform(gen, 0.1, 5.0);
    TorqueDrive drive;
    drive.total.peak = support::uniform(gen, 1.0, 50.0);
    drive.alpha = alpha;
    rover.setDrive(drive);
    const Eigen::VectorXd q = randomVector(gen, 1.0), v = randomVector(gen, 2.0);
    const double t = 5.0;  // inside the hold of the trapezoid
    const Evaluated e = evaluateAt(rover, t, q, v);
    const double scale = p.totalMass() * (1.0 + p.b1 * p.b1 + p.b2 * p.b2 + p.h * p.h) + p.body_inertia;
    EXPECT_LT((e.M - printedMassMatrix(p, q[2])).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((e.c - printedCoriolis(p, q[2], v[2])).cwiseAbs().maxCoeff(), 1e-12 * scale * 4.0);
    // The thesis's T_1 is minus the forward drive torque of wheel 1.
    const double T1 = -drive.front(t);
    EXPECT_LT((e.f - printedForces(p, q[2], T1, alpha)).cwiseAbs().maxCoeff(),
              1e-12 * (scale * p.gravity + drive.total.peak));
  }
}

TEST(PlanarRover, MassMatrixIsTheHessianOfTheKineticEnergyFromTheGeometry) {
  std::mt19937 gen(7);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    PlanarRover rover(p);
    const Eigen::VectorXd q = randomVector(gen, 1.5);
    const Evaluated e = evaluateAt(rover, 0.0, q, Eigen::VectorXd::Zero(5));
    // Polarization: T(e_j + e_k) - T(e_j) - T(e_k) = M_jk for T = v^T M v / 2.
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const Eigen::VectorXd ej = Eigen::VectorXd::Unit(5, j), ek = Eigen::VectorXd::Unit(5, k);
        const double Mjk = j == k ? 2.0 * support::kineticEnergy(p, q, ej)
                                  : support::kineticEnergy(p, q, ej + ek) - support::kineticEnergy(p, q, ej) -
                                        support::kineticEnergy(p, q, ek);
        EXPECT_NEAR(e.M(j, k), Mjk, 1e-7 * e.M.cwiseAbs().maxCoeff()) << "M(" << j << "," << k << ")";
      }
  }
}

TEST(PlanarRover, CoriolisTermsFollowFromLagrangesEquations) {
  // c_j = sum_k (dM_jk/dt) v_k - 1/2 v^T (dM/dq_j) v, by central differences of M(q).
  std::mt19937 gen(11);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    PlanarRover rover(p);
    const Eigen::VectorXd q = randomVector(gen, 1.5), v = randomVector(gen, 3.0);
    const Evaluated e = evaluateAt(rover, 0.0, q, v);
    const double eps = 1e-6;
    auto M = [&](const Eigen::VectorXd& x) { return evaluateAt(rover, 0.0, x, v).M; };
    const Eigen::Matrix<double, 5, 5> Mdot = (M(q + eps * v) - M(q - eps * v)) / (2 * eps);
    Eigen::VectorXd c = Mdot * v;
    for (int j = 0; j < 5; ++j) {
      const Eigen::VectorXd dq = eps * Eigen::VectorXd::Unit(5, j);
      const Eigen::Matrix<double, 5, 5> dM = (M(q + dq) - M(q - dq)) / (2 * eps);
      c[j] -= 0.5 * v.dot(dM * v);
    }
    EXPECT_LT((e.c - c).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + c.cwiseAbs().maxCoeff()));
  }
}

TEST(PlanarRover, GravityIsMinusTheGradientOfThePotentialOfTheThreeMasses) {
  std::mt19937 gen(13);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    PlanarRover rover(p);
    const Eigen::VectorXd q = randomVector(gen, 1.5);
    const Evaluated e = evaluateAt(rover, 0.0, q, Eigen::VectorXd::Zero(5));
    EXPECT_NEAR(rover.potentialEnergy(0.0, q, *e.data), support::potentialEnergy(p, q),
                1e-12 * p.gravity * p.totalMass() * 10.0);
    for (int j = 0; j < 5; ++j) {
      const double eps = 1e-6;
      const Eigen::VectorXd dq = eps * Eigen::VectorXd::Unit(5, j);
      const double dV = (support::potentialEnergy(p, q + dq) - support::potentialEnergy(p, q - dq)) / (2 * eps);
      EXPECT_NEAR(e.f[j], -dV, 1e-6 * p.gravity * p.totalMass());
    }
  }
}

TEST(PlanarRover, SpecificationRowsAreTheContactPointAndDriveKinematics) {
  std::mt19937 gen(17);
  for (int trial = 0; trial < 20; ++trial) {
    const PlanarRoverParameters p = randomRover(gen);
    const double alpha = support::uniform(gen, 0.2, 4.0);
    const MotionLaw law = MotionLaw::linear(0.3, 0.7);
    PlanarRover rover(p, observativeSpecifications(alpha, law));
    const Eigen::VectorXd q = randomVector(gen, 0.8), v = randomVector(gen, 2.0);
    const double t = 0.4;
    const Evaluated e = evaluateAt(rover, t, q, v);
    const Eigen::MatrixXd A = Eigen::MatrixXd(mbd::jacobianMatrix(rover.layout(), e.terms));
    ASSERT_EQ(A.rows(), 5);
    const double r = p.wheel_radius, eps = 1e-6;
    // Contact point P_i = centre - r y (flat ground): velocity of the material
    // point of the wheel at P_i = centre velocity + omega_abs x (0, -r).
    auto contactVelocity = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u, int i) {
      const Eigen::Vector2d vc =
          (support::wheelCentre(p, x + eps * u, i) - support::wheelCentre(p, x - eps * u, i)) / (2 * eps);
      return Eigen::Vector2d(vc.x() + r * (u[2] + u[3 + i]), vc.y());
    };
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector2d vp = contactVelocity(q, Eigen::VectorXd::Unit(5, k), i);
        EXPECT_NEAR(A(i, k), vp.x(), 1e-8) << "no-slip row " << i;
        EXPECT_NEAR(A(2 + i, k), vp.y(), 1e-8) << "no-penetration row " << i;
      }
    EXPECT_NEAR(A(4, 3), 1.0, 0.0);
    EXPECT_NEAR(A(4, 4), alpha, 0.0);
    // gamma = Adot v + bdot, Adot by central differences along v.
    auto rowsAt = [&](const Eigen::VectorXd& x) {
      return Eigen::MatrixXd(mbd::jacobianMatrix(rover.layout(), evaluateAt(rover, t, x, v).terms));
    };
    const Eigen::MatrixXd Adot = (rowsAt(q + eps * v) - rowsAt(q - eps * v)) / (2 * eps);
    Eigen::VectorXd gamma = Adot * v;
    gamma[4] += (1.0 + alpha) * law.rate(t) / r;
    EXPECT_LT((e.terms.gamma - gamma).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + gamma.cwiseAbs().maxCoeff()));
    // The holonomic no-penetration rows: d phi / dt = A v.
    for (int i = 2; i < 4; ++i) {
      const double dphi =
          (evaluateAt(rover, t, q + eps * v, v).terms.phi[i] - evaluateAt(rover, t, q - eps * v, v).terms.phi[i]) /
          (2 * eps);
      EXPECT_NEAR(dphi, A.row(i).dot(v), 1e-7);
      EXPECT_NEAR(e.terms.phi[i], support::wheelCentre(p, q, i - 2).y() - r, 1e-12);
    }
    // Drive row: A v + b = 0 means phi_1' + alpha phi_2' = -(1 + alpha) v(t) / r.
    EXPECT_NEAR(e.terms.b[4], (1.0 + alpha) * law.value(t) / r, 1e-12);
  }
}

TEST(PlanarRover, SoilForcesAreTheVirtualWorkOfTheWheelReactions) {
  // Eq. (3.36): the generalized soil forces are J_C^T (F_u, F_v) + J_omega^T T_r,
  // with J_C the Jacobian of the wheel centre (from the geometry) and
  // J_omega = d(psi + phi_i)/dq'.
  const terra::Soil soil = terra::loadSoil(ROVER_SOURCE_DIR "/data/soils/table3_1.toml");
  std::mt19937 gen(19);
  for (int trial = 0; trial < 20; ++trial) {
    PlanarRoverParameters p = randomRover(gen);
    p.wheels_per_axle = trial % 2 + 1;
    PlanarRover free(p), rover(p, {}, SoilContact{soil, {}});
    Eigen::VectorXd q = randomVector(gen, 0.1), v = randomVector(gen, 1.0);
    q[2] = support::uniform(gen, -0.02, 0.02);
    q[1] = 0.0;
    // Both wheels in the soil: the higher one sinks by 5 % of the radius.
    const double top = std::max(support::wheelCentre(p, q, 0).y(), support::wheelCentre(p, q, 1).y());
    q[1] = 0.95 * p.wheel_radius - top;
    v[0] = support::uniform(gen, 0.2, 1.0);
    const Evaluated e0 = evaluateAt(free, 0.0, q, v);
    const Evaluated e1 = evaluateAt(rover, 0.0, q, v);
    const Eigen::VectorXd f_soil = e1.f - e0.f;
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(5);
    const double eps = 1e-6;
    for (int i = 0; i < 2; ++i) {
      const AxleReading& rd = rover.reading(*e1.data, i);
      ASSERT_GT(rd.state.z, 0.0);
      EXPECT_NEAR(rd.tangential, p.wheels_per_axle * (rd.forces.traction - rd.forces.resistance), 1e-9);
      for (int k = 0; k < 5; ++k) {
        const Eigen::VectorXd dq = eps * Eigen::VectorXd::Unit(5, k);
        const Eigen::Vector2d Jk = (support::wheelCentre(p, q + dq, i) - support::wheelCentre(p, q - dq, i)) / (2 * eps);
        expected[k] += Jk.x() * rd.tangential + Jk.y() * rd.normal;
      }
      expected[2] += rd.torque;
      expected[3 + i] += rd.torque;
    }
    EXPECT_LT((f_soil - expected).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + expected.cwiseAbs().maxCoeff()));
  }
}

TEST(PlanarRover, EnergyOfTheFreeRoverIsConservedByTheTrapezoidalRule) {
  // No soil, no specifications: a rigid 5-DoF system in gravity. Energy is
  // conserved; the trapezoidal rule keeps it to O(h^2), forward Euler does not.
  std::mt19937 gen(23);
  const PlanarRoverParameters p = randomRover(gen);
  auto drift = [&](mbd::Integrator kind) {
    PlanarRover rover(p);
    mbd::FormulationOptions fo;
    fo.kind = mbd::Formulation::Unconstrained;
    mbd::IntegratorOptions io;
    io.kind = kind;
    io.step = 1e-3;
    mbd::Simulator sim(rover, fo, io);
    mbd::State s;
    s.q = Eigen::VectorXd::Zero(5);
    s.v = Eigen::VectorXd(5);
    s.v << 0.5, 2.0, 1.5, -3.0, 4.0;
    sim.initialize(s);
    auto energy = [&](const mbd::State& x) {
      mbd::Terms T;
      T.resize(rover.layout());
      rover.evaluate(x.t, x.q, x.v, mbd::eval::kMass, T, sim.data());
      return 0.5 * mbd::quadraticM(rover.layout(), T, x.v) + rover.potentialEnergy(x.t, x.q, sim.data());
    };
    const double E0 = energy(s);
    double worst = 0.0;
    sim.advance(s, 2.0, [&](const mbd::State& x) { worst = std::max(worst, std::abs(energy(x) - E0)); });
    return worst / std::abs(E0);
  };
  const double trapezoidal = drift(mbd::Integrator::Trapezoidal);
  const double euler = drift(mbd::Integrator::ForwardEuler);
  EXPECT_LT(trapezoidal, 1e-5);
  EXPECT_LT(trapezoidal, 0.01 * euler);
}

TEST(PlanarRover, HelpersMoveTheCentreOfMassAndComposeThePayload) {
  PlanarRoverParameters p;
  p.name = "t";
  p.body_mass = 10;
  p.body_inertia = 1;
  p.wheel_mass = 1;
  p.wheel_inertia = 0.01;
  p.wheel_radius = 0.1;
  p.wheel_width = 0.1;
  p.b1 = 0.3;
  p.b2 = 0.5;
  p.h = 0.1;
  const PlanarRoverParameters o = withCentreOfMassOffset(p, 0.05);
  EXPECT_DOUBLE_EQ(o.wheelbase(), p.wheelbase());
  EXPECT_DOUBLE_EQ(o.centreOfMassOffset(), 0.05);
  // A 5 kg payload 0.6 m ahead and 0.3 m above G: the combined G moves by a third.
  const PlanarRoverParameters w = withPayload(p, {5.0, 0.6, 0.3, 0.2});
  EXPECT_DOUBLE_EQ(w.body_mass, 15.0);
  EXPECT_NEAR(w.b1, 0.3 - 0.2, 1e-15);
  EXPECT_NEAR(w.b2, 0.5 + 0.2, 1e-15);
  EXPECT_NEAR(w.h, 0.1 + 0.1, 1e-15);
  // Parallel axes: 1 + 10 (0.2^2 + 0.1^2) + 0.2 + 5 (0.4^2 + 0.2^2).
  EXPECT_NEAR(w.body_inertia, 1.0 + 10 * 0.05 + 0.2 + 5 * 0.2, 1e-12);
}

}  // namespace planar_rover_test
