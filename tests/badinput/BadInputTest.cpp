// The bad-input regression suite (issue 18): a table of invocations of every
// tool and study that a demanding user might try -- absurd and non-finite
// numbers, --threads far beyond the machine, --out paths that cannot be
// written, files that are directories, unknown or malformed --set / config,
// bad soil, curves, experiment and rover description files. Each case runs
// in a fresh scratch directory as the working directory (so that a default
// output path lands there too) and must:
//   - exit with status 2 (bad input),
//   - print exactly one non-empty line on stderr, naming the fault (`expect`),
//   - print nothing on stdout,
//   - leave the scratch directory exactly as the case made it (no output
//     file or directory, no journal, no lock, no temporary file).
// The `Baseline` tests run the valid invocation each tool's cases start from
// and check it succeeds, so every bad case differs from a good run by its one
// fault only.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../rovers/DescriptionTestSupport.hpp"
#include "TestTempDir.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

/// A file (or directory) a case creates in its scratch directory before the
/// run: `text`, with each `edits` (from, to) applied once (`from` must occur).
struct FileSpec {
  std::string path;
  std::string text;
  std::vector<std::pair<std::string, std::string>> edits;
  bool directory = false;
};

struct Case {
  std::string name;
  std::string tool;
  std::vector<std::string> args;  ///< {dir}, {data} and {long} are substituted
  std::string expect;             ///< a substring of the one stderr line
  std::vector<FileSpec> files;
};

