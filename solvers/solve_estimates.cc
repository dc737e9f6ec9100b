#include "frode/solvers/solve_estimates.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "frode/solvers/history/history_convolution.h"

namespace frode {
namespace {

// Every scheme sums at most two kernels per step (ABM's predictor and corrector, product
// integration's pair); the work model counts two.
constexpr double kKernelsPerStep = 2.0;
// Bytes of one stored sparse entry: the value and its row index.
constexpr double kSparseEntryBytes = sizeof(double) + sizeof(int);

double NewtonBytes(const NewtonJacobianPlan& plan, double d) {
  using Kind = NewtonJacobianPlan::Kind;
  const double dense_matrix = sizeof(double) * d * d;
  switch (plan.kind) {
    case Kind::kNone:
      return 0.0;
    case Kind::kFiniteDifference:
      return dense_matrix;  // KINSOL's difference quotients fill its SUNDenseMatrix in place
    case Kind::kDense:
      // SUNDenseMatrix (factored in place) plus the Eigen matrix the callback fills.
      return (plan.dense_analytic ? 2.0 : 1.0) * dense_matrix;
    case Kind::kSparse: {
      // J_f as the callback left it, I - diag(mu) J_f's pattern and values, KINSOL's copy and
      // SUNSparseMatrix, and KLU's factors twice: the modified Newton loop solves with its
      // own copy of them (solvers/nonlinear/klu_factors.h) and keeps KLU's to refactor.
      const double newton = plan.nonzeros + d;
      return kSparseEntryBytes * (plan.nonzeros + 3.0 * newton + 2.0 * kKluFillFactor * newton) +
             (plan.dense_analytic ? dense_matrix : 0.0);
    }
  }
  return 0.0;
}

// Multiply-adds of one implicit step's Newton linear algebra: kNewtonIterationsPerStep
// iterations, each a factorization (dense, fd, KINSOL on KLU) or a solve with a kept one
// plus its share of the factorization (frode's modified Newton on KLU).
double NewtonStepWork(const NewtonJacobianPlan& plan, double d) {
  using Kind = NewtonJacobianPlan::Kind;
  switch (plan.kind) {
    case Kind::kNone:
      return kNewtonIterationsPerStep * d;
    case Kind::kFiniteDifference:  // LU plus d calls of an f costing ~d
    case Kind::kDense:
      return kNewtonIterationsPerStep * (d * d * d / 3.0 + d * d);
    case Kind::kSparse: {
      const double factor_entries = kKluFillFactor * (plan.nonzeros + d);
      const double factorization = kKluWorkPerFactorEntry * factor_entries;
      if (plan.steps_per_factorization <= 1.0)
        return kNewtonIterationsPerStep * (factorization + factor_entries);
      return kNewtonIterationsPerStep * factor_entries +
             factorization / plan.steps_per_factorization;
    }
  }
  return kNewtonIterationsPerStep * d;
}

bool Fits(const Problem& problem, const SolverOptions& options, const Scheme& scheme,
          std::size_t num_steps, double memory_limit, const NewtonJacobianPlan& plan) {
  if (!IsAvailable(options.history) || !scheme.Supports(problem, options, nullptr)) return false;
  if (memory_limit > 0.0 && EstimateBytes(problem, options, scheme, num_steps, plan) > memory_limit)
    return false;
  return options.max_work == 0.0 ||
         EstimateWork(problem, options, num_steps, plan) <= options.max_work;
}

}  // namespace

NewtonJacobianPlan PlanNewtonJacobian(const Problem& problem, const SolverOptions& options,
                                      const Scheme& scheme, double sparse_nonzeros) {
  using Kind = NewtonJacobianPlan::Kind;
  NewtonJacobianPlan plan;
  if (!scheme.IsImplicit() || options.nonlinear.type == NonlinearSolverType::kFixedPoint)
    return plan;
  const bool sparse = problem.sparse_jacobian || (problem.has_jacobian_pattern() &&
                                                  !problem.dense_jacobian);
  const bool dense = static_cast<bool>(problem.dense_jacobian);
  const double d = problem.dimension();
  plan.nonzeros = sparse ? sparse_nonzeros : d * d;
  switch (options.nonlinear.jacobian) {
    case JacobianType::kAutomatic:
      plan.kind = sparse ? Kind::kSparse : dense ? Kind::kDense : Kind::kFiniteDifference;
      break;
    case JacobianType::kDense:
      plan.kind = Kind::kDense;
      break;
    case JacobianType::kSparse:
      plan.kind = Kind::kSparse;
      break;
    case JacobianType::kFiniteDifference:
      plan.kind = Kind::kFiniteDifference;
      break;
  }
  plan.dense_analytic = dense && !sparse;
  if (plan.kind == Kind::kSparse && options.nonlinear.type == NonlinearSolverType::kNewton) {
    const int kept = options.nonlinear.max_steps_between_jacobians;
    plan.steps_per_factorization = kept > 0 ? kept : kAutomaticStepsBetweenSparseJacobians;
  }
  return plan;
}

double EstimateBytes(const Problem& problem, const SolverOptions& options, const Scheme& scheme,
                     std::size_t num_steps, const NewtonJacobianPlan& plan) {
  const double points = static_cast<double>(num_steps) + 1.0;
  const double d = problem.dimension();
  // t and y of the solution, plus the mesh; with output_every = k > 1 on a fixed mesh y
  // keeps N/k + 2 points and two scratch columns (solve.cc's StepStore).
  const double every = static_cast<double>(std::max<std::size_t>(1, options.output_every));
  const double kept = options.adaptive || every == 1.0 ? points : std::floor(num_steps / every) + 4.0;
  const double solution = sizeof(double) * (points * 2.0 + kept * d);
  const double newton = NewtonBytes(plan, d);
  // Guard against size_t overflow inside the scheme's estimate.
  if (points * (d + 4.0) * 8.0 > 1e18) return points * (d + 4.0) * 8.0 + newton;
  return solution + newton +
         static_cast<double>(scheme.EstimateBytes(problem, num_steps, options.history));
}

double EstimateWork(const Problem& problem, const SolverOptions& options, std::size_t num_steps,
                    const NewtonJacobianPlan& plan) {
  const double n = static_cast<double>(num_steps);
  const double d = problem.dimension();
  const double history = kKernelsPerStep * d * EstimateHistoryWork(options.history, num_steps);
  // f is assumed to cost ~d multiply-adds: two calls per explicit step, one per Newton
  // iteration plus one per implicit step.
  const bool implicit = plan.kind != NewtonJacobianPlan::Kind::kNone ||
                        options.nonlinear.type == NonlinearSolverType::kFixedPoint;
  const double calls = implicit ? kNewtonIterationsPerStep + 1.0 : 2.0 * options.corrector_iterations;
  double work = history + n * calls * d;
  if (plan.kind != NewtonJacobianPlan::Kind::kNone)
    work += n * NewtonStepWork(plan, d);
  return work;
}

HistoryType ChooseHistory(const Problem& problem, const SolverOptions& options,
                          const Scheme& scheme, std::size_t num_steps, double memory_limit,
                          const NewtonJacobianPlan& plan) {
  if (options.history != HistoryType::kAuto) return options.history;
  SolverOptions trial = options;
  auto fits = [&](HistoryType history) {
    trial.history = history;
    return Fits(problem, trial, scheme, num_steps, memory_limit, plan);
  };
  // An adaptive solve's step count is known only at its end (num_steps is the bound
  // max_steps): soe costs O(N_exp) per step whatever N becomes, direct O(N).
  if (options.adaptive && num_steps >= kAutoHistoryAdaptiveSoeFromMaxSteps &&
      IsAvailable(HistoryType::kSoe) && fits(HistoryType::kSoe))
    return HistoryType::kSoe;
  const bool uniform = options.UsesUniformMesh();
  const std::size_t crossover = problem.dimension() >= kAutoHistoryLargeDimension
                                    ? kAutoHistoryFftFromStepsLarge
                                    : kAutoHistoryFftFromSteps;
  const HistoryType first = uniform && num_steps >= crossover && IsAvailable(HistoryType::kFft)
                                ? HistoryType::kFft
                                : HistoryType::kDirect;
  if (fits(first)) return first;
  if (fits(HistoryType::kSoe)) return HistoryType::kSoe;
  if (first == HistoryType::kDirect && uniform && fits(HistoryType::kFft)) return HistoryType::kFft;
  return first;  // nothing fits: the refusal names the first choice
}

std::string FormatDuration(double work) {
  const double seconds = work * kSecondsPerWorkUnit;
  char buf[64];
  if (seconds < 120.0)
    std::snprintf(buf, sizeof buf, "%.3g s", seconds);
  else if (seconds < 7200.0)
    std::snprintf(buf, sizeof buf, "%.3g minutes", seconds / 60.0);
  else if (seconds < 2.0 * 86400.0)
    std::snprintf(buf, sizeof buf, "%.3g hours", seconds / 3600.0);
  else
    std::snprintf(buf, sizeof buf, "%.3g days", seconds / 86400.0);
  return buf;
}

}  // namespace frode
