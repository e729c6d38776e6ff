// Every predefined study (the executables `studies --names` lists) run end to
// end on a small grid, as a child process with one thread: it exits 0, writes
// results.csv with ok rows, a meta.json that names it and at least one plot
// script, and its small run shows one physical statement of the thesis
// section it reproduces. A study without a smoke case here fails
// EveryListedStudyHasASmokeCase, which asks for one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ChildProcess.hpp"
#include "rover/core/Csv.hpp"
#include "rover/rovers/ObservativeModel.hpp"
#include "rover/rovers/PlanarRoverFile.hpp"
#include "rover/rovers/description/DesignParameters.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/rovers/description/StaticWheelLoads.hpp"

using namespace rover;
using namespace rover::test;

namespace {

/// A study's results.csv with lookups by column name.
class Results {
 public:
  explicit Results(const fs::path& file) : t_(CsvTable::read(file)) {}
  const CsvTable& table() const { return t_; }
  double num(const CsvRow& r, const std::string& col) const { return t_.number(r, t_.column(col)); }
  const std::string& text(const CsvRow& r, const std::string& col) const { return r.fields[t_.column(col)]; }
  /// The rows with status ok.
  std::vector<const CsvRow*> ok() const {
    std::vector<const CsvRow*> out;
    for (const CsvRow& r : t_.rows())
      if (text(r, "status") == "ok") out.push_back(&r);
    return out;
  }
  /// The one ok row whose columns hold the given texts (numbers as the study
  /// prints them, e.g. "0.5").
  const CsvRow& row(std::initializer_list<std::pair<std::string, std::string>> where) const {
    const CsvRow* found = nullptr;
    for (const CsvRow* r : ok()) {
      bool match = true;
      for (const auto& [col, value] : where) match = match && text(*r, col) == value;
      if (match) {
        if (found) throw std::runtime_error("several rows match in " + t_.source());
        found = r;
      }
    }
    if (!found) throw std::runtime_error("no ok row matches in " + t_.source());
    return *found;
  }

