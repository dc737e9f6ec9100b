#ifndef FRODE_CLI_GRID_ERROR_H_
#define FRODE_CLI_GRID_ERROR_H_

// The grid error of `frode solve` (error_max): max over the grid of max_i |y_i(t_n) -
// exact_i(t_n)|, one exact evaluation per point (a Mittag-Leffler function for relaxation,
// stiff and heat, the matrix function for linear-system).
//
// The solve of a scalar problem runs on one core. For a mesh known before the solve
// (uniform or graded, not adaptive) the exact half of the grid error does not need the
// solution, so GridError evaluates it on a second thread while the solve runs and
// compares afterwards: the wall time of the default `frode solve` loses most of the grid
// error (issue 21), its CPU time does not. The values are the same bits as on one thread:
// the worker and the serial pass walk the same grid in the same order with fresh
// evaluators of the same kind (CatalogProblem::exact_on_grid): the last point first, then
// t_0, t_1, ..., the order of the per-point loop before (an evaluator's history can
// matter in the last bits, problem_catalog.h), and the reduction after the solve is the
// serial one.
//
// Without a written trajectory (no --out) the solve need not store y at all. Where the
// grid is too large for the worker (more than kMaxPrecomputedValues values, heat with
// nx = 10^4 and 2^12 steps: 328 MB of y) and the mesh is fixed, the CLI asks the library
// for t_0 and t_N only (StoreOnlyReportedPoints) and GridError folds the maximum during the
// solve from the observer: the points the user's output_every keeps are copied into a
// piece of the size the serial pass uses, and each full piece is evaluated and folded with
// the serial pass's code, in its order (t_N first, then t_0, t_1, ...). Smaller grids keep
// y (at most 16 MiB) and their pass after the solve, threaded or not: their page work is
// small, and the solve's stats.seconds stays the solve's own (the cold-start figures read
// it, bench/cold_start.sh), where a fold would add the exact evaluations to it.

#include <atomic>
#include <cstddef>
#include <future>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/options.h"
#include "frode/solvers/solution.h"
#include "frode/verification/problem_catalog.h"

namespace frode::cli {

// Whether the exact values are evaluated on a second thread during the solve
// (`frode solve --error-max-thread`).
enum class GridErrorThread {
  kAuto,  // where it pays: two cores and a 1-minute load average below their number
  kOn,    // wherever it is safe, whatever the load (the tests of the threaded path)
  kOff,   // after the solve, on the calling thread
};

class GridError {
 public:
  // Exact values kept for the comparison after the solve: at most this many doubles
  // (16 MiB); larger grids (heat with large nx) are evaluated after the solve, in pieces.
  static constexpr std::size_t kMaxPrecomputedValues = std::size_t{1} << 21;

  // Before the solve. Unless `thread` is kOff, a second thread starts evaluating the exact
  // solution on the mesh the solve will use, where that is safe: the catalog's
  // exact_on_grid is set (thread-safe), the mesh is not adaptive, the values fit in
  // kMaxPrecomputedValues and the machine has at least two cores; with kAuto also only
  // where it pays, a 1-minute load average below the number of cores (on a saturated
  // machine the thread takes its time from the solve). Otherwise nothing happens until Max.
  GridError(const CatalogProblem& catalog, const Problem& problem, const SolverOptions& options,
            GridErrorThread thread);
  // Stops the worker (at its next piece of the grid) and waits for it.
  ~GridError();
  GridError(const GridError&) = delete;
  GridError& operator=(const GridError&) = delete;

  // After the solve: `start` folded with std::max, in the order n = 0, 1, ..., with
  // (y.col(n) - exact(t_n)).cwiseAbs().maxCoeff() for every n < solution.t.size() - 1
  // (the last point is the caller's error_final). Uses the worker's values where
  // solution.t is the planned mesh, bit for bit; otherwise (an adaptive mesh, a solve that
  // stopped early) evaluates on the calling thread; after FoldDuringSolve, the fold's
  // maximum (the solution's points are not read).
  double Max(const Solution& solution, double start);

  // Before the solve, for a solve whose trajectory nobody reads: where no worker runs, the
  // mesh is fixed and the points options->output_every keeps hold more than `fold_from`
  // values (d x points; the tests pass a small one), installs an observer on *options
  // (chained before one already set) that folds the grid error of every kept point as the
  // solve computes it, and returns true: the caller may then let the solve store only its
  // last point (StoreOnlyReportedPoints). Max then gives what it would have given for the
  // stored solution, bit for bit for a solve that reaches t_N; a solve that fails or is
  // stopped is folded over the steps it computed (its last one excluded, as always), with
  // t_N evaluated first unless it ends within the first piece (~2 MiB of values): near
  // zeros of an oscillating E that can move the last bits (problem_catalog.h). The
  // observer never throws: an exception of the exact solution is rethrown by Max.
  // `problem` must outlive the solve (the observer reads its mesh when its first piece is
  // full). Solution::stats.seconds then includes the fold's exact evaluations.
  bool FoldDuringSolve(const Problem& problem, SolverOptions* options,
                       std::size_t fold_from = kMaxPrecomputedValues);

  // Whether a worker was started (for the tests of the CLI's own code paths).
  bool threaded() const { return worker_.valid(); }

 private:
  class Fold;  // the observer's state (grid_error.cc)

  double MaxOnThisThread(const Solution& solution, std::size_t count, double start) const;

  const CatalogProblem& catalog_;
  std::vector<double> planned_t_;    // the mesh the worker evaluates, n < N
  double t_last_ = 0.0;              // t_N, error_final's point
  Eigen::MatrixXd planned_exact_;    // its exact values, column n at planned_t_[n]
  std::atomic<std::size_t> needed_;  // columns the worker still has to reach
  std::future<void> worker_;
  std::unique_ptr<Fold> fold_;
};

// The options `frode solve` hands the library when it writes no trajectory (no --out):
// on a fixed mesh the solve stores only t_0 and t_N (options->output_every = N; a failed
// or stopped solve also its last computed step, solvers/options.h), which is all the JSON
// and the text output print, where no grid error needs the points (grid_error is null) or
// GridError::FoldDuringSolve(problem, options, fold_from) takes them during the solve.
// Unchanged: adaptive solves, which keep every point while stepping anyway, and grid
// errors FoldDuringSolve declines (a worker's, or a small grid's pass after the solve).
// Returns whether the options were changed.
bool StoreOnlyReportedPoints(const Problem& problem, GridError* grid_error, SolverOptions* options,
                             std::size_t fold_from = GridError::kMaxPrecomputedValues);

}  // namespace frode::cli

#endif  // FRODE_CLI_GRID_ERROR_H_
