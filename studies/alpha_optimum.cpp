// alpha_optimum: the torque ratio alpha = T_2/T_1 that minimizes the virtual
// friction coefficient max_i |lambda_ui / lambda_vi| (Section 2.4, Lamon et
// al.'s criterion, Section 3.1) on the observative model, found by NLopt
// (COBYLA, rover::opt::minimizeVirtualFriction), per rover and forward
// acceleration. Each point also checks the optimum against a fine log-spaced
// sweep of alpha (within_resolution = 1 when they agree to the sweep's step)
// and against the closed form alpha* of TorqueSplitOptimizer.hpp.
// Report: the virtual friction vs alpha for every rover and acceleration with
// the optimizer's answers.
#include <cmath>
#include <filesystem>
#include <map>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/TorqueSplitOptimizer.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter3/Chapter3Study.hpp"

using namespace rover;
namespace ch3 = rover::study::chapter3;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace alpha_optimum_study {
namespace {

// Columns of the check against the fine sweep of alpha.
const ch3::SweepCheckNames kCheck = {"alpha_opt",          "virtual_friction_opt", "alpha_grid",
                                     "virtual_friction_grid", "grid_step_ln_alpha", "ln_alpha_difference"};

struct AlphaOptimum : study::Study {
  study::StudyInfo info() const override {
    return {"alpha_optimum", "Torque ratio minimizing the virtual friction coefficient (observative model, NLopt)",
            "Section 3.4 with Section 2.4"};
  }

  void declare(study::Parameters& p) const override {
    p.addTexts("rovers", {"small_rover", "juno"}, "-", "rover files: names in data/rovers/ or paths");
    p.addNumbers("accelerations", {0.25, 0.5, 1.0, 2.0}, "m/s^2", "forward accelerations x_G'' (non-zero)")
        .atLeast(-20)
        .atMost(20);
    p.addNumbers("alpha_bounds", {0.05, 20.0}, "-", "search interval of alpha").atLeast(1e-3).atMost(1e3);
    p.addInteger("grid_points", 4001, "-", "points of the check sweep (log-spaced in alpha)")
        .atLeast(2)
        .atMost(1000000);
  }

  static opt::TorqueSplitOptions options(const study::Parameters& p) {
    const auto& b = p.numbers("alpha_bounds");
    if (b.size() != 2 || !(b[0] < b[1])) throw InputError("parameter 'alpha_bounds': need [min, max] with min < max");
    opt::TorqueSplitOptions o;
    o.alpha_min = b[0];
    o.alpha_max = b[1];
    return o;
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    std::map<std::string, rovers::PlanarRoverParameters> rovers_by_name;
    for (const auto& [name, d] : ch3::loadRovers(p, plan.inputs)) rovers_by_name.emplace(name, d.rover());
    for (double a : p.numbers("accelerations"))
      if (a == 0.0) throw InputError("parameter 'accelerations': 0 has no optimum (no traction is needed)");
    const opt::TorqueSplitOptions o = options(p);
    const int grid = static_cast<int>(p.integer("grid_points"));
    plan.sweep = opt::Sweep::grid({opt::texts("rover", p.texts("rovers")),
                                   opt::numbers("acceleration_m_s2", p.numbers("accelerations"))});
    plan.outputs = ch3::sweepCheckColumns(kCheck);
    for (const char* c : {"alpha_closed_form", "closed_form_relative_error", "alpha_load_ratio", "lambda_u1_N",
                          "lambda_u2_N", "lambda_v1_N", "lambda_v2_N", "evaluations"})
      plan.outputs.push_back(c);
    plan.evaluate = [rovers_by_name, o, grid](const opt::Point& x) -> opt::Outputs {
      const rovers::PlanarRoverParameters& rover = rovers_by_name.at(x.text("rover"));
      const double a = x.number("acceleration_m_s2");
      const opt::TorqueSplitOptimum best = opt::minimizeVirtualFriction(rover, a, o);
      const opt::TorqueSplitGridBest g = opt::sweepVirtualFriction(rover, a, o, grid);
      const double cf = opt::equalFrictionAlpha(rover, a);
      // The grid is even in ln alpha: compare there.
      const double dln = std::abs(std::log(best.alpha) - std::log(g.alpha));
      const auto& r = best.reactions;
      opt::Outputs out = ch3::sweepCheckOutputs(
          kCheck, {best.alpha, best.virtual_friction, g.alpha, g.virtual_friction, g.spacing, dln});
      out.insert(out.end(), {{"alpha_closed_form", cf},
                             {"closed_form_relative_error", std::abs(best.alpha - cf) / cf},
                             {"alpha_load_ratio", r.normal[1] / r.normal[0]},
                             {"lambda_u1_N", r.tangential[0]},
                             {"lambda_u2_N", r.tangential[1]},
                             {"lambda_v1_N", r.normal[0]},
                             {"lambda_v2_N", r.normal[1]},
                             {"evaluations", static_cast<double>(best.evaluations)}});
      return out;
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const auto& p = r.params();
    const opt::TorqueSplitOptions o = options(p);
    const CsvTable& t = r.results();
    const std::size_t status = t.column("status"), rc = t.column("rover"), al = t.column("alpha_opt"),
                      mu = t.column("virtual_friction_opt");
    for (const auto& name : p.texts("rovers")) {
      const rovers::PlanarRoverParameters rover = ch3::loadRoverParameters(name);
      PlotSpec s;
      s.title = "Virtual friction vs alpha (observative), " + rover.name + "; points: NLopt optima";
      s.xlabel = "Torque ratio alpha = T_2/T_1 [-]";
      s.ylabel = "max_i |lambda_ui / lambda_vi| [-]";
      PlotSeries optima{"NLopt optimum", {}, {}, "points"};
      for (double a : p.numbers("accelerations")) {
        PlotSeries c{"a = " + formatNumber(a) + " m/s^2", {}, {}, "lines"};
        for (int k = 0; k <= 200; ++k) {
          const double alpha = o.alpha_min * std::pow(o.alpha_max / o.alpha_min, k / 200.0);
          c.x.push_back(alpha);
          c.y.push_back(rovers::observativeReactions(rover, alpha, a).virtualFriction());
        }
        s.series.push_back(c);
      }
      for (const CsvRow& row : t.rows())
        if (row.fields[status] == "ok" && row.fields[rc] == name) {
          optima.x.push_back(t.number(row, al));
          optima.y.push_back(t.number(row, mu));
        }
      s.series.push_back(optima);
      s.extra = {"set logscale x 2"};
      s.legend_position = "top right";
      std::string key = std::filesystem::path(name).stem().string();
      r.plot("virtual_friction_" + key, s);
    }
  }
};

}  // namespace

ROVER_STUDY(AlphaOptimum);

}  // namespace alpha_optimum_study
