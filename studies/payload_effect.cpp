// payload_effect: Fig. 4.36 (Section 4.10.2, L1354-L1360). The RCP climbs a
// 7.5 deg slope of soil B at constant wheel rate carrying a 22.5 kg or a 45 kg
// movable element; the slip vs the NFD during the climb for both. The thesis
// (L1360): "similar behaviour in the two cases for eta < 115 N. When the NFD
// exceeds 115 N, the rover with a 45-kg payload developed a slip close to
// 90 %, while with the lighter payload of 22.5 kg it was able to climb the
// slope keeping the slip under 40 % until the NFD reached 150 N"; hence
// "reducing the NFD has a more significant impact on the performance of
// heavier rovers" (L1354).
//
// Where the thesis is silent (--list-params, README): how the NFD was varied
// (as Fig. 4.11, nfd_slope_slip: the element moved along x, `payload_x`,
// between the rear and front attachments of L1057, and the side-bogie torque,
// `bogie_torques`, 0-60 N m: with the element alone the NFD stays above
// ~150 N); the wheel rate (0.4 rad/s, the
// Chapter 4 slope runs, L976); where the heavier element sits (the same
// element with twice the mass, at the same positions). NFD, slip, models and
// failed climbs as in kphi_effect (ClimbCurves.hpp): one dynamic run per point
// (`model = dynamic`, the reference) and the quasi-static steady state beside
// it (qs_* columns).
//
// thesis_comparison.csv (primary model, named in the notes): the NFD where the
// 45 kg curve first reaches `high_slip` (90 %: "close to 90 %") beside 115 N;
// the NFD where the 22.5 kg curve first reaches `low_slip` (40 %) beside
// 150 N; trend rows: at every payload position the heavier payload needs at
// least as much slip; the slip's sensitivity to the NFD (least-squares slope)
// is larger with 45 kg; and, where both curves have points below 115 N, their
// slips there differ by less than 0.1 ("similar behaviour").
#include <algorithm>
#include <cmath>
#include <map>

