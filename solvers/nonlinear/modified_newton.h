#ifndef FRODE_SOLVERS_NONLINEAR_MODIFIED_NEWTON_H_
#define FRODE_SOLVERS_NONLINEAR_MODIFIED_NEWTON_H_

#include <memory>
#include <string>

#include "frode/solvers/nonlinear/nonlinear_solver.h"

namespace frode {

// frode's own Newton iteration, NonlinearSolverType::kNewton (the default). Systems whose
// Newton matrix is sparse (options.jacobian = sparse, or auto and the system has a sparse
// Jacobian) are solved by the modified Newton loop below, with KLU called directly; every
// other system (dense, fd, no analytic Jacobian) goes to KINSOL exactly as with
// NonlinearSolverType::kKinsol (kinsol_newton.h), flags and messages included.
//
// The sparse loop follows CVODE's Newton iteration (Hindmarsh et al., ACM TOMS 31 (2005),
// section 2.1, and cvode_nls.c) adapted to frode's absolute tolerance on y:
//   * the Newton matrix M = dF/dy and its KLU factorization are kept across Solve() calls
//     and refreshed (a new Jacobian at the current iterate, and a refactorization unless
//     the values are those KLU holds) only
//       - at the first step, on another system object, after a failed step;
//       - when M is max_steps_between_jacobians steps old (automatic: 20, CVODE's MSBP,
//         and no limit once M was found constant, below);
//       - when the weights the matrix depends on (NonlinearSystem::NewtonMatrixWeights,
//         the scheme's mu) changed by more than 30% (CVODE's DGMAX);
//       - within a step, when the corrections shrink by less than 0.3 per iteration
//         (CVODE's CRDOWN), or a kept matrix has not converged in 5 corrections
//         (CVODE's NLS_MAXCOR is 3, for its looser tolerance), or the corrections grow
//         by more than 2 (CVODE's RDIV; the iteration then restarts from the guess with
//         the fresh matrix);
//       - every max_setup_calls iterations in a step that started with a fresh matrix, as
//         KINSOL's msbset (1, the default, is exact Newton there).
//   * Constant Jacobian: when a refresh finds exactly the values KLU factored, M is marked
//     constant (a linear f with fixed weights): no Jacobian is formed again while the
//     weights stay exactly the same and every step converges in one correction, so a
//     linear problem costs one factorization per solve and one solve per step. A step
//     that needs a second correction (f not linear after all) clears the mark.
//   * Convergence is tested on the residual of the iterate, which the scheme needs anyway
//     (f at the accepted y is then cached, ImplicitStepSystem::RhsAtLastResidual): y is
//     accepted when every component satisfies
//         |F_i(y)| <= max(function_tolerance, 8 eps (|M| |y|)_i),
//     i.e. max|F| <= function_tolerance, or F at the level roundoff in evaluating F leaves
//     (a componentwise backward error of a few eps; an ill-conditioned M, e.g. a fine
//     spatial grid, puts that level far above an absolute 1e-12, kinsol_newton.h). The
//     floor test costs one O(nnz) product and no solve, so a step at the floor ends
//     without a futile line search. If F stays above that bound while the corrections
//     stagnate with a fresh matrix, the correction itself is compared with the roundoff
//     floor of y, max|M^{-1} (8 eps |M| |y|)| (one more solve, only then).
//   * No line search. Every failure of the loop (divergence with a fresh matrix,
//     max_iterations corrections, a residual or Jacobian that cannot be evaluated, a
//     singular M) reruns the step from its guess with KINSOL's exact Newton and line search
//     (options.line_search; a fresh Jacobian at every iteration as max_setup_calls asks),
//     and that run's outcome is reported: a step frode's loop cannot do fails only if
//     KINSOL fails it too, with KINSOL's flag and message (plus what frode's loop saw) and
//     the counts of both runs.
// Flags of the sparse loop: NEWTON_SUCCESS (max|F| <= function_tolerance) and
// NEWTON_ROUNDOFF_FLOOR (accepted at the roundoff floor; the message gives max|F| and the
// floor), both converged; failures carry KINSOL's flags (KIN_*) or
// FRODE_DIMENSION_MISMATCH / FRODE_LINEAR_SOLVER_SETUP_FAIL.
//
// iterations counts the Newton corrections (each one linear solve), factorizations the KLU
// factorizations. One solver per dimension, reused for every step; it allocates its
// vectors once and the matrix at the first Jacobian. Not thread-safe. An exception thrown
// by the system propagates from Solve() and drops the kept matrix.
std::unique_ptr<NonlinearSolver> CreateModifiedNewtonSolver(const NonlinearSolverOptions& options,
                                                            int dimension, std::string* error);

}  // namespace frode

#endif  // FRODE_SOLVERS_NONLINEAR_MODIFIED_NEWTON_H_