std::ostream& operator<<(std::ostream& o, const Case& c) { return o << c.name; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string data(const std::string& rel) { return slurp(fs::path(ROVER_SOURCE_DIR) / "data" / rel); }

FileSpec file(std::string path, std::string text, std::vector<std::pair<std::string, std::string>> edits = {}) {
  return {std::move(path), std::move(text), std::move(edits), false};
}
FileSpec directory(std::string path) { return {std::move(path), "", {}, true}; }

/// The soil B file with edits (a valid soil when there are none).
FileSpec soil(std::string path, std::vector<std::pair<std::string, std::string>> edits) {
  return file(std::move(path), data("soils/B.toml"), std::move(edits));
}

const std::string kCurvesHeader = "wheel,multiplicity,c0,c1,c2,min_load_N,max_load_N\n";
const std::string kCurveRows = "front,2,0.21912,0.25183,-0.00016,0,600\nmiddle,2,0.56284,0.29135,-0.00016,0,600\n"
                               "rear,2,0.66572,0.29848,-0.00016,0,600\n";
const std::string kExperiments =
    "slip,drawbar_pull_N,normal_load_N,sinkage_m,wheel_radius_m,wheel_width_m\n"
    "0.05,-9.757,150,0.01397,0.175,0.15\n0.2,16.26,150,0.01482,0.175,0.15\n0.35,31.77,225,0.01946,0.175,0.15\n"
    "0.5,50.1,300,0.0251,0.175,0.15\n0.7,60.3,300,0.0281,0.175,0.15\n";

/// `base` with `flag`'s value replaced by `value` (appended when absent).
std::vector<std::string> with(std::vector<std::string> base, const std::string& flag, const std::string& value) {
  const auto it = std::find(base.begin(), base.end(), flag);
  if (it != base.end() && it + 1 != base.end()) {
    *(it + 1) = value;
  } else {
    base.push_back(flag);
    base.push_back(value);
  }
  return base;
}
std::vector<std::string> without(std::vector<std::string> base, const std::string& flag) {
  const auto it = std::find(base.begin(), base.end(), flag);
  if (it != base.end()) base.erase(it, it + 2);
  return base;
}
std::vector<std::string> plus(std::vector<std::string> base, std::vector<std::string> more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

// The valid invocations the cases start from.
const std::vector<std::string> kWheel{"--soil", "B", "--radius", "0.175", "--width", "0.15",
                                      "--slip", "0.2", "--load", "100", "--out", "{dir}/out.csv"};
const std::vector<std::string> kLoads{"--curves", "{data}/curves/thesis_soilA_slip60.csv", "--total-load", "1424.7"};
const std::vector<std::string> kIdentify{"--csv", "{data}/experiments/synthetic_tableA1_rcp.csv", "--prior",
                                         "{data}/soils/tableA_1.toml", "--out", "{dir}/fit", "--starts", "1",
                                         "--quiet"};
const std::vector<std::string> kSynthetic{"--soil", "{data}/soils/B.toml", "--out", "{dir}/e.csv"};
const std::vector<std::string> kDescribe{"tiny.toml"};
// A 10 ms run without the start-up phase (the start named, so that the cases
// do not depend on the default start): every option is checked before it.
const std::vector<std::string> kSim{"--rover", "{data}/rovers/rcp.toml", "--soil", "A", "--duration", "0.01",
                                    "--start", "settle", "--settle", "0", "--out", "{dir}/out"};

/// One study's parameters used by its cases.
struct StudyParams {
  std::string name;
  std::string number;     ///< a numeric parameter (nan, inf, 1e308 and -1e308 are all out of its range)
  std::string positive;   ///< a parameter with a positive lower bound (1e-300 below it), "" if none
  std::string file_text;  ///< a soil or rover name parameter, "" if none
  std::string missing_file = "no_such_file";  ///< its value naming a missing file
};

const std::vector<StudyParams> kStudies{
    {"actuator_design", "actuator_force", "step_height", "rover"},
    {"alpha_optimum", "accelerations", "alpha_bounds", "rovers"},
    {"alpha_sweep", "alphas", "alphas", "rover"},
    {"com_optimum", "accelerations", "", "rovers"},
    {"com_sweep", "slip", "omega", "rover"},
    {"fd_vs_fn", "wheel_radius", "wheel_width", "soils"},
    {"juno_configurations", "shift", "omega", "rover"},
    {"multipass_fig447", "duration", "wheel_radius", "soil"},
    {"multipass_optimum", "wheel_radius", "max_wheel_load", "soils", "no_such_file,B"},
    {"radius_sweep", "radii", "radii", "rover"},
    {"calibrate_rcp", "weights", "omega", "soil"},
    {"nfd_slope_slip", "payload_x", "omega", "soil"},
    {"max_slope_vs_nfd", "payload_x", "omega", "soil"},
    {"rcp_design_optimum", "slope_deg", "slope_tolerance_deg", "soil"},
    {"step_climbing", "bogie_torques", "resolution", "rover"},
    {"bogie_torque_slopes", "torques", "duration", "rover"},
    {"online_actuation", "torques", "duration", "soil"},
    {"dbp_experiments", "exp4_torques", "body_velocity", "soil"},
    {"rcp_alpha_sweep", "slope_deg", "dynamic_duration_s", "soil"},
    {"rcp_radius_sweep", "slope_deg", "dynamic_duration_s", "rover"},
    {"rcp_com_sweep", "slope_deg", "dynamic_duration_s", "soil"},
    {"kphi_effect", "payload_x", "omega", "soils", "table4_8_slope1,table4_8_slope2,no_such_file"},
    {"payload_effect", "payload_x", "omega", "soil"},
    {"multipass_rover", "payload_x", "omega", "soil"},
    {"uncertain_design", "slope_deg", "slope_tolerance_deg", "rover"},
    {"multipass_realized", "total_load", "total_load", "rover"},
    {"example_sinkage", "slip", "", "soils"},
    {"example_quadrature", "sleep_ms", "", ""},
};

/// A value as part of a test name: 1e-300 -> 1em300, -0.175 -> m0p175.
std::string label(const std::string& v) {
  if (v.empty()) return "empty";
  std::string out;
  for (char ch : v) out += ch == '-' ? std::string("m") : ch == '.' ? std::string("p") : ch == '+' ? std::string("plus")
                           : std::isalnum(static_cast<unsigned char>(ch)) ? std::string(1, ch) : std::string("_");
  return out.size() > 24 ? out.substr(0, 24) : out;
}

std::vector<Case> allCases() {
  std::vector<Case> cs;
  auto add = [&](const std::string& tool, const std::string& label, std::vector<std::string> args,
                 const std::string& expect, std::vector<FileSpec> files = {}) {
    cs.push_back({tool + "_" + label, tool, std::move(args), expect, std::move(files)});
  };
  const std::string long_name(300, 'x');  // over NAME_MAX (255)

  // ---- single_wheel ----------------------------------------------------------
  for (const auto& [flag, values] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"--radius", {"inf", "nan", "1e308", "1e-300", "-0.175", "0", "1e309", "abc"}},
           {"--width", {"inf", "nan", "1e308", "1e-300", "-0.15"}},
           {"--load", {"inf", "nan", "1e308", "1e-300", "-100", "100,nan", "100,,200", ""}},
           {"--slip", {"nan", "2", "-1.5", "inf", "0.2;0.3"}},
           {"--passes", {"0", "101", "100000", "1.5", "nan"}},
           {"--grouser", {"-0.01", "nan", "1e308"}},
           {"--model", {"bekker2"}},
       }) {
    for (const auto& v : values) add("single_wheel", flag.substr(2) + "_" + label(v), with(kWheel, flag, v), flag);
  }
  add("single_wheel", "threads_flag", plus(kWheel, {"--threads", "100000"}), "--threads");
  add("single_wheel", "missing_radius", without(kWheel, "--radius"), "--radius");
  add("single_wheel", "soil_missing", with(kWheel, "--soil", "no_such_soil"), "no_such_soil");
  add("single_wheel", "soil_is_directory", with(kWheel, "--soil", "{dir}/sdir"), "sdir", {directory("sdir")});
  const std::vector<std::tuple<std::string, std::string, std::string, std::string>> soil_faults{
      {"missing_K", "K = 0.015", "", "'K'"},
      {"unknown_key", "K = 0.015", "K = 0.015\nk_phii = 1.0", "k_phii"},
      {"non_number", "c = 220.0", "c = \"much\"", "'c'"},
      {"nan_value", "k_phi = 820000.0", "k_phi = nan", "k_phi"},
      {"inf_value", "k_phi = 820000.0", "k_phi = inf", "k_phi"},
      {"huge_value", "k_phi = 820000.0", "k_phi = 1e308", "k_phi"},
      {"negative_K", "K = 0.015", "K = -0.015", "'K'"},
      {"zero_n", "n = 1.0", "n = 0.0", "'n'"},
      {"phi_90", "phi_deg = 33.1", "phi_deg = 90.0", "phi_deg"},
      {"negative_c", "c = 220.0", "c = -220.0", "'c'"},
      {"syntax", "K = 0.015", "K = = 0.015", "soil.toml"},
      {"duplicate_key", "K = 0.015", "K = 0.015\nK = 0.02", "soil.toml"},
      {"huge_K", "K = 0.015", "K = 1e308", "'K'"},
      {"n_tiny", "n = 1.0", "n = 1e-300", "'n'"},
      {"n_huge", "n = 1.0", "n = 7.0", "'n'"},
      {"K_tiny", "K = 0.015", "K = 1e-6", "'K'"},
      {"K_y_huge", "K = 0.015", "K = 0.015\nK_y = 2.0", "K_y"},
      {"K_y_negative", "K = 0.015", "K = 0.015\nK_y = -0.01", "K_y"},
      {"K_y_nan", "K = 0.015", "K = 0.015\nK_y = nan", "K_y"},
      {"pressure_modulus_negative", "k_c = 1400.0", "k_c = -200000.0", "k_c"},
  };
  for (const auto& [label, from, to, expect] : soil_faults)
    add("single_wheel", "soil_" + label, with(kWheel, "--soil", "{dir}/soil.toml"), expect,
        {soil("soil.toml", {{from, to}})});
  add("single_wheel", "soil_empty", with(kWheel, "--soil", "{dir}/soil.toml"), "soil.toml", {file("soil.toml", "")});
  add("single_wheel", "out_under_a_file", with(kWheel, "--out", "{dir}/afile/out.csv"), "--out", {file("afile", "x")});
  add("single_wheel", "out_name_too_long", with(kWheel, "--out", "{dir}/" + long_name), "--out");
  add("single_wheel", "out_is_directory", with(kWheel, "--out", "{dir}/odir"), "--out", {directory("odir")});
  add("single_wheel", "out_unwritable", with(kWheel, "--out", "/proc/rover_badinput/out.csv"), "rover_badinput");
  add("single_wheel", "out_names_directory", with(kWheel, "--out", "{dir}/odir/"), "--out");

  // ---- optimize_loads --------------------------------------------------------
  {
    for (const std::string v : {"nan", "inf", "1e308", "-1424.7", "0", "1e-300", "abc"})
      add("optimize_loads", "total_load_" + label(v), with(kLoads, "--total-load", v), "--total-load");
  }
  add("optimize_loads", "solver_unknown", plus(kLoads, {"--solver", "newton"}), "--solver");
  add("optimize_loads", "threads_flag", plus(kLoads, {"--threads", "100000"}), "--threads");
  add("optimize_loads", "curves_missing", with(kLoads, "--curves", "{dir}/none.csv"), "none.csv");
  add("optimize_loads", "curves_is_directory", with(kLoads, "--curves", "{dir}/cdir"), "cdir", {directory("cdir")});
  const std::vector<std::tuple<std::string, std::string, std::string>> curve_faults{
      {"missing_column", "wheel,c0,c1,c2\nfront,0.2,0.25,-0.00016\n", "multiplicity"},
      {"unknown_column", "wheel,multiplicity,c0,c1,c2,colour\nfront,2,0.2,0.25,-0.00016,red\n", "colour"},
      {"gap_in_coefficients", "wheel,multiplicity,c0,c2\nfront,2,0.2,-0.00016\n", "c"},
      {"non_number", kCurvesHeader + "front,2,abc,0.25,-0.00016,0,600\n", "c0"},
      {"nan_coefficient", kCurvesHeader + "front,2,nan,0.25,-0.00016,0,600\n", "c0"},
      {"inf_coefficient", kCurvesHeader + "front,2,0.2,inf,-0.00016,0,600\n", "c1"},
      {"multiplicity_zero", kCurvesHeader + "front,0,0.2,0.25,-0.00016,0,600\n", "multiplicity"},
      {"multiplicity_fraction", kCurvesHeader + "front,1.5,0.2,0.25,-0.00016,0,600\n", "multiplicity"},
      {"multiplicity_huge", kCurvesHeader + "front,1e12,0.2,0.25,-0.00016,0,600\n", "multiplicity"},
      {"repeated_wheel", kCurvesHeader + kCurveRows + "front,2,0.2,0.25,-0.00016,0,600\n", "front"},
      {"empty_wheel_name", kCurvesHeader + ",2,0.2,0.25,-0.00016,0,600\n", "wheel"},
      {"crossed_bounds", kCurvesHeader + "front,2,0.2,0.25,-0.00016,600,0\n", "load"},
      {"negative_bound", kCurvesHeader + "front,2,0.2,0.25,-0.00016,-5,600\n", "min_load_N"},
      {"no_rows", kCurvesHeader, "curves.csv"},
      {"empty_file", "", "curves.csv"},
      {"short_row", kCurvesHeader + "front,2,0.2,0.25\n", "curves.csv"},
      {"long_row", kCurvesHeader + "front,2,0.2,0.25,-0.00016,0,600,7\n", "curves.csv"},
  };
  for (const auto& [label, text, expect] : curve_faults)
    add("optimize_loads", "curves_" + label, with(kLoads, "--curves", "{dir}/curves.csv"), expect,
        {file("curves.csv", text)});

  // ---- identify_soil ---------------------------------------------------------
  for (const auto& [flag, values] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"--starts", {"1e9", "0", "-1", "1000000000"}},
           {"--threads", {"100000", "0", "-2"}},
           {"--max-iterations", {"0", "-5"}},
           {"--sinkage-weight", {"nan", "-1", "inf"}},
           {"--radius", {"inf", "nan", "1e308", "-0.175", "1e-300"}},
           {"--width", {"inf", "nan", "1e308", "0"}},
           {"--loss", {"quadratic", "huber:nan", "huber:-1", "cauchy:", "huber:inf"}},
           {"--fit", {"k_phi,mass", "", "k_phi,k_phi"}},
           {"--bound", {"k_phi:1e6:1e5", "k_phi:nan:1e7", "mass:0:1", "k_phi:1e5"}},
       }) {
    for (const auto& v : values) add("identify_soil", label(flag.substr(2)) + "_" + label(v), with(kIdentify, flag, v), flag);
  }
  add("identify_soil", "prior_missing", with(kIdentify, "--prior", "{dir}/none.toml"), "none.toml");
  add("identify_soil", "prior_bad_soil", with(kIdentify, "--prior", "{dir}/soil.toml"), "'K'",
      {soil("soil.toml", {{"K = 0.015", "K = 0"}})});
  add("identify_soil", "csv_missing", with(kIdentify, "--csv", "{dir}/none.csv"), "none.csv");
  add("identify_soil", "csv_is_directory", with(kIdentify, "--csv", "{dir}/cdir"), "cdir", {directory("cdir")});
  const std::vector<std::tuple<std::string, std::string, std::string, std::string>> csv_faults{
      {"slip_out_of_range", "0.05,-9.757", "2.5,-9.757", "slip"},
      {"slip_nan", "0.05,-9.757", "nan,-9.757", "slip"},
      {"zero_load", "0.05,-9.757,150", "0.05,-9.757,0", "normal_load_N"},
      {"inf_load", "0.05,-9.757,150", "0.05,-9.757,inf", "normal_load_N"},
      {"huge_pull", "0.05,-9.757", "0.05,1e309", "drawbar_pull_N"},
      {"sinkage_beyond_radius", "0.01397,0.175", "0.5,0.175", "sinkage_m"},
      {"negative_sinkage", "0.01397,0.175", "-0.01,0.175", "sinkage_m"},
      {"zero_radius", "0.01397,0.175", "0.01397,0", "wheel_radius_m"},
      {"non_number", "0.05,-9.757", "five,-9.757", "slip"},
      {"short_row", "0.05,-9.757,150,0.01397,0.175,0.15\n", "0.05,-9.757\n", "csv"},
  };
  for (const auto& [label, from, to, expect] : csv_faults)
    add("identify_soil", "csv_" + label, with(kIdentify, "--csv", "{dir}/data.csv"), expect,
        {file("data.csv", kExperiments, {{from, to}})});
  add("identify_soil", "csv_missing_column", with(kIdentify, "--csv", "{dir}/data.csv"), "normal_load_N",
      {file("data.csv", "slip,drawbar_pull_N,wheel_radius_m,wheel_width_m\n0.2,16,0.175,0.15\n")});
  add("identify_soil", "csv_unknown_column", with(kIdentify, "--csv", "{dir}/data.csv"), "colour",
      {file("data.csv", "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m,colour\n0.2,16,150,0.175,0.15,red\n")});
  add("identify_soil", "csv_header_only", with(kIdentify, "--csv", "{dir}/data.csv"), "data.csv",
      {file("data.csv", "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m\n")});
  add("identify_soil", "csv_weight_zero", with(kIdentify, "--csv", "{dir}/data.csv"), "weight",
      {file("data.csv", "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m,weight\n0.2,16,150,0.175,0.15,0\n")});
  add("identify_soil", "csv_pass_zero", with(kIdentify, "--csv", "{dir}/data.csv"), "pass",
      {file("data.csv", "slip,drawbar_pull_N,normal_load_N,wheel_radius_m,wheel_width_m,pass\n0.2,16,150,0.175,0.15,0\n")});
  add("identify_soil", "out_is_a_file", with(kIdentify, "--out", "{dir}/afile"), "--out", {file("afile", "x")});
  add("identify_soil", "out_under_a_file", with(kIdentify, "--out", "{dir}/afile/fit"), "--out", {file("afile", "x")});
  add("identify_soil", "out_name_too_long", with(kIdentify, "--out", "{dir}/" + long_name), "--out");
  add("identify_soil", "out_unwritable", with(kIdentify, "--out", "/proc/rover_badinput/fit"), "--out");

  // ---- realize_loads, sample_soils (issue 17) -------------------------------------
  {
    const std::vector<std::string> kRealize{"--rover", "{data}/rovers/rcp.toml", "--soil", "{data}/soils/A.toml",
                                            "--slip", "0.6", "--target", "152.7,270.3,289.4", "--dynamic-duration", "0"};
    for (const std::string v : {"nan", "inf", "1.5", "-0.1"})
      add("realize_loads", "slip_" + label(v), with(kRealize, "--slip", v), "--slip");
    for (const std::string v : {"100,nan", "1e308,1,1", "100,200", "100,,200", "-5,1,1"})
      add("realize_loads", "target_" + label(v), with(kRealize, "--target", v), "target");
    add("realize_loads", "rover_missing", with(kRealize, "--rover", "{dir}/none.toml"), "none.toml");
    add("realize_loads", "variable_unknown", plus(kRealize, {"--variables", "no_such_parameter"}), "no_such_parameter");
    add("realize_loads", "variable_bounds", plus(kRealize, {"--variables", "bogie_torque_Nm:-500:0"}), "bogie_torque_Nm");
    const std::vector<std::string> kSample{"--fit", "{dir}/fit", "--out", "{dir}/out"};
    add("sample_soils", "fit_missing", kSample, "fit");
    add("sample_soils", "samples_0", plus(kSample, {"--samples", "0"}), "--samples");
    add("sample_soils", "covariance_scale_nan", plus(kSample, {"--covariance-scale", "nan"}), "--covariance-scale");
    add("sample_soils", "out_under_a_file", {"--fit", "{dir}/fit", "--out", "{dir}/afile/out"}, "--out",
        {file("afile", "x")});
  }

  // ---- make_synthetic_experiments ----------------------------------------------
  for (const auto& [flag, values] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"--radius", {"inf", "nan", "1e308", "1e-300", "-1"}},
           {"--width", {"inf", "nan", "1e308", "1e-300"}},
           {"--points", {"0", "-3", "1000000000", "1.5"}},
           {"--slip-range", {"0.9:0.05", "0:2", "nan:0.5", "0.5", "a:b"}},
           {"--loads", {"150,nan", "-150", "inf", "1e308", "1e-300", "150,,300"}},
           {"--dbp-noise", {"nan", "-2", "inf", "1e308"}},
           {"--sinkage-noise", {"nan", "-0.001", "1e308"}},
           {"--seed", {"-1", "abc"}},
       }) {
    for (const auto& v : values)
      add("make_synthetic_experiments", label(flag.substr(2)) + "_" + label(v), with(kSynthetic, flag, v), flag);
  }
  add("make_synthetic_experiments", "soil_missing", with(kSynthetic, "--soil", "no_such_soil"), "no_such_soil");
  add("make_synthetic_experiments", "soil_nan", with(kSynthetic, "--soil", "{dir}/soil.toml"), "'c'",
      {soil("soil.toml", {{"c = 220.0", "c = nan"}})});
  add("make_synthetic_experiments", "out_under_a_file", with(kSynthetic, "--out", "{dir}/afile/e.csv"), "--out",
      {file("afile", "x")});
  add("make_synthetic_experiments", "out_is_directory", with(kSynthetic, "--out", "{dir}/odir"), "--out",
      {directory("odir")});
  add("make_synthetic_experiments", "out_name_too_long", with(kSynthetic, "--out", "{dir}/" + long_name), "--out");
  add("make_synthetic_experiments", "out_unwritable", with(kSynthetic, "--out", "/proc/rover_badinput/e.csv"),
      "rover_badinput");

  // ---- rover_describe ----------------------------------------------------------
  const std::string tiny = rover::test::kTinyRover;
  const std::vector<std::tuple<std::string, std::vector<std::pair<std::string, std::string>>, std::string>>
      rover_faults{
          {"unknown_field", {{"mass = 10.0\n", "mass = 10.0\ncolour = \"red\"\n"}}, "colour"},
          {"missing_bodies",
           {{"[[bodies]]\nname = \"chassis\"\nmass = 10.0\ncom = [0.1, 0.5, 0.05]\ninertia = [1.0, 1.2, 1.5]\n", ""}},
           "chassis"},
          {"disconnected_body",
           {{"[[joints]]\nname = \"bogie\"\ntype = \"revolute\"\nparent = \"chassis\"\nchild = \"rear_bogie\"\n"
             "point = [-0.5, 0.3, 0.0]\naxis = [1.0, 0.0, 0.0]\n",
             ""}},
           "rear_bogie"},
          {"zero_mass", {{"mass = 10.0", "mass = 0.0"}}, "mass"},
          {"negative_mass", {{"mass = 10.0", "mass = -10.0"}}, "mass"},
          {"nan_mass", {{"mass = 10.0", "mass = nan"}}, "mass"},
          {"inertia_not_positive", {{"inertia = [1.0, 1.2, 1.5]", "inertia = [1.0, -1.2, 1.5]"}}, "inertia"},
          {"inertia_triangle", {{"inertia = [1.0, 1.2, 1.5]", "inertia = [1.0, 1.0, 5.0]"}}, "inertia"},
          {"inertia_inf", {{"inertia = [1.0, 1.2, 1.5]", "inertia = [1.0, inf, 1.5]"}}, "inertia"},
          {"box_overflow", {{"size = [0.1, 0.1, 0.8]", "size = [1e200, 0.1, 0.8]"}}, "shape"},
          {"zero_axis", {{"axis = [1.0, 0.0, 0.0]\n", "axis = [0.0, 0.0, 0.0]\n"}}, "axis"},
          {"wheel_off_ground", {{"center = [0.5, 0.2, -0.4]", "center = [0.5, 0.3, -0.4]"}}, "center"},
          {"wheel_radius_huge", {{"radius = 0.2\nwidth = 0.1\nmass = 1.0\n\n[[wheels]]\nname = \"w_fr\"",
                                  "radius = 1e308\nwidth = 0.1\nmass = 1.0\n\n[[wheels]]\nname = \"w_fr\""}},
           "w_fl"},
          {"joint_missing_body", {{"child = \"rear_bogie\"", "child = \"rear_boggie\""}}, "rear_boggie"},
          {"duplicate_name", {{"name = \"w_fr\"", "name = \"w_fl\""}}, "w_fl"},
          {"parameter_default_outside", {{"default = 0.3", "default = 0.7"}}, "default"},
          {"parameter_drives_nothing", {{"drives = [\"payloads.p.x\"]", "drives = [\"payloads.q.x\"]"}}, "payloads.q"},
          {"syntax", {{"mass = 10.0", "mass = = 10.0"}}, "tiny.toml"},
          {"missing_soil", {{"source = \"test\"\n", "source = \"test\"\n[scenario]\nsoil = \"no_such.toml\"\n"}},
           "no_such"},
          // Joint limits (the revolute `bogie` joint, axis x; the root joint is free).
          {"stop_lo_ge_hi",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [10.0, -10.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_nan",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [nan, 10.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_design_pose_outside",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [5.0, 10.0]\nstop_stiffness = 1e4\n"}},
           "design pose"},
          {"stop_zero_stiffness",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = 0.0\n"}},
           "stop_stiffness"},
          {"stop_inf_stiffness",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = inf\n"}},
           "stop_stiffness"},
          {"stop_negative_damping",
           {{"axis = [1.0, 0.0, 0.0]\n",
             "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = 1e4\nstop_damping = -5.0\n"}},
           "stop_damping"},
          {"stop_on_free_joint",
           {{"type = \"free\"\n", "type = \"free\"\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = 1e4\n"}},
           "revolute"},
          {"stop_negative_stiffness",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = -1e4\n"}},
           "stop_stiffness"},
          {"stop_nan_stiffness",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = nan\n"}},
           "stop_stiffness"},
          {"stop_equal_limits",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [0.0, 0.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_inf_limit",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-inf, 10.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_limit_180",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-180.0, 10.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_limit_beyond_turn",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 400.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_one_limit",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [10.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_three_limits",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 0.0, 10.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_limits_text",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = \"wide\"\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_limits_scalar",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = 10.0\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_without_stiffness",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\n"}},
           "stop_stiffness"},
          {"stop_stiffness_without_limits",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nstop_stiffness = 1e4\n"}},
           "limits_deg"},
          {"stop_damping_only",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nstop_damping = 5.0\n"}},
           "limits_deg"},
          {"stop_nan_damping",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = 1e4\nstop_damping = nan\n"}},
           "stop_damping"},
          {"stop_inf_damping",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = 1e4\nstop_damping = inf\n"}},
           "stop_damping"},
          {"stop_on_prismatic_joint",
           {{"type = \"revolute\"\nparent = \"chassis\"\nchild = \"rear_bogie\"", "type = \"prismatic\"\nparent = \"chassis\"\nchild = \"rear_bogie\""}, {"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimits_deg = [-10.0, 10.0]\nstop_stiffness = 1e4\n"}},
           "revolute"},
          {"stop_misspelt_field",
           {{"axis = [1.0, 0.0, 0.0]\n", "axis = [1.0, 0.0, 0.0]\nlimit_deg = [-10.0, 10.0]\nstop_stiffness = 1e4\n"}},
           "limit_deg"},
      };
  for (const auto& [label, edits, expect] : rover_faults)
    add("rover_describe", label, kDescribe, expect, {file("tiny.toml", tiny, edits)});
  const FileSpec tiny_file = file("tiny.toml", tiny);
  add("rover_describe", "unknown_parameter", plus(kDescribe, {"--set", "wheelbase=1"}), "wheelbase", {tiny_file});
  add("rover_describe", "set_malformed", plus(kDescribe, {"--set", "px"}), "px", {tiny_file});
  add("rover_describe", "set_nan", plus(kDescribe, {"--set", "px=nan"}), "px", {tiny_file});
  add("rover_describe", "set_out_of_range", plus(kDescribe, {"--set", "px=1e308"}), "px", {tiny_file});
  add("rover_describe", "set_not_a_number", plus(kDescribe, {"--set", "px=left"}), "px", {tiny_file});
  add("rover_describe", "unknown_configuration", plus(kDescribe, {"--configuration", "sport"}), "sport", {tiny_file});
  add("rover_describe", "file_missing", {"{dir}/none.toml"}, "none.toml");
  add("rover_describe", "file_is_directory", {"{dir}/rdir"}, "rdir", {directory("rdir")});
  add("rover_describe", "file_empty", kDescribe, "tiny.toml", {file("tiny.toml", "")});
  add("rover_describe", "no_file", {}, "file");

  // ---- the studies -------------------------------------------------------------
  const FileSpec bad_config = file("bad.toml", "slip = [\n");
  const FileSpec unknown_config = file("unknown.toml", "no_such_parameter = 1.0\n");
  for (const auto& s : kStudies) {
    const std::vector<std::string> base{"--out", "{dir}/out", "--quiet"};
    add(s.name, "threads_100000", plus(base, {"--threads", "100000"}), "--threads");
    add(s.name, "threads_0", plus(base, {"--threads", "0"}), "--threads");
    add(s.name, "set_unknown", plus(base, {"--set", "no_such_parameter=1"}), "no_such_parameter");
    add(s.name, "set_malformed", plus(base, {"--set", s.number}), s.number);
    add(s.name, "set_nan", plus(base, {"--set", s.number + "=nan"}), s.number);
    add(s.name, "set_inf", plus(base, {"--set", s.number + "=inf"}), s.number);
    add(s.name, "set_huge", plus(base, {"--set", s.number + "=1e308"}), s.number);
    add(s.name, "set_minus_huge", plus(base, {"--set", s.number + "=-1e308"}), s.number);
    if (!s.positive.empty()) add(s.name, "set_tiny", plus(base, {"--set", s.positive + "=1e-300"}), s.positive);
    if (!s.file_text.empty())
      add(s.name, "set_missing_file", plus(base, {"--set", s.file_text + "=" + s.missing_file}), "no_such_file");
    add(s.name, "config_malformed", plus(base, {"--config", "{dir}/bad.toml"}), "bad.toml", {bad_config});
    add(s.name, "config_unknown_key", plus(base, {"--config", "{dir}/unknown.toml"}), "no_such_parameter",
        {unknown_config});
    add(s.name, "config_is_directory", plus(base, {"--config", "{dir}/cdir"}), "cdir", {directory("cdir")});
    add(s.name, "config_missing", plus(base, {"--config", "{dir}/none.toml"}), "none.toml");
    add(s.name, "out_under_a_file", {"--out", "{dir}/afile/out", "--quiet"}, "--out", {file("afile", "x")});
    add(s.name, "out_name_too_long", {"--out", "{dir}/" + long_name, "--quiet"}, "--out");
    add(s.name, "out_directory_where_results_go", base, "results.csv", {directory("out/results.csv")});
    add(s.name, "shard_invalid", plus(base, {"--shard", "3/2"}), "--shard");
  }
  add("studies", "unknown_flag", {"--bogus"}, "--bogus");
  add("studies_mpi", "no_study", {}, "study");
  add("studies_mpi", "unknown_study", {"no_such_study", "--out", "{dir}/out"}, "no_such_study");
  add("studies_mpi", "threads_100000", {"fd_vs_fn", "--out", "{dir}/out", "--threads", "100000"}, "--threads");
  add("studies_mpi", "set_nan", {"fd_vs_fn", "--out", "{dir}/out", "--set", "wheel_radius=nan"}, "wheel_radius");

  // ---- options added in sessions 4 and 5 ---------------------------------------
  // rover_sim (the start-up phase, the integrator and terrain options, the
  // description's joint stops through the simulator's reader).
  {
    for (const auto& [flag, values] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"--start", {"bogus", "", "quasi_static", "Settle"}},
             {"--settle", {"-1", "nan", "inf", "1e308", "-0.5", "abc"}},
             {"--settle-step", {"-0.001", "nan", "inf", "0", "1e308", "1", "1e-300"}},
             {"--step", {"0", "nan", "-0.001", "1"}},
             {"--duration", {"nan", "0", "1e308"}},
             {"--window", {"nan", "0"}},
             {"--sample", {"0", "inf"}},
             {"--max-iterations", {"0", "100000", "1.5"}},
             {"--corrector-tolerance", {"nan", "inf", "-1", "0", "1e-300", "1"}},
             {"--damping", {"-1", "nan", "1e308"}},
             {"--body-velocity", {"inf", "6", "nan"}},
             {"--speed-regularization", {"0", "nan", "2"}},
             {"--terrain", {"bogus", "slope:nan", "slope:90", "step:2", "step:", "heightfield:none.csv"}},
             {"--ground", {"mud"}},
         }) {
      std::string name = flag.substr(2);
      std::replace(name.begin(), name.end(), '-', '_');
      for (const auto& v : values) add("rover_sim", name + "_" + label(v), with(kSim, flag, v), flag);
    }
    add("rover_sim", "soil_missing", with(kSim, "--soil", "no_such_soil"), "no_such_soil");
    add("rover_sim", "soil_is_directory", with(kSim, "--soil", "{dir}/sdir"), "sdir", {directory("sdir")});
    add("rover_sim", "soil_nan", with(kSim, "--soil", "{dir}/soil.toml"), "k_phi",
        {soil("soil.toml", {{"k_phi = 820000.0", "k_phi = nan"}})});
    add("rover_sim", "soil_pressure_modulus_negative", with(kSim, "--soil", "{dir}/soil.toml"), "k_c",
        {soil("soil.toml", {{"k_c = 1400.0", "k_c = -200000.0"}})});
    add("rover_sim", "rover_missing", with(kSim, "--rover", "{dir}/none.toml"), "none.toml");
    add("rover_sim", "set_unknown", plus(kSim, {"--set", "no_such_parameter=1"}), "no_such_parameter");
    add("rover_sim", "set_nan", plus(kSim, {"--set", "payload_x_m=nan"}), "payload_x_m");
    add("rover_sim", "set_out_of_range", plus(kSim, {"--set", "side_bogie_pivot_y_m=0.9"}), "side_bogie_pivot_y_m");
    add("rover_sim", "configuration_unknown", plus(kSim, {"--configuration", "sport"}), "sport");
    add("rover_sim", "quasi_static_on_a_step", plus(with(kSim, "--terrain", "step:0.1"), {"--quasi-static"}),
        "--quasi-static");
    add("rover_sim", "no_out", without(kSim, "--out"), "--out");
    add("rover_sim", "out_under_a_file", with(kSim, "--out", "{dir}/afile/out"), "--out", {file("afile", "x")});
    add("rover_sim", "out_name_too_long", with(kSim, "--out", "{dir}/" + long_name), "--out");
    add("rover_sim", "out_history_is_directory", kSim, "history.csv", {directory("out/history.csv")});
    add("rover_sim", "unknown_flag", plus(kSim, {"--settle-start"}), "--settle-start");
    const std::string rcp = data("rovers/rcp.toml");
    const std::string stop = "stop_stiffness = 30000.0";
    add("rover_sim", "rover_stop_negative_stiffness", with(kSim, "--rover", "{dir}/rcp.toml"), "stop_stiffness",
        {file("rcp.toml", rcp, {{stop, "stop_stiffness = -30000.0"}})});
    add("rover_sim", "rover_stop_reversed", with(kSim, "--rover", "{dir}/rcp.toml"), "limits_deg",
        {file("rcp.toml", rcp, {{"limits_deg = [-40.0, 40.0]", "limits_deg = [40.0, -40.0]"}})});
  }

  // step_climbing: the model list, the bogie torque (T_g) and height lists and
  // the dynamic climb's options.
  {
    const std::vector<std::string> base{"--out", "{dir}/out", "--quiet"};
    for (const std::string v :
         {"models=bogus", "models=quasi_static,bogus", "models=", "models=quasi_static,,dynamic", "models=Dynamic",
          "models=quasi_static,dynamic,quasi_static",
          "bogie_torques=", "bogie_torques=0,nan", "bogie_torques=0,101", "bogie_torques=-1e9", "bogie_torques=0;5",
          "step_heights=0.1,nan", "step_heights=2", "step_heights=0", "step_heights=-0.1", "dynamic_step=0",
          "dynamic_step=nan", "dynamic_step=1", "dynamic_max_time=1", "dynamic_max_time=inf", "dynamic_max_time=1e9",
          "dynamic_required=3", "dynamic_required=-1", "dynamic_required=1.5", "dynamic_required=nan",
          "required_tolerance=0", "required_tolerance=nan", "required_tolerance=-1", "torque_limit=0",
          "gain=-100", "omega_ref=inf", "approach=-0.05", "beyond=nan", "resolution=0"}) {
      const std::string key = v.substr(0, v.find('='));
      add("step_climbing", "set_" + label(v), plus(base, {"--set", v}), key);
    }
    add("step_climbing", "rover_without_bogie_torque", plus(base, {"--set", "rover={dir}/tiny.toml"}),
        "bogie_torque_Nm", {file("tiny.toml", rover::test::kTinyRover)});
  }

  // calibrate_rcp: validity (min_load_fraction, max_pitch_deg, penalty), the
  // free parameters with their start inside the file's bounds (the side-bogie
  // pivot height 0.30-0.60 m), the optimizer and the slope search.
  {
    const std::vector<std::string> base{"--out", "{dir}/out", "--quiet"};
    for (const std::string v :
         {"min_load_fraction=nan", "min_load_fraction=-0.1", "min_load_fraction=inf", "min_load_fraction=2",
          "penalty=-1", "penalty=nan", "penalty=inf", "penalty=1e308", "max_pitch_deg=0", "max_pitch_deg=nan",
          "max_pitch_deg=91", "weights=1,1,1,-1", "weights=1,1,nan,1", "algorithm=bfgs", "grid=medium",
          "max_evaluations=0", "max_evaluations=1.5", "x_tolerance=0", "f_tolerance=-1", "initial_step=0",
          "rest_duration=0.1", "slope_parallel=0", "slope_tolerance=0", "slip_limit=1", "slope12_deg=nan",
          "start=0,0.2,0.6,nan"}) {
      const std::string key = v.substr(0, v.find('='));
      add("calibrate_rcp", "set_" + label(v), plus(base, {"--set", v}), key);
    }
    add("calibrate_rcp", "free_unknown", plus(base, {"--set", "free=no_such_parameter", "--set", "start=0"}),
        "no_such_parameter");
    add("calibrate_rcp", "start_count", plus(base, {"--set", "free=main_com_x_m"}), "start");
    add("calibrate_rcp", "weights_count", plus(base, {"--set", "weights=1,1,1"}), "weights");
    add("calibrate_rcp", "pivot_height_above_bounds", plus(base, {"--set", "start=0,0.2,0.6,0.9"}),
        "side_bogie_pivot_y_m");
    add("calibrate_rcp", "pivot_height_below_bounds", plus(base, {"--set", "start=0,0.2,0.6,0.1"}),
        "side_bogie_pivot_y_m");
    add("calibrate_rcp", "pivot_x_outside_bounds",
        plus(base, {"--set", "free=side_bogie_pivot_x_m", "--set", "start=0.6"}), "side_bogie_pivot_x_m");
    add("calibrate_rcp", "slope_bracket_reversed", plus(base, {"--set", "slope_lo=20", "--set", "slope_hi=10"}),
        "slope_lo");
    add("calibrate_rcp", "soil_slope12_missing", plus(base, {"--set", "soil_slope12=no_such_file"}), "no_such_file");
  }

  // The other studies' parameters of sessions 4 and 5.
  {
    const std::vector<std::string> base{"--out", "{dir}/out", "--quiet"};
    const std::vector<std::pair<std::string, std::string>> sets{
        {"multipass_fig447", "cases=first_pass,first_pass"},
        {"rcp_design_optimum", "dynamic_local_evals=-1"},
        {"rcp_design_optimum", "dynamic_starts=0"},
        {"rcp_design_optimum", "dynamic_slope_tolerance_deg=0"},
        {"rcp_design_optimum", "verify_max_slope=2"},
        {"multipass_rover", "oscillation_limit=nan"},
        {"rcp_design_optimum", "objective=bogus"},
        {"rcp_design_optimum", "variables=no_such_parameter"},
        {"rcp_design_optimum", "variables=payload_x_m:1:-1"},
        {"rcp_design_optimum", "variables=payload_x_m,payload_x_m"},
        {"uncertain_design", "question=bogus"},
        {"uncertain_design", "alternative=payload_x_m"},
        {"uncertain_design", "alternative=no_such_parameter=1"},
        {"uncertain_design", "alternative=payload_x_m=nan"},
        {"uncertain_design", "samples=1"},
        {"uncertain_design", "covariance_scale=nan"},
        {"uncertain_design", "variables=no_such_parameter"},
        {"uncertain_design", "fit=no_such_file"},
        {"payload_effect", "model=bogus"},
        {"payload_effect", "payload_masses=22.5,50"},
        {"payload_effect", "oscillation_limit=nan"},
        {"payload_effect", "low_slip=1"},
        {"kphi_effect", "model=bogus"},
        {"kphi_effect", "slope_angles=10,9.3"},
        {"kphi_effect", "slope1_limit=nan"},
        {"multipass_rover", "dynamic=2"},
        {"multipass_rover", "bogie_torques=0,1e9"},
        {"rcp_alpha_sweep", "design=no_such_parameter=1"},
        {"rcp_alpha_sweep", "torque_speed_m_s=0"},
        {"rcp_alpha_sweep", "dynamic_points=-1"},
        {"rcp_alpha_sweep", "values=nan"},
        {"rcp_radius_sweep", "values=0.175,inf"},
        {"rcp_com_sweep", "dynamic_duration_s=0.5"},
        {"multipass_realized", "target_source=bogus"},
        {"multipass_realized", "slips=0.5"},
        {"multipass_realized", "variables=no_such_parameter"},
        {"multipass_realized", "starts=0"},
        {"multipass_realized", "dynamic_duration=-1"},
        {"dbp_experiments", "experiments=5"},
        {"dbp_experiments", "experiments=1,1"},
        {"dbp_experiments", "exp4_torques=16"},
        {"dbp_experiments", "quasi_static=maybe"},
        {"online_actuation", "stage_starts=1,4,8"},
        {"online_actuation", "stage_starts=0,8,4"},
        {"online_actuation", "configuration=Sport_Config"},
        {"bogie_torque_slopes", "cases=4"},
        {"bogie_torque_slopes", "cases=1,1"},
        {"bogie_torque_slopes", "torques=0,20"},
        {"actuator_design", "placement=bogus"},
        {"actuator_design", "angle_min=70"},
        {"actuator_design", "actuator=no_such_actuator"},
        {"max_slope_vs_nfd", "slope_lo=20"},
        {"max_slope_vs_nfd", "rest_duration=0.1"},
    };
    for (const auto& [study, v] : sets) {
      // The message names the parameter, or the unknown name it was given.
      const std::string key = v.find("no_such") != std::string::npos ? "no_such" : v.substr(0, v.find('='));
      add(study, "set_" + label(v), plus(base, {"--set", v}), key);
    }
  }

  // realize_loads and sample_soils options.
  {
    const std::vector<std::string> kRealize{"--rover", "{data}/rovers/rcp.toml", "--soil", "{data}/soils/A.toml",
                                            "--slip", "0.6", "--target", "152.7,270.3,289.4", "--dynamic-duration", "0"};
    add("realize_loads", "starts_0", plus(kRealize, {"--starts", "0"}), "--starts");
    add("realize_loads", "starts_1000", plus(kRealize, {"--starts", "1000"}), "--starts");
    add("realize_loads", "tolerance_nan", plus(kRealize, {"--tolerance", "nan"}), "--tolerance");
    add("realize_loads", "tolerance_0", plus(kRealize, {"--tolerance", "0"}), "--tolerance");
    add("realize_loads", "dynamic_duration_m1", with(kRealize, "--dynamic-duration", "-1"), "--dynamic-duration");
    add("realize_loads", "dynamic_duration_inf", with(kRealize, "--dynamic-duration", "inf"), "--dynamic-duration");
    add("realize_loads", "seed_abc", plus(kRealize, {"--seed", "abc"}), "--seed");
    add("realize_loads", "soil_missing", with(kRealize, "--soil", "{dir}/none.toml"), "none.toml");
    add("realize_loads", "variables_duplicate", plus(kRealize, {"--variables", "payload_x_m,payload_x_m"}),
        "payload_x_m");
    add("realize_loads", "target_and_target_file", plus(kRealize, {"--target-file", "{dir}/loads.csv"}),
        "--target", {file("loads.csv", "wheel,normal_load_N\nfront,100\n")});
    const std::vector<std::string> kRealizeFile = plus(without(kRealize, "--target"), {"--target-file", "{dir}/loads.csv"});
    add("realize_loads", "target_file_missing", kRealizeFile, "loads.csv");
    add("realize_loads", "target_file_no_column", kRealizeFile, "normal_load_N",
        {file("loads.csv", "wheel,load\nfront,100\n")});
    add("realize_loads", "target_file_no_rows", kRealizeFile, "loads.csv", {file("loads.csv", "wheel,normal_load_N\n")});
    add("realize_loads", "target_file_nan", kRealizeFile, "normal_load_N",
        {file("loads.csv", "wheel,normal_load_N\nfront,nan\nmiddle,270\nrear,289\n")});
    add("realize_loads", "target_file_negative", kRealizeFile, "--target-file",
        {file("loads.csv", "wheel,normal_load_N\nfront,-5\nmiddle,270\nrear,289\n")});
    add("realize_loads", "no_target", without(kRealize, "--target"), "--target");
    const std::vector<std::string> kSample{"--fit", "{dir}/fit", "--out", "{dir}/out"};
    add("sample_soils", "samples_huge", plus(kSample, {"--samples", "10000000"}), "--samples");
    add("sample_soils", "covariance_scale_0", plus(kSample, {"--covariance-scale", "0"}), "--covariance-scale");
    add("sample_soils", "seed_abc", plus(kSample, {"--seed", "abc"}), "--seed");
  }

  // The new parameters through --config (TOML types), --merge / --shard of the
  // two studies, and chapter4_table.
  {
    const std::vector<std::string> base{"--out", "{dir}/out", "--quiet"};
    const std::vector<std::string> cfg = plus(base, {"--config", "{dir}/c.toml"});
    for (const auto& [study, lbl, text, expect] : std::vector<std::tuple<std::string, std::string, std::string, std::string>>{
             {"step_climbing", "models_bogus", "models = [\"bogus\"]\n", "models"},
             {"step_climbing", "models_number", "models = 1\n", "models"},
             {"step_climbing", "bogie_torques_empty", "bogie_torques = []\n", "bogie_torques"},
             {"step_climbing", "bogie_torques_nan", "bogie_torques = [0.0, nan]\n", "bogie_torques"},
             {"step_climbing", "dynamic_required_float", "dynamic_required = 1.5\n", "dynamic_required"},
             {"step_climbing", "dynamic_step_text", "dynamic_step = \"fast\"\n", "dynamic_step"},
             {"calibrate_rcp", "penalty_minus_inf", "penalty = -inf\n", "penalty"},
             {"calibrate_rcp", "min_load_fraction_nan", "min_load_fraction = nan\n", "min_load_fraction"},
             {"calibrate_rcp", "free_number", "free = [1, 2]\n", "free"},
             {"calibrate_rcp", "start_texts", "start = [\"a\", \"b\"]\n", "start"},
         })
      add(study, "config_" + lbl, cfg, expect, {file("c.toml", text)});
    for (const std::string study : {"step_climbing", "calibrate_rcp"}) {
      add(study, "merge_nothing", {"--merge", "--out", "{dir}/out", "--quiet"}, "merge", {directory("out")});
      add(study, "merge_with_set", {"--merge", "--out", "{dir}/out", "--quiet", "--set", "penalty=1"}, "--merge");
      add(study, "shard_0_of_0", plus(base, {"--shard", "0/0"}), "--shard");
      add(study, "shard_text", plus(base, {"--shard", "a/b"}), "--shard");
    }
    add("chapter4_table", "missing_dir", {"{dir}/none"}, "none");
    add("chapter4_table", "file_not_dir", {"{dir}/afile"}, "afile", {file("afile", "x")});
    add("chapter4_table", "empty_dir", {"{dir}/r"}, "thesis_comparison.csv", {directory("r")});
    add("chapter4_table", "two_arguments", {"{dir}/r", "{dir}/r"}, "argument", {directory("r")});
    add("chapter4_table", "csv_no_item_column", {"{dir}/r"}, "item", {file("r/st/thesis_comparison.csv", "garbage,x\n")});
    add("chapter4_table", "csv_short_row", {"{dir}/r"}, "thesis_comparison.csv",
        {file("r/st/thesis_comparison.csv", "a,b\n1\n")});
  }
  return cs;
}

