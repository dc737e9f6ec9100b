// Adaptive solves (SolverOptions::adaptive, docs/adaptive.md): tolerance proportionality,
// rejected steps that leave no trace in the history, the step-size floor, the mesh refining
// near t0 and coarsening after, per-component tolerances, the counts and the refusals.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

SolverOptions Adaptive(SchemeType scheme, double rtol, double atol) {
  SolverOptions options;
  options.scheme = scheme;
  options.adaptive = true;
  options.rtol = rtol;
  options.atol = atol;
  options.history = HistoryType::kDirect;  // auto would be soe (adaptive_l1_test.cc)
  return options;
}

double ErrorAtT(const CatalogProblem& problem, const Solution& s) {
  return (s.final_value() - problem.exact(problem.problem.T)).cwiseAbs().maxCoeff();
}

const std::vector<SchemeType> kAdaptiveSchemes = {SchemeType::kPi1Explicit, SchemeType::kPi1Implicit,
                                                  SchemeType::kPi2Implicit, SchemeType::kAbm};

TEST(AdaptiveSolve, ReachesTWithCountsThatAddUp) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0);
  for (SchemeType scheme : kAdaptiveSchemes) {
    // The first-order rectangles take N ~ 1/tol steps (6,300 at 1e-4): 1e-3 keeps them short.
    const bool rectangle = scheme == SchemeType::kPi1Explicit || scheme == SchemeType::kPi1Implicit;
    const double tol = rectangle ? 1e-3 : 1e-4;
    const Solution s = Solve(problem.problem, Adaptive(scheme, tol, tol));
    ASSERT_TRUE(s.IsUsable()) << ToString(scheme) << ": " << s.message;
    EXPECT_EQ(s.t.back(), 10.0);
    EXPECT_EQ(s.stats.accepted_steps, s.t.size() - 1) << ToString(scheme);
    EXPECT_EQ(s.stats.steps, s.t.size() - 1);
    EXPECT_EQ(s.history, HistoryType::kDirect);
    for (std::size_t n = 1; n < s.t.size(); ++n) ASSERT_GT(s.t[n], s.t[n - 1]);
    EXPECT_LT(ErrorAtT(problem, s), 10.0 * tol) << ToString(scheme);
  }
}

