#ifndef FRODE_SOLVERS_OPTIONS_H_
#define FRODE_SOLVERS_OPTIONS_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/history_type.h"
#include "frode/solvers/nonlinear_options.h"
#include "frode/solvers/scheme_type.h"

namespace frode {

// Called from the step loop at most every SolverOptions::progress_interval_seconds, and
// once after the last step.
using ProgressCallback =
    std::function<void(std::size_t step, std::size_t num_steps, double t)>;

// What an observer tells the solve after seeing a step.
enum class ObserverAction { kContinue, kStop };
// Sees every accepted step n (n = 0 is the initial value at t0) with its time and value,
// before the next step starts. y is valid only during the call. Returning kStop ends the
// solve with SolverStatus::kStoppedByObserver and the points 0..n kept. May throw: the
// solve then ends with kCallbackFailed (docs/library.md, "Callbacks and their contracts").
using ObserverCallback = std::function<ObserverAction(
    std::size_t step, double t, const Eigen::Ref<const Eigen::VectorXd>& y)>;

// The default work ceiling: 1e13 multiply-adds, about 1.5 hours at the 0.56 ns per
// multiply-add measured for the direct history sums (docs/library.md, "History choice and
// the work estimate").
inline constexpr double kDefaultMaxWork = 1e13;
// Above this dimension, an implicit solve whose Newton would form a dense finite-difference
// Jacobian (no analytic Jacobian and no Problem::jacobian_pattern) gets a warning naming the
// cost: d f calls and 8 d^2 bytes per Jacobian.
inline constexpr int kFiniteDifferenceJacobianWarningDimension = 200;

// The points a fixed-mesh solve with output_every = `every` keeps of steps 0..`steps`:
// every every-th and the last (the storage Solve allocates, and what a failed solve that
// reached `steps` kept).
inline std::size_t KeptPoints(std::size_t steps, std::size_t every) {
  return steps / every + 1 + (steps % every != 0);
}

struct SolverOptions {
  // The discretisation (see docs/schemes.md) and how its history sums are computed:
  // kAuto chooses by the number of steps and the memory limit (history_type.h);
  // Solution::history says which strategy ran.
  SchemeType scheme = SchemeType::kAbm;
  HistoryType history = HistoryType::kAuto;
  // history = kSoe: the relative error of the exponential sum against the kernel on the far
  // zone (the history sums then carry a relative error of at most this, measured against
  // sum_j |W(n, j)| |g_j|), in (0, 1); below ~1e-14 it cannot be reached in double and
  // the solve is refused. And the number of newest entries summed exactly, >= 1.
  double soe_tolerance = 1e-12;
  std::size_t soe_local_window = 16;

  // The mesh: give either step_size h > 0 or num_steps N > 0 (num_steps wins when both
  // are set). With h, N = ceil((T - t0) / h) rounded to the nearest integer when within
  // 1e-9 of one, and the mesh step is (T - t0) / N.
  double step_size = 0.0;
  std::size_t num_steps = 0;
  // Mesh grading r >= 1: t_n = t0 + (T - t0)(n/N)^r. 1 is the uniform mesh. Only schemes
  // and history strategies that support non-uniform meshes accept r > 1.
  double mesh_grading = 1.0;
  // A mesh of your own: the points t_0 = Problem::t0 < t_1 < ... < t_N = Problem::T
  // (strictly increasing, finite, at least two). When set it replaces step_size, num_steps
  // and mesh_grading (which must then stay 1). Schemes that support non-uniform meshes
  // (pi1-explicit, pi1-implicit, pi2-implicit, abm, l1) accept it with history direct or
  // soe; fft needs a uniform mesh (docs/adaptive.md).
  std::vector<double> mesh;

