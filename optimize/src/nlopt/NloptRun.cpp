#include "rover/optimize/nlopt/NloptRun.hpp"

#include <new>
#include <stdexcept>

#include "rover/core/Error.hpp"

namespace rover::opt {

const char* nloptResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    case nlopt::ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "FORCED_STOP";
    case nlopt::INVALID_ARGS: return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case nlopt::FAILURE: return "FAILURE";
    default: return "UNKNOWN";
  }
}

NloptOutcome runNlopt(nlopt::opt& opt, std::vector<double>& x, double& f) {
  NloptOutcome out;
  try {
    out.result = opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    out.result = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop& e) {
    out.result = nlopt::FORCED_STOP;
    out.failure = e.what();
  } catch (const std::invalid_argument& e) {
    out.result = nlopt::INVALID_ARGS;
    out.failure = e.what();
  } catch (const std::bad_alloc& e) {
    out.result = nlopt::OUT_OF_MEMORY;
    out.failure = e.what();
  } catch (const rover::Error&) {
    throw;
  } catch (const std::exception& e) {
    out.result = nlopt::FAILURE;
    out.failure = e.what();
  }
  return out;
}

nlopt::result optimizeOrThrow(nlopt::opt& opt, std::vector<double>& x, double& f, const std::string& who) {
  const NloptOutcome run = runNlopt(opt, x, f);
  if (!run.converged())
    throw ComputationError(who + ": NLopt stopped with " + run.name() +
                           (run.failure.empty() ? "" : ": " + run.failure));
  return run.result;
}

}  // namespace rover::opt