// ---- running a case ----------------------------------------------------------

std::string substitute(std::string s, const fs::path& dir) {
  const std::map<std::string, std::string> vars{{"{dir}", dir.string()},
                                                {"{data}", (fs::path(ROVER_SOURCE_DIR) / "data").string()}};
  for (const auto& [k, v] : vars)
    for (std::size_t at; (at = s.find(k)) != std::string::npos;) s.replace(at, k.size(), v);
  return s;
}

struct Outcome {
  int status = -1;
  std::string out, err;
};

/// Runs bin/<tool> with `args` in `cwd`, stdout and stderr to files under
/// `logs`; kills it after `timeout` (a case must fail fast: it is checked
/// before anything is computed).
Outcome runIn(const std::string& tool, const std::vector<std::string>& args, const fs::path& cwd,
              const fs::path& logs, std::chrono::seconds timeout = std::chrono::seconds(60)) {
  const std::string exe = std::string(ROVER_BIN_DIR) + "/" + tool;
  const std::string out = (logs / "stdout").string(), err = (logs / "stderr").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  std::vector<std::string> argv{exe};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargs;
  for (auto& a : argv) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = -1;
  Outcome o;
  if (posix_spawn(&pid, exe.c_str(), &fa, nullptr, cargs.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  if (pid <= 0) return o;
  const auto t0 = std::chrono::steady_clock::now();
  int st = 0;
  while (::waitpid(pid, &st, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - t0 > timeout) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      o.err = "(killed after the timeout: the input was not rejected before computing)\n";
      o.status = 128 + SIGKILL;
      return o;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}

/// Every entry under `dir`: relative path -> "d" or "f:<content>".
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    s[rel] = e.is_directory() ? "d" : "f:" + slurp(e.path());
  }
  return s;
}

void makeFiles(const fs::path& dir, const std::vector<FileSpec>& files) {
  for (const auto& f : files) {
    const fs::path p = dir / f.path;
    if (f.directory) {
      fs::create_directories(p);
      continue;
    }
    fs::create_directories(p.parent_path());
    std::string text = f.text;
    for (const auto& [from, to] : f.edits) {
      const std::size_t at = text.find(from);
      ASSERT_NE(at, std::string::npos) << "the edit of " << f.path << " does not apply: " << from;
      text.replace(at, from.size(), to);
    }
    std::ofstream(p, std::ios::binary) << text;
  }
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsTwoWithOneLineOnStderrAndWritesNothing) {
  const Case& c = GetParam();
  rover::test::TestTempDir root("badinput");
  const fs::path cwd = root / "cwd", logs = root / "logs";
  fs::create_directories(cwd);
  fs::create_directories(logs);
  makeFiles(cwd, c.files);
  if (HasFatalFailure()) return;
  const auto before = snapshot(cwd);
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(substitute(a, cwd));
  const Outcome o = runIn(c.tool, args, cwd, logs);
  std::string shown;
  for (const auto& a : args) shown += " " + (a.size() > 80 ? a.substr(0, 77) + "..." : a);
  SCOPED_TRACE(c.tool + shown);
  EXPECT_EQ(o.status, 2) << "stderr: " << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "stderr: " << o.err;
  EXPECT_TRUE(!o.err.empty() && o.err.back() == '\n' && o.err.size() > 1) << "stderr: " << o.err;
  EXPECT_NE(o.err.find(c.expect), std::string::npos) << "the message does not name '" << c.expect << "': " << o.err;
  EXPECT_EQ(o.out, "");
  const auto after = snapshot(cwd);
  for (const auto& [path, what] : after)
    EXPECT_TRUE(before.count(path) && before.at(path) == what) << "written or changed: " << path;
  for (const auto& [path, what] : before) EXPECT_TRUE(after.count(path)) << "removed: " << path;
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(allCases()), caseName);

TEST(BadInputTable, HasAtLeast150CasesOverEveryToolAndStudy) {
  const auto cs = allCases();
  EXPECT_GE(cs.size(), 150u);
  std::map<std::string, int> per_tool;
  for (const auto& c : cs) ++per_tool[c.tool];
  for (const std::string t : {"single_wheel", "optimize_loads", "identify_soil", "make_synthetic_experiments",
                              "rover_describe", "rover_sim", "realize_loads", "sample_soils", "chapter4_table",
                              "studies", "studies_mpi"})
    EXPECT_GT(per_tool[t], 0) << t;
  // Every predefined study the index lists has cases.
  rover::test::TestTempDir root("badinput_index");
  const Outcome o = runIn("studies", {"--names"}, root.path(), root.path());
  ASSERT_EQ(o.status, 0) << o.err;
  std::istringstream in(o.out);
  int studies = 0;
  for (std::string name; std::getline(in, name);)
    if (!name.empty()) {
      ++studies;
      EXPECT_GE(per_tool[name], 10) << name;
    }
  EXPECT_GE(studies, 9);
}

/// The valid invocations the cases are variations of succeed, in the same
/// kind of scratch directory, so each case fails for its one fault.
TEST(BadInputBaseline, ValidInvocationsSucceed) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs{
      {"single_wheel", kWheel},       {"optimize_loads", kLoads},     {"identify_soil", kIdentify},
      {"make_synthetic_experiments", kSynthetic}, {"rover_describe", kDescribe}, {"rover_sim", kSim},
      {"single_wheel", with(kWheel, "--soil", "{dir}/soil.toml")}};
  for (const auto& [tool, base] : runs) {
    rover::test::TestTempDir root("badinput_baseline");
    const fs::path cwd = root / "cwd";
    fs::create_directories(cwd);
    makeFiles(cwd, {file("tiny.toml", rover::test::kTinyRover), soil("soil.toml", {})});
    std::vector<std::string> args;
    for (const auto& a : base) args.push_back(substitute(a, cwd));
    const Outcome o = runIn(tool, args, cwd, root.path());
    EXPECT_EQ(o.status, 0) << tool << ": " << o.err;
  }
}

}  // namespace
