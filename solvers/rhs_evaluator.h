#ifndef FRODE_SOLVERS_RHS_EVALUATOR_H_
#define FRODE_SOLVERS_RHS_EVALUATOR_H_

#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "frode/solvers/problem.h"
#include "frode/solvers/solution.h"
#include "frode/solvers/timer.h"

namespace frode {

// What a user callback threw (or how it broke its contract), on its way from the call
// site through the scheme and the nonlinear solver to Solve(), which turns it into
// SolverStatus::kCallbackFailed. Internal: Solve() never lets it escape.
class CallbackError : public std::runtime_error {
 public:
  // callback: "f", "the dense Jacobian", ...; t: the time it was called at.
  CallbackError(const std::string& callback, double t, const std::string& what);
};

// Runs a user callback `call` (f, a Jacobian, the observer, ...) named `callback` at time t;
// any exception it throws becomes a CallbackError "<callback> threw at t = ...: <what>".
template <typename Call>
void GuardCallback(const char* callback, double t, Call&& call) {
  try {
    call();
  } catch (const std::exception& e) {
    throw CallbackError(std::string(callback) + " threw", t, e.what());
  } catch (...) {
    throw CallbackError(std::string(callback) + " threw", t,
                        "an exception not derived from std::exception");
  }
}

// Every call a scheme, the stability probe or a nonlinear solver makes to f or its
// Jacobians goes through here, so evaluations are counted and timed in one place, a
// non-finite value is caught at the call that produced it, and an exception of the user's
// code becomes a CallbackError naming the callback and t.
//
// The Jacobian contracts (docs/library.md, "Callbacks and their contracts"):
//   dense:  jac is d x d and zeroed before every call, so a callback may write only its
//           nonzeros.
//   sparse: jac is d x d and holds what the callback left in it at its previous call on the
//           same matrix (empty, 0 stored entries, the first time); its values are not reset.
//           The pattern (stored entries, explicit zeros included) must be the same at every
//           call of one solve; a changed pattern is a CallbackError.
// With Problem::jacobian_pattern and no analytic Jacobian, SparseJacobian forms the
// Jacobian by finite differences on a column colouring of the pattern (Curtis, Powell and
// Reid 1974): one f call per colour plus one at y.
class RhsEvaluator {
 public:
  RhsEvaluator(const Problem& problem, SolverStats* stats);

  // f = f(t, y). Returns false when any entry of f is NaN or Inf.
  bool Evaluate(double t, const Eigen::VectorXd& y, Eigen::VectorXd& f);

  bool has_dense_jacobian() const { return static_cast<bool>(problem_.dense_jacobian); }
  // An analytic sparse Jacobian, or a pattern to difference on.
  bool has_sparse_jacobian() const { return sparse_kind_ != SparseKind::kNone; }
  // Jacobians; return false when an entry is not finite.
  bool DenseJacobian(double t, const Eigen::VectorXd& y, Eigen::MatrixXd& jac);
  bool SparseJacobian(double t, const Eigen::VectorXd& y, Eigen::SparseMatrix<double>& jac);

  const Problem& problem() const { return problem_; }
  int dimension() const { return problem_.dimension(); }
  SolverStats* stats() { return stats_; }

 private:
  enum class SparseKind { kNone, kAnalytic, kColouredDifferences };

  // GuardCallback, timed into SolverStats::seconds_rhs (f's calls sampled: f_sampler_).
  template <typename Call>
  void Guard(const char* callback, double t, Call&& call);
  // Throws a CallbackError when jac's pattern differs from the first one seen.
  void CheckSparsePattern(double t, const Eigen::SparseMatrix<double>& jac);
  bool ColouredDifferenceJacobian(double t, const Eigen::VectorXd& y,
                                  Eigen::SparseMatrix<double>& jac);

  const Problem& problem_;
  SolverStats* stats_;
  SparseKind sparse_kind_;
  CallSampler f_sampler_;  // f is called every step; the rarer Jacobians are always timed

  // The first sparse pattern the callback produced (column pointers, row indices).
  bool have_pattern_ = false;
  std::vector<int> pattern_outer_;
  std::vector<int> pattern_inner_;

  // Coloured differences: the colour of each column, the number of colours, workspace.
  std::vector<int> colour_;
  int num_colours_ = 0;
  Eigen::VectorXd f0_, f1_, y_shift_;
};

// Greedy column colouring of a sparsity pattern: columns of one colour share no row, so one
// f call differences them all. Returns the colour of each column; *num_colours the count.
std::vector<int> ColourColumns(const Eigen::SparseMatrix<double>& pattern, int* num_colours);

}  // namespace frode

#endif  // FRODE_SOLVERS_RHS_EVALUATOR_H_
