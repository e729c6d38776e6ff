// com_optimum: the centre-of-mass position that equalizes the normal
// reactions of the observative model (Eqs. 3.25-3.26) at a given forward
// acceleration, found by NLopt (SLSQP, rover::opt::equalizeNormalReactions),
// per rover and acceleration; for a rover with a movable payload (Juno) also
// the payload position that does it (the reconfiguration of Section 3.5).
// Each point checks the optimum against a fine sweep of the variable
// (within_resolution = 1 when they agree to the sweep's step) and against the
// closed form d* of CentreOfMassOptimizer.hpp.
// Report: the optimum offset vs acceleration per rover (closed form as a line).
#include <cmath>
#include <filesystem>
#include <map>

#include "rover/optimize/design/CentreOfMassOptimizer.hpp"
#include "rover/rovers/ObservativeModel.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/chapter3/Chapter3Study.hpp"

using namespace rover;
namespace ch3 = rover::study::chapter3;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace com_optimum_study {
namespace {

// Columns of the check against the fine sweep of the variable.
const ch3::SweepCheckNames kCheck = {"value_opt_m", "normal_difference_opt_N", "value_grid_m",
                                     "normal_difference_grid_N", "grid_step_m", "difference_to_grid_m"};

struct ComOptimum : study::Study {
  study::StudyInfo info() const override {
    return {"com_optimum",
            "CoM position (or payload position) equalizing the observative normal reactions (NLopt)",
            "Section 3.5 (Eqs. 3.25-3.26)"};
  }

  void declare(study::Parameters& p) const override {
    p.addTexts("rovers", {"small_rover", "juno"}, "-", "rover files: names in data/rovers/ or paths");
    p.addNumbers("accelerations", {0.0, 0.5, 1.0, 2.0}, "m/s^2", "forward accelerations x_G''").atLeast(-20).atMost(20);
    p.addInteger("grid_points", 2001, "-", "points of the check sweep").atLeast(2).atMost(1000000);
  }

  study::Plan plan(const study::Parameters& p) const override {
    study::Plan plan;
    const std::map<std::string, rovers::RoverDescription> rovers_by_name = ch3::loadRovers(p, plan.inputs);
    std::vector<std::vector<opt::Value>> points;
    for (const auto& name : p.texts("rovers")) {
      std::vector<std::string> variables = {"offset"};
      if (rovers_by_name.at(name).payload.mass > 0.0) variables.push_back("payload");
      for (const auto& v : variables)
        for (double a : p.numbers("accelerations")) points.push_back({name, v, a});
    }
    plan.sweep = opt::Sweep::list({"rover", "variable", "acceleration_m_s2"}, points);
    plan.outputs = ch3::sweepCheckColumns(kCheck);
    for (const char* c : {"value_closed_form_m", "closed_form_error_m", "offset_opt_m", "lambda_v1_N", "lambda_v2_N",
                          "evaluations"})
      plan.outputs.push_back(c);
    const int grid = static_cast<int>(p.integer("grid_points"));
    plan.evaluate = [rovers_by_name, grid](const opt::Point& x) -> opt::Outputs {
      const rovers::RoverDescription& d = rovers_by_name.at(x.text("rover"));
      const opt::BalanceVariable var =
          x.text("variable") == "offset" ? opt::BalanceVariable::Offset : opt::BalanceVariable::PayloadPosition;
      const double a = x.number("acceleration_m_s2");
      const opt::BalanceOptions o = opt::defaultBalanceBounds(d, var);
      const opt::BalanceOptimum best = opt::equalizeNormalReactions(d, var, a, o);
      const opt::BalanceGridBest g = opt::sweepNormalBalance(d, var, a, o, grid);
      // Closed form d* (offset of the combined main body); for the payload,
      // the position that puts the combined G there: d_base + m_p x / m = d*.
      const double dstar = opt::balancingOffset(d.rover(), a);
      const double m = d.base.body_mass + d.payload.mass;
      const double cf = var == opt::BalanceVariable::Offset
                            ? dstar
                            : (dstar - d.base.centreOfMassOffset()) * m / d.payload.mass;
      const rovers::ObservativeReactions r = rovers::observativeReactions(best.rover, 1.0, a);
      opt::Outputs out = ch3::sweepCheckOutputs(kCheck, {best.value, best.normal_difference, g.value,
                                                         g.normal_difference, g.spacing, std::abs(best.value - g.value)});
      out.insert(out.end(), {{"value_closed_form_m", cf},
                             {"closed_form_error_m", std::abs(best.value - cf)},
                             {"offset_opt_m", best.rover.centreOfMassOffset()},
                             {"lambda_v1_N", r.normal[0]},
                             {"lambda_v2_N", r.normal[1]},
                             {"evaluations", static_cast<double>(best.evaluations)}});
      return out;
    };
    return plan;
  }

  void report(study::Report& r) const override {
    const auto& p = r.params();
    const CsvTable& t = r.results();
    PlotSpec s;
    s.title = "CoM offset equalizing the observative normal reactions vs acceleration (lines: closed form)";
    s.xlabel = "Forward acceleration x_G'' [m/s^2]";
    s.ylabel = "Offset d of G forward of the axles' midpoint [m]";
    const std::size_t status = t.column("status"), rc = t.column("rover"), vc = t.column("variable"),
                      ac = t.column("acceleration_m_s2"), oc = t.column("offset_opt_m");
    for (const auto& name : p.texts("rovers")) {
      const rovers::PlanarRoverParameters rover = ch3::loadRoverParameters(name);
      PlotSeries pts{rover.name + " (NLopt, offset)", {}, {}, "points"};
      for (const CsvRow& row : t.rows())
        if (row.fields[status] == "ok" && row.fields[rc] == name && row.fields[vc] == "offset") {
          pts.x.push_back(t.number(row, ac));
          pts.y.push_back(t.number(row, oc));
        }
      PlotSeries line{rover.name + " (closed form)", {}, {}, "lines"};
      line.dash = 2;
      double lo = 0.0, hi = 0.0;
      for (double a : p.numbers("accelerations")) {
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
      for (int k = 0; k <= 50; ++k) {
        const double a = lo + (hi - lo) * k / 50.0;
        line.x.push_back(a);
        line.y.push_back(opt::balancingOffset(rover, a));
      }
      s.series.push_back(pts);
      s.series.push_back(line);
    }
    r.plot("balancing_offset", s);
  }
};

}  // namespace

ROVER_STUDY(ComOptimum);

}  // namespace com_optimum_study
