// Diagnostic for docs/dig_in.md (not part of the build; scripts/dig_in.sh
// compiles it against build/release): the RCP's dynamic run started from a
// quasi-static steady state instead of from rest. The quasi-static solution
// (solveQuasiStatic: the rover translating rigidly at V, wheels at their motor
// rate) gives every body's pose; every body gets the rigid translation V d on
// top of its design-pose twist (the wheel spins), as RoverSimulation.cpp's
// quasi-static start does with V = 0; the simulator's initial projection makes
// the state consistent. Then the run is free (no prescribed velocity).
//
// usage: dig_in_from_qs ROVER SOIL SLOPE_DEG V_POSE DURATION [payload_x_m]
//        dig_in_from_qs --wheel SOIL Z   (one RCP wheel, omega 0.4 rad/s, at
//        sinkage Z [m]: WongReeceWheel::evaluate across the low-speed band and
//        evaluateAtSlip, the classical model)
//   V_POSE = 0: the free quasi-static steady state (V an unknown, from its
//   start at 20 % slip: the climbing root); V_POSE > 0: the quasi-static
//   pose with the body speed prescribed at V_POSE (any point of the
//   net-force-vs-speed curve, e.g. either side of the unstable root).
// Settings as rover_sim / RoverRuns.cpp: c_z 600 N s/m when the soil file
// gives none, v_eps 1 mm/s, 1 ms steps, absolute corrector tolerance 1e-12.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "rover/multibody/Simulator.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/RoverModel.hpp"
#include "rover/rovers/quasistatic/QuasiStaticRover.hpp"
#include "rover/terramechanics/SoilFile.hpp"
#include "rover/wheelsoil/WheelSoilForce.hpp"

using namespace rover;
using namespace rover::description;

namespace {
int wheelTable(const char* soil_file, double z) {
  const terra::Soil soil = terra::loadSoil(soil_file);
  terra::WheelModelOptions o;
  o.speed_regularization = 1e-3;
  const terra::WongReeceWheel m(terra::Wheel{}, soil, o);
  std::printf("sinkage %.4f m, omega 0.4 rad/s (r omega 0.07 m/s), v_eps 1 mm/s\n  v_t_mm_s   slip     F_t     R_c     F_n     F_D\n", z);
  for (double v : {0.047, 0.0206, 0.01, 0.002, 0.001, 0.0009, 0.0008, 0.0007, 0.0005, 0.0002, 0.0}) {
    terra::WheelState st;
    st.z = z;
    st.v_t = v;
    st.omega = 0.4;
    const terra::WheelForces f = m.evaluate(st);
    std::printf("%10.3f %7.4f %7.1f %7.1f %7.1f %7.1f\n", 1e3 * v, f.slip, f.traction, f.resistance, f.normal, f.drawbar_pull);
  }
  std::printf("classical (evaluateAtSlip): the forward patch at slip i; i = -1 is the mirrored (backward) patch at v_t -> 0-\n");
  for (double i : {0.3, 0.7, 0.9, 1.0, -1.0}) {
    const terra::WheelForces f = m.evaluateAtSlip(z, i);
    std::printf("  i %5.2f: F_t %7.1f R_c %7.1f F_n %7.1f F_D %7.1f\n", i, f.traction, f.resistance, f.normal, f.drawbar_pull);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--wheel") return wheelTable(argv[2], std::atof(argv[3]));
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s ROVER SOIL SLOPE_DEG V_POSE DURATION [payload_x_m]\n", argv[0]);
    return 2;
  }
  RoverDescription d = readRoverDescription(argv[1]);
  if (argc > 6) d = applyDesignParameters(d, {{"payload_x_m", std::atof(argv[6])}});
  terra::Soil soil = terra::loadSoil(argv[2]);
  if (soil.c_z == 0.0) soil.c_z = 600.0;
  const double slope = std::atof(argv[3]), v_pose = std::atof(argv[4]), duration = std::atof(argv[5]);
  BuildOptions bo;
  bo.gravity = d.scenario.gravity;
  bo.ground = ContactModel::Soil;
  bo.soil = soil;
  bo.terrain.kind = TerrainSpec::Kind::Slope;
  bo.terrain.slope_deg = slope;
  bo.wheel_options.speed_regularization = 1e-3;
  const RoverModel m = buildRoverModel(d, bo);

  quasistatic::QuasiStaticScenario q;
  q.slope_deg = slope;
  q.soil = soil;
  q.gravity = bo.gravity;
  q.wheel_options = bo.wheel_options;
  if (v_pose > 0.0) q.body_velocity = v_pose;
  const quasistatic::QuasiStaticResult r = quasistatic::solveQuasiStatic(d, q);
  const double V = v_pose > 0.0 ? v_pose : r.body_speed_m_s;
  std::printf("start: quasi-static state at V = %.6f m/s, rover slip %.4f (net force along d held by the prescribed speed: %.3f N)\n",
              V, r.rover_slip, v_pose > 0.0 ? r.drawbar_pull_N : 0.0);

  const mbd::MultibodySystem& sys = *m.system;
  mbd::State s = sys.initialState();
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const int e = m.body[b].value();
    const mbd::Quat R0(s.q.segment<4>(7 * e + 3));
    s.q.segment<3>(7 * e) = r.body_com_W[b];
    s.q.segment<4>(7 * e + 3) = (r.body_rotation[b] * R0).normalized().coeffs();
    s.v.segment<3>(6 * e) = r.body_rotation[b] * mbd::Vec3(s.v.segment<3>(6 * e)) + V * m.travel_W;
    s.v.segment<3>(6 * e + 3) = r.body_rotation[b] * mbd::Vec3(s.v.segment<3>(6 * e + 3));
  }
  mbd::IntegratorOptions io;
  io.step = 1e-3;
  io.absolute_tolerance = 1e-12;
  io.auto_return_steps = 40;
  mbd::Simulator sim(sys, {}, io);
  const auto& data = sim.multibodyData();
  const auto& ws = data.forceData<wheelsoil::WheelSoilData>(*m.soil);
  const mbd::BodyIndex main = m.body[static_cast<std::size_t>(m.main_body)];
  // Starboard wheels in rcp.toml order: 0 front, 1 middle, 4 rear.
  const int front = 0, middle = 1, rear = 4;
  std::printf("  t_s  V_body_m_s | slip front middle rear | sinkage_mm front middle rear | F_n_N front middle rear\n");
  double next = 0.0;
  while (s.t < duration - 0.5 * io.step) {
    sim.step(s);
    if (s.t < next - 1e-9) continue;
    next += 0.25;
    const double vb = data.kinematics(main).v_WG.dot(m.travel_W);
    std::printf("%5.2f %10.5f | %6.4f %6.4f %6.4f | %5.1f %5.1f %5.1f | %5.0f %5.0f %5.0f\n", s.t, vb,
                ws.reading(front).forces.slip, ws.reading(middle).forces.slip, ws.reading(rear).forces.slip,
                1e3 * ws.reading(front).state.z, 1e3 * ws.reading(middle).state.z, 1e3 * ws.reading(rear).state.z,
                ws.reading(front).forces.normal, ws.reading(middle).forces.normal, ws.reading(rear).forces.normal);
  }
  return 0;
}
