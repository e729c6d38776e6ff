// multipass_optimum: the normal-load distribution that maximizes the RCP's
// drawbar pull when every wheel rolls in the rut compacted by the wheels ahead
// (thesis Section 4.12: Eqs. 4.11-4.12, Tables 4.12-4.13, Figs. 4.48-4.49).
//
// One point per operating case (soil, slip, total weight w_t). Each point runs
// rover::opt::analyzeMultipass (optimize/include/rover/optimize/loads/
// MultipassAnalysis.hpp): per-pass F_D-vs-F_n samples from the quasi-static
// test bed on the multipass soil, polynomial fits, the Ipopt maximum on the
// fits (thesis method; NLopt SLSQP and the exact KKT solution as checks), the
// Ipopt maximum on the wheel model itself (no fit; NLopt check), and the Fig.
// 4.49 verification judged by the wheel model. results.csv holds the optima
// and checks; the report recomputes the (deterministic) samples and families
// for the figures and writes:
//   curves.csv      samples of every pass with the fitted and the model F_D
//   fits.csv        the coefficients of every fit
//   nfd_family.csv  total F_D over the NFD families (line and envelope)
//   fig4_48a_<case>, fig4_48b_<case>, fig4_49_<case>_W<w_t>  (plots)
// and prints a short summary on stdout.
//
// Choices where the thesis is silent (README): sample loads 50..600 N in steps
// of 50 N (the optimum then reproduces Tables 4.12 and 4.13 within 0.6 N and
// the thesis's NFDs within 0.5 N; a 20 N grid matches the printed
// polynomials' c0 more closely but the tables less well); per-wheel
// loads bounded to [0, 600 N], the sampled range; every pass at the same slip;
// totals count all six wheels (the thesis's F_D = sum_{i=1}^3 F_Di counts one
// side: the optimum is the same, its total half ours); NFDs reported in both
// forms, plotted in the sample form (the form of the thesis's 43.7 and
// 66.6 N).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "rover/core/AtomicFile.hpp"
#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/optimize/loads/MultipassAnalysis.hpp"
#include "rover/optimize/loads/QuasiStaticCurve.hpp"
#include "rover/studies/Study.hpp"
#include "rover/terramechanics/Multipass.hpp"
#include "rover/terramechanics/SoilFile.hpp"

