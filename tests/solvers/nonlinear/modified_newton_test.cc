// frode's own modified Newton loop on KLU (modified_newton.h): the Jacobian and factorization
// rules, the roundoff-floor test, the KINSOL rescue, and the failure reports.
#include "frode/solvers/nonlinear/modified_newton.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frode/solvers/solve.h"
#include "frode/tests/solvers/nonlinear/test_systems.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::CubicSystem;
using testing::LambdaSystem;

std::unique_ptr<NonlinearSolver> MakeNewton(NonlinearSolverOptions options, int dimension) {
  std::string error;
  auto solver = CreateModifiedNewtonSolver(options, dimension, &error);
  EXPECT_NE(solver, nullptr) << error;
  return solver;
}

// F(y) = (I + s A) y + k y^3 - b, A the 1D Laplacian stencil (2, -1, -1): linear for k = 0,
// with the exact, constant Jacobian I + s A; for k > 0 the Jacobian moves with y.
struct TridiagonalStep {
  int n = 30;
  double s = 100.0;
  double k = 0.0;
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(30, 1.0, 2.0);

  Eigen::SparseMatrix<double> Matrix(const Eigen::VectorXd& y) const {
    Eigen::SparseMatrix<double> m(n, n);
    for (int i = 0; i < n; ++i) {
      m.insert(i, i) = 1.0 + 2.0 * s + 3.0 * k * y[i] * y[i];
      if (i > 0) m.insert(i, i - 1) = -s;
      if (i + 1 < n) m.insert(i, i + 1) = -s;
    }
    m.makeCompressed();
    return m;
  }
  void Residual(const Eigen::VectorXd& y, Eigen::VectorXd& r) const {
    r = Matrix(Eigen::VectorXd::Zero(n)) * y + k * y.array().cube().matrix() - b;
  }
  LambdaSystem System() const {
    return LambdaSystem(
        n,
        [this](const Eigen::VectorXd& y, Eigen::VectorXd& r) {
          Residual(y, r);
          return true;
        },
        nullptr,
        [this](const Eigen::VectorXd& y, Eigen::SparseMatrix<double>& jac) {
          jac = Matrix(y);
          return true;
        });
  }
  // A step from the guess y, which must converge to max|F| <= 1e-12.
  NonlinearSolveResult Step(NonlinearSolver& solver, LambdaSystem& system,
                            Eigen::VectorXd& y) const {
    const NonlinearSolveResult r = solver.Solve(system, y);
    EXPECT_TRUE(r.converged) << r.flag_name << ": " << r.message;
    Eigen::VectorXd residual;
    Residual(y, residual);
    EXPECT_LE(residual.lpNorm<Eigen::Infinity>(), 1e-12);
    return r;
  }
};

