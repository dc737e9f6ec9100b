#ifndef FRODE_SOLVERS_SOLVE_ESTIMATES_H_
#define FRODE_SOLVERS_SOLVE_ESTIMATES_H_

// Internal: what Solve() works out before the first step, from the problem, the options
// and the scheme: the history strategy `auto` stands for, the Jacobian Newton will form,
// and the memory and work the solve will take (docs/library.md, "History choice and the
// work estimate").

#include <cstddef>
#include <string>

#include "frode/solvers/options.h"
#include "frode/solvers/problem.h"
#include "frode/solvers/scheme.h"

namespace frode {

// The matrix Newton will hold, resolved as KinsolNewtonSolver does (kinsol_newton.h).
struct NewtonJacobianPlan {
  enum class Kind { kNone, kDense, kSparse, kFiniteDifference };
  Kind kind = Kind::kNone;  // kNone: explicit scheme or fixed-point iteration
  double nonzeros = 0.0;    // kSparse: stored entries of J_f
  bool dense_analytic = false;  // kDense or kSparse from an analytic dense Jacobian
  // kSparse: implicit steps one factorization serves. frode's modified Newton keeps the
  // matrix and its KLU factors across steps (NonlinearSolverOptions::
  // max_steps_between_jacobians, automatic 20), so a step costs its corrections' solves and
  // a share of one factorization; KINSOL ("kinsol") is counted at one per iteration, as it
  // runs with max_setup_calls = 1 (heat, 2^12 steps: 8608 factorizations for 8607
  // iterations, docs/performance.md).
  double steps_per_factorization = 1.0;
};
NewtonJacobianPlan PlanNewtonJacobian(const Problem& problem, const SolverOptions& options,
                                      const Scheme& scheme, double sparse_nonzeros);

// Bytes of the solution, the mesh, the scheme's weights and history and Newton's matrices,
// as a double so that absurd requests (h = 1e-15) do not overflow size_t.
double EstimateBytes(const Problem& problem, const SolverOptions& options, const Scheme& scheme,
                     std::size_t num_steps, const NewtonJacobianPlan& plan);

// KLU's factors L + U are estimated at kKluFillFactor x nnz(I - diag(mu) J), and the
// numeric factorization at kKluWorkPerFactorEntry multiply-adds per factor entry. Measured
// with KLU's default ordering on the 2D 5-point Laplacian: fill 4.7 and 9 multiply-adds per
// entry on 30 x 30, 8.3 and 29 on 100 x 100 (fill grows like log d); the constants keep a
// margin above the 100 x 100 figures.
inline constexpr double kKluFillFactor = 12.0;
inline constexpr double kKluWorkPerFactorEntry = 30.0;
// Newton iterations assumed per implicit step in the work estimate.
inline constexpr double kNewtonIterationsPerStep = 3.0;
// Seconds per multiply-add of the history sums, measured (docs/library.md): turns the work
// estimate into a duration for messages.
inline constexpr double kSecondsPerWorkUnit = 0.56e-9;

// Multiply-adds of the whole solve (options.history must be resolved).
double EstimateWork(const Problem& problem, const SolverOptions& options, std::size_t num_steps,
                    const NewtonJacobianPlan& plan);

// What kAuto stands for with these options: direct below the crossover of history_type.h
// (and on a graded mesh, which fft does not support), fft from there on, soe when the
// choice's memory exceeds memory_limit (0: no limit) or its work exceeds options.max_work
// and soe's does not; for an adaptive solve with num_steps (max_steps) >=
// kAutoHistoryAdaptiveSoeFromMaxSteps, soe when it fits. Any other history is returned
// unchanged.
HistoryType ChooseHistory(const Problem& problem, const SolverOptions& options,
                          const Scheme& scheme, std::size_t num_steps, double memory_limit,
                          const NewtonJacobianPlan& plan);

// "1.2e+04 s (3.3 hours)": a work estimate as a duration, for messages.
std::string FormatDuration(double work);

}  // namespace frode

#endif  // FRODE_SOLVERS_SOLVE_ESTIMATES_H_
