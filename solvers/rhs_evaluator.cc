#include "frode/solvers/rhs_evaluator.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "frode/solvers/timer.h"

namespace frode {
namespace {

std::string CallbackMessage(const std::string& callback, double t, const std::string& what) {
  std::ostringstream msg;
  msg.precision(17);
  msg << callback << " at t = " << t << ": " << what;
  return msg.str();
}

bool ValuesFinite(const Eigen::SparseMatrix<double>& jac) {
  for (int k = 0; k < jac.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(jac, k); it; ++it)
      if (!std::isfinite(it.value())) return false;
  return true;
}

// A callback that resized the matrix it was handed broke its contract.
template <typename Matrix>
void CheckSquare(const char* callback, double t, const Matrix& jac, int d) {
  if (jac.rows() != d || jac.cols() != d)
    throw CallbackError(callback, t, "it resized the matrix to " + std::to_string(jac.rows()) +
                                         " x " + std::to_string(jac.cols()) + ", not " +
                                         std::to_string(d) + " x " + std::to_string(d));
}

}  // namespace

CallbackError::CallbackError(const std::string& callback, double t, const std::string& what)
    : std::runtime_error(CallbackMessage(callback, t, what)) {}

RhsEvaluator::RhsEvaluator(const Problem& problem, SolverStats* stats)
    : problem_(problem),
      stats_(stats),
      sparse_kind_(problem.sparse_jacobian ? SparseKind::kAnalytic
                   : problem.has_jacobian_pattern() && !problem.dense_jacobian
                       ? SparseKind::kColouredDifferences
                       : SparseKind::kNone) {}

template <typename Call>
void RhsEvaluator::Guard(const char* callback, double t, Call&& call) {
  ScopedTimer timer(&stats_->seconds_rhs);
  GuardCallback(callback, t, call);
}

bool RhsEvaluator::Evaluate(double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
  f.resize(problem_.dimension());
  {
    ScopedTimer timer(&stats_->seconds_rhs, f_sampler_.NextWeight());
    GuardCallback("f", t, [&] { problem_.rhs(t, y, f); });
  }
  ++stats_->rhs_evaluations;
  if (f.size() != problem_.dimension())
    throw CallbackError("f", t, "it resized f to " + std::to_string(f.size()) +
                                    " entries; the problem has " +
                                    std::to_string(problem_.dimension()));
  return f.allFinite();
}

bool RhsEvaluator::DenseJacobian(double t, const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
  const int d = problem_.dimension();
  jac.setZero(d, d);
  Guard("the dense Jacobian", t, [&] { problem_.dense_jacobian(t, y, jac); });
  ++stats_->jacobian_evaluations;
  CheckSquare("the dense Jacobian", t, jac, d);
  return jac.allFinite();
}

void RhsEvaluator::CheckSparsePattern(double t, const Eigen::SparseMatrix<double>& jac) {
  const int d = problem_.dimension();
  const int nnz = static_cast<int>(jac.nonZeros());
  if (!have_pattern_) {
    pattern_outer_.assign(jac.outerIndexPtr(), jac.outerIndexPtr() + d + 1);
    pattern_inner_.assign(jac.innerIndexPtr(), jac.innerIndexPtr() + nnz);
    have_pattern_ = true;
    return;
  }
  if (static_cast<int>(pattern_inner_.size()) == nnz &&
      std::equal(pattern_outer_.begin(), pattern_outer_.end(), jac.outerIndexPtr()) &&
      std::equal(pattern_inner_.begin(), pattern_inner_.end(), jac.innerIndexPtr()))
    return;
  std::ostringstream why;
  why << "its sparsity pattern changed (" << nnz << " stored entries, " << pattern_inner_.size()
      << " at the first call); the pattern must stay the same for the whole solve: store "
         "every entry that can ever be nonzero, as an explicit zero where it is zero now";
  throw CallbackError("the sparse Jacobian", t, why.str());
}

bool RhsEvaluator::SparseJacobian(double t, const Eigen::VectorXd& y,
                                  Eigen::SparseMatrix<double>& jac) {
  if (sparse_kind_ == SparseKind::kColouredDifferences)
    return ColouredDifferenceJacobian(t, y, jac);
  const int d = problem_.dimension();
  if (jac.rows() != d || jac.cols() != d) jac.resize(d, d);
  Guard("the sparse Jacobian", t, [&] { problem_.sparse_jacobian(t, y, jac); });
  ++stats_->jacobian_evaluations;
  CheckSquare("the sparse Jacobian", t, jac, d);
  // A callback may fill the matrix with insert(), which leaves it uncompressed.
  jac.makeCompressed();
  CheckSparsePattern(t, jac);
  return ValuesFinite(jac);
}

std::vector<int> ColourColumns(const Eigen::SparseMatrix<double>& pattern, int* num_colours) {
  // Rows -> columns, so that the columns sharing a row with column j are found fast.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> by_row = pattern;
  const int d = static_cast<int>(pattern.cols());
  std::vector<int> colour(d, -1);
  std::vector<int> used_by(d + 1, -1);  // used_by[c] == j: colour c is taken near column j
  int count = 0;
  for (int j = 0; j < d; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator row(pattern, j); row; ++row)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator col(by_row, row.row());
           col; ++col)
        if (colour[col.col()] >= 0) used_by[colour[col.col()]] = j;
    int c = 0;
    while (used_by[c] == j) ++c;
    colour[j] = c;
    count = std::max(count, c + 1);
  }
  if (num_colours) *num_colours = count;
  return colour;
}

bool RhsEvaluator::ColouredDifferenceJacobian(double t, const Eigen::VectorXd& y,
                                              Eigen::SparseMatrix<double>& jac) {
  const Eigen::SparseMatrix<double>& pattern = problem_.jacobian_pattern;
  const int d = problem_.dimension();
  if (colour_.empty()) colour_ = ColourColumns(pattern, &num_colours_);
  const bool has_pattern = jac.rows() == d && jac.cols() == d && jac.isCompressed() &&
                           jac.nonZeros() == pattern.nonZeros();
  if (!has_pattern) {
    jac = pattern;
    jac.makeCompressed();
  }
  if (!Evaluate(t, y, f0_)) return false;
  const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  Eigen::VectorXd steps(d);
  for (int j = 0; j < d; ++j) steps[j] = root_eps * std::max(1.0, std::abs(y[j]));
  for (int c = 0; c < num_colours_; ++c) {
    y_shift_ = y;
    for (int j = 0; j < d; ++j)
      if (colour_[j] == c) y_shift_[j] += steps[j];
    if (!Evaluate(t, y_shift_, f1_)) return false;
    // Column j of one colour owns the rows of its pattern: no other column of the colour
    // touches them, so (f1 - f0)_i / step_j is J_ij.
    for (int j = 0; j < d; ++j) {
      if (colour_[j] != c) continue;
      for (Eigen::SparseMatrix<double>::InnerIterator it(jac, j); it; ++it)
        it.valueRef() = (f1_[it.row()] - f0_[it.row()]) / steps[j];
    }
  }
  ++stats_->jacobian_evaluations;
  return ValuesFinite(jac);
}

}  // namespace frode