// A linear problem: the first step forms and factors M, every later one runs on the kept
// factorization with one correction (one solve, two residuals); the age refresh finds the
// values unchanged, so M counts as constant and no Jacobian is formed after it.
TEST(ModifiedNewtonTest, LinearProblemFactorsOnceAndSolvesEachStepOnce) {
  TridiagonalStep step;
  LambdaSystem system = step.System();
  auto solver = MakeNewton(NonlinearSolverOptions{}, step.n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(step.n);
  int jacobians = 0, factorizations = 0;
  for (int call = 0; call < 60; ++call) {
    step.b[3] = 1.0 + 0.01 * call;  // a new step: new right-hand side, same matrix
    const NonlinearSolveResult r = step.Step(*solver, system, y);
    EXPECT_EQ(r.iterations, 1) << call;
    EXPECT_EQ(r.residual_evaluations, 2) << call;
    EXPECT_THAT(r.flag_name, StartsWith("NEWTON_")) << call;
    jacobians += r.jacobian_evaluations;
    factorizations += r.factorizations;
  }
  EXPECT_EQ(factorizations, 1);
  EXPECT_EQ(jacobians, 2);  // the first step and the age refresh at step 20
}

// The kept matrix goes stale when the Jacobian changes under it. s +2%: the corrections
// shrink by ~0.02 each, too slowly to reach 1e-12 in NLS_MAXCOR = 3 corrections, so the
// matrix is refreshed within the step. s +50%: the rate ~0.33 is above CRDOWN = 0.3 at the
// second correction: refreshed there. Either way the next step reuses the new matrix.
TEST(ModifiedNewtonTest, KeptJacobianIsRefreshedWhenConvergenceSlows) {
  for (double new_s : {102.0, 150.0}) {
    TridiagonalStep step;
    LambdaSystem system = step.System();
    auto solver = MakeNewton(NonlinearSolverOptions{}, step.n);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(step.n);
    step.Step(*solver, system, y);
    step.s = new_s;
    const NonlinearSolveResult stale = step.Step(*solver, system, y);
    EXPECT_EQ(stale.jacobian_evaluations, 1) << new_s;
    EXPECT_EQ(stale.factorizations, 1) << new_s;
    EXPECT_GE(stale.iterations, 2) << new_s;
    step.b[0] += 0.01;
    const NonlinearSolveResult reused = step.Step(*solver, system, y);
    EXPECT_EQ(reused.jacobian_evaluations, 0) << new_s;
    EXPECT_EQ(reused.iterations, 1) << new_s;
  }
}

// A nonlinear system whose root moves from step to step, the age rule switched off: the
// kept matrix serves several steps (4-5 corrections each at 1e-12), and as it goes stale
// the cap of kMaxCorrectionsWithKeptMatrix corrections refreshes it.
constexpr int kMaxCorrectionsWithKeptMatrix = 5;
TEST(ModifiedNewtonTest, NonlinearStepsReuseAndRefreshTheMatrix) {
  TridiagonalStep step;
  step.s = 10.0;
  step.k = 5.0;
  LambdaSystem system = step.System();
  NonlinearSolverOptions options;
  options.max_steps_between_jacobians = 1000;  // no age refresh: only the rate rules
  auto solver = MakeNewton(options, step.n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(step.n);
  int jacobians = 0, kept = 0;
  for (int call = 0; call < 100; ++call) {
    step.b.array() += 0.005;  // the root, and with it J = I + s A + 3 k diag(y^2), moves
    const NonlinearSolveResult r = step.Step(*solver, system, y);
    if (call == 0) continue;  // exact Newton from y = 0
    jacobians += r.jacobian_evaluations;
    if (r.jacobian_evaluations == 0) ++kept;
    EXPECT_LE(r.iterations, kMaxCorrectionsWithKeptMatrix + 1) << call;
  }
  EXPECT_GT(kept, 50);       // most steps run on a kept matrix...
  EXPECT_GE(jacobians, 10);  // ...which the 5-correction cap refreshes as it goes stale
}

// A kept matrix far off (the cubic's J = 13 at the root y = 2, 1 at y = 0), no line search:
// divergence restarts the step with a fresh matrix, or KINSOL rescues it; the root is found
// from every guess.
TEST(ModifiedNewtonTest, DivergenceWithKeptMatrixStillFindsTheRoot) {
  NonlinearSolverOptions options;
  options.jacobian = JacobianType::kSparse;
  auto solver = MakeNewton(options, 1);
  LambdaSystem cubic = CubicSystem();
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  ASSERT_TRUE(solver->Solve(cubic, y).converged);
  for (double guess : {0.0, -3.0, 40.0, 2.5}) {
    y.setConstant(guess);
    const NonlinearSolveResult r = solver->Solve(cubic, y);
    ASSERT_TRUE(r.converged) << guess << ": " << r.message;
    EXPECT_NEAR(y[0], 2.0, 1e-12) << guess;
  }
}

// Full Newton steps on atan(y) = 0 diverge from |y| = 3; frode's loop fails, and KINSOL's
// line search (the rescue) converges: the step succeeds with KINSOL's flag.
TEST(ModifiedNewtonTest, KinsolLineSearchRescuesAFailedStep) {
  LambdaSystem atan_system(
      1,
      [](const Eigen::VectorXd& y, Eigen::VectorXd& r) {
        r[0] = std::atan(y[0]);
        return true;
      },
      nullptr,
      [](const Eigen::VectorXd& y, Eigen::SparseMatrix<double>& jac) {
        testing::ToSparse(Eigen::MatrixXd::Constant(1, 1, 1.0 / (1.0 + y[0] * y[0])), jac);
        return true;
      });
  auto solver = MakeNewton(NonlinearSolverOptions{}, 1);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 3.0);
  const NonlinearSolveResult r = solver->Solve(atan_system, y);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_THAT(r.flag_name, StartsWith("KIN_"));
  EXPECT_NEAR(y[0], 0.0, 1e-12);
  EXPECT_GT(r.iterations, 2);  // both runs are counted
}

// No root (y^2 + 1 = 0): the rescue fails too, and the message names KINSOL's flag and what
// frode's loop saw; y is the rescue's last iterate.
TEST(ModifiedNewtonTest, NoRootFailsWithBothCauses) {
  LambdaSystem no_root(
      1,
      [](const Eigen::VectorXd& y, Eigen::VectorXd& r) {
        r[0] = y[0] * y[0] + 1.0;
        return true;
      },
      nullptr,
      [](const Eigen::VectorXd& y, Eigen::SparseMatrix<double>& jac) {
        testing::ToSparse(Eigen::MatrixXd::Constant(1, 1, 2.0 * y[0]), jac);
        return true;
      });
  auto solver = MakeNewton(NonlinearSolverOptions{}, 1);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 0.7);
  const NonlinearSolveResult r = solver->Solve(no_root, y);
  EXPECT_FALSE(r.converged);
  EXPECT_THAT(r.flag_name, StartsWith("KIN_"));
  EXPECT_THAT(r.message, HasSubstr("frode's modified Newton failed"));
  EXPECT_TRUE(y.allFinite());
}

