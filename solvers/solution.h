#ifndef FRODE_SOLVERS_SOLUTION_H_
#define FRODE_SOLVERS_SOLUTION_H_

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/history_type.h"
#include "frode/solvers/status.h"

namespace frode {

struct SolverStats {
  std::size_t steps = 0;                 // mesh steps completed
  std::size_t rhs_evaluations = 0;       // calls of f(t, y)
  std::size_t jacobian_evaluations = 0;  // analytic or finite-difference Jacobians formed
  std::size_t newton_iterations = 0;     // nonlinear iterations over all implicit steps
  std::size_t accepted_steps = 0;        // adaptive solves: steps that passed the error test
  std::size_t rejected_steps = 0;        // adaptive solves: steps retried with a smaller h
  double seconds_total = 0.0;            // wall time of Solve()
  // Wall time inside the history's Sum and Append, and inside f(t, y) and its Jacobians.
  // Append and the Jacobians are timed at every call; Sum and f, called every step and
  // often cheaper than two clock reads, are timed at their first 1024 calls and then at a
  // random eighth of them, counted 8 times (an unbiased estimate, ~1 % for 10^5 calls;
  // CallSampler in timer.h).
  double seconds_history = 0.0;
  double seconds_rhs = 0.0;
};

// What Solve() returns. On failure the grid and values hold every step completed before
// it (t.size() == y.cols() always), so partial results can still be written and plotted.
// With SolverOptions::output_every = k > 1 they hold every k-th step and the last one.
struct Solution {
  SolverStatus status = SolverStatus::kInternalError;
  std::string message;  // empty on success; otherwise names the cause, step and time
  // Doubts about a result that still succeeded, e.g. the stability probe's finding that the
  // scheme amplifies a stiff mode at this h (stability_probe.h).
  std::vector<std::string> warnings;

  // Set when a step failed: the step index n and its time t_n.
  std::size_t failed_step = 0;
  double failed_time = 0.0;

  std::vector<double> t;  // t_0 .. t_n of the completed steps
  Eigen::MatrixXd y;      // column n is y(t_n); rows are components

  SolverStats stats;
  // The history strategy that ran (what HistoryType::kAuto resolved to).
  HistoryType history = HistoryType::kAuto;

  bool IsUsable() const { return frode::IsUsable(status); }
  std::size_t num_points() const { return t.size(); }
  // y at the last point kept (t.back()); empty when nothing was computed.
  Eigen::VectorXd final_value() const;
  // y(time) for time in [t.front(), t.back()], by Lagrange interpolation through the
  // (up to) four kept points nearest to it: exact at the points, error O(H^4) for a smooth y
  // with H the spacing of the kept points, O(H^alpha) in the first intervals where y
  // behaves like (t - t0)^alpha (plus the scheme's own error at the points). Empty outside
  // that range or when nothing was computed.
  Eigen::VectorXd ValueAt(double time) const;
  // One line: status, steps, evaluations and times; for logs and the CLI.
  std::string BriefReport() const;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_SOLUTION_H_
