#include "rover/optimize/loads/LoadProblem.hpp"

#include <algorithm>
#include <cmath>

#include "rover/core/Csv.hpp"
#include "rover/core/Error.hpp"
#include "rover/terramechanics/NormalForceDispersion.hpp"

namespace rover::opt {

double effectiveMinLoad(const WheelGroup& g) { return std::max(g.min_load, g.curve ? g.curve->minLoad() : 0.0); }

double effectiveMaxLoad(const WheelGroup& g) {
  return std::min(g.max_load, g.curve ? g.curve->maxLoad() : std::numeric_limits<double>::infinity());
}

int wheelCount(const LoadProblem& problem) {
  int m = 0;
  for (const auto& g : problem.wheels) m += g.multiplicity;
  return m;
}

void validateLoadProblem(const LoadProblem& problem) {
  if (problem.wheels.empty()) throw InputError("load problem: no wheel");
  const double W = problem.total_load;
  if (!std::isfinite(W) || W <= 0.0)
    throw InputError("load problem: the total load must be positive and finite, got " + formatNumber(W) + " N");
  double sum_lo = 0.0, sum_hi = 0.0, sum_fd_lo = 0.0, sum_fd_hi = 0.0;
  for (const auto& g : problem.wheels) {
    const std::string who = "wheel '" + g.name + "'";
    if (!g.curve) throw InputError("load problem: " + who + " has no drawbar-pull curve");
    if (g.multiplicity < 1)
      throw InputError("load problem: " + who + ": multiplicity must be >= 1, got " + std::to_string(g.multiplicity));
    if (std::isnan(g.min_load) || std::isnan(g.max_load) || g.min_load < 0.0 || g.min_load > g.max_load)
      throw InputError("load problem: " + who + ": need 0 <= min_load <= max_load, got [" + formatNumber(g.min_load) +
                       ", " + formatNumber(g.max_load) + "] N");
    const double lo = effectiveMinLoad(g), hi = effectiveMaxLoad(g);
    if (lo > hi)
      throw InputError("load problem: " + who + ": the bounds [" + formatNumber(g.min_load) + ", " +
                       formatNumber(g.max_load) + "] N do not meet the curve's range [" +
                       formatNumber(g.curve->minLoad()) + ", " + formatNumber(g.curve->maxLoad()) + "] N");
    sum_lo += g.multiplicity * lo;
    sum_hi += g.multiplicity * hi;
    double fd_lo = lo, fd_hi = hi;
    if (const auto hull = g.curve->nonNegativeHull(lo, hi)) {
      if (hull->first > hull->second)
        throw InputError("load problem: " + who + ": F_D < 0 for every load in [" + formatNumber(lo) + ", " +
                         formatNumber(hi) + "] N, so F_D >= 0 (Eq. 4.11) cannot hold");
      fd_lo = hull->first;
      fd_hi = hull->second;
    }
    sum_fd_lo += g.multiplicity * fd_lo;
    sum_fd_hi += g.multiplicity * fd_hi;
  }
  if (W > sum_hi)
    throw InputError("load problem: infeasible: the total load " + formatNumber(W) +
                     " N exceeds the sum of the wheels' maximum loads, " + formatNumber(sum_hi) + " N");
  if (W < sum_lo)
    throw InputError("load problem: infeasible: the total load " + formatNumber(W) +
                     " N is below the sum of the wheels' minimum loads, " + formatNumber(sum_lo) + " N");
  if (W > sum_fd_hi * (1.0 + 1e-12))
    throw InputError("load problem: infeasible: with " + formatNumber(W) +
                     " N some wheel must carry a load at which its F_D < 0; F_D >= 0 (Eq. 4.11) holds on every "
                     "wheel only up to a total of " +
                     formatNumber(sum_fd_hi) + " N");
  if (W < sum_fd_lo * (1.0 - 1e-12))
    throw InputError("load problem: infeasible: with " + formatNumber(W) +
                     " N some wheel must carry a load at which its F_D < 0; F_D >= 0 (Eq. 4.11) needs a total of "
                     "at least " +
                     formatNumber(sum_fd_lo) + " N");
}

std::vector<double> uniformLoads(const LoadProblem& problem) {
  const int m = wheelCount(problem);
  return std::vector<double>(problem.wheels.size(), m > 0 ? problem.total_load / m : 0.0);
}

std::vector<double> expandByMultiplicity(const LoadProblem& problem, const std::vector<double>& per_group) {
  std::vector<double> all;
  for (std::size_t i = 0; i < problem.wheels.size(); ++i)
    all.insert(all.end(), static_cast<std::size_t>(std::max(0, problem.wheels[i].multiplicity)), per_group.at(i));
  return all;
}

LoadSolution evaluateDistribution(const LoadProblem& problem, const std::vector<double>& loads) {
  if (loads.size() != problem.wheels.size())
    throw Error("evaluateDistribution: " + std::to_string(loads.size()) + " loads for " +
                std::to_string(problem.wheels.size()) + " wheel groups");
  LoadSolution s;
  s.normal_loads = loads;
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const auto& g = problem.wheels[i];
    const double fd = g.curve->evaluate(loads[i]).drawbar_pull;
    s.drawbar_pulls.push_back(fd);
    s.total_drawbar_pull += g.multiplicity * fd;
  }
  const auto all = expandByMultiplicity(problem, loads);
  s.nfd_population = terra::normalForceDispersion(all, terra::DispersionForm::Population);  // Eq. (4.2)
  s.nfd_sample = terra::normalForceDispersion(all, terra::DispersionForm::Sample);
  const double even = problem.total_load / wheelCount(problem);
  s.uniform_total_drawbar_pull = 0.0;
  for (const auto& g : problem.wheels) {
    if (!(even >= g.curve->minLoad() && even <= g.curve->maxLoad())) {
      s.uniform_total_drawbar_pull = std::numeric_limits<double>::quiet_NaN();
      break;
    }
    s.uniform_total_drawbar_pull += g.multiplicity * g.curve->evaluate(even).drawbar_pull;
  }
  s.gain = s.total_drawbar_pull - s.uniform_total_drawbar_pull;
  return s;
}

double constraintViolation(const LoadProblem& problem, const std::vector<double>& loads) {
  double balance = -problem.total_load, worst = 0.0;
  for (std::size_t i = 0; i < problem.wheels.size(); ++i) {
    const auto& g = problem.wheels[i];
    const double x = loads.at(i);
    balance += g.multiplicity * x;
    worst = std::max({worst, effectiveMinLoad(g) - x, x - effectiveMaxLoad(g)});
    if (x >= g.curve->minLoad() && x <= g.curve->maxLoad())
      worst = std::max(worst, -g.curve->evaluate(x).drawbar_pull);
  }
  return std::max(worst, std::abs(balance));
}

}  // namespace rover::opt