// A Jacobian that cannot be evaluated fails as KINSOL's KIN_LSETUP_FAIL would, and a
// dimension mismatch is refused before anything runs.
TEST(ModifiedNewtonTest, BadJacobianAndDimensionAreReported) {
  LambdaSystem bad(
      1,
      [](const Eigen::VectorXd& y, Eigen::VectorXd& r) {
        r[0] = y[0] - 1.0;
        return true;
      },
      nullptr, [](const Eigen::VectorXd&, Eigen::SparseMatrix<double>&) { return false; });
  auto solver = MakeNewton(NonlinearSolverOptions{}, 1);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
  NonlinearSolveResult r = solver->Solve(bad, y);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.flag_name, "KIN_LSETUP_FAIL");
  EXPECT_THAT(r.message, HasSubstr("Jacobian"));
  Eigen::VectorXd y2 = Eigen::VectorXd::Zero(2);
  r = solver->Solve(bad, y2);
  EXPECT_EQ(r.flag_name, "FRODE_DIMENSION_MISMATCH");
}

// An exception from the system reaches the caller; the solver drops its matrix and solves
// the next step normally.
TEST(ModifiedNewtonTest, ExceptionPropagatesAndSolverSurvives) {
  TridiagonalStep step;
  bool throw_now = false;
  LambdaSystem system(
      step.n,
      [&](const Eigen::VectorXd& y, Eigen::VectorXd& r) {
        if (throw_now) throw std::runtime_error("user f failed");
        step.Residual(y, r);
        return true;
      },
      nullptr,
      [&](const Eigen::VectorXd& y, Eigen::SparseMatrix<double>& jac) {
        jac = step.Matrix(y);
        return true;
      });
  auto solver = MakeNewton(NonlinearSolverOptions{}, step.n);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(step.n);
  step.Step(*solver, system, y);
  throw_now = true;
  EXPECT_THROW(solver->Solve(system, y), std::runtime_error);
  throw_now = false;
  EXPECT_EQ(step.Step(*solver, system, y).jacobian_evaluations, 1);
}

// Dense Newton matrices go to KINSOL unchanged (its flags), sparse ones to frode's loop.
TEST(ModifiedNewtonTest, DenseSystemsGoToKinsol) {
  for (JacobianType jacobian : {JacobianType::kAutomatic, JacobianType::kDense,
                                JacobianType::kSparse, JacobianType::kFiniteDifference}) {
    NonlinearSolverOptions options;
    options.jacobian = jacobian;
    auto solver = MakeNewton(options, 1);
    LambdaSystem cubic = CubicSystem(/*dense=*/true, /*sparse=*/false);
    Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 1.0);
    const NonlinearSolveResult r = solver->Solve(cubic, y);
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_NEAR(y[0], 2.0, 1e-12);
    EXPECT_THAT(r.flag_name, StartsWith(jacobian == JacobianType::kSparse ? "NEWTON_" : "KIN_"))
        << ToString(jacobian);
  }
}

// The ill-conditioned heat case at a size that runs in a fraction of a second: cond(M) ~
// mu / dx^2 ~ 1e6 puts F's roundoff (~1e-9) far above function_tolerance = 1e-12, so no
// step can pass the residual test, and every step ends at the roundoff floor after one
// correction: no line search, no second correction, the same answer as KINSOL.
TEST(ModifiedNewtonTest, IllConditionedHeatStopsAtTheFloorWithoutLineSearch) {
  const CatalogProblem heat = MakeHeat(0.5, 2000, 1.0);
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.history = HistoryType::kFft;
  options.num_steps = 256;
  options.nonlinear.jacobian = JacobianType::kSparse;
  const Solution newton = Solve(heat.problem, options);
  ASSERT_TRUE(newton.IsUsable()) << newton.message;
  const double steps = static_cast<double>(newton.stats.steps);
  EXPECT_LE(static_cast<double>(newton.stats.newton_iterations), 2.0 * steps);
  EXPECT_LE(static_cast<double>(newton.stats.newton_iterations), 1.05 * steps);
  EXPECT_LE(newton.stats.jacobian_evaluations, 3u);
  options.nonlinear.type = NonlinearSolverType::kKinsol;
  const Solution kinsol = Solve(heat.problem, options);
  ASSERT_TRUE(kinsol.IsUsable()) << kinsol.message;
  EXPECT_GT(kinsol.stats.rhs_evaluations, newton.stats.rhs_evaluations + steps);
  EXPECT_LE((newton.y - kinsol.y).cwiseAbs().maxCoeff(), 1e-9);
  const double error = (newton.y.col(newton.y.cols() - 1) -
                        heat.exact(newton.t.back())).cwiseAbs().maxCoeff();
  EXPECT_LT(error, 1e-4);
}

