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
                              "rover_describe", "studies", "studies_mpi"})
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
      {"make_synthetic_experiments", kSynthetic}, {"rover_describe", kDescribe},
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
