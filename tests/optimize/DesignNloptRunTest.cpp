// The NLopt run helper shared by the design optimizers and the load solver:
// every way nlopt::opt::optimize can end (a converged stop, the evaluation
// cap, a failure inside a callback, a forced stop, invalid arguments) maps to
// its result code, and only converged stops pass optimizeOrThrow.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rover/core/Error.hpp"
#include "rover/optimize/nlopt/NloptRun.hpp"

using namespace rover;
using namespace rover::opt;

namespace {

// (x - 3)^2 + 1, minimum 1 at x = 3.
double shiftedSquare(unsigned, const double* x, double* grad, void*) {
  if (grad) grad[0] = 2.0 * (x[0] - 3.0);
  return (x[0] - 3.0) * (x[0] - 3.0) + 1.0;
}

// Rosenbrock's function: COBYLA needs far more than a handful of evaluations.
double rosenbrock(unsigned, const double* x, double*, void*) {
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

double throwing(unsigned, const double*, double*, void*) {
  throw ComputationError("the model failed");
}

double stopping(unsigned, const double* x, double*, void* data) {
  static_cast<nlopt::opt*>(data)->force_stop();
  return x[0];
}

nlopt::opt oneDimensional(nlopt::algorithm a) {
  nlopt::opt o(a, 1);
  o.set_lower_bounds({-10.0});
  o.set_upper_bounds({10.0});
  o.set_xtol_abs({1e-12});
  o.set_maxeval(500);
  return o;
}

}  // namespace

TEST(DesignNloptRun, ConvergedRunFindsTheMinimumOfAQuadratic) {
  nlopt::opt o = oneDimensional(nlopt::LD_SLSQP);
  o.set_min_objective(shiftedSquare, nullptr);
  std::vector<double> x = {-7.0};
  double f = 0.0;
  const NloptOutcome r = runNlopt(o, x, f);
  EXPECT_TRUE(r.converged()) << r.name();
  EXPECT_TRUE(r.failure.empty());
  EXPECT_NEAR(x[0], 3.0, 1e-8);
  EXPECT_NEAR(f, 1.0, 1e-14);

  std::vector<double> y = {8.0};
  EXPECT_GT(optimizeOrThrow(o, y, f, "quadratic"), 0);
  EXPECT_NEAR(y[0], 3.0, 1e-8);
}

TEST(DesignNloptRun, TheEvaluationCapIsNotConvergence) {
  nlopt::opt o(nlopt::LN_COBYLA, 2);
  o.set_min_objective(rosenbrock, nullptr);
  o.set_lower_bounds({-5.0, -5.0});
  o.set_upper_bounds({5.0, 5.0});
  o.set_xtol_abs({1e-14, 1e-14});
  o.set_maxeval(5);
  std::vector<double> x = {-1.2, 1.0};
  double f = 0.0;
  const NloptOutcome r = runNlopt(o, x, f);
  EXPECT_EQ(r.result, nlopt::MAXEVAL_REACHED);
  EXPECT_FALSE(r.converged());
  EXPECT_STREQ(r.name(), "MAXEVAL_REACHED");
  x = {-1.2, 1.0};
  try {
    optimizeOrThrow(o, x, f, "rosenbrock");
    FAIL() << "expected ComputationError";
  } catch (const ComputationError& e) {
    EXPECT_EQ(std::string(e.what()), "rosenbrock: NLopt stopped with MAXEVAL_REACHED");
  }
}

TEST(DesignNloptRun, AnExceptionInACallbackIsAFailureNotAConvergedStop) {
  // NLopt 2.7.1's C++ wrapper swallows the callback's exception and reports a failure.
  nlopt::opt o = oneDimensional(nlopt::LN_COBYLA);
  o.set_min_objective(throwing, nullptr);
  std::vector<double> x = {0.0};
  double f = 0.0;
  const NloptOutcome r = runNlopt(o, x, f);
  EXPECT_EQ(r.result, nlopt::FAILURE);
  EXPECT_FALSE(r.converged());
  EXPECT_FALSE(r.failure.empty());
  EXPECT_THROW(optimizeOrThrow(o, x, f, "throwing"), ComputationError);
}

TEST(DesignNloptRun, ForcedStopAndInvalidArgumentsAreReported) {
  nlopt::opt o = oneDimensional(nlopt::LN_COBYLA);
  o.set_min_objective(stopping, &o);
  std::vector<double> x = {0.0};
  double f = 0.0;
  const NloptOutcome stopped = runNlopt(o, x, f);
  EXPECT_EQ(stopped.result, nlopt::FORCED_STOP);
  EXPECT_FALSE(stopped.converged());

  nlopt::opt bad = oneDimensional(nlopt::LD_SLSQP);
  bad.set_min_objective(shiftedSquare, nullptr);
  std::vector<double> wrong_size = {0.0, 0.0};  // two values for a one-dimensional problem
  const NloptOutcome invalid = runNlopt(bad, wrong_size, f);
  EXPECT_EQ(invalid.result, nlopt::INVALID_ARGS);
  EXPECT_STREQ(invalid.name(), "INVALID_ARGS");
  EXPECT_FALSE(invalid.converged());
}

TEST(DesignNloptRun, ResultNamesAreNloptsOwn) {
  EXPECT_STREQ(nloptResultName(nlopt::SUCCESS), "SUCCESS");
  EXPECT_STREQ(nloptResultName(nlopt::STOPVAL_REACHED), "STOPVAL_REACHED");
  EXPECT_STREQ(nloptResultName(nlopt::FTOL_REACHED), "FTOL_REACHED");
  EXPECT_STREQ(nloptResultName(nlopt::XTOL_REACHED), "XTOL_REACHED");
  EXPECT_STREQ(nloptResultName(nlopt::MAXTIME_REACHED), "MAXTIME_REACHED");
  EXPECT_STREQ(nloptResultName(nlopt::ROUNDOFF_LIMITED), "ROUNDOFF_LIMITED");
  EXPECT_STREQ(nloptResultName(nlopt::OUT_OF_MEMORY), "OUT_OF_MEMORY");
  EXPECT_STREQ(nloptResultName(static_cast<nlopt::result>(42)), "UNKNOWN");
  NloptOutcome roundoff;
  roundoff.result = nlopt::ROUNDOFF_LIMITED;
  EXPECT_TRUE(roundoff.converged());  // SLSQP's stop at machine precision
  NloptOutcome maxtime;
  maxtime.result = nlopt::MAXTIME_REACHED;
  EXPECT_FALSE(maxtime.converged());
}
