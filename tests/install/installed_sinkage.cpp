// installed_sinkage: a study built outside the tree against the installed
// package (tests/install). Steady sinkage of the RCP wheel vs load, with the
// normal force re-evaluated at the solved sinkage, so the test can check the
// equilibrium F_n(z) = W (Eq. 3.9 balanced against the load) and that the
// sinkage grows with the load.
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/QuasiStaticWheel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

struct InstalledSinkage : study::Study {
  study::StudyInfo info() const override {
    return {"installed_sinkage", "Sinkage vs load, built against the installed roverkit", "-"};
  }
  void declare(study::Parameters& p) const override {
    p.addText("soil", "A", "-", "soil name in the data directory (ROVER_DATA_DIR) or a path");
    p.addNumbers("loads", {50, 100, 200}, "N", "vertical loads W").atLeast(0.1).atMost(1e5);
    p.addNumber("slip", 0.2, "-", "slip ratio i").atLeast(-1).atMost(1);
  }
  study::Plan plan(const study::Parameters& p) const override {
    const terra::WongReeceWheel wheel({0.175, 0.15}, terra::loadSoil(study::dataFile("soils", p.text("soil"), ".toml")));
    const double slip = p.number("slip");
    return {opt::Sweep::grid({opt::numbers("load_N", p.numbers("loads"))}),
            {"sinkage_m", "normal_force_N"},
            [wheel, slip](const opt::Point& x) -> opt::Outputs {
              const auto r = terra::solveQuasiStatic(wheel, x.number("load_N"), slip);
              double Fn = 0.0, dFn_dz = 0.0;
              terra::normalForceAndDerivative(wheel, r.sinkage, slip, Fn, dFn_dz);
              return {{"sinkage_m", r.sinkage}, {"normal_force_N", Fn}};
            }};
  }
};
ROVER_STUDY(InstalledSinkage);
