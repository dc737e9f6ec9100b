// Adaptive solves of delay FDEs (SolverOptions::adaptive with Solve(DelayProblem)): the
// lagged states interpolated on the growing non-uniform mesh, against the method of steps'
// exact solution, a fine uniform solve, and the tau -> 0 limit with a lag far inside the
// first steps (where the first-step heuristic's trial point must not be interpolated).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "frode/solvers/delay.h"
#include "frode/solvers/solve.h"

namespace frode {
namespace {

// D^alpha y = -y(t - tau), phi = 1, y(0) = 1, on [0, T].
DelayProblem Retarded(double alpha, double tau, double T) {
  return DelayProblem::Scalar(
      "retarded", alpha, {1.0}, {tau}, [](double) { return 1.0; },
      [](double, double, const Eigen::Ref<const Eigen::VectorXd>& z) { return -z[0]; }, 0.0, T);
}

SolverOptions Adaptive(double rtol, HistoryType history = HistoryType::kSoe) {
  SolverOptions o;
  o.scheme = SchemeType::kPi2Implicit;
  o.adaptive = true;
  o.rtol = rtol;
  o.atol = 1e-3 * rtol;
  o.history = history;
  return o;
}

// y at t by linear interpolation of the solution (the reference is fine enough for it).
double At(const Solution& s, double t) {
  const auto k = static_cast<std::size_t>(std::upper_bound(s.t.begin(), s.t.end(), t) - s.t.begin());
  const std::size_t i = std::clamp<std::size_t>(k, 1, s.t.size() - 1);
  const double w = (t - s.t[i - 1]) / (s.t[i] - s.t[i - 1]);
  return (1.0 - w) * s.y(0, static_cast<Eigen::Index>(i - 1)) + w * s.y(0, static_cast<Eigen::Index>(i));
}

TEST(DelayAdaptive, MatchesTheMethodOfStepsSolution) {
  // alpha = 1, tau = 1: y = 1 - t on [0, 1], 1 - t + (t - 1)^2 / 2 on [1, 2] (y'' jumps
  // from 0 to 1 at t = 1, which the steps there have to resolve).
  const Solution s = Solve(Retarded(1.0, 1.0, 2.0), Adaptive(1e-7));
  ASSERT_EQ(s.status, SolverStatus::kSuccess) << s.message;
  EXPECT_GT(s.stats.accepted_steps, 10u);
  double worst = 0.0;
  for (std::size_t n = 0; n < s.t.size(); ++n) {
    const double t = s.t[n], exact = t <= 1.0 ? 1.0 - t : 1.0 - t + 0.5 * (t - 1.0) * (t - 1.0);
    worst = std::max(worst, std::abs(s.y(0, static_cast<Eigen::Index>(n)) - exact));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(DelayAdaptive, AgreesWithAFineUniformSolveAndSoeWithDirect) {
  // alpha = 1, tau = 0.3 (not on any mesh): tolerance-proportional against h = 2^-14. (At
  // alpha < 1 it is not: the layer (t - tau)^alpha that the lag carries to t = tau is
  // neither tracked nor refined; docs/input-delay.md, "Adaptive steps", measured there.)
  const DelayProblem p = Retarded(1.0, 0.3, 2.0);
  SolverOptions uniform;
  uniform.scheme = SchemeType::kPi2Implicit;
  uniform.num_steps = 1 << 14;
  const Solution ref = Solve(p, uniform);
  ASSERT_EQ(ref.status, SolverStatus::kSuccess) << ref.message;
  for (double rtol : {1e-4, 1e-6}) {
    const Solution s = Solve(p, Adaptive(rtol));
    ASSERT_EQ(s.status, SolverStatus::kSuccess) << s.message;
    EXPECT_EQ(s.history, HistoryType::kSoe);
    double worst = 0.0;
    for (std::size_t n = 0; n < s.t.size(); ++n)
      worst = std::max(worst, std::abs(s.y(0, static_cast<Eigen::Index>(n)) - At(ref, s.t[n])));
    EXPECT_LT(worst, 10.0 * rtol) << rtol;
    EXPECT_LT(s.stats.accepted_steps + s.stats.rejected_steps, 2000u) << rtol;
  }
  // soe against direct on a fractional one, on direct's mesh.
  const DelayProblem q = Retarded(0.6, 0.3, 2.0);
  const Solution soe = Solve(q, Adaptive(1e-6)), direct = Solve(q, Adaptive(1e-6, HistoryType::kDirect));
  ASSERT_EQ(soe.status, SolverStatus::kSuccess) << soe.message;
  ASSERT_EQ(direct.status, SolverStatus::kSuccess) << direct.message;
  ASSERT_EQ(soe.t.size(), direct.t.size());
  double worst = 0.0;
  for (std::size_t n = 0; n < soe.t.size(); ++n)
    worst = std::max(worst, std::abs(soe.y(0, static_cast<Eigen::Index>(n)) - At(direct, soe.t[n])));
  EXPECT_LT(worst, 1e-10);
}

TEST(DelayAdaptive, ALagInsideTheFirstStepsIsTheUndelayedEquation) {
  // tau = 1e-9 lies inside the first steps, whose lagged values go through the point being
  // solved for (and not the first-step heuristic's trial point): D^0.7 y = -y(t - tau)
  // agrees with D^0.7 y = -y to O(tau).
  const Solution delayed = Solve(Retarded(0.7, 1e-9, 1.0), Adaptive(1e-8));
  Problem plain = Problem::Scalar("plain", 0.7, {1.0}, [](double, double y) { return -y; }, 0.0, 1.0);
  const Solution undelayed = Solve(plain, Adaptive(1e-8));
  ASSERT_EQ(delayed.status, SolverStatus::kSuccess) << delayed.message;
  ASSERT_EQ(undelayed.status, SolverStatus::kSuccess) << undelayed.message;
  double worst = 0.0;
  for (std::size_t n = 0; n < delayed.t.size(); ++n)
    worst = std::max(worst, std::abs(delayed.y(0, static_cast<Eigen::Index>(n)) - At(undelayed, delayed.t[n])));
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
}  // namespace frode