  // Adaptive step size with error control (docs/adaptive.md): the mesh is built during the
  // solve, each step accepted when its local error estimate e satisfies
  // |e_i| <= atol_i + rtol_i |y_i| for every component, the next step chosen by a PI
  // controller. Schemes pi1-explicit, pi1-implicit, pi2-implicit, abm and l1; history
  // direct, soe (O(N N_exp), its kernel tolerance tied to rtol: docs/adaptive.md) or auto
  // (soe; direct when max_steps < 256). step_size, num_steps, mesh_grading and mesh must
  // stay unset.
  bool adaptive = false;
  // Relative and absolute tolerances, > 0 (rtol >= 1e-14); per component when the vectors
  // are given (one entry per component of the problem), which then replace rtol / atol.
  double rtol = 1e-6;
  double atol = 1e-9;
  std::vector<double> component_rtol;
  std::vector<double> component_atol;
  // The first step; 0 chooses it from f at t0 so that the t^alpha layer is resolved.
  double initial_step = 0.0;
  // The step-size floor: a step that would have to be smaller ends the solve with
  // kStepSizeTooSmall (t and h in the message, the points before kept). 0 means only the
  // rounding floor, 8 ulps of t (near t0 = 0 the t^alpha layer may need steps far below
  // 1e-12 at tight tolerances and small alpha).
  double min_step = 0.0;
  // The largest step; 0 means (T - t0) / 10.
  double max_step = 0.0;
  // The most accepted steps an adaptive solve may take (the storage is sized for it);
  // reaching it ends the solve with kStepSizeTooSmall.
  std::size_t max_steps = 100000;

  // Whether the solve runs on the uniform mesh (no grading, no mesh of one's own, not
  // adaptive).
  bool UsesUniformMesh() const { return mesh_grading == 1.0 && mesh.empty() && !adaptive; }

  // ABM: corrector applications per step (PECE = 1, P(EC)^k E = k).
  int corrector_iterations = 1;

  // Implicit schemes: how each step's nonlinear equation is solved.
  NonlinearSolverOptions nonlinear;

  // Refuse a solve whose estimated memory exceeds this many bytes. 0 means the memory the
  // machine has available now (MemAvailable in /proc/meminfo).
  std::size_t memory_limit_bytes = 0;
  // Refuse a solve whose estimated work exceeds this many multiply-adds (status
  // kWorkLimitExceeded, nothing computed); a solve above 1/100 of it runs with a warning.
  // The estimate: steps x components x (history cost per step, summed over the scheme's
  // kernels, + f calls) + Newton's linear algebra for implicit schemes. 0 = no ceiling.
  double max_work = kDefaultMaxWork;

  // Before the step loop, run the scheme on D^alpha y = lambda y for the stiffest damped
  // modes of the linearisation at t0: warn (Solution::warnings) if it amplifies them or
  // misses E_alpha(lambda t^alpha) by more than kStabilityProbeAccuracy at T, and end an
  // explicit scheme's solve with kUnstable once |y| grows past the probe's bound
  // (stability_probe.h). Off for the probe's own solves.
  bool stability_probe = true;

  // Keep only every k-th step in the Solution (t_0, t_k, t_2k, ... and always t_N), k >= 1.
  // A solve that fails or is stopped keeps the kept points and its last computed step.
  // The observer still sees every step. On a fixed mesh (uniform, graded or given) the
  // storage of y shrinks with k: d x (N/k + 4) doubles instead of d x (N + 1), which is also
  // the time of first touching them (heat with 10^4 components and 2^12 steps stores
  // 328 MB at k = 1; docs/performance.md); the schemes read only y_0 and y_{n-1}
  // (step_values.h) and the history keeps what it needs itself. Adaptive solves keep every
  // point while stepping (their error estimates look back two steps) and thin at the end.
  std::size_t output_every = 1;
  // Optional: sees every accepted step and may stop the solve.
  ObserverCallback observer;

  // Optional progress report for long runs.
  ProgressCallback progress;
  double progress_interval_seconds = 0.5;

  // Names the first violated constraint, e.g. "SolverOptions::step_size = -1 must be > 0".
  bool IsValid(std::string* error) const;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_OPTIONS_H_
