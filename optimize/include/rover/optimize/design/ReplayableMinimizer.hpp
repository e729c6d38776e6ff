#pragma once
/// \file ReplayableMinimizer.hpp
/// A bounded derivative-free NLopt minimization that can be replayed: the
/// objective is a function of the call index and the point, and may stop the
/// run at any call. NLopt's local derivative-free algorithms are
/// deterministic (no random numbers), so replaying a run with the same
/// objective values visits the same points in the same order. That lets a
/// sequential optimizer live in a resumable sweep whose point k is the k-th
/// evaluation (studies/calibrate_rcp.cpp): evaluations 0..k-1 come from a
/// cache or a journal, only evaluation k is computed.
///
/// No NLopt type appears here, so any module can call it.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rover::opt {

struct ReplayableMinimizerOptions {
  /// "neldermead", "bobyqa", "cobyla" or "sbplx" (NLopt LN_*); InputError otherwise.
  std::string algorithm = "neldermead";
  std::vector<double> start, lower, upper;
  double initial_step_fraction = 0.15;  ///< initial step = this x (upper - lower), per variable
  double x_tolerance_abs = 1e-3;        ///< per variable
  double f_tolerance_abs = 1e-4;
  int max_evaluations = 50;
};

/// The objective of call j (0-based) at x, or nullopt to stop the run there.
using ReplayObjective = std::function<std::optional<double>(std::size_t call, const std::vector<double>& x)>;

struct ReplayOutcome {
  std::string stop;        ///< NLopt's result name (FORCED_STOP when the objective or `last` stopped it)
  bool stopped_by_caller = false;  ///< the run was cut at `last` or by a nullopt
  std::size_t calls = 0;   ///< objective calls answered
  std::vector<double> x;   ///< NLopt's final point
  double f = 0.0;          ///< its objective
};

/// Runs the minimization, answering at most calls 0..last (the call after
/// `last` stops the run). InputError for bad options.
ReplayOutcome replayMinimizer(const ReplayableMinimizerOptions& options, std::size_t last,
                              const ReplayObjective& objective);

}  // namespace rover::opt
