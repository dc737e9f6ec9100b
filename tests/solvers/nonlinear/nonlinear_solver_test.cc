#include "frode/solvers/nonlinear/nonlinear_solver.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frode/tests/solvers/nonlinear/test_systems.h"

namespace frode {
namespace {

using ::testing::HasSubstr;

TEST(NonlinearSolverOptionsTest, DefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(NonlinearSolverOptions{}.IsValid(&error));
  EXPECT_EQ(error, "untouched");
  EXPECT_TRUE(NonlinearSolverOptions{}.IsValid(nullptr));
}

TEST(NonlinearSolverOptionsTest, InvalidFieldsAreNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::function<void(NonlinearSolverOptions&)> corrupt;
    std::string expected;
  };
  const std::string ftol = "NonlinearSolverOptions::function_tolerance";
  const Case cases[] = {
      {[](auto& o) { o.function_tolerance = 0.0; }, ftol + " = 0"},
      {[](auto& o) { o.function_tolerance = -1e-8; }, ftol},
      {[nan](auto& o) { o.function_tolerance = nan; }, ftol},
      {[inf](auto& o) { o.function_tolerance = inf; }, ftol},
      {[](auto& o) { o.step_tolerance = 0.0; }, "NonlinearSolverOptions::step_tolerance = 0"},
      {[nan](auto& o) { o.step_tolerance = nan; }, "NonlinearSolverOptions::step_tolerance"},
      {[](auto& o) { o.max_iterations = 0; }, "NonlinearSolverOptions::max_iterations = 0"},
      {[](auto& o) { o.max_setup_calls = 0; }, "NonlinearSolverOptions::max_setup_calls = 0"},
      {[](auto& o) { o.max_newton_step = -1.0; }, "NonlinearSolverOptions::max_newton_step = -1"},
      {[inf](auto& o) { o.max_newton_step = inf; }, "NonlinearSolverOptions::max_newton_step"},
      {[](auto& o) { o.type = static_cast<NonlinearSolverType>(7); },
       "NonlinearSolverOptions::type = 7"},
      {[](auto& o) { o.jacobian = static_cast<JacobianType>(9); },
       "NonlinearSolverOptions::jacobian = 9"},
  };
  for (const Case& c : cases) {
    NonlinearSolverOptions options;
    c.corrupt(options);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << c.expected;
    EXPECT_THAT(error, HasSubstr(c.expected));
    // The factory refuses the same options with the same message.
    std::string factory_error;
    EXPECT_EQ(CreateNonlinearSolver(options, 2, &factory_error), nullptr) << c.expected;
    EXPECT_THAT(factory_error, HasSubstr(c.expected));
  }
}

TEST(NonlinearSolverOptionsTest, NamesRoundTrip) {
  for (auto type : {NonlinearSolverType::kNewton, NonlinearSolverType::kFixedPoint,
                    NonlinearSolverType::kKinsol})
    EXPECT_EQ(NonlinearSolverTypeFromString(ToString(type)), type);
  for (auto jacobian : {JacobianType::kAutomatic, JacobianType::kDense, JacobianType::kSparse,
                        JacobianType::kFiniteDifference})
    EXPECT_EQ(JacobianTypeFromString(ToString(jacobian)), jacobian);
  EXPECT_FALSE(NonlinearSolverTypeFromString("broyden").has_value());
  EXPECT_FALSE(JacobianTypeFromString("banded").has_value());
}

TEST(CreateNonlinearSolverTest, DispatchesToEachBackend) {
  for (auto type : {NonlinearSolverType::kNewton, NonlinearSolverType::kFixedPoint,
                    NonlinearSolverType::kKinsol}) {
    NonlinearSolverOptions options;
    options.type = type;
    std::string error;
    auto solver = CreateNonlinearSolver(options, 1, &error);
    ASSERT_NE(solver, nullptr) << ToString(type) << ": " << error;
    // y = 0.5 cos(y) + 1 is a contraction, so both backends solve it.
    testing::LambdaSystem system(
        1,
        [](const Eigen::VectorXd& y, Eigen::VectorXd& r) {
          r[0] = y[0] - 0.5 * std::cos(y[0]) - 1.0;
          return true;
        },
        [](const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
          jac(0, 0) = 1.0 + 0.5 * std::sin(y[0]);
          return true;
        });
    Eigen::VectorXd y = Eigen::VectorXd::Zero(1);
    const NonlinearSolveResult result = solver->Solve(system, y);
    ASSERT_TRUE(result.converged) << ToString(type) << ": " << result.message;
    EXPECT_NEAR(y[0] - 0.5 * std::cos(y[0]) - 1.0, 0.0, 1e-12);
    // Which backend ran shows in the flag's prefix (newton hands a dense Jacobian to KINSOL).
    EXPECT_EQ(result.flag_name.substr(0, 4),
              type == NonlinearSolverType::kFixedPoint ? "FIXE" : "KIN_");
  }
}

TEST(CreateNonlinearSolverTest, RejectsBadDimension) {
  std::string error;
  EXPECT_EQ(CreateNonlinearSolver(NonlinearSolverOptions{}, 0, &error), nullptr);
  EXPECT_THAT(error, HasSubstr("dimension = 0"));
}

}  // namespace
}  // namespace frode