using namespace rover;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace multipass_optimum_study {
namespace {


/// A file-name-safe name for a case.
std::string caseKey(const std::string& soil, double slip) {
  std::string s = std::filesystem::path(soil).stem().string() + "_slip" + formatNumber(slip);
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') ch = '_';
  return s;
}

std::string fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

/// The analysis settings from the parameters, for one case.
struct Settings {
  terra::Wheel wheel;
  terra::WheelModelOptions options;
  int passes = 3, multiplicity = 2, degree = 2, envelope_samples = 360;
  std::vector<double> sample_loads, family_t, envelope_nfds;
  double max_load = 600.0, model_min_load = 1.0;
  std::map<std::string, terra::Soil> soils;

  opt::MultipassCase makeCase(const std::string& soil, double slip, double total, bool families) const {
    opt::MultipassCase c;
    c.wheel = wheel;
    c.soil = soils.at(soil);
    c.options = options;
    c.slip = slip;
    c.passes = passes;
    c.multiplicity = multiplicity;
    c.total_load = total;
    c.sample_loads = sample_loads;
    c.degree = degree;
    c.max_load = max_load;
    c.model_min_load = model_min_load;
    if (families) {
      c.family_t = family_t;
      c.envelope_nfds = envelope_nfds;
    }
    c.envelope_samples = envelope_samples;
    return c;
  }
};

Settings settings(const study::Parameters& p, std::vector<std::filesystem::path>* inputs) {
  Settings s;
  s.wheel = {p.number("wheel_radius"), p.number("wheel_width"), p.number("grouser_height")};
  s.options.stress = p.text("model") == "literal" ? terra::StressModel::Literal : terra::StressModel::WongReece;
  s.passes = static_cast<int>(p.integer("passes"));
  s.multiplicity = static_cast<int>(p.integer("multiplicity"));
  s.degree = static_cast<int>(p.integer("degree"));
  s.envelope_samples = static_cast<int>(p.integer("envelope_samples"));
  s.sample_loads = p.numbers("sample_loads");
  s.max_load = p.number("max_wheel_load");
  s.model_min_load = p.number("model_min_load");
  for (int k = -40; k <= 100; ++k) s.family_t.push_back(k / 40.0);  // t in [-1, 2.5] by 0.025
  const int n = static_cast<int>(p.integer("nfd_points"));
  for (int k = 0; k < n; ++k) s.envelope_nfds.push_back(n > 1 ? p.number("nfd_max") * k / (n - 1) : 0.0);
  for (const auto& name : p.texts("soils"))
    if (!s.soils.count(name)) {
      const auto path = study::dataFile("soils", name, ".toml");
      s.soils.emplace(name, terra::loadSoil(path));
      if (inputs) inputs->push_back(path);
    }
  return s;
}

std::vector<std::string> outputColumns(int passes, int degree) {
  std::vector<std::string> o;
  for (int k = 1; k <= passes; ++k) {
    for (int j = 0; j <= degree; ++j) o.push_back("fit" + std::to_string(k) + "_c" + std::to_string(j));
    o.push_back("fit" + std::to_string(k) + "_rms_N");
  }
  for (const std::string src : {"fit", "model"}) {
    for (int k = 1; k <= passes; ++k) o.push_back(src + "_Fn" + std::to_string(k) + "_N");
    for (int k = 1; k <= passes; ++k) o.push_back(src + "_FD" + std::to_string(k) + "_N");
    for (const char* name : {"_total_drawbar_pull_N", "_uniform_total_drawbar_pull_N", "_gain_N", "_gain_percent",
                             "_nfd_population_N", "_nfd_sample_N", "_marginal_drawbar_pull", "_rearward",
                             "_ipopt_iterations", "_nlopt_max_difference_N"})
      o.push_back(src + name);
  }
  for (const char* name : {"fit_kkt_max_difference_N", "optimum_distance_N", "model_total_at_fit_optimum_N",
                           "fit_optimum_shortfall_N", "model_line_peak_t", "envelope_peak_nfd_sample_N",
                           "envelope_peak_total_N", "envelope_peak_distance_N"})
    o.push_back(name);
  return o;
}

opt::Outputs outputs(const opt::MultipassAnalysis& a, int passes) {
  opt::Outputs o;
  for (int k = 0; k < passes; ++k) {
    const auto& f = a.fits[k];
    for (std::size_t j = 0; j < f.coefficients.size(); ++j)
      o.push_back({"fit" + std::to_string(k + 1) + "_c" + std::to_string(j), f.coefficients[j]});
    o.push_back({"fit" + std::to_string(k + 1) + "_rms_N", f.rms_residual});
  }
  for (const auto* src : {&a.fit, &a.model}) {
    const std::string p = src == &a.fit ? "fit" : "model";
    const auto& s = src->ipopt;
    for (int k = 0; k < passes; ++k) o.push_back({p + "_Fn" + std::to_string(k + 1) + "_N", s.normal_loads[k]});
    for (int k = 0; k < passes; ++k) o.push_back({p + "_FD" + std::to_string(k + 1) + "_N", s.drawbar_pulls[k]});
    o.push_back({p + "_total_drawbar_pull_N", s.total_drawbar_pull});
    o.push_back({p + "_uniform_total_drawbar_pull_N", s.uniform_total_drawbar_pull});
    o.push_back({p + "_gain_N", s.gain});
    o.push_back({p + "_gain_percent", 100.0 * s.gain / s.uniform_total_drawbar_pull});
    o.push_back({p + "_nfd_population_N", s.nfd_population});
    o.push_back({p + "_nfd_sample_N", s.nfd_sample});
    o.push_back({p + "_marginal_drawbar_pull", s.marginal_drawbar_pull});
    o.push_back({p + "_rearward", src->rearward ? 1.0 : 0.0});
    o.push_back({p + "_ipopt_iterations", static_cast<double>(s.iterations)});
    o.push_back({p + "_nlopt_max_difference_N", src->nlopt_max_difference});
  }
  o.push_back({"fit_kkt_max_difference_N", a.fit.kkt_max_difference});
  o.push_back({"optimum_distance_N", a.optimum_distance});
  o.push_back({"model_total_at_fit_optimum_N", a.model_total_at_fit_optimum});
  o.push_back({"fit_optimum_shortfall_N", a.model.ipopt.total_drawbar_pull - a.model_total_at_fit_optimum});
  o.push_back({"model_line_peak_t", a.model_line_peak_t});
  o.push_back({"envelope_peak_nfd_sample_N", a.envelope_peak_nfd_sample});
  o.push_back({"envelope_peak_total_N", a.envelope_peak_total});
  o.push_back({"envelope_peak_distance_N", a.envelope_peak_distance});
  return o;
}

std::string loadsText(const std::vector<double>& x) {
  std::string s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i) s += ", ";
    s += fixed(x[i], 1);
  }
  s += " N";
  return s;
}

