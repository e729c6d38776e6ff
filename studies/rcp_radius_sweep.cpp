// rcp_radius_sweep: the wheel-radius study of thesis Section 3.4.3 (Fig. 3.5,
// radius_sweep) generalized to the RCP (issue 16): the description's
// wheel_radius_m (mass ~ r^2, the rover raised to stay on the ground:
// DesignParameters.hpp), the wheels at the description's motor rates
// (0.4 rad/s lock motors, so the rim speed grows with r). Per radius: the
// observative rigid-slope loads with equal friction coefficients (the
// torque they need, sum F_k r_k, grows with r), the quasi-static steady
// state, and at a few radii the dynamic run (RcpSweep.hpp). Choices: slope
// 10 deg (the Chapter 4 slope runs), r 0.12-0.30 m.
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter4/RcpSweep.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace rcp_radius_sweep_study {
namespace {
const ch4::RcpSweepSpec kSpec{"wheel_radius_m",
                              "Wheel radius r [m]",
                              {0.12, 0.14, 0.16, 0.175, 0.2, 0.225, 0.25, 0.275, 0.3},
                              10.0,
                              {"bogie_torque_Nm=0"},
                              false,
                              0.1, 0.3};

struct RcpRadiusSweep : study::Study {
  study::StudyInfo info() const override {
    return {"rcp_radius_sweep",
            "RCP wheel radius: observative, quasi-static and dynamic loads, slip, torque and energy, with their "
            "trend agreement",
            "Section 3.4.3 (Fig. 3.5) applied to the Chapter 4 RCP"};
  }
  void declare(study::Parameters& p) const override { ch4::declareRcpSweep(p, kSpec); }
  study::Plan plan(const study::Parameters& p) const override { return ch4::planRcpSweep(p, kSpec); }
  void report(study::Report& r) const override { ch4::reportRcpSweep(r, kSpec); }
};
}  // namespace

ROVER_STUDY(RcpRadiusSweep);

}  // namespace rcp_radius_sweep_study