// The promise of Scheme::TryStep: a rejected try leaves nothing behind. Replaying the
// accepted mesh as a fixed mesh (no try is ever rejected there) must give the same values:
// bit for bit for the explicit ABM, to Newton's tolerance for pi2-implicit (Newton starts
// from the same guess, but KINSOL may keep a Jacobian formed during a rejected try).
TEST(AdaptiveSolve, RejectedStepsLeaveTheHistoryAsIfNotTried) {
  const CatalogProblem problem = MakeRelaxation(0.6, -3.0, 1.0, 0.0, 1.0);
  for (SchemeType scheme : {SchemeType::kAbm, SchemeType::kPi2Implicit}) {
    const double tol = scheme == SchemeType::kAbm ? 1e-5 : 1e-7;  // both have rejections
    const Solution adaptive = Solve(problem.problem, Adaptive(scheme, tol, tol));
    ASSERT_TRUE(adaptive.IsUsable()) << adaptive.message;
    ASSERT_GT(adaptive.stats.rejected_steps, 0u) << "the test needs rejections";
    SolverOptions fixed;
    fixed.scheme = scheme;
    fixed.history = HistoryType::kDirect;
    fixed.mesh = adaptive.t;
    const Solution replay = Solve(problem.problem, fixed);
    ASSERT_TRUE(replay.IsUsable()) << replay.message;
    ASSERT_EQ(replay.y.cols(), adaptive.y.cols());
    if (scheme == SchemeType::kAbm)
      EXPECT_EQ((replay.y - adaptive.y).cwiseAbs().maxCoeff(), 0.0);
    else
      EXPECT_LE((replay.y - adaptive.y).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// The largest error over the accepted points (every one of the first 200, where the t^alpha
// layer is, then ~400 spread over the rest).
double MaxError(const CatalogProblem& problem, const Solution& s) {
  const std::size_t stride = std::max<std::size_t>(1, s.t.size() / 400);
  double error = ErrorAtT(problem, s);
  for (std::size_t n = 1; n < s.t.size(); n += n < 200 ? 1 : stride)
    error = std::max(error, (s.y.col(static_cast<Eigen::Index>(n)) - problem.exact(s.t[n]))
                                .cwiseAbs().maxCoeff());
  return error;
}

// Tolerance proportionality (docs/adaptive.md, "Error control"): on relaxation over
// T = 1, pi2-implicit with rtol = atol = 1e-4 ... 1e-10 (soe history, to keep the 4e4
// steps at 1e-10 short), the largest error is within 10x of the tolerance on both sides,
// the error at T at most 10x above it, and log(error) against log(tol) has slope 1 within
// 0.1 (the controller of the error per step this replaced had 0.6-0.75).
void ExpectProportional(double alpha) {
  const CatalogProblem problem = MakeRelaxation(alpha, -1.0, 1.0, 0.0, 1.0);
  double sum_x = 0.0, sum_y = 0.0, sum_xx = 0.0, sum_xy = 0.0;
  int count = 0;
  for (int k = 4; k <= 10; ++k) {
    const double tol = std::pow(10.0, -k);
    SolverOptions options = Adaptive(SchemeType::kPi2Implicit, tol, tol);
    options.history = HistoryType::kSoe;
    const Solution s = Solve(problem.problem, options);
    ASSERT_TRUE(s.IsUsable()) << s.message;
    const double error = MaxError(problem, s);
    EXPECT_LE(error, 10.0 * tol) << "alpha " << alpha << ", tol " << tol;
    EXPECT_GE(error, 0.1 * tol) << "alpha " << alpha << ", tol " << tol << " (wasted steps)";
    EXPECT_LE(ErrorAtT(problem, s), 10.0 * tol) << "alpha " << alpha << ", tol " << tol;
    const double x = std::log10(tol), y = std::log10(error);
    sum_x += x, sum_y += y, sum_xx += x * x, sum_xy += x * y, ++count;
  }
  const double slope = (count * sum_xy - sum_x * sum_y) / (count * sum_xx - sum_x * sum_x);
  EXPECT_NEAR(slope, 1.0, 0.1) << "alpha " << alpha;
}

TEST(AdaptiveSolve, ErrorIsProportionalToTheToleranceAlpha05) { ExpectProportional(0.5); }
TEST(AdaptiveSolve, ErrorIsProportionalToTheToleranceAlpha08) { ExpectProportional(0.8); }

TEST(AdaptiveSolve, RefinesNearT0AndCoarsensAfter) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0);
  const Solution s = Solve(problem.problem, Adaptive(SchemeType::kPi2Implicit, 1e-6, 1e-6));
  ASSERT_TRUE(s.IsUsable()) << s.message;
  const double first = s.t[1] - s.t[0];
  double largest = 0.0;
  for (std::size_t n = 1; n < s.t.size(); ++n) largest = std::max(largest, s.t[n] - s.t[n - 1]);
  EXPECT_LT(first, 1e-3);                 // the t^alpha layer is resolved
  EXPECT_GT(largest, 1e3 * first);        // and the steps grow after it
  EXPECT_LT(s.t.size(), 2000u);
}

// D^0.8 y = y^2, y(0) = 1 blows up in finite time: the steps shrink to the floor, and the
// solve ends with kStepSizeTooSmall naming t and h, the points before kept.
TEST(AdaptiveSolve, StepSizeFloorEndsTheSolveKeepingThePoints) {
  Problem p = Problem::System(Eigen::VectorXd::Constant(1, 0.8), Eigen::VectorXd::Ones(1),
                              [](double, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f = y.cwiseProduct(y); },
                              0.0, 5.0);
  SolverOptions options = Adaptive(SchemeType::kPi2Implicit, 1e-4, 1e-4);
  options.min_step = 1e-7;
  const Solution s = Solve(p, options);
  EXPECT_EQ(s.status, SolverStatus::kStepSizeTooSmall) << s.message;
  EXPECT_NE(s.message.find("t = "), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("h = "), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("min_step"), std::string::npos) << s.message;
  ASSERT_GT(s.t.size(), 10u);
  EXPECT_EQ(s.t.size(), static_cast<std::size_t>(s.y.cols()));
  EXPECT_TRUE(s.y.allFinite());
  EXPECT_LT(s.t.back(), 5.0);
  EXPECT_EQ(s.failed_time, s.t.back());
  EXPECT_GT(s.y(0, s.y.cols() - 1), 100.0);  // it got close to the blow-up
}

TEST(AdaptiveSolve, MaxStepsEndsTheSolveKeepingThePoints) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0);
  SolverOptions options = Adaptive(SchemeType::kPi2Implicit, 1e-8, 1e-8);
  options.max_steps = 20;
  const Solution s = Solve(problem.problem, options);
  EXPECT_EQ(s.status, SolverStatus::kStepSizeTooSmall);
  EXPECT_NE(s.message.find("max_steps = 20"), std::string::npos) << s.message;
  EXPECT_EQ(s.t.size(), 21u);
  EXPECT_EQ(s.stats.accepted_steps, 20u);
  EXPECT_EQ(s.failed_time, s.t.back());
}

