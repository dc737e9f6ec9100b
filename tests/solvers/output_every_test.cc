// SolverOptions::output_every = k on a fixed mesh stores only the kept points (step_values.h,
// solve.cc's StepStore): the kept points must be bit for bit those of the solve that keeps
// every point, for every scheme; failed and stopped solves keep their last computed step;
// the memory estimate shrinks with k.
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

// The points a thinned solve of `full`'s steps must hold: 0, k, 2k, ... and the last.
void ExpectKeptPointsOf(const Solution& full, const Solution& thinned, std::size_t every,
                        const std::string& what) {
  ASSERT_EQ(thinned.status, full.status) << what << ": " << thinned.message;
  std::vector<std::size_t> steps;
  for (std::size_t n = 0; n < full.t.size(); n += every) steps.push_back(n);
  if (steps.back() != full.t.size() - 1) steps.push_back(full.t.size() - 1);
  ASSERT_EQ(thinned.t.size(), steps.size()) << what;
  ASSERT_EQ(thinned.y.cols(), static_cast<Eigen::Index>(steps.size())) << what;
  ASSERT_EQ(thinned.y.rows(), full.y.rows()) << what;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(thinned.t[k], full.t[steps[k]]) << what << ", point " << k;
    for (Eigen::Index i = 0; i < full.y.rows(); ++i)
      ASSERT_EQ(thinned.y(i, static_cast<Eigen::Index>(k)),
                full.y(i, static_cast<Eigen::Index>(steps[k])))
          << what << ", point " << k << " (step " << steps[k] << "), component " << i;
  }
  EXPECT_EQ(thinned.stats.steps, full.stats.steps) << what;
  EXPECT_EQ(thinned.stats.rhs_evaluations, full.stats.rhs_evaluations) << what;
  EXPECT_EQ(thinned.stats.newton_iterations, full.stats.newton_iterations) << what;
}

Solution SolveEvery(const Problem& problem, SolverOptions options, std::size_t every) {
  options.output_every = every;
  return Solve(problem, options);
}

TEST(OutputEvery, EverySchemeKeepsBitIdenticalPointsOnTheUniformMesh) {
  const CatalogProblem system = MakeLinearSystem(0.6, 1.0, 1.0);
  for (const std::string& name : SchemeNames()) {
    const SchemeType scheme = *SchemeTypeFromString(name);
    if (!IsAvailable(scheme)) continue;
    for (HistoryType history : {HistoryType::kDirect, HistoryType::kFft}) {
      SolverOptions options;
      options.scheme = scheme;
      options.history = history;
      options.num_steps = 101;  // not a multiple of the strides: the last point is extra
      const Solution full = Solve(system.problem, options);
      ASSERT_EQ(full.status, SolverStatus::kSuccess) << name << ": " << full.message;
      for (std::size_t every : {2u, 7u, 101u, 500u})
        ExpectKeptPointsOf(full, SolveEvery(system.problem, options, every), every,
                           name + " " + ToString(history) + " every " + std::to_string(every));
    }
  }
}

TEST(OutputEvery, GradedGivenMeshMultiTermAndNewtonOnKlu) {
  SolverOptions graded;
  graded.scheme = SchemeType::kPi2Implicit;
  graded.history = HistoryType::kSoe;
  graded.num_steps = 64;
  graded.mesh_grading = 2.0;
  const CatalogProblem system = MakeLinearSystem(0.4, 1.0, 1.0);
  ExpectKeptPointsOf(Solve(system.problem, graded), SolveEvery(system.problem, graded, 8), 8,
                     "graded pi2-implicit soe");

  SolverOptions given;
  given.scheme = SchemeType::kL1;
  given.history = HistoryType::kDirect;
  for (int i = 0; i <= 40; ++i) given.mesh.push_back(1.0 * (i * i) / 1600.0);
  ExpectKeptPointsOf(Solve(system.problem, given), SolveEvery(system.problem, given, 3), 3,
                     "given mesh l1");

  // Bagley-Torvik: the lower-order term's history starts from y_0 (column 0).
  const CatalogProblem bagley = MakeBagleyTorvik(1.0, 1.0, 1.0);
  SolverOptions multi;
  multi.scheme = SchemeType::kPi2Implicit;
  multi.num_steps = 90;
  ExpectKeptPointsOf(Solve(bagley.problem, multi), SolveEvery(bagley.problem, multi, 4), 4,
                     "multi-term pi2-implicit");

  // Heat: the modified Newton on KLU guesses y_{n-1} from the scratch column.
  const CatalogProblem heat = MakeHeat(0.5, 200, 1.0);
  SolverOptions klu;
  klu.scheme = SchemeType::kPi2Implicit;
  klu.history = HistoryType::kFft;
  klu.num_steps = 256;
  klu.nonlinear.jacobian = JacobianType::kSparse;
  ExpectKeptPointsOf(Solve(heat.problem, klu), SolveEvery(heat.problem, klu, 16), 16,
                     "heat pi2-implicit fft KLU");
}