struct MultipassOptimum : study::Study {
  study::StudyInfo info() const override {
    return {"multipass_optimum",
            "Optimum normal-load distribution of a multi-axle rover in compacted ruts (multipass), Ipopt on fitted "
            "curves and on the wheel model, with its Fig. 4.49 verification",
            "Section 4.12: Tables 4.12-4.13, Figs. 4.48-4.49"};
  }

  void declare(study::Parameters& p) const override {
    p.addTexts("soils", {"B", "A"}, "-",
               "untouched soil of each case: names in data/soils/ or TOML paths; paired with 'slips' by position");
    p.addNumbers("slips", {0.5, 0.6}, "-", "slip ratio of every wheel of each case (Eq. 3.12)").atLeast(0).atMost(1);
    p.addNumbers("total_loads", {1424.7}, "N", "total weight w_t on all wheels, Eq. (4.12)").atLeast(1).atMost(1e6);
    p.addInteger("passes", 3, "-", "wheels in each rut (axles): pass k sees the soil compacted k-1 times").atLeast(1).atMost(10);
    p.addInteger("multiplicity", 2, "-", "wheels per axle (the RCP's two sides)").atLeast(1).atMost(8);
    p.addInteger("degree", 2, "-", "degree of the fitted polynomials (thesis: 2)").atLeast(1).atMost(8);
    p.addNumbers("sample_loads", opt::decimalSteps(50, 50, 12), "N", "loads of the single-wheel samples of each pass").atLeast(0.1).atMost(1e5);
    p.addNumber("max_wheel_load", 600.0, "N", "per-wheel load bound of both sources (the fits' sampled range)").atLeast(0.1).atMost(1e5);
    p.addNumber("model_min_load", 1.0, "N", "smallest load of the wheel-model source (dF_D/dW -> inf at 0)").atLeast(0.01).atMost(1e3);
    p.addNumber("nfd_max", 120.0, "N", "largest NFD (sample form) of the Fig. 4.49 envelope").above(0).atMost(1e5);
    p.addInteger("nfd_points", 61, "-", "NFD values of the envelope, 0..nfd_max").atLeast(3).atMost(10000);
    p.addInteger("envelope_samples", 360, "-", "distributions sampled per NFD (angles on the circle)").atLeast(8).atMost(1000000);
    p.addText("model", "wong-reece", "-", "normal stress: wong-reece (rear region) or literal (Eq. 3.11 as printed)")
        .oneOf({"wong-reece", "literal"});
    p.addNumber("wheel_radius", 0.175, "m", "wheel radius r (RCP wheel)").atLeast(0.01).atMost(2);
    p.addNumber("wheel_width", 0.15, "m", "wheel width b (RCP wheel)").atLeast(0.01).atMost(2);
    p.addNumber("grouser_height", 0.0, "m", "grouser height added to the radius (Section 2.3)").atLeast(0).atMost(0.2);
  }

