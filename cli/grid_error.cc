#include "frode/cli/grid_error.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <thread>

#include "frode/solvers/fixed_mesh.h"
#include "frode/solvers/solve.h"

namespace frode::cli {
namespace {

// Columns per piece of the grid: pieces of ~2 MiB of exact values, so that a serial pass
// over a large system (heat, nx = 1e4) never holds more than that, and the worker sees a
// stop request within ~0.1-1 ms.
std::size_t PieceColumns(Eigen::Index dimension) {
  constexpr std::size_t kPieceValues = std::size_t{1} << 18;
  return std::clamp<std::size_t>(kPieceValues / static_cast<std::size_t>(std::max<Eigen::Index>(1, dimension)),
                                 1, 4096);
}

// The mesh Solve steps on for these options, where it is known before the solve; empty for
// adaptive solves. Max checks the solution's points against it bit for bit, so a mismatch
// costs the thread, never a wrong value.
std::vector<double> PlannedMesh(const Problem& problem, const SolverOptions& options,
                                std::size_t steps) {
  if (options.adaptive) return {};
  try {
    return FixedMesh(problem, options, steps).points();
  } catch (...) {
    return {};  // options the solve will refuse: nothing to plan
  }
}

// The grid function evaluates the last point first, its value dropped: the order the
// serial loop of `frode solve` has always taken (error_final's t_N, then t_0, t_1, ...),
// so that its evaluators have the history of that loop on a fresh thread (the bits can
// depend on it near zeros of an oscillating E, problem_catalog.h).
void FirstTheLastPoint(const ExactOnGrid& grid, double t_last, Eigen::Index dimension) {
  Eigen::MatrixXd dropped(dimension, 1);
  grid(&t_last, 1, dropped);
}

// A second thread pays only where a core is free: on a saturated machine it takes its time
// from the solve (measured at load 10 on 2 cores: the default process 7 ms slower in wall
// time than the serial pass, the solve's own stats.seconds 15 ms slower). The 1-minute load
// average below the number of cores says a core is free on average (a quiet machine
// running one benchmark process after another stays near 1 on 2 cores).
bool CoreLooksFree(unsigned cores) {
  double load[1];
  return getloadavg(load, 1) != 1 || load[0] < static_cast<double>(cores);
}

}  // namespace

GridError::GridError(const CatalogProblem& catalog, const Problem& problem,
                     const SolverOptions& options, GridErrorThread thread)
    : catalog_(catalog), needed_(0) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (thread == GridErrorThread::kOff || !catalog.exact_on_grid || cores < 2) return;
  // With output_every > 1 the solution keeps every k-th point only: the planned grid would
  // never match it, so the kept points are evaluated after the solve.
  if (options.output_every > 1) return;
  if (thread == GridErrorThread::kAuto && !CoreLooksFree(cores)) return;
  const auto d = static_cast<std::size_t>(problem.dimension());
  const std::size_t steps = NumSteps(problem, options);
  if (d == 0 || steps == 0 || steps > kMaxPrecomputedValues / d) return;
  planned_t_ = PlannedMesh(problem, options, steps);
  if (planned_t_.size() < 2) return;
  t_last_ = planned_t_.back();
  planned_t_.pop_back();  // the last point is error_final's, evaluated by the caller
  planned_exact_.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(planned_t_.size()));
  needed_ = planned_t_.size();
  try {
    worker_ = std::async(std::launch::async, [this, grid = catalog.exact_on_grid()] {
      FirstTheLastPoint(grid, t_last_, planned_exact_.rows());
      const std::size_t piece = PieceColumns(planned_exact_.rows());
      for (std::size_t begin = 0; begin < needed_.load(std::memory_order_relaxed); begin += piece) {
        const std::size_t count = std::min(piece, planned_t_.size() - begin);
        grid(planned_t_.data() + begin, count,
             planned_exact_.middleCols(static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(count)));
      }
    });
  } catch (const std::system_error&) {
    // No thread to be had (resource limits): Max evaluates after the solve, as on one core.
  }
}

GridError::~GridError() {
  if (!worker_.valid()) return;
  needed_ = 0;
  worker_.wait();
}

double GridError::Max(const Solution& solution, double start) {
  const std::size_t count = solution.t.empty() ? 0 : solution.t.size() - 1;
  if (worker_.valid()) {
    // The worker's values serve if the solve ran on the planned points, bit for bit (a solve
    // that stopped early evaluates its own last point first: the serial pass).
    const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    const bool planned =
        count == planned_t_.size() && same_bits(solution.t[count], t_last_) &&
        std::equal(planned_t_.begin(), planned_t_.end(), solution.t.begin(), same_bits);
    needed_ = planned ? count : 0;
    bool done = planned;
    try {
      worker_.get();
    } catch (...) {
      done = false;  // e.g. out of memory in the worker: the serial pass decides
    }
    if (done) {
      double max_error = start;
      for (std::size_t n = 0; n < count; ++n) {
        const auto c = static_cast<Eigen::Index>(n);
        max_error = std::max(max_error, (solution.y.col(c) - planned_exact_.col(c)).cwiseAbs().maxCoeff());
      }
      return max_error;
    }
  }
  return MaxOnThisThread(solution, count, start);
}

double GridError::MaxOnThisThread(const Solution& solution, std::size_t count, double start) const {
  if (count == 0) return start;
  const ExactOnGrid grid = MakeExactOnGrid(catalog_);
  FirstTheLastPoint(grid, solution.t[count], solution.y.rows());
  const std::size_t piece = PieceColumns(solution.y.rows());
  Eigen::MatrixXd exact(solution.y.rows(), static_cast<Eigen::Index>(std::min(piece, count)));
  double max_error = start;
  for (std::size_t begin = 0; begin < count; begin += piece) {
    const std::size_t columns = std::min(piece, count - begin);
    grid(solution.t.data() + begin, columns, exact.leftCols(static_cast<Eigen::Index>(columns)));
    for (std::size_t j = 0; j < columns; ++j) {
      const auto n = static_cast<Eigen::Index>(begin + j);
      max_error = std::max(
          max_error, (solution.y.col(n) - exact.col(static_cast<Eigen::Index>(j))).cwiseAbs().maxCoeff());
    }
  }
  return max_error;
}

}  // namespace frode::cli