 private:
  CsvTable t_;
};

rovers::RoverDescription roverFile(const std::string& name) {
  return rovers::loadRover(std::string(ROVER_SOURCE_DIR) + "/data/rovers/" + name + ".toml");
}

/// One study's smoke run: the --set values that make it small, and the
/// physical statement its results must show.
struct SmokeCase {
  std::vector<std::string> set;
  std::string statement;
  std::function<void(const Results&, const fs::path& dir)> check;
};

const std::map<std::string, SmokeCase>& smokeCases() {
  static const std::map<std::string, SmokeCase> cases = {
      {"actuator_design",
       {{"d_values=0.106,0.189", "angle_points=9", "climb_points=13"},
        "Section 4.6.5 (Figs. 4.22-4.26): the engine's loop closure gives the closed-form actuator length and "
        "transmission; a larger column offset d meets the singular configuration (dL/dtheta = 0) at a smaller "
        "rotation; the bogie torque is the actuator force times the transmission dL/dtheta (virtual work); "
        "whether 400 N keeps 60 N m over the climb (L1157) is a prediction, in thesis_comparison.csv",
        [](const Results& r, const fs::path& dir) {
          for (const CsvRow* x : r.ok()) {
            EXPECT_NEAR(r.num(*x, "actuator_length_m"), r.num(*x, "length_closed_form_m"), 1e-10);
            EXPECT_NEAR(r.num(*x, "transmission_m"), r.num(*x, "transmission_closed_form_m"), 1e-9);
            EXPECT_NEAR(r.num(*x, "bogie_torque_Nm"), 400.0 * r.num(*x, "transmission_m"), 1e-7);
          }
          // At -70 deg (shortening side, past both singular angles of ~-56 and ~-47 deg) the torque has
          // changed sign for both offsets; at -52.5 deg only for d = a = 0.189 m.
          EXPECT_LT(r.num(r.row({{"case", "mechanism"}, {"d_m", "0.106"}, {"bogie_angle_set_deg", "-70"}}),
                          "transmission_m"), 0.0);
          EXPECT_GT(r.num(r.row({{"case", "mechanism"}, {"d_m", "0.106"}, {"bogie_angle_set_deg", "-52.5"}}),
                          "transmission_m"), 0.0);
          EXPECT_LT(r.num(r.row({{"case", "mechanism"}, {"d_m", "0.189"}, {"bogie_angle_set_deg", "-52.5"}}),
                          "transmission_m"), 0.0);
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"fd_vs_fn",
       {{"soils=A", "slips=0.3", "loads=50,100,150"},
        "Section 4.3.1: at the first loads the drawbar pull grows with the load",
        [](const Results& r, const fs::path&) {
          const double f50 = r.num(r.row({{"load_N", "50"}}), "drawbar_pull_N");
          const double f100 = r.num(r.row({{"load_N", "100"}}), "drawbar_pull_N");
          const double f150 = r.num(r.row({{"load_N", "150"}}), "drawbar_pull_N");
          EXPECT_LT(f50, f100);
          EXPECT_LT(f100, f150);
        }}},
      {"multipass_optimum",
       {{"soils=B", "slips=0.5", "nfd_points=3", "envelope_samples=8"},
        "Section 4.12 (Table 4.12): the optimum loads the wheels in the rut more than the one ahead, carries "
        "w_t (Eq. 4.12) and beats the even distribution",
        [](const Results& r, const fs::path&) {
          const CsvRow& x = r.row({{"soil", "B"}});
          for (const std::string src : {"fit", "model"}) {
            const double n1 = r.num(x, src + "_Fn1_N"), n2 = r.num(x, src + "_Fn2_N"), n3 = r.num(x, src + "_Fn3_N");
            EXPECT_GT(n3, n2) << src;
            EXPECT_GT(n2, n1) << src;
            EXPECT_NEAR(2.0 * (n1 + n2 + n3), 1424.7, 1e-6 * 1424.7) << src;  // two wheels per axle
            EXPECT_GT(r.num(x, src + "_gain_N"), 0.0) << src;
          }
        }}},
      {"multipass_fig447",
       {{"slips=0.3"},
        "Fig. 4.47 b, d: on the rut a second pass sinks less and pulls more than the first pass, and more so "
        "after a 50 %-slip first pass than after a towed one",
        [](const Results& r, const fs::path&) {
          auto at = [&](const char* c, const char* col) { return r.num(r.row({{"case", c}}), col); };
          EXPECT_LT(at("second_after_towed", "sinkage_m"), at("first_pass", "sinkage_m"));
          EXPECT_LT(at("second_after_50pct", "sinkage_m"), at("second_after_towed", "sinkage_m"));
          EXPECT_GT(at("second_after_towed", "drawbar_pull_N"), at("first_pass", "drawbar_pull_N"));
          EXPECT_GT(at("second_after_50pct", "drawbar_pull_N"), at("second_after_towed", "drawbar_pull_N"));
        }}},
      {"alpha_sweep",
       {{"kc_factors=1", "kphi_factors=1", "alphas=0.5,2"},
        "Section 3.4.3, Eqs. (3.25)-(3.26): the observative normal reactions do not depend on alpha (only on the "
        "acceleration); more torque to the rear lowers the front slip and raises the rear slip",
        [](const Results& r, const fs::path&) {
          const rovers::PlanarRoverParameters rover = roverFile("small_rover").rover();
          for (const CsvRow* x : r.ok()) {
            // Eq. (3.19) at the row's acceleration but alpha = 1 gives the row's normal reactions.
            const rovers::ObservativeReactions o =
                rovers::observativeReactions(rover, 1.0, r.num(*x, "acceleration_m_s2"));
            EXPECT_NEAR(r.num(*x, "lambda_v1_N"), o.normal[0], 1e-9 * o.normal[0]);
            EXPECT_NEAR(r.num(*x, "lambda_v2_N"), o.normal[1], 1e-9 * o.normal[1]);
          }
          const CsvRow &lo = r.row({{"alpha", "0.5"}}), &hi = r.row({{"alpha", "2"}});
          EXPECT_GT(r.num(lo, "slip1"), r.num(hi, "slip1"));
          EXPECT_LT(r.num(lo, "slip2"), r.num(hi, "slip2"));
        }}},
      {"rcp_design_optimum",
       {{"objective=min_slip", "screen_points=6", "local_evals=15", "verify_duration=0"},
        "Issue 16 items 3-5: the local phase (BOBYQA, quasi-static RCP, soil A, 10 deg) ends at a design at "
        "least as good as every feasible screening design and as the default design, and best.json names it",
        [](const Results& r, const fs::path& dir) {
          const auto best = nlohmann::json::parse(readFile(dir / "best.json"));
          for (const char* k : {"objective", "slip", "design", "constraints", "default_slip", "screening", "local"})
            EXPECT_TRUE(best.contains(k)) << k;
          const double slip = best.at("slip").get<double>();
          EXPECT_GT(slip, 0.0);
          EXPECT_LE(slip, best.at("default_slip").get<double>());
          int feasible = 0;
          for (const CsvRow* x : r.ok())
            if (r.num(*x, "feasible") > 0.5) {
              ++feasible;
              EXPECT_LE(slip, r.num(*x, "slip"));
              EXPECT_GT(r.num(*x, "min_normal_N"), 0.0);
            }
          EXPECT_GT(feasible, 0);
          EXPECT_GT(best.at("constraints").at("min_normal_N").get<double>(), 0.0);
          EXPECT_TRUE(fs::exists(dir / "history.csv"));
          EXPECT_TRUE(fs::exists(dir / "best.set"));
        }}},
      {"rcp_com_sweep",
       {{"values=-0.3,0,0.3", "slope_deg=0", "dynamic_points=0"},
        "Issue 16 / Fig. 3.7 on the RCP: at slope 0 the observative loads are the statically determinate loads "
        "(StaticWheelLoads, computed here); the observative and quasi-static NFD rank the CoM positions alike",
        [](const Results& r, const fs::path& dir) {
          const auto base = description::readRoverDescription(std::string(ROVER_SOURCE_DIR "/data/rovers/rcp.toml"));
          auto cell = [&](const CsvRow& row, const std::string& c) { return std::strtod(r.text(row, c).c_str(), nullptr); };
          for (const CsvRow* x : r.ok()) {
            const auto d = description::applyDesignParameters(base, {{"payload_x_m", r.num(*x, "payload_x_m")}});
            const auto L = description::staticWheelLoads(d, d.scenario.gravity);
            // Wheels in description order: front, middle, front, middle, rear, rear.
            EXPECT_NEAR(cell(*x, "obs_front_N"), 0.5 * (L.normal_N[0] + L.normal_N[2]), 1e-6 * L.weight_N);
            EXPECT_NEAR(cell(*x, "obs_middle_N"), 0.5 * (L.normal_N[1] + L.normal_N[3]), 1e-6 * L.weight_N);
            EXPECT_NEAR(cell(*x, "obs_rear_N"), 0.5 * (L.normal_N[4] + L.normal_N[5]), 1e-6 * L.weight_N);
            EXPECT_EQ(cell(*x, "qs_steady"), 1.0);
          }
          const CsvTable ta = CsvTable::read(dir / "trend_agreement.csv");
          for (const CsvRow& row : ta.rows()) {
            const std::string& rho = row.fields[ta.column("spearman")];
            if (rho.empty()) continue;
            EXPECT_GE(std::stod(rho), -1.0);
            EXPECT_LE(std::stod(rho), 1.0);
            if (row.fields[ta.column("pair")] == "NFD: observative vs quasi-static") {
              EXPECT_DOUBLE_EQ(std::stod(rho), 1.0);
            }
          }
        }}},
      {"rcp_radius_sweep",
       {{"values=0.2,0.25,0.3", "dynamic_points=0"},
        "Fig. 3.5 on the RCP: larger wheels slip less on the 10 deg slope; the observative (rigid, equal-friction) "
        "torque is W sin(a) r",
        [](const Results& r, const fs::path&) {
          const auto base = description::readRoverDescription(std::string(ROVER_SOURCE_DIR "/data/rovers/rcp.toml"));
          auto cell = [&](const CsvRow& row, const std::string& c) { return std::strtod(r.text(row, c).c_str(), nullptr); };
          const CsvRow &small = r.row({{"wheel_radius_m", "0.2"}}), &large = r.row({{"wheel_radius_m", "0.3"}});
          EXPECT_LT(cell(large, "qs_slip"), cell(small, "qs_slip"));
          for (const CsvRow* x : r.ok()) {
            const double rad = r.num(*x, "wheel_radius_m");
            const auto d = description::applyDesignParameters(base, {{"wheel_radius_m", rad}});
            const double W = d.totalMass() * d.scenario.gravity;
            EXPECT_NEAR(cell(*x, "obs_torque_Nm"), W * std::sin(10.0 * M_PI / 180.0) * rad, 1e-9 * W * rad);
          }
        }}},
      {"rcp_alpha_sweep",
       {{"values=1,1.25", "dynamic_points=1"},
        "Fig. 3.3b on the RCP (bogie torque 60 N m, 5 deg): more torque to the rear lowers the front slip and "
        "raises the rear slip; the dynamic run with the quasi-static torques holds the prescribed speed with "
        "~zero drawbar pull at the quasi-static slip",
        [](const Results& r, const fs::path&) {
          auto cell = [&](const CsvRow& row, const std::string& c) { return std::strtod(r.text(row, c).c_str(), nullptr); };
          const CsvRow &lo = r.row({{"torque_ratio", "1"}}), &hi = r.row({{"torque_ratio", "1.25"}});
          EXPECT_GT(cell(lo, "qs_front_slip"), cell(hi, "qs_front_slip"));
          EXPECT_LT(cell(lo, "qs_rear_slip"), cell(hi, "qs_rear_slip"));
          ASSERT_EQ(cell(lo, "dyn_run"), 1.0);
          EXPECT_EQ(cell(lo, "dyn_steady"), 1.0);
          EXPECT_LT(std::abs(cell(lo, "dyn_drawbar_N")), 0.01 * 1424.7);  // 1 % of the RCP's weight (L1584)
          EXPECT_NEAR(cell(lo, "dyn_slip"), cell(lo, "qs_slip"), 0.02);
        }}},
      {"radius_sweep",
       {{"kc_factors=1", "kphi_factors=1", "radii=0.16,0.24"},
        "Fig. 3.5: larger wheels slip less under the same torque; at alpha = 1 the observative model splits the "
        "traction equally (Eqs. 3.23-3.24)",
        [](const Results& r, const fs::path&) {
          const CsvRow &small = r.row({{"radius_m", "0.16"}}), &large = r.row({{"radius_m", "0.24"}});
          EXPECT_LT(r.num(large, "slip1"), r.num(small, "slip1"));
          EXPECT_LT(r.num(large, "slip2"), r.num(small, "slip2"));
          for (const CsvRow* x : r.ok())
            EXPECT_NEAR(r.num(*x, "lambda_u1_N"), r.num(*x, "lambda_u2_N"), 1e-9 * std::abs(r.num(*x, "lambda_u1_N")));
        }}},
      {"com_sweep",
       {{"kc_factors=1", "kphi_factors=1", "offsets=-0.2,0,0.2"},
        "Fig. 3.7a: moving G forward loads the front axle in both models; at constant speed the observative "
        "normal reactions are equal with G midway and always sum to the weight",
        [](const Results& r, const fs::path&) {
          const rovers::PlanarRoverParameters rover = roverFile("juno").rover();
          const double weight = rover.totalMass() * rover.gravity;
          const CsvRow &back = r.row({{"com_offset_m", "-0.2"}}), &mid = r.row({{"com_offset_m", "0"}}),
                       &front = r.row({{"com_offset_m", "0.2"}});
          EXPECT_LT(r.num(back, "F_v1_N"), r.num(mid, "F_v1_N"));
          EXPECT_LT(r.num(mid, "F_v1_N"), r.num(front, "F_v1_N"));
          EXPECT_LT(r.num(back, "lambda_v1_N"), r.num(front, "lambda_v1_N"));
          EXPECT_NEAR(r.num(mid, "lambda_v1_N"), r.num(mid, "lambda_v2_N"), 1e-9 * weight);
          for (const CsvRow* x : r.ok())
            EXPECT_NEAR(r.num(*x, "lambda_v1_N") + r.num(*x, "lambda_v2_N"), weight, 1e-9 * weight);
        }}},
      {"juno_configurations",
       {{"kc_factors=1", "kphi_factors=1", "slips=0.2"},
        "Section 3.5: the observative normal-force difference is 1571.6 N for A and 812.3 N for B, so the "
        "observative model ranks B above A, as the measurement does",
        [](const Results& r, const fs::path& dir) {
          const Results ranking(dir / "ranking.csv");
          ASSERT_EQ(ranking.table().rows().size(), 1u);
          const CsvRow& k = ranking.table().rows().front();
          EXPECT_NEAR(ranking.num(k, "normal_difference_A_N"), 1571.6, 0.05);
          EXPECT_NEAR(ranking.num(k, "normal_difference_B_N"), 812.3, 0.05);
          EXPECT_EQ(ranking.text(k, "observative_ranks_B_above_A"), "1");
          EXPECT_EQ(ranking.text(k, "measured_ranks_B_above_A"), "1");
          // The same numbers in results.csv (configuration B has the payload 0.91 m further back).
          EXPECT_NEAR(r.num(r.row({{"configuration", "A"}}), "payload_x_m") -
                          r.num(r.row({{"configuration", "B"}}), "payload_x_m"),
                      0.91, 1e-12);
        }}},
      {"alpha_optimum",
       {{"rovers=small_rover", "accelerations=0.5,1", "grid_points=201"},
        "Section 2.4 criterion: at the torque ratio that minimizes the virtual friction both wheels need the "
        "same friction |lambda_u / lambda_v|; the optimum is the closed form alpha* and lies within the sweep's "
        "resolution",
        [](const Results& r, const fs::path&) {
          ASSERT_EQ(r.ok().size(), 2u);
          for (const CsvRow* x : r.ok()) {
            const double mu1 = std::abs(r.num(*x, "lambda_u1_N") / r.num(*x, "lambda_v1_N"));
            const double mu2 = std::abs(r.num(*x, "lambda_u2_N") / r.num(*x, "lambda_v2_N"));
            EXPECT_NEAR(mu1, mu2, 1e-7 * mu1);
            EXPECT_NEAR(r.num(*x, "virtual_friction_opt"), std::max(mu1, mu2), 1e-12);
            EXPECT_LT(r.num(*x, "closed_form_relative_error"), 1e-7);
            EXPECT_EQ(r.text(*x, "within_resolution"), "1");
          }
        }}},
      {"calibrate_rcp",
       {{"grid=fast", "max_evaluations=1", "slope_parallel=1"},
        "Section 4.4 (Eq. 4.2) and the statics of the default configuration: the NFD reported is the sample std of "
        "the six normal forces, which carry the rover's weight, port = starboard",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 1u);
          const CsvRow& x = *r.ok().front();
          std::vector<double> f;
          for (const char* w : {"front_starboard", "middle_starboard", "front_port", "middle_port", "rear_starboard",
                                "rear_port"})
            f.push_back(r.num(x, std::string("rest_wheel_") + w + "_N"));
          double mean = 0.0, ss = 0.0;
          for (double v : f) mean += v / 6.0;
          for (double v : f) ss += (v - mean) * (v - mean);
          EXPECT_NEAR(r.num(x, "nfd_rest_N"), std::sqrt(ss / 5.0), 1e-9 * mean);
          EXPECT_NEAR(r.num(x, "nfd_rest_population_N"), std::sqrt(ss / 6.0), 1e-9 * mean);
          // 145.229 kg x 9.81 (rcp.toml header, L1584); at rest on soil within 1 %.
          EXPECT_NEAR(6.0 * mean, 1424.7, 0.01 * 1424.7);
          for (int k : {0, 1, 4}) EXPECT_NEAR(f[k], f[k + (k == 4 ? 1 : 2)], 1e-6 * mean) << k;
          // The dynamic rest NFD agrees with the static solver's (an independent path from the design pose)
          // within 10 %: the wheels sink in and the bogies turn, which moves the contact points (about 5 % at the
          // calibrated geometry, where the front wheels carry little).
          EXPECT_NEAR(r.num(x, "nfd_rest_N"), r.num(x, "nfd_static_N"), 0.10 * r.num(x, "nfd_static_N"));
          const double slip = r.num(x, "slip_slope12");
          EXPECT_GT(slip, 0.0);
          EXPECT_LT(slip, 1.0);
          EXPECT_TRUE(fs::exists(dir / "calibration.json"));
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"nfd_slope_slip",
       {{"payload_x=-0.525,0", "duration=2"},
        "Section 4.5.1: moving the payload forward takes load off the rear wheels; on the slope the normal forces "
        "carry the weight's component normal to the slope",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 2u);
          const CsvRow& rear = r.row({{"payload_x_m", "-0.525"}});
          const CsvRow& front = r.row({{"payload_x_m", "0"}});
          EXPECT_GT(r.num(rear, "rear_N"), r.num(front, "rear_N"));
          EXPECT_GT(r.num(front, "middle_N"), r.num(rear, "middle_N"));
          for (const CsvRow* x : r.ok()) {
            const double n = 2.0 * (r.num(*x, "front_N") + r.num(*x, "middle_N") + r.num(*x, "rear_N"));
            EXPECT_NEAR(n, 1424.7 * std::cos(10.0 * M_PI / 180.0), 0.05 * 1424.7);
            EXPECT_GT(r.num(*x, "slip"), 0.0);
            EXPECT_LT(r.num(*x, "slip"), 1.0);
          }
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"kphi_effect",
       {{"soils=table4_8_slope3", "slope_angles=8.7", "payload_x=-0.3,0.55", "bogie_torques=40", "duration=3"},
        "Section 4.10.1 (Fig. 4.35): on slope 3 (k_phi 820 kN/m^3) the slip rises with the NFD; the normal forces "
        "carry the weight's component normal to the slope; the quasi-static model agrees with the dynamic run",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 2u);
          // Which payload position loads the wheels less evenly, and by how
          // much, depends on the calibrated geometry (rcp.toml: 137 vs 151 N
          // at the validity-constrained calibration, 50 N and more before), so
          // the order is read from the run: the two positions must differ in
          // NFD, and the slip must rise with it (Fig. 4.35).
          const CsvRow* low = &r.row({{"payload_x_m", "-0.3"}});
          const CsvRow* high = &r.row({{"payload_x_m", "0.55"}});
          if (r.num(*high, "nfd_N") < r.num(*low, "nfd_N")) std::swap(low, high);
          EXPECT_GT(r.num(*high, "nfd_N"), r.num(*low, "nfd_N") + 10.0);
          EXPECT_GT(r.num(*high, "slip"), r.num(*low, "slip"));
          for (const CsvRow* x : r.ok()) {
            EXPECT_EQ(r.num(*x, "k_phi_kN"), 820.0);
            EXPECT_EQ(r.num(*x, "climbed"), 1.0);
            const double n = 2.0 * (r.num(*x, "front_N") + r.num(*x, "middle_N") + r.num(*x, "rear_N"));
            EXPECT_NEAR(n, 1424.7 * std::cos(8.7 * M_PI / 180.0), 0.03 * 1424.7);
            EXPECT_NEAR(r.num(*x, "qs_slip"), r.num(*x, "slip"), 0.03);
            EXPECT_NEAR(r.num(*x, "qs_nfd_N"), r.num(*x, "nfd_N"), 0.05 * r.num(*x, "nfd_N"));
          }
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"payload_effect",
       {{"payload_masses=22.5,45", "payload_x=0", "bogie_torques=20", "duration=3"},
        "Section 4.10.2 (Fig. 4.36): at the same payload position the 45 kg payload needs more slip than 22.5 kg; "
        "the normal forces carry each rover's weight normal to the 7.5 deg slope",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 2u);
          const CsvRow& light = r.row({{"payload_mass_kg", "22.5"}});
          const CsvRow& heavy = r.row({{"payload_mass_kg", "45"}});
          EXPECT_GT(r.num(heavy, "slip"), r.num(light, "slip") + 0.01);
          EXPECT_GT(r.num(heavy, "qs_slip"), r.num(light, "qs_slip") + 0.01);
          for (const CsvRow* x : {&light, &heavy}) {
            const double w = 1424.7 + 9.81 * (r.num(*x, "payload_mass_kg") - 22.5);
            const double n = 2.0 * (r.num(*x, "front_N") + r.num(*x, "middle_N") + r.num(*x, "rear_N"));
            EXPECT_NEAR(n, w * std::cos(7.5 * M_PI / 180.0), 0.03 * w);
            EXPECT_NEAR(r.num(*x, "qs_slip"), r.num(*x, "slip"), 0.03);
          }
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"multipass_rover",
       {{"payload_x=0.55", "bogie_torques=60", "duration=3"},
        "Section 4.12.2 (Figs. 4.48-4.49a): at 50 % slip the front, middle and rear wheels make passes 1, 2, 3; the "
        "prescribed-velocity force equals the sum of the wheels' drawbar pulls; at its load each following wheel "
        "develops more than a first-pass wheel; the quasi-static model and the single-wheel analysis agree with "
        "the dynamic run",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 1u);
          const CsvRow& x = *r.ok().front();
          EXPECT_EQ(r.num(x, "steady"), 1.0);
          EXPECT_NEAR(r.num(x, "rover_slip"), 0.5, 0.01);
          EXPECT_EQ(r.num(x, "front_pass"), 1.0);
          EXPECT_EQ(r.num(x, "middle_pass"), 2.0);
          EXPECT_EQ(r.num(x, "rear_pass"), 3.0);
          // Flat ground, horizontal pull: the normal forces carry the weight.
          const double n = 2.0 * (r.num(x, "front_N") + r.num(x, "middle_N") + r.num(x, "rear_N"));
          EXPECT_NEAR(n, 1424.7, 0.01 * 1424.7);
          const double pull = r.num(x, "drawbar_pull_N");
          EXPECT_GT(pull, 0.0);
          EXPECT_NEAR(r.num(x, "wheels_dbp_N"), pull, 0.01 * pull);
          EXPECT_GT(r.num(x, "middle_dbp_N"), r.num(x, "sw_first_pass_at_middle_dbp_N"));
          EXPECT_GT(r.num(x, "rear_dbp_N"), r.num(x, "sw_first_pass_at_rear_dbp_N"));
          EXPECT_NEAR(r.num(x, "qs_drawbar_pull_N"), pull, 0.03 * pull);
          EXPECT_NEAR(r.num(x, "sw_total_dbp_N"), pull, 0.03 * pull);
          for (const char* a : {"front", "middle", "rear"})
            EXPECT_NEAR(r.num(x, std::string("qs_") + a + "_N"), r.num(x, std::string(a) + "_N"), 0.03 * 1424.7 / 6)
                << a;
          EXPECT_TRUE(fs::exists(dir / "single_wheel_analysis.json"));
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"multipass_realized",
       {{"soils=A", "slips=0.6", "starts=1", "evaluations=150", "dynamic_duration=2"},
        "Section 4.12 (Table 4.13) made a design (issue 17): the multipass optimum loads the rear wheels most; "
        "the least squares from the default design ends closer to it than the default (its start), and either "
        "reaches it within the tolerance or names what binds; moving the payload forward loads the front wheels, "
        "which the default design leaves almost unloaded at 60 % slip, in the quasi-static and the dynamic run",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 1u);
          const CsvRow& x = *r.ok().front();
          EXPECT_LT(r.num(x, "target_Fn1_N"), r.num(x, "target_Fn2_N"));
          EXPECT_LT(r.num(x, "target_Fn2_N"), r.num(x, "target_Fn3_N"));
          EXPECT_NEAR(2.0 * (r.num(x, "target_Fn1_N") + r.num(x, "target_Fn2_N") + r.num(x, "target_Fn3_N")), 1424.7,
                      1e-6 * 1424.7);
          EXPECT_LT(r.num(x, "residual_rms_N"), r.num(x, "default_residual_rms_N"));
          if (r.num(x, "reachable") == 1.0) {
            EXPECT_LT(r.num(x, "residual_rms_N"), 1.0);
          } else {
            EXPECT_GT(r.num(x, "binds_payload_x_m") + r.num(x, "binds_payload_mass_kg") + r.num(x, "binds_bogie_torque_Nm") +
                          r.num(x, "binds_liftoff"),
                      0.0);
          }
          EXPECT_GT(r.num(x, "reached_Fn1_N"), r.num(x, "default_Fn1_N") + 50.0);
          EXPECT_GT(r.num(x, "dynamic_reached_Fn1_N"), r.num(x, "dynamic_default_Fn1_N") + 50.0);
          EXPECT_TRUE(fs::exists(dir / "realized.json"));
        }}},
      {"uncertain_design",
       {{"samples=4", "candidates=1", "slope_tolerance_deg=0.05"},
        "Fig. 4.20 under the identified soil's uncertainty (issue 17): on the nominal identified soil the CoM "
        "forward + 60 N m design climbs steeper than the default (L1070); every sampled soil lies in the fit's "
        "bounds; the per-sample optimum is at least as good as every design on that soil, so its percentiles "
        "bound those of the nominal optimum; the probability's standard error is the binomial one",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 5u * 3u);  // (nominal + 4 soils) x (baseline, alternative, 1 candidate)
          const auto u = nlohmann::json::parse(readFile(dir / "uncertainty.json"));
          EXPECT_EQ(u.at("samples").get<int>(), 4);
          EXPECT_GT(u["nominal"]["alternative"].get<double>(), u["nominal"]["baseline"].get<double>());
          const auto& fit = nlohmann::json::parse(readFile(dir / "fit" / "fit.json"));
          for (const CsvRow* x : r.ok())
            for (const char* q : {"k_phi", "K"}) {
              const auto& b = fit["parameters"][q]["bounds"];
              EXPECT_GE(r.num(*x, q), b[0].get<double>());
              EXPECT_LE(r.num(*x, q), b[1].get<double>());
            }
          const CsvRow& nominal = r.row({{"soil_sample", "-1"}, {"design", "baseline"}});
          EXPECT_DOUBLE_EQ(r.num(nominal, "k_phi"), fit["parameters"]["k_phi"]["estimate"].get<double>());
          for (const char* q : {"p05", "p50", "p95"})
            EXPECT_GE(u["per_sample_optimum"][q]["value"].get<double>(), u["at_nominal_optimum"][q]["value"].get<double>()) << q;
          EXPECT_LE(u["alternative_minus_baseline"]["p05"]["value"].get<double>(),
                    u["alternative_minus_baseline"]["p95"]["value"].get<double>());
          const auto& p = u["probability_alternative_beats_baseline"];
          const double pr = p["value"].get<double>();
          EXPECT_DOUBLE_EQ(pr, p["wins"].get<double>() / 4.0);
          EXPECT_NEAR(p["std_error"].get<double>(), std::sqrt(std::max(pr * (1 - pr), 0.25 / 4) / 4), 1e-12);
          EXPECT_TRUE(fs::exists(dir / "distributions.gp"));
        }}},
      {"max_slope_vs_nfd",
       {{"payload_x=0.55", "slope_lo=10", "slope_hi=18", "slope_tolerance=5", "duration=2", "rest_duration=1"},
        "Sections 4.5.2 and 4.6.3: with the middle wheels carrying most (L1204), a bogie torque that moves load "
        "from the middle to the front wheels lowers the NFD; the max slope lies in the searched bracket",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 3u);
          const CsvRow& torque = r.row({{"case", "forward_torque"}});
          const CsvRow& plain = r.row({{"case", "payload"}});
          EXPECT_LT(r.num(torque, "nfd_rest_N"), r.num(plain, "nfd_rest_N"));
          for (const CsvRow* x : r.ok()) {
            EXPECT_GE(r.num(*x, "max_slope_deg"), 10.0);
            EXPECT_LE(r.num(*x, "max_slope_deg"), 18.0);
            if (r.num(*x, "bracketed") == 1.0) {
              EXPECT_GE(r.num(*x, "max_slope_deg"), r.num(*x, "bracket_lo_deg"));
              EXPECT_LE(r.num(*x, "max_slope_deg"), r.num(*x, "bracket_hi_deg"));
            }
          }
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"step_climbing",
       {{"step_heights=0.1,0.3", "bogie_torques=0,30", "resolution=0.002", "dynamic_required=1",
         "required_tolerance=2"},
        "Section 4.11 (Eq. 4.4), both models: a bogie torque that moves load from the front to the middle wheels "
        "lowers the torque the front wheels' climb needs; quasi-static: a higher step needs more torque, the "
        "motors' and the bogie torque's work equals the lift weight x h, Newton-Euler statics balances the motor "
        "torques; dynamic (3-D RCP, corner pin): the climb completes, the motors and bogie torque do at least the "
        "lift and balance lift, kinetic energy and impact losses, the constraints hold",
        [](const Results& r, const fs::path& dir) {
          ASSERT_EQ(r.ok().size(), 8u);
          for (const char* model : {"quasi_static", "dynamic"})
            for (const char* h : {"0.1", "0.3"})
              EXPECT_LT(r.num(r.row({{"model", model}, {"step_height_m", h}, {"T_g_Nm", "30"}}), "required_front_climb_Nm"),
                        r.num(r.row({{"model", model}, {"step_height_m", h}, {"T_g_Nm", "0"}}), "required_front_climb_Nm"))
                  << model << " " << h;
          for (const char* tg : {"0", "30"}) {
            const CsvRow& lo = r.row({{"model", "quasi_static"}, {"step_height_m", "0.1"}, {"T_g_Nm", tg}});
            const CsvRow& hi = r.row({{"model", "quasi_static"}, {"step_height_m", "0.3"}, {"T_g_Nm", tg}});
            EXPECT_GT(r.num(hi, "required_torque_Nm"), r.num(lo, "required_torque_Nm")) << tg;
            // The 0.1 m climb completes with the default motors (k omega_ref = 120 N m).
            ASSERT_EQ(r.num(lo, "completed"), 1.0) << tg;
            const double lift = r.num(lo, "weight_side_N") * 0.1;
            EXPECT_NEAR(r.num(lo, "lift_energy_J"), lift, 1e-9 * lift);
            EXPECT_NEAR(r.num(lo, "motor_work_J") + r.num(lo, "bogie_work_J"), lift, 1e-9 * lift);
            EXPECT_EQ(r.num(lo, "T_g_applied_Nm"), std::stod(tg));
            // The dynamic climb of the same step: energies per side as the quasi-static model's.
            const CsvRow& d = r.row({{"model", "dynamic"}, {"step_height_m", "0.1"}, {"T_g_Nm", tg}});
            ASSERT_EQ(r.num(d, "completed"), 1.0) << tg;
            EXPECT_NEAR(r.num(d, "weight_side_N"), r.num(lo, "weight_side_N"), 1e-9 * r.num(lo, "weight_side_N"));
            EXPECT_NEAR(r.num(d, "lift_energy_J"), lift, 1e-3 * lift);
            const double work = r.num(d, "motor_work_J") + r.num(d, "bogie_work_J");
            EXPECT_GE(work, r.num(d, "lift_energy_J"));
            EXPECT_GT(r.num(d, "impact_loss_J"), 0.0);
            // work = lift + kinetic energy change + impact losses, up to the integrator's dissipation
            EXPECT_LT(std::abs(r.num(d, "energy_residual_J")), 0.02 * lift);
            EXPECT_EQ(r.num(d, "impacts"), 12.0);  // six wheels: ground -> corner -> top
            EXPECT_LT(r.num(d, "max_violation_m"), 1e-6);
            EXPECT_EQ(r.num(d, "T_g_applied_Nm"), std::stod(tg));
          }
          for (const CsvRow* x : r.ok()) {
            if (r.text(*x, "model") == "quasi_static") {
              EXPECT_LT(r.num(*x, "statics_residual_N"), 0.01 * r.num(*x, "weight_side_N"));
            }
          }
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
          EXPECT_TRUE(fs::exists(dir / "histories.csv"));
          EXPECT_TRUE(fs::exists(dir / "histories_dynamic.csv"));
        }}},
      {"bogie_torque_slopes",
       {{"cases=2", "torques=20,50", "stage_starts=0,1.5", "ramp=0.5", "duration=3", "constant_duration=2.5",
         "history_interval=0.5"},
        "Section 4.7 (L1204, L1211): a larger torque on the side bogies moves load from the middle to the front "
        "wheels and lowers the NFD; climbing steadily, the wheels' drawbar pulls carry the weight's component "
        "along the slope; the dynamic steady state equals the quasi-static model's (an independent path)",
        [](const Results& r, const fs::path& dir) {
          const CsvRow& t20 = r.row({{"row", "stage"}, {"scenario", "case2_T20"}});
          const CsvRow& t50 = r.row({{"row", "stage"}, {"scenario", "case2_T50"}});
          const CsvRow& seq20 = r.row({{"row", "stage"}, {"scenario", "case2"}, {"stage", "0"}});
          const CsvRow& seq50 = r.row({{"row", "stage"}, {"scenario", "case2"}, {"stage", "1"}});
          for (const CsvRow* x : {&t20, &t50}) ASSERT_EQ(r.num(*x, "valid"), 1.0);
          EXPECT_GT(r.num(t50, "front_N"), r.num(t20, "front_N") + 20.0);
          EXPECT_LT(r.num(t50, "middle_N"), r.num(t20, "middle_N") - 20.0);
          EXPECT_LT(r.num(t50, "nfd_N"), r.num(t20, "nfd_N"));
          const double weight = 1424.7, down_slope = weight * std::sin(12.0 * M_PI / 180.0);
          for (const CsvRow* x : {&t20, &t50}) {
            EXPECT_NEAR(r.num(*x, "wheel_dbp_sum_N"), down_slope, 0.03 * down_slope);
            EXPECT_NEAR(2.0 * (r.num(*x, "front_N") + r.num(*x, "middle_N") + r.num(*x, "rear_N")),
                        weight * std::cos(12.0 * M_PI / 180.0), 0.02 * weight);
          }
          // The same torque from t = 0, dynamic vs quasi-static (the sequential run's qs_* columns).
          EXPECT_NEAR(r.num(t20, "nfd_N"), r.num(seq20, "qs_nfd_N"), 0.03 * r.num(seq20, "qs_nfd_N"));
          EXPECT_NEAR(r.num(t50, "nfd_N"), r.num(seq50, "qs_nfd_N"), 0.03 * r.num(seq50, "qs_nfd_N"));
          EXPECT_NEAR(r.num(t50, "slip"), r.num(seq50, "qs_slip"), 0.02);
          // History rows follow the torque program (20 N m, then ramped to 50 N m over 1.5-2 s).
          EXPECT_NEAR(r.num(r.row({{"row", "history"}, {"scenario", "case2"}, {"t_s", "1"}}), "torque_Nm"), 20.0, 0.2);
          EXPECT_NEAR(r.num(r.row({{"row", "history"}, {"scenario", "case2"}, {"t_s", "2.5"}}), "torque_Nm"), 50.0, 1e-9);
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"dbp_experiments",
       {{"experiments=1", "duration=3", "history_interval=0.5"},
        "Section 4.9 (L1236, L1300): with the body held at 0.027 m/s and omega = 0.4 rad/s the slip is "
        "1 - 0.027 / (0.175 x 0.4); the prescribed-velocity constraint force (the drawbar pull) equals the sum of "
        "the wheels' drawbar pulls on flat ground at steady state, and the quasi-static model's",
        [](const Results& r, const fs::path& dir) {
          const CsvRow& e1 = r.row({{"row", "stage"}, {"scenario", "exp1"}});
          ASSERT_EQ(r.num(e1, "valid"), 1.0);
          EXPECT_NEAR(r.num(e1, "slip"), 1.0 - 0.027 / (0.175 * 0.4), 2e-3);
          const double dbp = r.num(e1, "drawbar_pull_N");
          EXPECT_GT(dbp, 0.0);
          EXPECT_NEAR(dbp, r.num(e1, "wheel_dbp_sum_N"), 0.01 * dbp);
          EXPECT_NEAR(dbp, r.num(e1, "qs_drawbar_pull_N"), 0.03 * dbp);
          EXPECT_NEAR(2.0 * (r.num(e1, "front_N") + r.num(e1, "middle_N") + r.num(e1, "rear_N")), 1424.7,
                      0.02 * 1424.7);
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"online_actuation",
       {{"stage_starts=0,1,2.5", "ramp=0.5", "duration=4", "history_interval=0.5"},
        "Section 4.8.1 (L1262): in Front_Config a larger side-bogie torque (16 -> 32 N m) takes load off the middle "
        "wheels and puts it on the front and rear wheels (quasi-static model, the rover driven at 0.027 m/s on "
        "flat soil: the normal forces carry the weight)",
        [](const Results& r, const fs::path& dir) {
          const CsvRow& a = r.row({{"row", "stage"}, {"stage", "1"}});
          const CsvRow& b = r.row({{"row", "stage"}, {"stage", "2"}});
          ASSERT_EQ(r.num(a, "qs_ok"), 1.0);
          ASSERT_EQ(r.num(b, "qs_ok"), 1.0);
          EXPECT_EQ(r.num(a, "torque_Nm"), 16.0);
          EXPECT_EQ(r.num(b, "torque_Nm"), 32.0);
          EXPECT_LT(r.num(b, "qs_middle_N"), r.num(a, "qs_middle_N"));
          EXPECT_GT(r.num(b, "qs_front_N"), r.num(a, "qs_front_N"));
          EXPECT_GT(r.num(b, "qs_rear_N"), r.num(a, "qs_rear_N"));
          EXPECT_LT(r.num(b, "qs_nfd_N"), r.num(a, "qs_nfd_N"));
          for (const CsvRow* x : {&a, &b})
            EXPECT_NEAR(2.0 * (r.num(*x, "qs_front_N") + r.num(*x, "qs_middle_N") + r.num(*x, "qs_rear_N")), 1424.7,
                        1e-3 * 1424.7);
          EXPECT_NEAR(r.num(r.row({{"row", "history"}, {"t_s", "1.5"}}), "torque_Nm"), 16.0, 1e-9);
          EXPECT_TRUE(fs::exists(dir / "thesis_comparison.csv"));
        }}},
      {"com_optimum",
       {{"rovers=juno", "accelerations=0,1", "grid_points=101"},
        "Section 3.5 (Eqs. 3.25-3.26): the optimum equalizes the observative normal reactions; at constant speed "
        "G is midway between the axles, when accelerating it moves forward",
        [](const Results& r, const fs::path&) {
          ASSERT_EQ(r.ok().size(), 4u);  // offset and payload, two accelerations
          for (const CsvRow* x : r.ok()) {
            const double n1 = r.num(*x, "lambda_v1_N"), n2 = r.num(*x, "lambda_v2_N");
            EXPECT_NEAR(n1, n2, 1e-6 * (n1 + n2)) << r.text(*x, "variable");
            EXPECT_EQ(r.text(*x, "within_resolution"), "1");
          }
          for (const char* v : {"offset", "payload"}) {
            EXPECT_NEAR(r.num(r.row({{"variable", v}, {"acceleration_m_s2", "0"}}), "offset_opt_m"), 0.0, 1e-6) << v;
            EXPECT_GT(r.num(r.row({{"variable", v}, {"acceleration_m_s2", "1"}}), "offset_opt_m"), 0.0) << v;
          }
        }}},
  };
  return cases;
}

/// The names `studies --names` prints, one per line.
std::vector<std::string> listedStudies() {
  const fs::path dir = scratch("smoke_index");
  std::string out, err;
  const int status = run({bin("studies"), "--names"}, dir / "studies", &out, &err);
  if (status != 0) throw std::runtime_error("`studies --names` exited " + std::to_string(status) + ": " + err);
  std::vector<std::string> names;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) names.push_back(line);
  return names;
}

std::vector<std::string> caseNames() {
  std::vector<std::string> names;
  for (const auto& [name, c] : smokeCases()) names.push_back(name);
  return names;
}

}  // namespace

TEST(PredefinedStudiesSmoke, EveryListedStudyHasASmokeCase) {
  const std::vector<std::string> listed = listedStudies();
  ASSERT_FALSE(listed.empty()) << "`studies --names` listed no study";
  for (const auto& name : listed)
    EXPECT_TRUE(smokeCases().count(name))
        << "study '" << name << "' is listed by `studies --names` but has no smoke case: add one to smokeCases() in "
        << "tests/studies/PredefinedStudiesSmokeTest.cpp (a --set grid that runs in well under 5 s on one core, and "
        << "a physical statement its results must show)";
  for (const auto& name : caseNames())
    EXPECT_TRUE(std::find(listed.begin(), listed.end(), name) != listed.end())
        << "smoke case '" << name << "' names no study listed by `studies --names`: remove or rename it";
}

class Smoke : public ::testing::TestWithParam<std::string> {};

TEST_P(Smoke, RunsOnASmallGridAndShowsItsPhysics) {
  const std::string name = GetParam();
  const SmokeCase& c = smokeCases().at(name);
  const fs::path dir = scratch("smoke_" + name) / "out";
  std::vector<std::string> argv{bin(name), "--out", dir.string(), "--threads", "1", "--quiet"};
  for (const auto& s : c.set) argv.insert(argv.end(), {"--set", s});
  std::string err;
  ASSERT_EQ(run(argv, dir.string() + ".log", nullptr, &err), 0) << name << ": " << err;

  ASSERT_TRUE(fs::exists(dir / "results.csv")) << name;
  const Results results(dir / "results.csv");
  EXPECT_TRUE(results.table().hasColumn("status")) << name;
  EXPECT_FALSE(results.ok().empty()) << name << ": no row with status ok";

  const auto meta = nlohmann::json::parse(readFile(dir / "meta.json"));
  EXPECT_EQ(meta.at("study"), name);

  std::size_t scripts = 0;
  for (const auto& e : fs::directory_iterator(dir)) scripts += e.path().extension() == ".gp";
  EXPECT_GE(scripts, 1u) << name << ": no plot script (.gp) written";

  SCOPED_TRACE(name + ": " + c.statement);
  c.check(results, dir);
}

INSTANTIATE_TEST_SUITE_P(PredefinedStudies, Smoke, ::testing::ValuesIn(caseNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });
