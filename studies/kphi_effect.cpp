// kphi_effect: Table 4.8 and Fig. 4.35 (Section 4.10.1, L1336-L1345). The
// RCP climbs three slopes at constant wheel rate, each on its own soil: soil A
// of Table 4.1 with k_phi = 2000 / 1410 / 820 kN/m^(n+2) (n = 1: kN/m^3, i.e.
// 2e6 / 1.41e6 / 8.2e5 N/m^3 in data/soils/table4_8_slope{1,2,3}.toml) on
// slopes of 10.0 / 9.3 / 8.7 deg, carrying the 22.5 kg movable element (caption
// L1352); the slip it needs vs the NFD during the climb. The thesis (L1345):
// below 100 N NFD the slip stays near 40 % on all three; on slope 3 it rises
// to 90 % for NFD > 100 N, on slope 2 for NFD > 225 N; on slope 1 it never
// exceeds 60 %: the lower k_phi, the more the climb depends on the load
// distribution.
//
// Where the thesis is silent (documented in --list-params and the README):
// how the NFD was varied (THESIS_CH4 3.11: "presumably by payload position");
// here as in Fig. 4.11 (nfd_slope_slip): the element at `payload_x` along the
// longitudinal axis between the rear and front attachments of L1057, and
// the side-bogie torque of Section 4.7 (`bogie_torques`, 0-60 N m: with the
// element alone the calibrated RCP's NFD stays above ~145 N, and the thesis's
// curves start near 0; the thesis names only the payload). Wheel rate 0.4 rad/s (the Chapter 4 slope runs, L976, L1218). NFD
// = 1/(p-1) sample std of the steady-state mean normal forces (A1); slip = the
// steady-state rover slip (A15). Each point is one dynamic run (`model =
// dynamic`, the reference: the thesis simulated) and, beside it, the
// quasi-static steady state (qs_* columns); `model = quasi_static` makes the
// quasi-static model the primary one (the fast main-job variant).
//
// thesis_comparison.csv (from the primary model, named in every note): the
// NFD where our slope-3 and slope-2 curves first reach `high_slip` (90 %,
// linear interpolation between the points around the crossing; a climb that
// slid back counts as 100 %) beside 100 N and 225 N; slope 1's largest slip
// beside 60 %; the mean slip of the climbs below 100 N NFD beside 40 %; trend
// rows: slope 1 stays under 60 %, slip rises with the NFD on slope 3, and the
// slip's sensitivity to the NFD (least-squares slope of slip vs NFD) grows as
// k_phi falls (slope 3 > slope 2 > slope 1). Curves, thresholds and trends use
// the steady climbs only; failed climbs (slid back, tipped, no steady state)
// are counted in the notes and plotted at slip 1.
#include <algorithm>
#include <cmath>
#include <map>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/RankCorrelation.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/ClimbCurves.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;
namespace desc = rover::description;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace kphi_effect_study {
namespace {

struct KphiEffect : study::Study {
  study::StudyInfo info() const override {
    return {"kphi_effect", "slip vs NFD of the RCP on the three Table 4.8 slopes (k_phi 2000/1410/820 kN/m^3)",
            "Table 4.8, Fig. 4.35"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addTexts("soils", {"table4_8_slope1", "table4_8_slope2", "table4_8_slope3"}, "-",
               "soil of each slope (Table 4.8: soil A with k_phi 2000, 1410, 820 kN/m^(n+2), L1336-L1343)");
    p.addNumbers("slope_angles", {10.0, 9.3, 8.7}, "deg", "angle of each slope, same order as soils (Table 4.8)")
        .atLeast(0)
        .atMost(45);
    p.addNumber("payload_mass", 22.5, "kg", "movable mass element (caption L1352)").atLeast(0).atMost(45);
    ch4::declareClimbCurveParameters(p, "the thesis names only the payload for Fig. 4.35; with the element alone "
                                        "the calibrated RCP's NFD stays above ~145 N");
    p.addNumber("high_slip", 0.9, "-", "slip level of the thresholds (L1345: 'rising up to 90 %')").above(0).below(1);
    p.addNumber("slope1_limit", 0.6, "-", "slope 1's bound (L1345: 'did not exceed 60 %')").above(0).below(1);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    plan.inputs = {rover_file};
    const desc::RoverDescription d = desc::applyDesignParameters(
        desc::readRoverDescription(rover_file),
        {{"wheel_omega_rad_s", p.number("omega")}, {"payload_mass_kg", p.number("payload_mass")}});
    const auto& soils = p.texts("soils");
    const auto& angles = p.numbers("slope_angles");
    if (soils.size() != angles.size())
      throw InputError("parameters 'soils' and 'slope_angles': " + std::to_string(soils.size()) + " soils but " +
                       std::to_string(angles.size()) + " angles (one angle per slope)");
    std::map<std::string, terra::Soil> soil_of;
    std::vector<std::vector<opt::Value>> slopes;
    for (std::size_t k = 0; k < soils.size(); ++k) {
      const auto f = study::dataFile("soils", soils[k], ".toml");
      plan.inputs.push_back(f);
      soil_of[soils[k]] = ch4::loadRoverSoil(f, d);
    }
    const ch4::ClimbCurveSettings settings = ch4::climbCurveSettings(p);
    for (std::size_t k = 0; k < soils.size(); ++k)
      slopes.push_back({static_cast<double>(k + 1), soils[k], angles[k], ch4::climbModelName(settings.model)});
    plan.sweep = opt::Sweep::product(
        opt::Sweep::list({"slope", "soil", "slope_deg", "model"}, slopes),
        opt::Sweep::grid({opt::numbers("bogie_torque_Nm", p.numbers("bogie_torques")),
                          opt::numbers("payload_x_m", p.numbers("payload_x"))}));
    plan.outputs = ch4::climbOutputColumns();
    plan.outputs.push_back("k_phi_kN");
    plan.evaluate = [d, soil_of, settings](const opt::Point& x) -> opt::Outputs {
      const desc::RoverDescription dx = desc::applyDesignParameters(
          d, {{"payload_x_m", x.number("payload_x_m")}, {"bogie_torque_Nm", x.number("bogie_torque_Nm")}});
      const terra::Soil& soil = soil_of.at(x.text("soil"));
      opt::Outputs out = ch4::climbOutputs(dx, soil, x.number("slope_deg"), settings);
      out.emplace_back("k_phi_kN", terra::kPhiToThesisUnits(soil.k_phi));
      return out;
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::size_t st = t.column("status"), sl = t.column("slope"), ac = t.column("slope_deg"),
                      kc = t.column("k_phi_kN");
    const std::string model = r.params().text("model");
    struct Curve : ch4::ClimbCurve {
      double angle = NAN, kphi = NAN;
    };
    std::map<int, Curve> curves;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[st] != "ok") continue;
      Curve& c = curves[static_cast<int>(t.numberOrNaN(row, sl))];
      c.angle = t.numberOrNaN(row, ac);
      c.kphi = t.numberOrNaN(row, kc);
      c.add(t, row);
    }
    std::vector<PlotSeries> series;
    for (auto& [k, c] : curves)
      c.appendSeries(series, "slope " + std::to_string(k) + " (k_phi " + formatNumber(c.kphi) + " kN/m^3, " +
                                 formatNumber(c.angle) + " deg)",
                     model);
    r.plot("slip_vs_nfd", {"RCP on the Table 4.8 slopes, " + formatNumber(r.params().number("payload_mass")) +
                               " kg payload (Fig. 4.35)",
                           "NFD [N]", "Slip [-] (failed climbs at 1)", series, "top left",
                           {"set yrange [0:1.6]"}});

    const double level = r.params().number("high_slip"), bound1 = r.params().number("slope1_limit");
    const std::string from = "ours: " + model + " model";
    auto crossingRow = [&](int k, double thesis, const std::string& line) -> study::ThesisComparisonRow {
      const Curve& c = curves[k];
      const double x = ch4::firstCrossing(c.nfd, c.slip, level);
      std::string note = "thesis " + line + "; " + from + ", NFD where the slope-" + std::to_string(k) +
                         " curve first reaches " + formatNumber(100 * level) + " % slip (interpolated)";
      if (c.failed > 0)
        note += "; " + std::to_string(c.failed) + " failed climbs left out" +
                (c.fail_nfd.empty() ? std::string()
                                    : " (NFD " + formatNumber(*std::min_element(c.fail_nfd.begin(), c.fail_nfd.end())) +
                                          "-" + formatNumber(*std::max_element(c.fail_nfd.begin(), c.fail_nfd.end())) +
                                          " N)");
      if (!std::isfinite(x) && !c.nfd.empty()) {
        const auto [lo, hi] = std::minmax_element(c.nfd.begin(), c.nfd.end());
        note += "; not reached in our NFD range " + formatNumber(*lo) + "-" + formatNumber(*hi) + " N (largest slip " +
                formatNumber(*std::max_element(c.slip.begin(), c.slip.end())) + ")";
      }
      return {"slope " + std::to_string(k) + " (k_phi " + formatNumber(c.kphi) + " kN/m^3): NFD above which the slip reaches " +
                  formatNumber(100 * level) + " %",
              thesis, x, "N", note};
    };
    std::vector<study::ThesisComparisonRow> rows;
    rows.push_back(crossingRow(3, 100.0, "L1345 (slope 3, eta > 100 N)"));
    rows.push_back(crossingRow(2, 225.0, "L1345 (slope 2, eta > 225 N)"));
    const Curve& c1 = curves[1];
    const double max1 = c1.slip.empty() ? NAN : *std::max_element(c1.slip.begin(), c1.slip.end());
    rows.push_back({"slope 1 (k_phi 2000 kN/m^3): largest slip over the NFD range", bound1, max1, "1",
                    "thesis L1345: 'did not exceed 60 %' (an upper bound); " + from + ", over " +
                        std::to_string(c1.slip.size()) + " steady climbs (" + std::to_string(c1.failed) +
                        " failed climbs left out)"});
    rows.push_back(study::trendRow("slope 1 (highest k_phi): the slip stays under 60 %", max1 < bound1 && c1.failed == 0,
                                   "largest slip on slope 1 = " + formatNumber(max1) + " over the steady climbs, " +
                                       std::to_string(c1.failed) + " failed climbs (a failure counts as exceeding) (" +
                                       from + "); L1345"));
    const Curve& c3 = curves[3];
    const double rho3 = c3.nfd.size() >= 2 ? opt::spearman(c3.nfd, c3.slip) : NAN;
    rows.push_back(study::trendRow("slope 3 (lowest k_phi): higher NFD, higher slip", rho3 > 0.0,
                                   "Spearman rank correlation of (NFD, slip) over " + std::to_string(c3.nfd.size()) +
                                       " points = " + formatNumber(rho3) + " (" + from + "); L1345"));
    const double b1 = ch4::leastSquaresSlope(curves[1].nfd, curves[1].slip),
                 b2 = ch4::leastSquaresSlope(curves[2].nfd, curves[2].slip), b3 = ch4::leastSquaresSlope(c3.nfd, c3.slip);
    rows.push_back(study::trendRow(
        "the lower k_phi, the more the slip depends on the NFD (Fig. 4.35)", b3 > b2 && b2 > b1,
        "least-squares slope of slip vs NFD [1/N]: slope 1 " + formatNumber(b1) + ", slope 2 " + formatNumber(b2) +
            ", slope 3 " + formatNumber(b3) + " (" + from + "); L1345"));
    // Below 100 N the thesis has ~40 % on all three: only where our curves reach that low.
    std::vector<double> low;
    for (auto& [k, c] : curves)
      for (std::size_t j = 0; j < c.nfd.size(); ++j)
        if (c.nfd[j] < 100.0) low.push_back(c.slip[j]);
    if (!low.empty()) {
      const auto [lo, hi] = std::minmax_element(low.begin(), low.end());
      double mean = 0.0;
      for (double v : low) mean += v / static_cast<double>(low.size());
      rows.push_back({"slip of the steady climbs below 100 N NFD, all three slopes (mean)", 0.4, mean, "1",
                      "thesis L1345: 'the slip remained near 40 % in the three cases'; " + from + ", " +
                          std::to_string(low.size()) + " climbs, slip " + formatNumber(*lo) + "-" + formatNumber(*hi)});
    }
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
  }
};

}  // namespace

ROVER_STUDY(KphiEffect);

}  // namespace kphi_effect_study