#include "rover/core/Error.hpp"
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
namespace payload_effect_study {
namespace {

// Slip of a curve at NFD x by linear interpolation in NFD order (NaN outside).
double slipAt(std::vector<double> nfd, std::vector<double> slip, double x) {
  std::vector<std::size_t> idx(nfd.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return nfd[a] < nfd[b]; });
  for (std::size_t j = 1; j < idx.size(); ++j) {
    const double a = nfd[idx[j - 1]], b = nfd[idx[j]];
    if (x >= a && x <= b && b > a) return slip[idx[j - 1]] + (x - a) / (b - a) * (slip[idx[j]] - slip[idx[j - 1]]);
  }
  return std::nan("");
}

struct PayloadEffect : study::Study {
  study::StudyInfo info() const override {
    return {"payload_effect", "slip vs NFD of the RCP climbing 7.5 deg of soil B with a 22.5 kg and a 45 kg payload",
            "Fig. 4.36"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover description: a name in data/rovers/ or a path");
    p.addText("soil", "B", "-", "soil (L1358: soil B of Table 4.1)");
    p.addNumber("slope_deg", 7.5, "deg", "slope angle (L1358)").atLeast(0).atMost(45);
    p.addNumbers("payload_masses", {22.5, 45.0}, "kg",
                 "masses of the movable element (L1358), both at the same positions")
        .atLeast(0)
        .atMost(45);
    ch4::declareClimbCurveParameters(p, "the thesis names only the payload; with the element alone the calibrated "
                                        "RCP's NFD stays above ~150 N");
    p.addNumber("high_slip", 0.9, "-", "the 45 kg threshold's slip level (L1360: 'a slip close to 90 %')")
        .above(0)
        .below(1);
    p.addNumber("low_slip", 0.4, "-", "the 22.5 kg threshold's slip level (L1360: 'under 40 % until 150 N')")
        .above(0)
        .below(1);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const auto rover_file = study::dataFile("rovers", p.text("rover"), ".toml");
    const auto soil_file = study::dataFile("soils", p.text("soil"), ".toml");
    plan.inputs = {rover_file, soil_file};
    const desc::RoverDescription d = desc::applyDesignParameters(desc::readRoverDescription(rover_file),
                                                                 {{"wheel_omega_rad_s", p.number("omega")}});
    const terra::Soil soil = ch4::loadRoverSoil(soil_file, d);
    const ch4::ClimbCurveSettings settings = ch4::climbCurveSettings(p);
    const double slope = p.number("slope_deg");
    plan.sweep = opt::Sweep::grid({opt::texts("model", {ch4::climbModelName(settings.model)}),
                                   opt::numbers("payload_mass_kg", p.numbers("payload_masses")),
                                   opt::numbers("bogie_torque_Nm", p.numbers("bogie_torques")),
                                   opt::numbers("payload_x_m", p.numbers("payload_x"))});
    plan.outputs = ch4::climbOutputColumns();
    plan.evaluate = [d, soil, settings, slope](const opt::Point& x) -> opt::Outputs {
      const desc::RoverDescription dx =
          desc::applyDesignParameters(d, {{"payload_mass_kg", x.number("payload_mass_kg")},
                                          {"payload_x_m", x.number("payload_x_m")},
                                          {"bogie_torque_Nm", x.number("bogie_torque_Nm")}});
      return ch4::climbOutputs(dx, soil, slope, settings);
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const CsvTable& t = r.results();
    const std::size_t st = t.column("status"), mc = t.column("payload_mass_kg"), xc = t.column("payload_x_m"),
                      tc = t.column("bogie_torque_Nm");
    const std::string model = r.params().text("model");
    // In the same-position comparison a failed climb counts as 100 % slip.
    struct Curve : ch4::ClimbCurve {
      std::map<std::pair<double, double>, double> at;  // (x, torque) -> slip, 1 for a failed climb
    };
    std::map<double, Curve> curves;
    for (const CsvRow& row : t.rows()) {
      if (row.fields[st] != "ok") continue;
      Curve& c = curves[t.numberOrNaN(row, mc)];
      const bool steady = c.add(t, row);
      c.at[{t.numberOrNaN(row, xc), t.numberOrNaN(row, tc)}] = steady ? c.slip.back() : 1.0;
    }
    std::vector<PlotSeries> series;
    for (auto& [m, c] : curves) c.appendSeries(series, formatNumber(m) + " kg payload", model);
    r.plot("slip_vs_nfd", {"RCP climbing " + formatNumber(r.params().number("slope_deg")) + " deg of soil " +
                               r.params().text("soil") + ", two payloads (Fig. 4.36)",
                           "NFD [N]", "Slip [-] (failed climbs at 1)", series, "top left",
                           {"set yrange [0:1.6]"}});

    const auto& masses = r.params().numbers("payload_masses");
    const double light = *std::min_element(masses.begin(), masses.end()),
                 heavy = *std::max_element(masses.begin(), masses.end());
    const Curve& L = curves[light];
    const Curve& H = curves[heavy];
    const double high = r.params().number("high_slip"), low = r.params().number("low_slip");
    const std::string from = "ours: " + model + " model";
    auto rangeNote = [](const Curve& c) {
      std::string note = "; " + std::to_string(c.failed) + " failed climbs left out";
      if (c.nfd.empty()) return note + ", no steady climb";
      const auto [lo, hi] = std::minmax_element(c.nfd.begin(), c.nfd.end());
      return note + "; steady climbs: NFD " + formatNumber(*lo) + "-" + formatNumber(*hi) + " N, slip " +
             formatNumber(*std::min_element(c.slip.begin(), c.slip.end())) + "-" +
             formatNumber(*std::max_element(c.slip.begin(), c.slip.end()));
    };
    std::vector<study::ThesisComparisonRow> rows;
    rows.push_back({formatNumber(heavy) + " kg payload: NFD above which the slip reaches " + formatNumber(100 * high) +
                        " %",
                    115.0, ch4::firstCrossing(H.nfd, H.slip, high), "N",
                    "thesis L1360 ('when the NFD exceeds 115 N ... a slip close to 90 %'); " + from +
                        ", first crossing of the curve, interpolated" + rangeNote(H)});
    rows.push_back({formatNumber(light) + " kg payload: NFD up to which the slip stays under " +
                        formatNumber(100 * low) + " %",
                    150.0, ch4::firstCrossing(L.nfd, L.slip, low), "N",
                    "thesis L1360 ('keeping the slip under 40 % until the NFD reached 150 N'); " + from +
                        ", first crossing of the curve, interpolated" + rangeNote(L)});
    // Same position, same torque: the heavier payload needs at least as much slip.
    int pairs = 0, holds = 0;
    for (const auto& [key, s] : L.at)
      if (H.at.count(key) && !(s == 1.0 && H.at.at(key) == 1.0)) {  // both failed: nothing to compare
        ++pairs;
        holds += H.at.at(key) >= s - 1e-3;
      }
    rows.push_back(study::trendRow("heavier payload, higher slip at the same payload position", pairs > 0 && holds == pairs,
                                   std::to_string(holds) + " of " + std::to_string(pairs) + " positions where at least one climbs: slip(" +
                                       formatNumber(heavy) + " kg) >= slip(" + formatNumber(light) + " kg), a failed climb counting as 1 (" + from + "); L1354, L1360"));
    const double bl = ch4::leastSquaresSlope(L.nfd, L.slip), bh = ch4::leastSquaresSlope(H.nfd, H.slip);
    rows.push_back(study::trendRow("reducing the NFD matters more for the heavier rover", bh > bl,
                                   "least-squares slope of slip vs NFD [1/N]: " + formatNumber(light) + " kg " +
                                       formatNumber(bl) + ", " + formatNumber(heavy) + " kg " + formatNumber(bh) + " (" +
                                       from + "); L1354"));
    // Below 115 N: compare where both curves have points.
    double worst = 0.0;
    int compared = 0;
    for (std::size_t j = 0; j < H.nfd.size(); ++j)
      if (H.nfd[j] < 115.0) {
        const double s = slipAt(L.nfd, L.slip, H.nfd[j]);
        if (std::isfinite(s)) worst = std::max(worst, std::abs(s - H.slip[j])), ++compared;
      }
    if (compared > 0)
      rows.push_back(study::trendRow("similar slip for both payloads below 115 N NFD", worst < 0.1,
                                     "largest slip difference at equal NFD below 115 N = " + formatNumber(worst) +
                                         " over " + std::to_string(compared) + " points (similar = below 0.1; " +
                                         from + "); L1360"));
    study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
  }
};

}  // namespace

ROVER_STUDY(PayloadEffect);

}  // namespace payload_effect_study
