// The sampling of the per-call timers (solvers/timer.h): which calls are timed and with
// what weight. Deterministic (the sampler's seed is fixed), so exact bounds hold.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "frode/solvers/solve.h"
#include "frode/solvers/timer.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

TEST(CallSampler, TimesEveryOneOfTheFirstCalls) {
  CallSampler sampler;
  for (std::uint64_t i = 0; i < CallSampler::kAlwaysTimed; ++i)
    ASSERT_EQ(sampler.NextWeight(), 1.0) << "call " << i;
}

// After them about one call in kSampleEvery, each weighted kSampleEvery: the weights sum
// to the number of calls within a few binomial standard deviations.
TEST(CallSampler, WeightsSumToTheNumberOfCalls) {
  CallSampler sampler;
  for (std::uint64_t i = 0; i < CallSampler::kAlwaysTimed; ++i) sampler.NextWeight();
  const int calls = 1 << 17;
  double sum = 0.0;
  int timed = 0;
  for (int i = 0; i < calls; ++i) {
    const double w = sampler.NextWeight();
    ASSERT_TRUE(w == 0.0 || w == static_cast<double>(CallSampler::kSampleEvery));
    sum += w;
    timed += w > 0.0;
  }
  const double k = static_cast<double>(CallSampler::kSampleEvery);
  const double sd = k * std::sqrt(calls * (1.0 / k) * (1.0 - 1.0 / k));
  EXPECT_NEAR(sum, calls, 4.0 * sd);
  EXPECT_NEAR(timed, calls / k, 4.0 * sd / k);
}

// A cost with a power-of-two period (the fft history's near-diagonal sums grow over each
// base block of r = 32 steps): a stride of 8 would time only 4 of the 32 phases and, with
// the costly phase never timed, estimate a quarter of the total. The random choice is off
// by a few standard deviations at most: sd^2 = (kSampleEvery - 1) sum cost^2.
TEST(CallSampler, DoesNotAliasWithAPeriodicCost) {
  for (int period : {2, 8, 32, 1024}) {
    CallSampler sampler;
    for (std::uint64_t i = 0; i < CallSampler::kAlwaysTimed; ++i) sampler.NextWeight();
    double exact = 0.0, estimate = 0.0, squares = 0.0;
    for (int i = 0; i < (1 << 18); ++i) {
      const double cost = (i % period == period - 1) ? 100.0 : 1.0;
      exact += cost;
      squares += cost * cost;
      estimate += sampler.NextWeight() * cost;
    }
    const double sd = std::sqrt((CallSampler::kSampleEvery - 1.0) * squares);
    EXPECT_NEAR(estimate, exact, 4.0 * sd) << "period " << period;
  }
}

TEST(CallSampler, SolveReportsTimesWithinTheSolvesOwn) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kAbm;
  options.history = HistoryType::kFft;
  options.num_steps = 8192;
  const Solution s = Solve(problem.problem, options);
  ASSERT_EQ(s.status, SolverStatus::kSuccess) << s.message;
  EXPECT_GT(s.stats.rhs_evaluations, 2 * CallSampler::kAlwaysTimed);
  EXPECT_GT(s.stats.seconds_rhs, 0.0);
  EXPECT_GT(s.stats.seconds_history, 0.0);
  EXPECT_LT(s.stats.seconds_rhs + s.stats.seconds_history, s.stats.seconds_total * 1.5);
}

}  // namespace
}  // namespace frode