TEST(OutputEvery, AStoppedSolveKeepsItsLastStepOffTheStride) {
  const CatalogProblem system = MakeLinearSystem(0.6, 1.0, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.num_steps = 100;
  const Solution full = Solve(system.problem, options);
  std::vector<std::size_t> seen;
  options.observer = [&](std::size_t n, double, const Eigen::Ref<const Eigen::VectorXd>& y) {
    seen.push_back(n);
    EXPECT_EQ(y, full.y.col(static_cast<Eigen::Index>(n))) << "the observer's y at step " << n;
    return n == 17 ? ObserverAction::kStop : ObserverAction::kContinue;
  };
  const Solution stopped = SolveEvery(system.problem, options, 5);
  EXPECT_EQ(stopped.status, SolverStatus::kStoppedByObserver);
  EXPECT_EQ(seen.size(), 18u);  // every step, 0..17
  ASSERT_EQ(stopped.t.size(), 5u);  // 0, 5, 10, 15 and 17
  EXPECT_EQ(stopped.t.back(), full.t[17]);
  EXPECT_EQ(stopped.y.col(4), full.y.col(17));
  EXPECT_EQ(stopped.y.col(3), full.y.col(15));
  EXPECT_EQ(stopped.stats.steps, 17u);
  EXPECT_EQ(stopped.failed_step, 17u);
}

TEST(OutputEvery, AFailedStepKeepsTheLastComputedStep) {
  // f throws from t > 0.5 on: steps 1..50 of 100 succeed.
  const CatalogProblem system = MakeLinearSystem(0.6, 1.0, 1.0);
  Problem failing = system.problem;
  const RhsFunction f = system.problem.rhs;
  failing.rhs = [f](double t, const Eigen::VectorXd& y, Eigen::VectorXd& out) {
    if (t > 0.505) throw std::runtime_error("no f past t = 0.5");
    f(t, y, out);
  };
  SolverOptions options;
  options.scheme = SchemeType::kAbm;
  options.history = HistoryType::kDirect;
  options.num_steps = 100;
  options.stability_probe = false;
  const Solution full = Solve(system.problem, options);
  const Solution failed = SolveEvery(failing, options, 8);
  EXPECT_EQ(failed.status, SolverStatus::kCallbackFailed) << failed.message;
  EXPECT_EQ(failed.failed_step, 51u) << failed.message;
  ASSERT_EQ(failed.t.size(), 8u);  // 0, 8, ..., 48 and 50
  EXPECT_EQ(failed.t.back(), full.t[50]);
  EXPECT_EQ(failed.y.col(7), full.y.col(50));
  EXPECT_EQ(failed.stats.steps, 50u);
}

TEST(OutputEvery, TheMemoryEstimateShrinksWithTheStride) {
  const CatalogProblem heat = MakeHeat(0.5, 10000, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.history = HistoryType::kFft;
  options.num_steps = 4096;
  const double all = static_cast<double>(EstimateSolveBytes(heat.problem, options));
  options.output_every = 64;
  const double strided = static_cast<double>(EstimateSolveBytes(heat.problem, options));
  // y of every point is 4097 x 10^4 doubles; at k = 64, 68 columns.
  EXPECT_NEAR(all - strided, 8.0 * 1e4 * (4097 - 68), 8.0 * 4097 * 4);
}

}  // namespace
}  // namespace frode