// Through Solve(): a sparse nonlinear problem solved with frode's loop matches KINSOL's,
// with fewer Jacobians than steps.
TEST(ModifiedNewtonTest, NonlinearReactionDiffusionMatchesKinsol) {
  CatalogProblem heat = MakeHeat(0.7, 40, 1.0);
  Problem p = heat.problem;
  p.name = "heat-cubic";
  for (auto& ic : p.initial_conditions) ic[0] *= 3.0;
  const auto linear_rhs = p.rhs;
  p.rhs = [linear_rhs](double t, const Eigen::VectorXd& u, Eigen::VectorXd& f) {
    linear_rhs(t, u, f);
    f -= u.array().cube().matrix();
  };
  const auto linear_jacobian = p.sparse_jacobian;
  p.sparse_jacobian = [linear_jacobian](double t, const Eigen::VectorXd& u,
                                        Eigen::SparseMatrix<double>& jac) {
    linear_jacobian(t, u, jac);
    for (int i = 0; i < u.size(); ++i) jac.coeffRef(i, i) = -2.0 * 1681.0 - 3.0 * u[i] * u[i];
  };
  SolverOptions options;
  options.scheme = SchemeType::kL1;
  options.num_steps = 200;
  const Solution newton = Solve(p, options);
  ASSERT_TRUE(newton.IsUsable()) << newton.message;
  options.nonlinear.type = NonlinearSolverType::kKinsol;
  const Solution kinsol = Solve(p, options);
  ASSERT_TRUE(kinsol.IsUsable()) << kinsol.message;
  EXPECT_LE((newton.y - kinsol.y).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(newton.stats.jacobian_evaluations, newton.stats.steps / 2);
  EXPECT_GT(newton.stats.jacobian_evaluations, newton.stats.steps / 20);
}

// A Newton failure through Solve(): the cubic term switched on at t = 0.5 needs more than
// the one correction allowed; frode's loop and KINSOL's rescue both fail, and the report
// names the flag, the step and t, and keeps the steps before it.
TEST(ModifiedNewtonTest, FailureThroughSolveNamesStepAndTime) {
  Problem p = Problem::Scalar("turns-nonlinear", 0.6, {1.0}, [](double t, double y) {
    return t < 0.5 ? -y : -y - 5.0 * y * y * y;
  }, 0.0, 1.0);
  p.sparse_jacobian = [](double t, const Eigen::VectorXd& y, Eigen::SparseMatrix<double>& jac) {
    testing::ToSparse(
        Eigen::MatrixXd::Constant(1, 1, t < 0.5 ? -1.0 : -1.0 - 15.0 * y[0] * y[0]), jac);
  };
  SolverOptions options;
  options.scheme = SchemeType::kPi1Implicit;
  options.num_steps = 64;
  options.nonlinear.max_iterations = 1;
  const Solution s = Solve(p, options);
  EXPECT_EQ(s.status, SolverStatus::kNonlinearSolverFailed);
  EXPECT_THAT(s.message, HasSubstr("KIN_MAXITER_REACHED"));
  EXPECT_THAT(s.message, HasSubstr("frode's modified Newton failed"));
  EXPECT_THAT(s.message, HasSubstr("step 32 "));
  EXPECT_EQ(s.failed_step, 32u);
  EXPECT_DOUBLE_EQ(s.failed_time, 0.5);
  ASSERT_EQ(s.num_points(), 32u);
  options.nonlinear.max_iterations = 50;
  const Solution full = Solve(p, options);
  ASSERT_TRUE(full.IsUsable()) << full.message;
  EXPECT_LT((s.y - full.y.leftCols(32)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ModifiedNewtonTest, FactoryRejectsInvalidOptionsAndDimension) {
  NonlinearSolverOptions options;
  options.max_iterations = 0;
  std::string error;
  EXPECT_EQ(CreateModifiedNewtonSolver(options, 1, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("NonlinearSolverOptions::max_iterations"));
  EXPECT_EQ(CreateModifiedNewtonSolver(NonlinearSolverOptions{}, 0, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("dimension = 0"));
}

}  // namespace
}  // namespace frode
