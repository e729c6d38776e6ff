// opt::replayMinimizer: a bounded NLopt minimization that can be cut at any
// call and replayed from recorded values (the sweep model of calibrate_rcp).
#include <gtest/gtest.h>

#include <cmath>

#include "rover/core/Error.hpp"
#include "rover/optimize/design/ReplayableMinimizer.hpp"

using namespace rover;
using namespace rover::opt;

namespace {

// A shifted, scaled quadratic with its minimum at (0.3, -0.2) inside the bounds.
double bowl(const std::vector<double>& x) {
  return (x[0] - 0.3) * (x[0] - 0.3) + 4.0 * (x[1] + 0.2) * (x[1] + 0.2);
}

ReplayableMinimizerOptions options(const std::string& algorithm) {
  ReplayableMinimizerOptions o;
  o.algorithm = algorithm;
  o.start = {0.0, 0.5};
  o.lower = {-1.0, -1.0};
  o.upper = {1.0, 1.0};
  o.x_tolerance_abs = 1e-7;
  o.f_tolerance_abs = 0.0;
  o.max_evaluations = 2000;
  return o;
}

}  // namespace

TEST(ReplayableMinimizer, FindsTheMinimumOfAQuadratic) {
  for (const char* a : {"neldermead", "bobyqa", "cobyla", "sbplx"}) {
    SCOPED_TRACE(a);
    const ReplayOutcome r = replayMinimizer(options(a), 1u << 30,
                                            [](std::size_t, const std::vector<double>& x) { return bowl(x); });
    EXPECT_FALSE(r.stopped_by_caller);
    EXPECT_NEAR(r.x[0], 0.3, 1e-4);
    EXPECT_NEAR(r.x[1], -0.2, 1e-4);
    EXPECT_NEAR(r.f, 0.0, 1e-8);
  }
}

TEST(ReplayableMinimizer, ReplayFromRecordedValuesVisitsTheSamePointsAndCutsWhereAsked) {
  // The full run, recording every point and value.
  std::vector<std::vector<double>> xs;
  std::vector<double> fs;
  const ReplayOutcome full = replayMinimizer(options("neldermead"), 1u << 30,
                                             [&](std::size_t j, const std::vector<double>& x) {
                                               EXPECT_EQ(j, xs.size());
                                               xs.push_back(x);
                                               fs.push_back(bowl(x));
                                               return fs.back();
                                             });
  ASSERT_GT(xs.size(), 20u);
  EXPECT_EQ(full.calls, xs.size());
  // Replays cut at call k: served from the record (no objective evaluated),
  // the same points in the same order, exactly.
  for (std::size_t k : {std::size_t(0), std::size_t(5), xs.size() / 2}) {
    std::size_t seen = 0;
    const ReplayOutcome r = replayMinimizer(options("neldermead"), k, [&](std::size_t j, const std::vector<double>& x) {
      EXPECT_EQ(x, xs[j]) << "call " << j;
      ++seen;
      return std::optional<double>(fs[j]);
    });
    EXPECT_TRUE(r.stopped_by_caller);
    EXPECT_EQ(r.stop, "FORCED_STOP");
    EXPECT_EQ(r.calls, k + 1);
    EXPECT_EQ(seen, k + 1);
  }
  // A missing value stops the run there.
  const ReplayOutcome cut = replayMinimizer(options("neldermead"), 1u << 30,
                                            [&](std::size_t j, const std::vector<double>&) -> std::optional<double> {
                                              if (j == 3) return std::nullopt;
                                              return fs[j];
                                            });
  EXPECT_TRUE(cut.stopped_by_caller);
  EXPECT_EQ(cut.calls, 3u);
  // The budget: NLopt's own stop after max_evaluations.
  ReplayableMinimizerOptions o = options("neldermead");
  o.max_evaluations = 7;
  const ReplayOutcome b = replayMinimizer(o, 1u << 30, [](std::size_t, const std::vector<double>& x) { return bowl(x); });
  EXPECT_EQ(b.stop, "MAXEVAL_REACHED");
  EXPECT_EQ(b.calls, 7u);
  EXPECT_FALSE(b.stopped_by_caller);
}

TEST(ReplayableMinimizer, BadOptionsAreInputErrors) {
  auto f = [](std::size_t, const std::vector<double>& x) { return bowl(x); };
  ReplayableMinimizerOptions o = options("newton");
  EXPECT_THROW(replayMinimizer(o, 10, f), InputError);
  o = options("neldermead");
  o.start = {2.0, 0.0};
  EXPECT_THROW(replayMinimizer(o, 10, f), InputError);
  o = options("neldermead");
  o.lower = {-1.0};
  EXPECT_THROW(replayMinimizer(o, 10, f), InputError);
}
