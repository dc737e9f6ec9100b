#include "frode/solvers/delay.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>
#include <utility>

#include "frode/solvers/delay_lagged_states.h"
#include "frode/solvers/solve.h"

namespace frode {
namespace {

// phi(t0) and y(t0) further apart than this, relative to max(1, |y(t0)|), get a warning.
constexpr double kHistoryJoinTolerance = 1e-10;

Solution Refuse(SolverStatus status, std::string message) {
  Solution s;
  s.status = status;
  s.message = std::move(message);
  return s;
}

// The ordinary Problem Solve() runs: base with f and the Jacobians evaluated at the lagged
// states `lagged` forms for each call.
Problem WrapDelayProblem(const DelayProblem& problem, LaggedStates* lagged) {
  Problem inner = problem.base;
  auto z = std::make_shared<Eigen::MatrixXd>();
  inner.rhs = [&problem, lagged, z](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    lagged->Evaluate(t, y, *z);
    problem.rhs(t, y, *z, f);
  };
  if (problem.dense_jacobian)
    inner.dense_jacobian = [&problem, lagged, z](double t, const Eigen::VectorXd& y,
                                                 Eigen::MatrixXd& jac) {
      lagged->Evaluate(t, y, *z);
      problem.dense_jacobian(t, y, *z, jac);
    };
  if (problem.sparse_jacobian)
    inner.sparse_jacobian = [&problem, lagged, z](double t, const Eigen::VectorXd& y,
                                                  Eigen::SparseMatrix<double>& jac) {
      lagged->Evaluate(t, y, *z);
      problem.sparse_jacobian(t, y, *z, jac);
    };
  return inner;
}

// Warns when phi(t0) is not y(t0). t0 lies outside phi's domain [t0 - max tau, t0), which
// the solve never evaluates there: a phi that throws or resizes at t0 is not checked.
void CheckHistoryJoin(const DelayProblem& problem, std::vector<std::string>* warnings) {
  const int d = problem.dimension();
  Eigen::VectorXd phi(d);
  try {
    problem.history(problem.base.t0, phi);
  } catch (...) {
    return;
  }
  if (phi.size() != d) return;
  for (int i = 0; i < d; ++i) {
    const double y0 = problem.base.initial_conditions[static_cast<std::size_t>(i)][0];
    if (!(std::abs(phi[i] - y0) <= kHistoryJoinTolerance * std::max(1.0, std::abs(y0)))) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "the history phi(t0) = " << phi[i] << " differs from y(t0) = " << y0
          << " in component " << i
          << ": the lagged state jumps at t0 + tau_j (allowed, but check "
             "DelayProblem::history against base.initial_conditions)";
      warnings->push_back(msg.str());
      return;
    }
  }
}

}  // namespace

double DelayProblem::max_lag() const {
  return lags.empty() ? 0.0 : *std::max_element(lags.begin(), lags.end());
}

bool DelayProblem::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (base.rhs || base.dense_jacobian || base.sparse_jacobian)
    return fail("DelayProblem::base.rhs, base.dense_jacobian and base.sparse_jacobian must be "
                "empty: a delay problem's f and Jacobians take the lagged states and are "
                "DelayProblem::rhs, dense_jacobian and sparse_jacobian");
  if (!rhs) return fail("DelayProblem::rhs is not set");
  if (!history) return fail("DelayProblem::history is not set (phi on [t0 - max tau, t0))");
  if (lags.empty())
    return fail("DelayProblem::lags is empty: give at least one lag tau_j > 0 (an equation "
                "without lags is an ordinary Problem)");
  for (std::size_t j = 0; j < lags.size(); ++j) {
    if (!(std::isfinite(lags[j]) && lags[j] > 0.0)) {
      std::ostringstream msg;
      msg << "DelayProblem::lags[" << j << "] = " << lags[j] << ": every lag must be finite and > 0";
      return fail(msg.str());
    }
  }
  Problem check = base;
  check.rhs = [](double, const Eigen::VectorXd&, Eigen::VectorXd&) {};
  std::string why;
  if (!check.IsValid(&why)) return fail("DelayProblem::base: " + why);
  return true;
}

HistoryFunction DelayProblem::ConstantHistory(Eigen::VectorXd value) {
  return [value = std::move(value)](double, Eigen::VectorXd& y) { y = value; };
}

DelayProblem DelayProblem::Scalar(
    std::string name, double alpha, std::vector<double> initial_values, std::vector<double> lags,
    std::function<double(double t)> history,
    std::function<double(double t, double y, const Eigen::Ref<const Eigen::VectorXd>& z)> f,
    double t0, double T) {
  DelayProblem p;
  p.base = Problem::Scalar(std::move(name), alpha, std::move(initial_values), nullptr, t0, T);
  p.base.rhs = nullptr;
  p.lags = std::move(lags);
  p.history = [history = std::move(history)](double t, Eigen::VectorXd& y) { y[0] = history(t); };
  p.rhs = [f = std::move(f)](double t, const Eigen::VectorXd& y, const Eigen::MatrixXd& lagged,
                             Eigen::VectorXd& out) {
    // The 1 x k lagged matrix is contiguous: a view, not a copy.
    out[0] = f(t, y[0], Eigen::Map<const Eigen::VectorXd>(lagged.data(), lagged.cols()));
  };
  return p;
}

DelayProblem DelayProblem::System(Eigen::VectorXd alpha, const Eigen::VectorXd& y0,
                                  std::vector<double> lags, HistoryFunction history,
                                  DelayRhsFunction f, double t0, double T,
                                  const Eigen::VectorXd& dy0) {
  DelayProblem p;
  p.base = Problem::System(std::move(alpha), y0, nullptr, t0, T, dy0);
  p.base.name = "delay system";
  p.lags = std::move(lags);
  p.history = std::move(history);
  p.rhs = std::move(f);
  return p;
}

Solution Solve(const DelayProblem& problem, const SolverOptions& options) {
  try {
    std::string error;
    if (!problem.IsValid(&error)) return Refuse(SolverStatus::kInvalidInput, error);
    std::vector<std::string> warnings;
    CheckHistoryJoin(problem, &warnings);

    LaggedStates lagged(problem, /*single_step=*/options.adaptive);
    const Problem inner = WrapDelayProblem(problem, &lagged);
    // The observer sees every accepted step, in order, before the next one starts: the
    // accepted points the lagged states interpolate.
    SolverOptions inner_options = options;
    inner_options.observer = [&lagged, &user = options.observer](
                                 std::size_t n, double t,
                                 const Eigen::Ref<const Eigen::VectorXd>& y) {
      lagged.Accept(t, y);
      return user ? user(n, t, y) : ObserverAction::kContinue;
    };
    Solution solution = Solve(inner, inner_options);
    solution.warnings.insert(solution.warnings.begin(), warnings.begin(), warnings.end());
    return solution;
  } catch (const std::bad_alloc&) {
    return Refuse(SolverStatus::kInsufficientMemory, "out of memory while setting up the delay solve");
  } catch (const std::exception& e) {
    return Refuse(SolverStatus::kInternalError, std::string("exception: ") + e.what());
  }
}

}  // namespace frode
