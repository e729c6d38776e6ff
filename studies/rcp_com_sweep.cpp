// rcp_com_sweep: the centre-of-mass study of thesis Sections 3.4.3 and 3.5
// (Fig. 3.7, com_sweep) generalized to the RCP (issue 16): the 22.5 kg
// movable mass element along the body (payload_x_m, L976, L1358), wheels at
// the description's 0.4 rad/s. Per position: the observative rigid-slope
// loads with equal friction coefficients (at slope 0 the statically
// determinate loads), the quasi-static steady state, and at a few positions
// the dynamic run (RcpSweep.hpp). Choices: slope 10 deg, positions over the
// parameter's range (-0.525 m, the rear attachment, to 0.55 m, the front tip).
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter4/RcpSweep.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace rcp_com_sweep_study {
namespace {
const ch4::RcpSweepSpec kSpec{"payload_x_m",
                              "Movable mass position x [m]",
                              {-0.525, -0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.55},
                              10.0,
                              {"bogie_torque_Nm=0"},
                              false,
                              -0.525, 0.55};

struct RcpComSweep : study::Study {
  study::StudyInfo info() const override {
    return {"rcp_com_sweep",
            "RCP centre of mass (movable mass position): observative, quasi-static and dynamic loads, slip, NFD "
            "and energy, with their trend agreement",
            "Sections 3.4.3, 3.5 (Fig. 3.7) applied to the Chapter 4 RCP (Section 4.10)"};
  }
  void declare(study::Parameters& p) const override { ch4::declareRcpSweep(p, kSpec); }
  study::Plan plan(const study::Parameters& p) const override { return ch4::planRcpSweep(p, kSpec); }
  void report(study::Report& r) const override { ch4::reportRcpSweep(r, kSpec); }
};
}  // namespace

ROVER_STUDY(RcpComSweep);

}  // namespace rcp_com_sweep_study