// Two decoupled relaxations; only the second component's tolerance is tightened, and only
// its error falls.
TEST(AdaptiveSolve, PerComponentTolerances) {
  Problem p = Problem::System(Eigen::VectorXd::Constant(2, 0.5), Eigen::VectorXd::Ones(2),
                              [](double, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f = -y; },
                              0.0, 2.0);
  const CatalogProblem reference = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 2.0);
  const double exact = reference.exact(2.0)[0];
  SolverOptions options = Adaptive(SchemeType::kPi2Implicit, 1e-4, 1e-4);
  const Solution loose = Solve(p, options);
  options.component_rtol = {1e-4, 1e-8};
  options.component_atol = {1e-4, 1e-8};
  const Solution tight = Solve(p, options);
  ASSERT_TRUE(loose.IsUsable() && tight.IsUsable()) << tight.message;
  const double loose_error = std::abs(loose.final_value()[1] - exact);
  const double tight_error = std::abs(tight.final_value()[1] - exact);
  EXPECT_LT(tight_error, 1e-2 * loose_error);
  EXPECT_GT(tight.t.size(), 3 * loose.t.size());
}

TEST(AdaptiveSolve, RefusalsNameTheCause) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  auto refusal = [&](SolverOptions options) {
    const Solution s = Solve(problem.problem, options);
    EXPECT_EQ(s.status, SolverStatus::kInvalidInput);
    EXPECT_TRUE(s.t.empty());
    return s.message;
  };
  SolverOptions o = Adaptive(SchemeType::kFlmmBdf2, 1e-6, 1e-6);
  EXPECT_NE(refusal(o).find("needs a uniform mesh"), std::string::npos);
  o = Adaptive(SchemeType::kAbm, 1e-6, 1e-6);
  o.history = HistoryType::kFft;
  EXPECT_NE(refusal(o).find("needs a uniform mesh"), std::string::npos);
  o = Adaptive(SchemeType::kAbm, 1e-6, 1e-6);
  o.step_size = 0.1;
  EXPECT_NE(refusal(o).find("leave step_size"), std::string::npos);
  o = Adaptive(SchemeType::kAbm, 0.0, 1e-6);
  EXPECT_NE(refusal(o).find("SolverOptions::rtol = 0"), std::string::npos);
  o = Adaptive(SchemeType::kAbm, 1e-6, 1e-6);
  o.component_atol = {1e-6, 1e-6};
  EXPECT_NE(refusal(o).find("component_atol has 2 entries"), std::string::npos);
}

}  // namespace
}  // namespace frode
