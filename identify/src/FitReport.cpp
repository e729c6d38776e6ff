#include "rover/identify/FitReport.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/core/Provenance.hpp"
#include "rover/identify/MeasurementModel.hpp"
#include "rover/terramechanics/SoilFile.hpp"

namespace rover::ident {

namespace {
using Json = nlohmann::ordered_json;
Json numberOrNull(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

const char* modelName(terra::StressModel m) {
  return m == terra::StressModel::WongReece ? "quasi-static wheel, Wong-Reece rear region (single_wheel default)"
                                            : "quasi-static wheel, Eq. (3.11) as printed";
}
}  // namespace

nlohmann::ordered_json fitJson(const FitResult& r, const FitOptions& options, const ExperimentSet& data,
                               const FitInputs& inputs) {
  using json = Json;
  json params = json::object();
  for (const auto& e : r.parameters) {
    json p;
    p["estimate"] = e.estimate;
    p["std_error"] = e.std_error ? json(*e.std_error) : json(nullptr);
    p["ci95"] = e.ci95 ? json::array({(*e.ci95)[0], (*e.ci95)[1]}) : json(nullptr);
    // ci95 is cut to the bounds; the linearized interval and the flag say whether it was.
    p["ci95_truncated"] = e.ci95_truncated;
    p["ci95_linearized"] =
        e.ci95_linearized ? json::array({(*e.ci95_linearized)[0], (*e.ci95_linearized)[1]}) : json(nullptr);
    p["unit"] = parameterUnit(e.parameter);
    p["prior"] = e.prior;
    p["bounds"] = json::array({e.bounds.lower, e.bounds.upper});
    p["at_bound"] = e.at_bound;
    p["confounded"] = e.confounded;
    params[parameterName(e.parameter)] = p;
  }
  json fixed = json::object();
  for (SoilParameter q : kAllSoilParameters) {
    if (std::find(options.free.begin(), options.free.end(), q) != options.free.end()) continue;
    fixed[parameterName(q)] = parameterValue(r.soil, q);
  }
  json out;
  out["parameters"] = params;
  out["rmse_N"] = r.rmse_dbp;
  out["r2"] = numberOrNull(r.r2_dbp);
  out["iterations"] = r.iterations;
  out["termination"] = r.termination;
  out["confounded"] = r.confounded;

  out["fixed"] = fixed;
  out["stress_peak"] = {{"a0", r.soil.stress_peak.a0}, {"a1", r.soil.stress_peak.a1}};
  out["model"] = modelName(options.model);
  out["scaling"] = "x = value / prior (typical scale when the prior is 0)";
  out["measurements"] = r.measurement_count;
  out["sinkage_measurements"] = data.sinkageCount();
  out["residuals"] = r.residual_count;
  out["rank"] = r.rank;
  out["degrees_of_freedom"] = r.degrees_of_freedom;
  out["cost"] = r.cost;
  out["residual_std_error_N"] = r.residual_std_error;
  out["t_quantile_975"] = r.t975;
  out["covariance"] = r.covariance_ok ? "ceres::Covariance DENSE_SVD scaled by s^2 = 2 cost / (N - rank)"
                                      : "not available";
  // The matrix itself (SI, rows and columns in the order of "parameter_names"),
  // for samplers of the confidence region (SoilSampler.hpp); its diagonal is std_error^2.
  if (r.covariance_ok && r.covariance_si.rows() == static_cast<Eigen::Index>(r.parameters.size())) {
    json names = json::array(), units = json::array(), rows = json::array();
    for (const auto& e : r.parameters) {
      names.push_back(parameterName(e.parameter));
      units.push_back(parameterUnit(e.parameter));
    }
    for (Eigen::Index i = 0; i < r.covariance_si.rows(); ++i) {
      json row = json::array();
      for (Eigen::Index j = 0; j < r.covariance_si.cols(); ++j) row.push_back(r.covariance_si(i, j));
      rows.push_back(row);
    }
    out["covariance_matrix"] = {{"parameter_names", names},
                                {"units", units},
                                {"note", "SI; entry (i, j) in units[i] * units[j]; phi in rad"},
                                {"matrix", rows}};
  } else {
    out["covariance_matrix"] = nullptr;
  }
  out["rmse_sinkage_m"] = r.rmse_sinkage ? json(*r.rmse_sinkage) : json(nullptr);
  out["sinkage_weight_N_per_m"] = options.sinkage_weight;
  out["loss"] = {{"type", toString(options.loss.kind)},
                 {"scale_N", options.loss.kind == LossKind::None ? json(nullptr) : json(options.loss.scale)}};
  json sv = json::array();
  for (Eigen::Index k = 0; k < r.identifiability.singular_values.size(); ++k)
    sv.push_back(r.identifiability.singular_values[k]);
  out["singular_values_equilibrated"] = sv;

  // Multi-start summary: the distinct other minima, each with how many starts reached it.
  json others = json::array();
  std::vector<int> counted;
  for (std::size_t s = 0; s < r.starts.size(); ++s) {
    const auto& st = r.starts[s];
    if (!st.usable || st.same_as_best) continue;
    bool dup = false;
    for (int c : counted) {
      const auto& o = r.starts[c];
      bool same = std::abs(o.cost - st.cost) <= 1e-6 * std::max(o.cost, st.cost) + 1e-300;
      for (std::size_t j = 0; j < st.estimate.size() && same; ++j)
        same = std::abs(o.estimate[j] - st.estimate[j]) <= 1e-3 * std::abs(o.estimate[j]);
      if (same) {
        dup = true;
        for (auto& m : others)
          if (m["first_start"] == c) m["starts"] = m["starts"].get<int>() + 1;
        break;
      }
    }
    if (dup) continue;
    counted.push_back(static_cast<int>(s));
    json m;
    m["cost"] = st.cost;
    json pv = json::object();
    for (std::size_t j = 0; j < st.estimate.size(); ++j) pv[parameterName(options.free[j])] = st.estimate[j];
    m["parameters"] = pv;
    // Same cost at other parameters: a flat valley (confounding), not a worse local minimum.
    m["same_cost_as_best"] = st.same_cost;
    m["first_start"] = static_cast<int>(s);
    m["starts"] = 1;
    others.push_back(m);
  }
  int unusable = 0;
  json notes = json::array();
  for (std::size_t s = 0; s < r.starts.size(); ++s)
    if (!r.starts[s].usable) {
      ++unusable;
      notes.push_back({{"start", static_cast<int>(s)}, {"note", r.starts[s].note}});
    }
  out["starts"] = {{"count", static_cast<int>(r.starts.size())},
                   {"seed", options.seed},
                   {"best", r.best_start},
                   {"converged_to_best", r.starts_at_best},
                   {"other_minima", others},
                   {"not_usable", unusable},
                   {"notes", notes}};
  out["run_time_s"] = r.run_time_s;
  out["input"] = {{"csv", inputs.csv}, {"prior", inputs.prior}};
  out["provenance"] = Json(provenance());
  return out;
}

std::string residualsCsv(const ExperimentSet& data, const FitResult& r) {
  std::ostringstream o;
  writeCsvRow(o, {"line", "slip", "normal_load_N", "wheel_radius_m", "wheel_width_m", "pass", "drawbar_pull_N",
                  "model_drawbar_pull_N", "residual_N", "sinkage_m", "model_sinkage_m"});
  for (std::size_t k = 0; k < data.rows.size(); ++k) {
    const auto& m = data.rows[k];
    const auto& p = r.predictions[k];
    writeCsvRow(o, {std::to_string(m.line), formatNumber(m.slip), formatNumber(m.normal_load), formatNumber(m.radius),
                    formatNumber(m.width), std::to_string(m.pass), formatNumber(m.drawbar_pull),
                    formatNumber(p.drawbar_pull), formatNumber(p.drawbar_pull - m.drawbar_pull),
                    m.sinkage ? formatNumber(*m.sinkage) : "", formatNumber(p.sinkage)});
  }
  return o.str();
}

PlotSpec drawbarPullPlot(const ExperimentSet& data, const FitResult& r, terra::StressModel model) {
  PlotSpec spec;
  spec.title = "Drawbar pull vs slip: data and identified soil (cf. thesis Fig. A.1)";
  spec.xlabel = "Slip i [-]";
  spec.ylabel = "Drawbar pull F_D [N]";
  PlotSeries measured;
  measured.title = "measured (" + std::filesystem::path(data.source).filename().string() + ")";
  measured.style = "points";
  double lo = 0.0, hi = 0.0;
  for (const auto& m : data.rows) {
    measured.x.push_back(m.slip);
    measured.y.push_back(m.drawbar_pull);
    lo = std::min(lo, m.slip);
    hi = std::max(hi, m.slip);
  }
  if (hi <= lo) hi = lo + 0.1;
  spec.series.push_back(measured);

  using Key = std::tuple<double, double, double, int>;  // load, radius, width, pass
  std::map<Key, int> conditions;
  for (const auto& m : data.rows) ++conditions[{m.normal_load, m.radius, m.width, m.pass}];
  auto curve = [&](const Key& key, const std::string& title) {
    PlotSeries s;
    s.title = title;
    s.style = "lines";
    Measurement m;
    std::tie(m.normal_load, m.radius, m.width, m.pass) = key;
    constexpr int kPoints = 61;
    for (int k = 0; k < kPoints; ++k) {
      m.slip = lo + (hi - lo) * k / (kPoints - 1);
      try {
        const Prediction p = predictMeasurement(r.soil, m, model);
        s.x.push_back(m.slip);
        s.y.push_back(p.drawbar_pull);
      } catch (const ComputationError&) {
        // the soil cannot carry this load at this slip: leave a gap
      }
    }
    return s;
  };
  const bool one_wheel = std::all_of(conditions.begin(), conditions.end(), [&](const auto& kv) {
    return std::get<1>(kv.first) == std::get<1>(conditions.begin()->first) &&
           std::get<2>(kv.first) == std::get<2>(conditions.begin()->first) && std::get<3>(kv.first) == 1;
  });
  auto label = [&](const Key& k) {
    std::string t = "fit, W = " + formatNumber(std::round(std::get<0>(k) * 10.0) / 10.0) + " N";
    if (!one_wheel)
      t += ", r = " + formatNumber(std::get<1>(k)) + " m, b = " + formatNumber(std::get<2>(k)) + " m, pass " +
           std::to_string(std::get<3>(k));
    return t;
  };
  if (conditions.size() <= 6) {
    for (const auto& kv : conditions) spec.series.push_back(curve(kv.first, label(kv.first)));
  } else {
    std::vector<Key> rows;
    for (const auto& m : data.rows) rows.push_back({m.normal_load, m.radius, m.width, m.pass});
    std::nth_element(rows.begin(), rows.begin() + rows.size() / 2, rows.end());
    spec.series.push_back(curve(rows[rows.size() / 2], label(rows[rows.size() / 2]) + " (median load)"));
    PlotSeries at;
    at.title = "fit at the measured conditions";
    at.style = "points";
    for (std::size_t k = 0; k < data.rows.size(); ++k) {
      at.x.push_back(data.rows[k].slip);
      at.y.push_back(r.predictions[k].drawbar_pull);
    }
    spec.series.push_back(at);
  }
  spec.legend_position = "bottom right";
  return spec;
}

std::string identifiedSoilComment(const FitResult& r, const FitInputs& inputs) {
  std::ostringstream o;
  o << "Identified by identify_soil from " << inputs.csv << " (" << r.measurement_count << " measurements)\n";
  o << "prior soil: " << inputs.prior << "; fixed parameters taken from it\n";
  for (const auto& e : r.parameters) {
    o << parameterName(e.parameter) << " = " << formatNumber(e.estimate) << " " << parameterUnit(e.parameter);
    if (e.confounded) o << " (confounded: not identifiable from these data)";
    else if (e.ci95) o << ", 95% CI [" << formatNumber((*e.ci95)[0]) << ", " << formatNumber((*e.ci95)[1]) << "]";
    if (e.ci95_truncated) o << " (interval truncated at the bound: poorly determined)";
    if (e.at_bound) o << " (at a bound)";
    o << '\n';
  }
  o << "rmse " << formatNumber(r.rmse_dbp) << " N, termination " << r.termination << "; details in fit.json";
  return o.str();
}

bool writeFitOutputs(const std::filesystem::path& dir, const FitResult& r, const FitOptions& options,
                     const ExperimentSet& data, const FitInputs& inputs, bool quiet) {
  std::filesystem::create_directories(dir);
  terra::Soil soil = r.soil;
  soil.name = r.soil.name + " (identified)";
  std::string freed;
  for (const auto& e : r.parameters) {
    if (!freed.empty()) freed += ',';
    freed += parameterName(e.parameter);
  }
  soil.source = "identify_soil --fit " + freed + " on " + inputs.csv;
  terra::saveSoil(dir / "soil.toml", soil, identifiedSoilComment(r, inputs));
  writeFileAtomic(dir / "fit.json", fitJson(r, options, data, inputs).dump(2) + "\n");
  writeFileAtomic(dir / "residuals.csv", residualsCsv(data, r));
  return writePlot(dir, "dbp_slip", drawbarPullPlot(data, r, options.model), quiet);
}

}  // namespace rover::ident