  study::Plan plan(const study::Parameters& p) const override {
    const auto& soils = p.texts("soils");
    const auto& slips = p.numbers("slips");
    if (soils.size() != slips.size())
      throw InputError("parameters 'soils' and 'slips' pair up by position (one case each): got " +
                       std::to_string(soils.size()) + " soils and " + std::to_string(slips.size()) + " slips");
    const int degree = static_cast<int>(p.integer("degree"));
    if (p.numbers("sample_loads").size() < static_cast<std::size_t>(degree + 1))
      throw InputError("parameter 'sample_loads': " + std::to_string(p.numbers("sample_loads").size()) +
                       " loads cannot determine a polynomial of degree " + std::to_string(degree));
    study::Plan plan;
    Settings s = settings(p, &plan.inputs);
    // Check every pass's multipass soil now (InputError before anything is written).
    std::set<std::pair<std::string, double>> cases;
    std::vector<std::vector<opt::Value>> points;
    for (std::size_t k = 0; k < soils.size(); ++k) {
      if (!cases.insert({soils[k], slips[k]}).second)
        throw InputError("parameters 'soils'/'slips': the case (" + soils[k] + ", " + formatNumber(slips[k]) +
                         ") is given twice");
      for (int pass = 1; pass <= s.passes; ++pass) terra::multipassSoil(s.soils.at(soils[k]), pass - 1, slips[k]);
      points.push_back({soils[k], slips[k]});
    }
    plan.sweep = opt::Sweep::product(opt::Sweep::list({"soil", "slip"}, points),
                                     opt::Sweep::grid({opt::numbers("total_load_N", p.numbers("total_loads"))}));
    plan.outputs = outputColumns(s.passes, degree);
    const int passes = s.passes;
    plan.evaluate = [s, passes](const opt::Point& x) -> opt::Outputs {
      const auto a = opt::analyzeMultipass(s.makeCase(x.text("soil"), x.number("slip"), x.number("total_load_N"), true));
      return outputs(a, passes);
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const auto& p = r.params();
    const Settings s = settings(p, nullptr);
    const CsvTable& t = r.results();
    std::ostringstream curves_csv, fits_csv, family_csv;
    writeCsvRow(curves_csv, {"soil", "slip", "pass", "normal_load_N", "drawbar_pull_N", "sinkage_m",
                             "fitted_drawbar_pull_N", "model_slope"});
    std::vector<std::string> fit_header = {"soil", "slip", "pass", "degree"};
    for (int j = 0; j <= s.degree; ++j) fit_header.push_back("c" + std::to_string(j));
    for (const char* h : {"rms_residual_N", "max_residual_N", "r_squared"}) fit_header.push_back(h);
    writeCsvRow(fits_csv, fit_header);
    writeCsvRow(family_csv, {"soil", "slip", "total_load_N", "family", "t", "nfd_population_N", "nfd_sample_N",
                             "total_drawbar_pull_N", "worst_total_drawbar_pull_N"});
    std::set<std::string> drawn_cases;
    std::ostringstream summary;
    for (const auto& row : t.rows()) {
      if (row.fields[t.column("status")] != "ok") continue;
      const std::string soil = row.fields[t.column("soil")];
      const double slip = t.number(row, t.column("slip"));
      const double W = t.number(row, t.column("total_load_N"));
      const auto a = opt::analyzeMultipass(s.makeCase(soil, slip, W, true));
      const std::string key = caseKey(soil, slip);
      const std::string sl = csvField(soil), sp = formatNumber(slip), wt = formatNumber(W);

      if (drawn_cases.insert(key).second) {
        // Fig. 4.48 a (samples) and b (fitted curves), and the files behind them.
        PlotSpec fa, fb;
        fa.title = "F_D vs F_n per pass, soil \"" + s.soils.at(soil).name + "\", slip " + sp + " (Fig. 4.48a)";
        fb.title = "Fitted polynomials of degree " + std::to_string(s.degree) + ", soil \"" + s.soils.at(soil).name +
                   "\", slip " + sp + " (Fig. 4.48b)";
        for (auto* f : {&fa, &fb}) {
          f->xlabel = "Normal force F_n [N]";
          f->ylabel = "Drawbar pull F_D [N]";
          f->extra = {"set xrange [0:*]"};
        }
        for (std::size_t k = 0; k < a.samples.size(); ++k) {
          const auto& smp = a.samples[k];
          const auto& fit = a.fits[k];
          const std::string pass = std::to_string(smp.pass);
          fa.series.push_back({"pass " + pass, smp.normal_loads, smp.drawbar_pulls, "points", 1});
          PlotSeries line{"pass " + pass + " fit", {}, {}, "lines", 1};
          const double lo = 0.0, hi = *std::max_element(smp.normal_loads.begin(), smp.normal_loads.end());
          for (int q = 0; q <= 120; ++q) {
            const double x = lo + (hi - lo) * q / 120.0;
            line.x.push_back(x);
            line.y.push_back(fit(x));
          }
          fb.series.push_back(line);
          fb.series.push_back({"pass " + pass + " samples", smp.normal_loads, smp.drawbar_pulls, "points", 1});
          for (std::size_t q = 0; q < smp.normal_loads.size(); ++q) {
            const double x = smp.normal_loads[q];
            const auto mv = a.model_problem.wheels[k].curve->evaluate(std::clamp(
                x, a.model_problem.wheels[k].curve->minLoad(), a.model_problem.wheels[k].curve->maxLoad()));
            writeCsvRow(curves_csv, {sl, sp, pass, formatNumber(x), formatNumber(smp.drawbar_pulls[q]),
                                     formatNumber(smp.sinkages[q]), formatNumber(fit(x)), formatNumber(mv.slope)});
          }
          std::vector<std::string> fr = {sl, sp, pass, std::to_string(s.degree)};
          for (double c : fit.coefficients) fr.push_back(formatNumber(c));
          for (double v : {fit.rms_residual, fit.max_residual, fit.r_squared}) fr.push_back(formatNumber(v));
          writeCsvRow(fits_csv, fr);
        }
        r.plot("fig4_48a_" + key, fa);
        r.plot("fig4_48b_" + key, fb);
      }

      // Fig. 4.49: total F_D over the NFD families, judged by the wheel model.
      const int M = opt::wheelCount(a.model_problem);
      const double to_sample = std::sqrt(M / (M - 1.0));
      PlotSpec f;
      f.title = "Total drawbar pull vs NFD, soil \"" + s.soils.at(soil).name + "\", slip " + sp + ", w_t = " + wt +
                " N (Fig. 4.49, wheel model)";
      f.xlabel = "Normal force dispersion NFD, Eq. (4.2) sample form [N]";
      f.ylabel = "Total drawbar pull, all wheels [N]";
      f.legend_position = "bottom left";
      PlotSeries best{"best distribution at each NFD", {}, {}, "lines", 1};
      PlotSeries worst{"worst distribution at each NFD", {}, {}, "lines", 2};
      for (const auto& e : a.envelope) {
        if (std::isnan(e.best_total)) continue;
        best.x.push_back(e.nfd_population * to_sample);
        best.y.push_back(e.best_total);
        worst.x.push_back(e.nfd_population * to_sample);
        worst.y.push_back(e.worst_total);
        writeCsvRow(family_csv, {sl, sp, wt, "envelope", "", formatNumber(e.nfd_population),
                                 formatNumber(e.nfd_population * to_sample), formatNumber(e.best_total),
                                 formatNumber(e.worst_total)});
      }
      PlotSeries rear{"line through the optimum: u + t (x* - u), t >= 0", {}, {}, "points", 1};
      PlotSeries front{"same line, load moved forward: t < 0", {}, {}, "points", 1};
      for (const auto& l : a.model_line) {
        (l.t >= 0 ? rear : front).x.push_back(l.nfd_sample);
        (l.t >= 0 ? rear : front).y.push_back(l.total_drawbar_pull);
        writeCsvRow(family_csv, {sl, sp, wt, "model_line", formatNumber(l.t), formatNumber(l.nfd_population),
                                 formatNumber(l.nfd_sample), formatNumber(l.total_drawbar_pull), ""});
      }
      for (const auto& l : a.fit_line)
        writeCsvRow(family_csv, {sl, sp, wt, "fit_line", formatNumber(l.t), formatNumber(l.nfd_population),
                                 formatNumber(l.nfd_sample), formatNumber(l.total_drawbar_pull), ""});
      const auto& mo = a.model.ipopt;
      const auto& fo = a.fit.ipopt;
      f.series = {best, worst, rear, front,
                  {"optimum on the wheel model", {mo.nfd_sample}, {mo.total_drawbar_pull}, "points", 1},
                  {"optimum on the fits, judged by the model", {fo.nfd_sample}, {a.model_total_at_fit_optimum},
                   "points", 1},
                  {"even distribution (NFD = 0)", {0.0}, {mo.uniform_total_drawbar_pull}, "points", 1}};
      f.extra = {"set xrange [0:*]"};
      r.plot("fig4_49_" + key + "_W" + wt, f);

      summary << "multipass_optimum: soil " << soil << ", slip " << sp << ", w_t = " << wt << " N on " << M
              << " wheels (" << s.passes << " passes x " << s.multiplicity << ")\n"
              << "  fitted polynomials (thesis method): F_n = " << loadsText(fo.normal_loads) << ", NFD "
              << fixed(fo.nfd_sample, 1) << " N sample / " << fixed(fo.nfd_population, 1)
              << " N population; total F_D " << fixed(fo.total_drawbar_pull, 2) << " N, "
              << (fo.gain >= 0 ? "+" : "") << fixed(fo.gain, 2) << " N ("
              << fixed(100.0 * fo.gain / fo.uniform_total_drawbar_pull, 2) << " %) over the even "
              << fixed(W / M, 1) << " N per wheel\n"
              << "  wheel model (no fit):               F_n = " << loadsText(mo.normal_loads) << ", NFD "
              << fixed(mo.nfd_sample, 1) << " N sample / " << fixed(mo.nfd_population, 1)
              << " N population; total F_D " << fixed(mo.total_drawbar_pull, 2) << " N, "
              << (mo.gain >= 0 ? "+" : "") << fixed(mo.gain, 2) << " N ("
              << fixed(100.0 * mo.gain / mo.uniform_total_drawbar_pull, 2) << " %) over the even distribution\n"
              << "  optima " << fixed(a.optimum_distance, 1) << " N apart; the fit optimum on the model gives "
              << fixed(a.model_total_at_fit_optimum, 2) << " N ("
              << fixed(a.model_total_at_fit_optimum - mo.total_drawbar_pull, 3) << " N)\n"
              << "  Fig. 4.49 check: model total peaks at t = " << fixed(a.model_line_peak_t, 4)
              << " on the line through the optimum and at NFD " << fixed(a.envelope_peak_nfd_sample, 2)
              << " N over all distributions (optimum: " << fixed(mo.nfd_sample, 2) << " N), not at NFD = 0\n";
    }
    writeFileAtomic(r.dir() / "curves.csv", curves_csv.str());
    writeFileAtomic(r.dir() / "fits.csv", fits_csv.str());
    writeFileAtomic(r.dir() / "nfd_family.csv", family_csv.str());
    if (!r.quiet()) std::cout << summary.str() << std::flush;
  }
};

}  // namespace

ROVER_STUDY(MultipassOptimum);

}  // namespace multipass_optimum_study
