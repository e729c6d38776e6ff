// rcp_alpha_sweep: the torque-ratio study of thesis Section 3.4.3 (Figs. 3.3,
// 3.4, alpha_sweep) generalized to the RCP (issue 16): the six wheels under
// constant torques split front -> middle -> rear as alpha^axle (the variable
// torque_ratio, RcpModels.hpp; alpha = T_{a+1}/T_a, Eq. 3.43 for two axles),
// the total the torque that climbs the slope steadily at 0.05 m/s. Per alpha:
// the observative rigid-slope loads with the torque shares (the Eq. 3.14
// view) and each wheel's friction demand, the quasi-static steady state
// (solveTorqueSplit), and at a few alphas the dynamic run with those torques
// (RcpSweep.hpp). Choices where the thesis is silent: the bogie torque of the
// thesis's slope design, 60 N m (L1070): at the passive calibrated RCP the
// light front and rear wheels spin out under any split on 5 deg; slope 5 deg;
// alpha 0.79-3 (below 1 no split climbs: the front wheels spin out, which the first value shows).
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter4/RcpSweep.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace rcp_alpha_sweep_study {
namespace {
const ch4::RcpSweepSpec kSpec{"torque_ratio",
                              "Torque ratio alpha = T_(a+1)/T_a, front to rear [-]",
                              {0.794, 1.0, 1.12, 1.26, 1.41, 1.587, 1.78, 2.0, 2.52, 3.0},
                              5.0,
                              {"bogie_torque_Nm=60"},
                              true,
                              0.05, 20.0};

struct RcpAlphaSweep : study::Study {
  study::StudyInfo info() const override {
    return {"rcp_alpha_sweep",
            "RCP torque split front/middle/rear: observative, quasi-static and dynamic loads, slip and energy, with "
            "their trend agreement",
            "Section 3.4.3 (Figs. 3.3-3.4) applied to the Chapter 4 RCP"};
  }
  void declare(study::Parameters& p) const override { ch4::declareRcpSweep(p, kSpec); }
  study::Plan plan(const study::Parameters& p) const override { return ch4::planRcpSweep(p, kSpec); }
  void report(study::Report& r) const override { ch4::reportRcpSweep(r, kSpec); }
};
}  // namespace

ROVER_STUDY(RcpAlphaSweep);

}  // namespace rcp_alpha_sweep_study
