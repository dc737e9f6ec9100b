// What Solve() decides before the first step: the history `auto` stands for, the memory
// Newton's Jacobian will take, the work estimate and its ceiling; and the conveniences of
// Problem::System and Solution (final value, interpolation, thinning).
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "frode/solvers/rhs_evaluator.h"
#include "frode/solvers/solve.h"
#include "frode/solvers/solve_estimates.h"
#include "frode/special/mittag_leffler.h"
#include "frode/verification/problem_catalog.h"
#include "tridiagonal_system.h"

namespace frode {
namespace {

bool Contains(const std::string& text, const std::string& fragment) {
  return text.find(fragment) != std::string::npos;
}

const CatalogProblem& Relaxation() {
  static const CatalogProblem p = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  return p;
}

SolverOptions Steps(std::size_t n, SchemeType scheme = SchemeType::kAbm) {
  SolverOptions options;
  options.scheme = scheme;
  options.num_steps = n;
  return options;
}

TEST(AutoHistory, IsTheDefaultAndChoosesByStepsMeshAndMemory) {
  EXPECT_EQ(SolverOptions().history, HistoryType::kAuto);
  EXPECT_EQ(Solve(Relaxation().problem, Steps(64)).history, HistoryType::kDirect);
  EXPECT_EQ(Solve(Relaxation().problem, Steps(kAutoHistoryFftFromSteps)).history, HistoryType::kFft);
  // A large system crosses over later.
  Problem large;
  large.alpha = Eigen::VectorXd::Constant(kAutoHistoryLargeDimension, 0.5);
  large.initial_conditions.assign(kAutoHistoryLargeDimension, Eigen::VectorXd::Constant(1, 1.0));
  large.rhs = [](double, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f = -y; };
  EXPECT_EQ(Solve(large, Steps(kAutoHistoryFftFromStepsLarge / 2)).history, HistoryType::kDirect);
  EXPECT_EQ(Solve(large, Steps(kAutoHistoryFftFromStepsLarge)).history, HistoryType::kFft);
  SolverOptions graded = Steps(512, SchemeType::kL1);
  graded.mesh_grading = 2.0;  // fft needs a uniform mesh
  EXPECT_EQ(Solve(Relaxation().problem, graded).history, HistoryType::kDirect);

  // 2^16 steps: fft's blocks and the solution need ~6 MiB, soe's fixed storage less.
  SolverOptions tight = Steps(1 << 16);
  const std::size_t fft_bytes = [&] {
    SolverOptions fft = tight;
    fft.history = HistoryType::kFft;
    return EstimateSolveBytes(Relaxation().problem, fft);
  }();
  SolverOptions soe = tight;
  soe.history = HistoryType::kSoe;
  const std::size_t soe_bytes = EstimateSolveBytes(Relaxation().problem, soe);
  ASSERT_LT(soe_bytes, fft_bytes);
  tight.memory_limit_bytes = (soe_bytes + fft_bytes) / 2;
  const Solution s = Solve(Relaxation().problem, tight);
  EXPECT_EQ(s.status, SolverStatus::kSuccess) << s.message;
  EXPECT_EQ(s.history, HistoryType::kSoe);
}

TEST(AutoHistory, AgreesWithDirectOnTheCatalog) {
  for (const std::string& name : CatalogProblemNames()) {
    ProblemParameters parameters;
    if (name == "multi-order") parameters.alpha = {0.8, 0.7};
    else if (name != "bagley-torvik") parameters.alpha = {0.6};
    std::string error;
    auto catalog = MakeCatalogProblem(name, parameters, &error);
    ASSERT_TRUE(catalog) << error;
    SolverOptions direct = Steps(kAutoHistoryFftFromStepsLarge, SchemeType::kPi2Implicit);
    if (!catalog->problem.is_multi_term() && name != "heat") direct.scheme = SchemeType::kAbm;
    SolverOptions automatic = direct;
    direct.history = HistoryType::kDirect;
    const Solution a = Solve(catalog->problem, automatic);
    const Solution b = Solve(catalog->problem, direct);
    ASSERT_EQ(a.status, b.status) << name << ": " << a.message << " / " << b.message;
    if (!a.IsUsable()) continue;
    EXPECT_EQ(a.history, HistoryType::kFft) << name;
    const double scale = std::max(1.0, b.y.cwiseAbs().maxCoeff());
    EXPECT_LE((a.y - b.y).cwiseAbs().maxCoeff(), 1e-12 * scale) << name;
  }
}

TEST(WorkEstimate, RefusesAnHoursLongDirectSolveBeforeItStartsAndSuggestsWhatFits) {
  // h = 1e-8 on [0, 1]: 1e8 steps of O(N^2) direct history, ~5e15 multiply-adds.
  SolverOptions options;
  options.step_size = 1e-8;
  options.history = HistoryType::kDirect;
  options.memory_limit_bytes = std::size_t{1} << 50;  // memory is not the question here
  const Solution s = Solve(Relaxation().problem, options);
  EXPECT_EQ(s.status, SolverStatus::kWorkLimitExceeded) << s.message;
  EXPECT_TRUE(s.t.empty());
  EXPECT_TRUE(Contains(s.message, "SolverOptions::max_work")) << s.message;
  EXPECT_TRUE(Contains(s.message, "SolverOptions::history = fft")) << s.message;
  EXPECT_TRUE(Contains(s.message, "hours") || Contains(s.message, "days")) << s.message;
  EXPECT_FALSE(Contains(s.message, "--")) << "library messages name no CLI flag: " << s.message;
  EXPECT_GT(EstimateSolveWork(Relaxation().problem, options), 1e15);

  // The estimate grows as N^2 for direct and about N log^2 N for fft.
  SolverOptions small = Steps(1000);
  small.history = HistoryType::kDirect;
  SolverOptions large = Steps(10000);
  large.history = HistoryType::kDirect;
  const double ratio = EstimateSolveWork(Relaxation().problem, large) /
                       EstimateSolveWork(Relaxation().problem, small);
  EXPECT_GT(ratio, 80.0);
  EXPECT_LT(ratio, 120.0);

  // A raised ceiling lets a solve through; 0 removes it.
  SolverOptions modest = Steps(4096);
  modest.history = HistoryType::kDirect;
  modest.max_work = 1e6;
  EXPECT_EQ(Solve(Relaxation().problem, modest).status, SolverStatus::kWorkLimitExceeded);
  modest.max_work = 0.0;
  EXPECT_EQ(Solve(Relaxation().problem, modest).status, SolverStatus::kSuccess);
  modest.max_work = -1.0;
  EXPECT_EQ(Solve(Relaxation().problem, modest).status, SolverStatus::kInvalidInput);
}

TEST(MemoryEstimate, RefusalNamesTheLibraryOptionNotACliFlag) {
  SolverOptions options = Steps(1 << 20);
  options.history = HistoryType::kFft;
  options.memory_limit_bytes = 1 << 20;
  const Solution s = Solve(Relaxation().problem, options);
  EXPECT_EQ(s.status, SolverStatus::kInsufficientMemory);
  EXPECT_TRUE(Contains(s.message, "SolverOptions::history = soe")) << s.message;
  EXPECT_FALSE(Contains(s.message, "--")) << s.message;
}

using test_systems::TridiagonalMatrix;

Problem Tridiagonal(int d) { return test_systems::TridiagonalSystem(d); }

TEST(MemoryEstimate, CountsTheJacobianNewtonWillHold) {
  const int d = 10000;
  Problem p = Tridiagonal(d);
  SolverOptions options = Steps(4, SchemeType::kPi1Implicit);
  const double dense = 8.0 * d * d;
  // No Jacobian: KINSOL's dense difference quotients, d^2 doubles.
  EXPECT_GE(static_cast<double>(EstimateSolveBytes(p, options)), dense);
  // A sparse Jacobian or a pattern: O(nnz), far below d^2.
  const Eigen::SparseMatrix<double> a = TridiagonalMatrix(d);
  Problem sparse = p;
  sparse.sparse_jacobian = [a](double, const Eigen::VectorXd&, Eigen::SparseMatrix<double>& jac) {
    jac = a;
  };
  EXPECT_LT(static_cast<double>(EstimateSolveBytes(sparse, options)), dense / 10.0);
  Problem pattern = p;
  pattern.jacobian_pattern = a;
  EXPECT_LT(static_cast<double>(EstimateSolveBytes(pattern, options)), dense / 10.0);
  // Forcing the dense matrix on a sparse Jacobian counts it again.
  options.nonlinear.jacobian = JacobianType::kDense;
  EXPECT_GE(static_cast<double>(EstimateSolveBytes(sparse, options)), dense);
  // An explicit scheme holds no Newton matrix.
  EXPECT_LT(static_cast<double>(EstimateSolveBytes(p, Steps(4))), dense / 100.0);
}

TEST(WorkEstimate, FrodesNewtonOnKluCountsOneFactorizationPerKeptMatrix) {
  // The heat shape: d = 10^4, a tridiagonal Jacobian, 2^12 steps. frode's modified Newton
  // factors once per max_steps_between_jacobians steps (measured: 3 factorizations), KINSOL
  // is counted at one per iteration; before, both were, and the 3 s heat solve was announced
  // as "2.36 minutes" in a warning.
  const int d = 10000;
  Problem p = Tridiagonal(d);
  const Eigen::SparseMatrix<double> a = TridiagonalMatrix(d);
  p.sparse_jacobian = [a](double, const Eigen::VectorXd&, Eigen::SparseMatrix<double>& jac) {
    jac = a;
  };
  SolverOptions options = Steps(4096, SchemeType::kPi2Implicit);
  options.history = HistoryType::kFft;
  options.nonlinear.jacobian = JacobianType::kSparse;
  const double history_and_f = [&] {
    SolverOptions fixed_point = options;
    fixed_point.nonlinear.type = NonlinearSolverType::kFixedPoint;
    return EstimateSolveWork(p, fixed_point);
  }();
  const double newton = EstimateSolveWork(p, options) - history_and_f;
  options.nonlinear.type = NonlinearSolverType::kKinsol;
  const double kinsol = EstimateSolveWork(p, options) - history_and_f;
  // Per step: 3 iterations x (factorization + solve) against 3 solves + 1/20 factorization;
  // a factorization costs kKluWorkPerFactorEntry solves.
  const double expected_ratio = 3.0 * (kKluWorkPerFactorEntry + 1.0) /
                                (3.0 + kKluWorkPerFactorEntry / kAutomaticStepsBetweenSparseJacobians);
  EXPECT_NEAR(kinsol / newton, expected_ratio, 1e-6 * expected_ratio);
  // The whole estimate stays under the warning threshold (1/100 of the default max_work).
  options.nonlinear.type = NonlinearSolverType::kNewton;
  EXPECT_LT(EstimateSolveWork(p, options), kDefaultMaxWork / 100.0);
  // Refreshing every step costs a factorization per step again.
  options.nonlinear.max_steps_between_jacobians = 1;
  EXPECT_NEAR((EstimateSolveWork(p, options) - history_and_f) / kinsol, 1.0, 1e-9);
}

TEST(MemoryEstimate, NewtonWithASparseJacobianAllocatesNoDenseMatrix) {
  // d = 2e5: a dense d x d would be 320 GB, so allocating one fails the solve.
  const int d = 200000;
  Problem p = Tridiagonal(d);
  const Eigen::SparseMatrix<double> a = TridiagonalMatrix(d);
  p.sparse_jacobian = [a](double, const Eigen::VectorXd&, Eigen::SparseMatrix<double>& jac) {
    if (jac.nonZeros() == 0) jac = a;
  };
  SolverOptions options = Steps(2, SchemeType::kPi1Implicit);
  options.nonlinear.jacobian = JacobianType::kSparse;
  Solution s;
  ASSERT_NO_THROW(s = Solve(p, options));
  EXPECT_EQ(s.status, SolverStatus::kSuccess) << s.message;
}

TEST(FiniteDifferenceJacobian, ALargeSystemWithoutAJacobianGetsAWarningNamingTheCost) {
  const int d = kFiniteDifferenceJacobianWarningDimension + 50;
  const Solution s = Solve(Tridiagonal(d), Steps(2, SchemeType::kPi1Implicit));
  ASSERT_EQ(s.status, SolverStatus::kSuccess) << s.message;
  bool warned = false;
  for (const std::string& w : s.warnings)
    warned |= Contains(w, "dense finite-difference Jacobian") && Contains(w, "jacobian_pattern") &&
              Contains(w, std::to_string(d) + " calls of f");
  EXPECT_TRUE(warned);
  // Below the threshold, or with a pattern, no such warning.
  Problem pattern = Tridiagonal(d);
  pattern.jacobian_pattern = TridiagonalMatrix(d);
  for (const std::string& w : Solve(pattern, Steps(2, SchemeType::kPi1Implicit)).warnings)
    EXPECT_FALSE(Contains(w, "finite-difference")) << w;
}

TEST(FiniteDifferenceJacobian, AColouredPatternGivesTheAnalyticSolutionWithFewCallsOfF) {
  int colours = 0;
  const std::vector<int> colour = ColourColumns(TridiagonalMatrix(50), &colours);
  EXPECT_EQ(colours, 3);
  for (int j = 0; j + 1 < 50; ++j) EXPECT_NE(colour[j], colour[j + 1]);

  const int d = 400;
  const Eigen::SparseMatrix<double> a = TridiagonalMatrix(d);
  Problem analytic = Tridiagonal(d);
  analytic.sparse_jacobian = [a](double, const Eigen::VectorXd&, Eigen::SparseMatrix<double>& jac) {
    jac = a;
  };
  Problem coloured = Tridiagonal(d);
  coloured.jacobian_pattern = a;
  const SolverOptions options = Steps(32, SchemeType::kPi2Implicit);
  const Solution exact_jac = Solve(analytic, options);
  const Solution fd_jac = Solve(coloured, options);
  ASSERT_EQ(exact_jac.status, SolverStatus::kSuccess) << exact_jac.message;
  ASSERT_EQ(fd_jac.status, SolverStatus::kSuccess) << fd_jac.message;
  EXPECT_LE((exact_jac.y - fd_jac.y).cwiseAbs().maxCoeff(), 1e-9);
  // Each Jacobian costs 1 + 3 calls of f, not d.
  ASSERT_GT(fd_jac.stats.jacobian_evaluations, 0u);
  EXPECT_LE(fd_jac.stats.rhs_evaluations,
            exact_jac.stats.rhs_evaluations + 4 * fd_jac.stats.jacobian_evaluations);

  Problem wrong = coloured;
  wrong.jacobian_pattern.resize(3, 3);
  wrong.jacobian_pattern.insert(0, 0) = 1.0;
  EXPECT_EQ(Solve(wrong, options).status, SolverStatus::kInvalidInput);
}

TEST(Convenience, SystemFromVectorsSolvesAMultiOrderProblem) {
  // D^0.8 y0 = -y0, D^0.6 y1 = -2 y1 (decoupled: exact Mittag-Leffler values), and
  // D^1.5 y2 = 0 with y2(0) = 1, y2'(0) = 3: y2 = 1 + 3 t.
  Eigen::Vector3d alpha(0.8, 0.6, 1.5), y0(1.0, 2.0, 1.0), dy0(0.0, 0.0, 3.0);
  const Problem p = Problem::System(
      alpha, y0,
      [](double, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
        f << -y[0], -2.0 * y[1], 0.0;
      },
      0.0, 1.0, dy0);
  std::string error;
  ASSERT_TRUE(p.IsValid(&error)) << error;
  const Solution s = Solve(p, Steps(1024, SchemeType::kPi2Implicit));
  ASSERT_EQ(s.status, SolverStatus::kSuccess) << s.message;
  const Eigen::VectorXd last = s.final_value();
  EXPECT_NEAR(last[0], MittagLeffler(0.8, 1.0, -1.0), 1e-5);
  EXPECT_NEAR(last[1], 2.0 * MittagLeffler(0.6, 1.0, -2.0), 1e-5);
  EXPECT_NEAR(last[2], 4.0, 1e-10);

  // Between the mesh points, by the documented 4-point interpolation.
  for (double t : {0.3337, 0.5001, 0.9999}) {
    const Eigen::VectorXd v = s.ValueAt(t);
    ASSERT_EQ(v.size(), 3);
    EXPECT_NEAR(v[0], MittagLeffler(0.8, 1.0, -std::pow(t, 0.8)), 1e-5) << t;
    EXPECT_NEAR(v[2], 1.0 + 3.0 * t, 1e-10) << t;
  }
  EXPECT_EQ(s.ValueAt(1.5).size(), 0);

  EXPECT_THROW(Problem::System(alpha, Eigen::Vector2d(1, 2), p.rhs, 0.0, 1.0), std::invalid_argument);
  // A slope for an order <= 1 is an initial value too many, reported by IsValid.
  const Problem extra = Problem::System(alpha, y0, p.rhs, 0.0, 1.0, Eigen::Vector3d(1, 0, 0));
  EXPECT_FALSE(extra.IsValid(&error));
  EXPECT_TRUE(Contains(error, "component 0")) << error;
}

TEST(Convenience, ValueAtIsExactForCubicsAndAtThePoints) {
  Solution s;
  s.status = SolverStatus::kSuccess;
  const int n = 9;
  s.y.resize(1, n);
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k * k;  // non-uniform
    s.t.push_back(t);
    s.y(0, k) = 2.0 - t + 0.5 * t * t * t;
  }
  for (double t : {0.0, 0.05, 0.1, 1.7, 3.9, 6.4}) EXPECT_NEAR(s.ValueAt(t)[0], 2.0 - t + 0.5 * t * t * t, 1e-11) << t;
  for (int k = 0; k < n; ++k) EXPECT_EQ(s.ValueAt(s.t[k])[0], s.y(0, k));
  EXPECT_EQ(s.final_value()[0], s.y(0, n - 1));
}

TEST(Convenience, OutputEveryKeepsEveryKthStepAndTheLast) {
  SolverOptions all = Steps(100);
  SolverOptions thinned = all;
  thinned.output_every = 7;
  const Solution a = Solve(Relaxation().problem, all);
  const Solution b = Solve(Relaxation().problem, thinned);
  ASSERT_EQ(b.status, SolverStatus::kSuccess);
  ASSERT_EQ(b.t.size(), 16u);  // 0, 7, ..., 98 and 100
  EXPECT_EQ(b.y.cols(), 16);
  for (std::size_t k = 0; k + 1 < b.t.size(); ++k) {
    EXPECT_EQ(b.t[k], a.t[7 * k]);
    EXPECT_EQ(b.y(0, k), a.y(0, 7 * k));
  }
  EXPECT_EQ(b.t.back(), 1.0);
  EXPECT_EQ(b.final_value()[0], a.final_value()[0]);
  EXPECT_EQ(b.stats.steps, 100u);
  thinned.output_every = 0;
  EXPECT_EQ(Solve(Relaxation().problem, thinned).status, SolverStatus::kInvalidInput);
}

}  // namespace
}  // namespace frode
