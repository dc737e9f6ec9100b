#ifndef FRODE_SOLVERS_NONLINEAR_OPTIONS_H_
#define FRODE_SOLVERS_NONLINEAR_OPTIONS_H_

// The options of the nonlinear solver that implicit schemes call at every step: public,
// small, and free of the solver interfaces (solvers/nonlinear/ is internal).

#include <optional>
#include <string>
#include <string_view>

namespace frode {

// How implicit steps solve their equation.
enum class NonlinearSolverType {
  // "newton": Newton's method for stiff problems. A sparse Newton matrix (jacobian = sparse,
  // or auto with a sparse Jacobian) gets frode's own modified Newton loop on KLU (CVODE's
  // rules, no line search, KINSOL's line search as the rescue of a failed step;
  // nonlinear/modified_newton.h); dense and fd matrices get KINSOL, as with kKinsol.
  kNewton,
  kFixedPoint,  // "fixed-point": plain Picard iteration y <- y - F(y) (non-stiff, cheap)
  // "kinsol": SUNDIALS KINSOL's Newton with line search for every Jacobian type
  // (nonlinear/kinsol_newton.h), the behaviour of "newton" before frode had its own loop.
  kKinsol,
};
const char* ToString(NonlinearSolverType type);
std::optional<NonlinearSolverType> NonlinearSolverTypeFromString(std::string_view name);

// Which Jacobian Newton uses.
enum class JacobianType {
  kAutomatic,         // "auto": sparse if the system has one, else dense, else finite differences
  kDense,             // "dense": analytic dense Jacobian, dense LU (SUNLinSol_Dense)
  kSparse,            // "sparse": analytic CSC Jacobian, KLU (SUNLinSol_KLU)
  kFiniteDifference,  // "fd": KINSOL's internal difference-quotient dense Jacobian
};
const char* ToString(JacobianType type);
std::optional<JacobianType> JacobianTypeFromString(std::string_view name);

// NonlinearSolverOptions::max_steps_between_jacobians = 0 for a sparse (KLU) Newton
// matrix: CVODE's MSBP.
inline constexpr int kAutomaticStepsBetweenSparseJacobians = 20;

struct NonlinearSolverOptions {
  NonlinearSolverType type = NonlinearSolverType::kNewton;
  JacobianType jacobian = JacobianType::kAutomatic;
  // Stop when max_i |F_i(y)| <= function_tolerance (KINSOL's fnormtol). F is scaled by the
  // implicit-step form y - mu f - c, so this is an absolute tolerance on y. Newton also
  // stops when its line search stalls at F's roundoff floor and the Newton step from y is
  // within function_tolerance or within the roundoff floor of y (stiff steps, ill-conditioned
  // Newton matrices; see kinsol_newton.h).
  double function_tolerance = 1e-12;
  // Newton only: stop when a step max_i |dy_i| / (|y_i| + 1) is below this (KINSOL's
  // scsteptol); reported as converged with flag KIN_STEP_LT_STPTOL.
  double step_tolerance = 1e-14;
  // Nonlinear iterations allowed per implicit step.
  int max_iterations = 50;
  // Backtracking line search (KIN_LINESEARCH) instead of full Newton steps (KIN_NONE).
  bool line_search = true;
  // Newton iterations between Jacobian updates (KINSOL's msbset); 1 = exact Newton.
  // With max_steps_between_jacobians = 1 every Solve() starts with a fresh Jacobian, so
  // values > 1 give a modified Newton iteration within one implicit step.
  int max_setup_calls = 1;
  // Newton only: how many implicit steps (Solve() calls) one Jacobian and its factorization
  // may serve. 1 = a fresh Jacobian at the start of every step (then max_setup_calls alone
  // decides, and 1 there is exact Newton). Above 1 = modified Newton across steps, as CVODE
  // does it: the Newton matrix I - diag(mu) J and its LU are kept from step to step and
  // refreshed (a) when a step converged slowly with it (more than 3 iterations, or the
  // residual shrinking by less than a factor 0.3 per iteration), (b) when a step fails with
  // it: the step is then rerun from the same guess as without reuse (a fresh Jacobian,
  // refreshed every max_setup_calls iterations) before a failure is reported, (c) when mu changed by more than 30% since the matrix was formed, (d) when it
  // is this many steps old, and (e) within a step that started from a kept matrix by
  // KINSOL's own safeguards (after max(max_setup_calls, 10) iterations, when its line search
  // or step test stalls, when its residual monitor sees too little decrease). A step that
  // starts with a fresh Jacobian runs exactly as without reuse. The accepted y meets the
  // same tolerances as with exact Newton. 0 = automatic: 20 for a sparse (KLU) Newton matrix, whose
  // factorization dominates the step of a large system, 1 for dense and fd.
  int max_steps_between_jacobians = 0;
  // Newton only: the largest scaled Newton step KINSOL takes (KINSOL's mxnewtstep); longer
  // steps are shortened to this length. 0 = automatic, 1000 * max(||y_guess||_2,
  // sqrt(dimension)) for each Solve(). KINSOL's own default, 1000 * ||y_guess||_2 with a
  // floor of 1, would cap the step at 1 when the guess is near zero and then fail with
  // KIN_MXNEWT_5X_EXCEEDED on a step that legitimately moves y by more than 1.
  double max_newton_step = 0.0;

  // Names the first violated constraint in *error, e.g.
  // "NonlinearSolverOptions::max_iterations = 0 must be >= 1".
  bool IsValid(std::string* error) const;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_NONLINEAR_OPTIONS_H_
