#include "frode/cli/grid_error.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <system_error>
#include <thread>
#include <utility>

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

// `max_error` folded with std::max, column by column in order, with
// (y.col(j) - exact.col(j)).cwiseAbs().maxCoeff(): the one reduction of every path.
double FoldMax(double max_error, const Eigen::Ref<const Eigen::MatrixXd>& y,
               const Eigen::Ref<const Eigen::MatrixXd>& exact) {
  for (Eigen::Index j = 0; j < y.cols(); ++j)
    max_error = std::max(max_error, (y.col(j) - exact.col(j)).cwiseAbs().maxCoeff());
  return max_error;
}

// One piece of the serial pass: the exact values at t[0..y.cols()) into *exact's first
// columns, folded against y.
double FoldPiece(const ExactOnGrid& grid, const double* t, const Eigen::Ref<const Eigen::MatrixXd>& y,
                 Eigen::MatrixXd* exact, double max_error) {
  auto values = exact->leftCols(y.cols());
  grid(t, static_cast<std::size_t>(y.cols()), values);
  return FoldMax(max_error, y, values);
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

// The grid error folded from the observer while the solve runs (FoldDuringSolve): the
// points output_every keeps are copied into a piece of the serial pass's size; a full piece
// is evaluated and folded when the next kept point arrives, so that it never holds the last
// point (error_final's), and what remains is evaluated by Max without the last point seen.
// The pieces start at the same points as the serial pass's, since the grid function may
// evaluate a piece as a whole.
class GridError::Fold {
 public:
  // Kept points at n = 0, every, ..., strides * every; `planned_last` gives t_N, called
  // when the first piece is full.
  Fold(ExactOnGrid grid, Eigen::Index dimension, std::size_t every, std::size_t strides,
       std::function<double()> planned_last)
      : grid_(std::move(grid)), every_(every), planned_last_(std::move(planned_last)),
        t_(std::min(PieceColumns(dimension) - 1, strides) + 1),
        y_(dimension, static_cast<Eigen::Index>(t_.size())),
        exact_(dimension, static_cast<Eigen::Index>(t_.size())) {}

  // The observer's body. It never throws: an exception of the solve's observer ends the
  // solve (kCallbackFailed), while the grid error's own failures have always come after
  // the solve, from Max.
  void See(std::size_t n, double t, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
    last_time_ = t;
    last_kept_ = n % every_ == 0;
    if (!last_kept_ || failure_) return;
    try {
      if (count_ == t_.size()) Evaluate(count_, planned_last_());
      t_[count_] = t;
      y_.col(static_cast<Eigen::Index>(count_)) = y;
      ++count_;
    } catch (...) {
      failure_ = std::current_exception();
    }
  }

  // `start` folded with every kept point seen but the last.
  double Max(double start) {
    if (failure_) std::rethrow_exception(failure_);
    const std::size_t columns = last_kept_ && count_ > 0 ? count_ - 1 : count_;
    if (columns > 0) Evaluate(columns, last_time_);
    return std::max(start, max_error_);
  }

 private:
  // The first `columns` of the piece; the grid function's first point is t_last, as in the
  // serial pass.
  void Evaluate(std::size_t columns, double t_last) {
    if (!started_) FirstTheLastPoint(grid_, t_last, y_.rows());
    started_ = true;
    max_error_ = FoldPiece(grid_, t_.data(), y_.leftCols(static_cast<Eigen::Index>(columns)), &exact_,
                           max_error_);
    count_ = 0;
  }

  const ExactOnGrid grid_;
  const std::size_t every_;
  const std::function<double()> planned_last_;
  std::vector<double> t_;      // the piece's times
  Eigen::MatrixXd y_, exact_;  // its values and, once evaluated, their exact solution
  std::size_t count_ = 0;      // columns of the piece filled
  bool started_ = false;       // the grid function has seen its first point
  bool last_kept_ = false;     // the last step seen is a kept point, in the piece
  double last_time_ = 0.0;
  // std::max(start, .) at the end gives the serial fold's value: std::max is exact and
  // order-free on the non-negative errors, and a NaN start wins either way.
  double max_error_ = -std::numeric_limits<double>::infinity();
  std::exception_ptr failure_;
};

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
  if (fold_) return fold_->Max(start);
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
    if (done) return FoldMax(start, solution.y.leftCols(static_cast<Eigen::Index>(count)), planned_exact_);
  }
  return MaxOnThisThread(solution, count, start);
}

bool GridError::FoldDuringSolve(const Problem& problem, SolverOptions* options, std::size_t fold_from) {
  if (threaded() || options->adaptive) return false;
  const std::size_t steps = NumSteps(problem, *options);
  const std::size_t every = options->output_every;
  if (steps == 0 || every == 0) return false;  // options the solve refuses
  const auto d = static_cast<std::size_t>(std::max(1, problem.dimension()));
  if (steps / every < fold_from / d) return false;  // at most fold_from values: stored
  // t_N from the mesh the solve builds, once the solve has accepted the options: planning it
  // here could build a mesh of any size for a solve that is then refused.
  auto planned_last = [&problem, mesh_options = *options, steps] {
    return FixedMesh(problem, mesh_options, steps).points().back();
  };
  fold_ = std::make_unique<Fold>(MakeExactOnGrid(catalog_), problem.dimension(), every,
                                 steps / every, std::move(planned_last));
  options->observer = [fold = fold_.get(), next = std::move(options->observer)](
                          std::size_t n, double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
    fold->See(n, t, y);
    return next ? next(n, t, y) : ObserverAction::kContinue;
  };
  return true;
}

double GridError::MaxOnThisThread(const Solution& solution, std::size_t count, double start) const {
  if (count == 0) return start;
  const ExactOnGrid grid = MakeExactOnGrid(catalog_);
  FirstTheLastPoint(grid, solution.t[count], solution.y.rows());
  const std::size_t piece = PieceColumns(solution.y.rows());
  Eigen::MatrixXd exact(solution.y.rows(), static_cast<Eigen::Index>(std::min(piece, count)));
  double max_error = start;
  for (std::size_t begin = 0; begin < count; begin += piece) {
    const auto columns = static_cast<Eigen::Index>(std::min(piece, count - begin));
    max_error = FoldPiece(grid, solution.t.data() + begin,
                          solution.y.middleCols(static_cast<Eigen::Index>(begin), columns), &exact,
                          max_error);
  }
  return max_error;
}

bool StoreOnlyReportedPoints(const Problem& problem, GridError* grid_error, SolverOptions* options,
                             std::size_t fold_from) {
  if (options->adaptive) return false;
  const std::size_t steps = NumSteps(problem, *options);
  if (steps <= 1) return false;  // nothing to leave out, or options the solve refuses
  if (grid_error && !grid_error->FoldDuringSolve(problem, options, fold_from)) return false;
  options->output_every = steps;
  return true;
}

}  // namespace frode::cli
