#pragma once
/// \file NloptRun.hpp
/// One NLopt 2.7.1 optimization run with the project's error convention, for
/// the NLopt drivers of optimize/ (design/TorqueSplitOptimizer,
/// design/CentreOfMassOptimizer, loads/NloptLoadSolver).
///
/// nlopt::opt::optimize reports most stops by throwing: roundoff_limited
/// (SLSQP's usual stop at convergence to machine precision; x then holds the
/// last point), forced_stop, std::invalid_argument, std::bad_alloc and
/// std::runtime_error for a generic failure (which is also what an exception
/// thrown by an objective or constraint becomes: the C++ wrapper swallows it).
/// runNlopt() turns all of them back into the result code they stand for, so
/// a driver decides with one test (converged()) and names the stop with
/// nloptResultName().
///
/// nlopt.hpp appears in this interface: include it only from sources of the
/// optimize library (which links NLopt).
///
/// Thread safety: as nlopt::opt (one object per thread).

#include <nlopt.hpp>
#include <string>
#include <vector>

namespace rover::opt {

/// NLopt's name of a result code: "SUCCESS", "STOPVAL_REACHED",
/// "FTOL_REACHED", "XTOL_REACHED", "MAXEVAL_REACHED", "MAXTIME_REACHED",
/// "ROUNDOFF_LIMITED", "FORCED_STOP", "INVALID_ARGS", "OUT_OF_MEMORY",
/// "FAILURE"; "UNKNOWN" for anything else.
const char* nloptResultName(nlopt::result result);

/// How a run ended.
struct NloptOutcome {
  nlopt::result result = nlopt::FAILURE;
  /// what() of the exception NLopt threw for a failed run (result < 0),
  /// e.g. "nlopt failure"; empty otherwise.
  std::string failure;

  /// A stop at a converged point: SUCCESS, STOPVAL_REACHED, FTOL_REACHED,
  /// XTOL_REACHED or ROUNDOFF_LIMITED (for the last, the caller checks the
  /// point; NLopt gives it a negative code, -4, like the failures).
  /// MAXEVAL_REACHED, MAXTIME_REACHED and every failure are not.
  bool converged() const {
    return result == nlopt::ROUNDOFF_LIMITED ||
           (result > 0 && result != nlopt::MAXEVAL_REACHED && result != nlopt::MAXTIME_REACHED);
  }
  const char* name() const { return nloptResultName(result); }
};

/// Runs opt.optimize(x, f); x holds the last point on return. NLopt's
/// exceptions become the outcome's result code (see the file comment), with
/// their what() in `failure` for the failures. A rover::Error passes through
/// unchanged (it already follows the project's convention).
NloptOutcome runNlopt(nlopt::opt& opt, std::vector<double>& x, double& f);

/// runNlopt(), then, unless converged(), ComputationError("<who>: NLopt
/// stopped with <NAME>" + (": <failure>" when NLopt threw)). Returns the
/// result code of the converged run.
nlopt::result optimizeOrThrow(nlopt::opt& opt, std::vector<double>& x, double& f, const std::string& who);

}  // namespace rover::opt
