#include "frode/solvers/solve.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <sstream>

#include "frode/solvers/adaptive/adaptive_stepper.h"
#include "frode/solvers/fixed_mesh.h"
#include "frode/solvers/memory.h"
#include "frode/solvers/mesh.h"
#include "frode/solvers/nonlinear/nonlinear_solver.h"
#include "frode/solvers/rhs_evaluator.h"
#include "frode/solvers/scheme.h"
#include "frode/solvers/solve_estimates.h"
#include "frode/solvers/stability_probe.h"

namespace frode {

Mesh FixedMesh(const Problem& problem, const SolverOptions& options, std::size_t num_steps) {
  if (!options.mesh.empty()) return Mesh::FromPoints(options.mesh);
  return options.mesh_grading == 1.0
             ? Mesh::Uniform(problem.t0, problem.T, num_steps)
             : Mesh::Graded(problem.t0, problem.T, num_steps, options.mesh_grading);
}
namespace {

// Magnitudes no physical solution reaches; past it an overflowing f signals blow-up.
constexpr double kBlowUpMagnitude = 1e100;

Solution Refuse(SolverStatus status, std::string message) {
  Solution s;
  s.status = status;
  s.message = std::move(message);
  return s;
}

// Stored entries of the analytic sparse Jacobian (one evaluation at t0) or of the user's
// pattern, for the memory estimate; d when neither is known. A callback that throws here
// is reported by the probe or the first step, which call it again.
double SparseJacobianNonzeros(const Problem& problem) {
  if (problem.sparse_jacobian) {
    try {
      SolverStats scratch;
      RhsEvaluator rhs(problem, &scratch);
      Eigen::VectorXd y0(problem.dimension());
      for (int i = 0; i < problem.dimension(); ++i) y0[i] = problem.initial_conditions[i][0];
      Eigen::SparseMatrix<double> jac;
      rhs.SparseJacobian(problem.t0, y0, jac);
      return static_cast<double>(jac.nonZeros());
    } catch (...) {
    }
  } else if (problem.has_jacobian_pattern()) {
    return static_cast<double>(problem.jacobian_pattern.nonZeros());
  }
  return problem.dimension();
}

std::string MemoryRefusal(const Problem& problem, const SolverOptions& options, double needed,
                          std::size_t limit, std::size_t num_steps) {
  std::ostringstream msg;
  msg << "the solve would need about "
      << (needed >= 1.8e19 ? std::string("more than 16 EiB")
                           : FormatBytes(static_cast<std::size_t>(needed)))
      << " (" << num_steps << " steps x " << problem.dimension() << " components, scheme '"
      << ToString(options.scheme) << "', history '" << ToString(options.history)
      << "'), more than the " << FormatBytes(limit)
      << " available (SolverOptions::memory_limit_bytes, 0 = the machine's); use a larger "
         "SolverOptions::step_size, a shorter interval"
      << (options.history == HistoryType::kSoe ? "" : ", or SolverOptions::history = soe");
  return msg.str();
}

// The largest step size whose work fits in the ceiling with this history (work grows
// at least linearly in N), as a suggestion.
double StepThatFits(const Problem& problem, const SolverOptions& options, std::size_t num_steps,
                    const NewtonJacobianPlan& plan) {
  std::size_t n = num_steps;
  while (n > 1 && EstimateWork(problem, options, n, plan) > options.max_work) n /= 2;
  return (problem.T - problem.t0) / static_cast<double>(n);
}

std::string WorkRefusal(const Problem& problem, const SolverOptions& options, double work,
                        std::size_t num_steps, const NewtonJacobianPlan& plan) {
  std::ostringstream msg;
  msg.precision(3);
  msg << "the solve would take about " << work << " multiply-adds (" << FormatDuration(work)
      << " at the measured " << kSecondsPerWorkUnit * 1e9 << " ns each: " << num_steps
      << " steps x " << problem.dimension() << " components, scheme '"
      << ToString(options.scheme) << "', history '" << ToString(options.history)
      << "'), more than SolverOptions::max_work = " << options.max_work << "; ";
  bool suggested = false;
  for (HistoryType other : {HistoryType::kFft, HistoryType::kSoe}) {
    if (other == options.history) continue;
    SolverOptions trial = options;
    trial.history = other;
    const double w = EstimateWork(problem, trial, num_steps, plan);
    if (w <= options.max_work && w < work) {
      msg << "SolverOptions::history = " << ToString(other) << " would take about "
          << FormatDuration(w) << ", or ";
      suggested = true;
      break;
    }
  }
  msg << (suggested ? "" : "use ") << "SolverOptions::step_size >= "
      << StepThatFits(problem, options, num_steps, plan)
      << ", or raise SolverOptions::max_work (0 = no ceiling)";
  return msg.str();
}

void KeepPoints(Solution& solution, std::size_t points) {
  solution.t.resize(points);
  solution.y.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(points));
}

// Keeps every k-th point and the last one, in place.
void Thin(Solution& solution, std::size_t every) {
  const std::size_t points = solution.t.size();
  if (every <= 1 || points <= 2) return;
  std::size_t kept = 0;
  for (std::size_t n = 0; n < points; ++n) {
    if (n % every != 0 && n + 1 != points) continue;
    solution.t[kept] = solution.t[n];
    solution.y.col(static_cast<Eigen::Index>(kept)) = solution.y.col(static_cast<Eigen::Index>(n));
    ++kept;
  }
  KeepPoints(solution, kept);
}

// Where the computed steps go. Every point in Solution::y (output_every = 1, and adaptive
// solves, thinned at the end), or, with output_every = k > 1 on a fixed mesh, only the
// kept points (every k-th and the last) in Solution::y while the steps are computed into a
// two-column scratch that also serves the scheme's y_{n-1}: d x (N/k + 4) doubles instead
// of d x (N + 1), and none of the page work of the dropped columns.
class StepStore {
 public:
  StepStore(Solution* solution, std::size_t every, bool strided)
      : solution_(*solution), every_(strided ? every : 1),
        values_(every_ > 1 ? StepValues(&solution->y, &recent_) : StepValues(&solution->y)) {}

  // Room for steps 0..num_steps of d components, y_0 from the initial conditions.
  void Allocate(const Problem& problem, std::size_t num_steps, double t0) {
    const int d = problem.dimension();
    num_steps_ = num_steps;
    const std::size_t points = KeptPoints(num_steps, every_);
    solution_.y.resize(d, static_cast<Eigen::Index>(points));
    AdviseHugePages(solution_.y.data(), sizeof(double) * static_cast<std::size_t>(solution_.y.size()));
    solution_.t.reserve(points + 1);
    if (every_ > 1) recent_.resize(d, 2);
    for (int i = 0; i < d; ++i) solution_.y(i, 0) = problem.initial_conditions[i][0];
    solution_.t.push_back(t0);
  }

  // Where step n is computed.
  Eigen::Ref<Eigen::VectorXd> Slot(std::size_t n) {
    return every_ == 1 ? solution_.y.col(static_cast<Eigen::Index>(n))
                       : recent_.col(static_cast<Eigen::Index>(n % 2));
  }
  // y_n of the newest accepted step (or of step n computed into Slot(n)).
  Eigen::Ref<const Eigen::VectorXd> Value(std::size_t n) const {
    if (n == 0 || every_ == 1) return solution_.y.col(static_cast<Eigen::Index>(n));
    return recent_.col(static_cast<Eigen::Index>(n % 2));
  }
  // Step n, computed into Slot(n), is accepted at time t.
  void Accept(std::size_t n, double t) {
    values_.set_newest(n);
    newest_ = n;
    if (every_ == 1) {
      solution_.t.push_back(t);
      return;
    }
    newest_time_ = t;
    if (n % every_ == 0 || n == num_steps_) KeepNewest();
  }
  // The last accepted step.
  std::size_t newest() const { return newest_; }
  // Ends the solve: the newest accepted step is kept even off the stride (a failed or
  // stopped solve keeps what it computed), the storage trimmed to the points kept.
  void Finish() {
    if (every_ > 1 && kept_step_ != newest_) KeepNewest();
    KeepPoints(solution_, solution_.t.size());
  }
  const StepValues* values() const { return &values_; }

 private:
  void KeepNewest() {
    solution_.y.col(static_cast<Eigen::Index>(solution_.t.size())) = Value(newest_);
    solution_.t.push_back(newest_time_);
    kept_step_ = newest_;
  }

  Solution& solution_;
  const std::size_t every_;
  Eigen::MatrixXd recent_;  // strided: column n % 2 holds y_n
  StepValues values_;
  std::size_t num_steps_ = 0;
  std::size_t newest_ = 0;
  double newest_time_ = 0.0;
  std::size_t kept_step_ = 0;  // strided: the step in the last kept column
};

}  // namespace

std::size_t NumSteps(const Problem& problem, const SolverOptions& options) {
  if (options.adaptive) return options.max_steps;
  if (!options.mesh.empty()) return options.mesh.size() - 1;
  if (options.num_steps > 0) return options.num_steps;
  if (!(options.step_size > 0.0) || !std::isfinite(options.step_size)) return 0;
  const double ratio = (problem.T - problem.t0) / options.step_size;
  if (!(ratio < 1e18)) return std::numeric_limits<std::size_t>::max();
  const double nearest = std::round(ratio);
  const double steps = std::abs(ratio - nearest) <= 1e-9 * std::max(1.0, ratio)
                           ? nearest
                           : std::ceil(ratio);
  return static_cast<std::size_t>(std::max(1.0, steps));
}

namespace {

// What Solve() decides before the first step.
struct SolvePlan {
  SolverOptions options;  // history resolved
  std::unique_ptr<Scheme> scheme;
  std::size_t num_steps = 0;
  NewtonJacobianPlan newton;
  double bytes = 0.0;
  double work = 0.0;
  std::size_t memory_limit = 0;
};

// Validates and resolves; on refusal returns the refused Solution.
std::optional<Solution> Plan(const Problem& problem, const SolverOptions& options,
                             SolvePlan* plan) {
  std::string error;
  if (!problem.IsValid(&error)) return Refuse(SolverStatus::kInvalidInput, error);
  if (!options.IsValid(&error)) return Refuse(SolverStatus::kInvalidInput, error);
  if (!options.mesh.empty() &&
      (options.mesh.front() != problem.t0 || options.mesh.back() != problem.T)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << "SolverOptions::mesh runs from " << options.mesh.front() << " to "
        << options.mesh.back() << "; it must start at Problem::t0 = " << problem.t0
        << " and end at Problem::T = " << problem.T;
    return Refuse(SolverStatus::kInvalidInput, msg.str());
  }

  const char* scheme_name = ToString(options.scheme);
  plan->scheme = CreateScheme(options.scheme);
  if (!plan->scheme)
    return Refuse(SolverStatus::kUnavailable,
                  std::string("scheme '") + scheme_name + "' is not available in this build");
  if (!IsAvailable(options.history))
    return Refuse(SolverStatus::kUnavailable, std::string("history strategy '") +
                                                  ToString(options.history) +
                                                  "' is not available in this build");
  if (problem.is_multi_term() && !plan->scheme->SupportsMultiTerm())
    return Refuse(SolverStatus::kInvalidInput,
                  std::string("scheme '") + scheme_name +
                      "' does not solve multi-term equations; use pi2-implicit or pi1-implicit");

  plan->num_steps = NumSteps(problem, options);
  plan->memory_limit =
      options.memory_limit_bytes > 0 ? options.memory_limit_bytes : AvailableMemoryBytes();
  plan->newton = PlanNewtonJacobian(problem, options, *plan->scheme,
                                    SparseJacobianNonzeros(problem));
  plan->options = options;
  plan->options.history =
      ChooseHistory(problem, options, *plan->scheme, plan->num_steps,
                    static_cast<double>(plan->memory_limit), plan->newton);
  if (!plan->scheme->Supports(problem, plan->options, &error))
    return Refuse(SolverStatus::kInvalidInput, error);
  if (plan->options.history == HistoryType::kFft && !options.UsesUniformMesh())
    return Refuse(SolverStatus::kInvalidInput,
                  "history strategy 'fft' needs a uniform mesh (Toeplitz lag weights); use "
                  "SolverOptions::history = direct or soe on a graded, given or adaptive mesh");
  if (options.adaptive && !AdaptiveSupported(problem, plan->options, *plan->scheme, &error))
    return Refuse(SolverStatus::kInvalidInput, error);

  plan->bytes = EstimateBytes(problem, plan->options, *plan->scheme, plan->num_steps, plan->newton);
  if (plan->memory_limit > 0 && plan->bytes > static_cast<double>(plan->memory_limit))
    return Refuse(SolverStatus::kInsufficientMemory,
                  MemoryRefusal(problem, plan->options, plan->bytes, plan->memory_limit,
                                plan->num_steps));
  plan->work = EstimateWork(problem, plan->options, plan->num_steps, plan->newton);
  if (options.max_work > 0.0 && plan->work > options.max_work)
    return Refuse(SolverStatus::kWorkLimitExceeded,
                  WorkRefusal(problem, plan->options, plan->work, plan->num_steps, plan->newton));
  return std::nullopt;
}

// Warnings about the cost the plan accepted.
void CostWarnings(const Problem& problem, const SolvePlan& plan, Solution* solution) {
  const int d = problem.dimension();
  if (plan.newton.kind == NewtonJacobianPlan::Kind::kFiniteDifference &&
      d > kFiniteDifferenceJacobianWarningDimension) {
    std::ostringstream msg;
    msg << "Newton forms a dense finite-difference Jacobian of this " << d
        << "-component system: " << FormatBytes(sizeof(double) * static_cast<std::size_t>(d) * d)
        << " and " << d << " calls of f per Jacobian, and an O(d^3) factorization; give "
           "Problem::sparse_jacobian, Problem::dense_jacobian or Problem::jacobian_pattern";
    solution->warnings.push_back(msg.str());
  }
  if (plan.options.max_work > 0.0 && plan.work > plan.options.max_work / 100.0) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "the solve is estimated at " << plan.work << " multiply-adds ("
        << FormatDuration(plan.work) << "), over 1/100 of SolverOptions::max_work";
    solution->warnings.push_back(msg.str());
  }
}

}  // namespace

namespace {

// The estimates of the public functions below: history resolved as Solve() does, without
// a memory limit. False when the scheme is not built.
template <typename Estimate>
bool WithResolvedPlan(const Problem& problem, const SolverOptions& options, Estimate&& estimate) {
  auto scheme = CreateScheme(options.scheme);
  if (!scheme) return false;
  const std::size_t num_steps = NumSteps(problem, options);
  const NewtonJacobianPlan newton =
      PlanNewtonJacobian(problem, options, *scheme, SparseJacobianNonzeros(problem));
  SolverOptions resolved = options;
  resolved.history = ChooseHistory(problem, options, *scheme, num_steps, 0.0, newton);
  estimate(resolved, *scheme, num_steps, newton);
  return true;
}

}  // namespace

std::size_t EstimateSolveBytes(const Problem& problem, const SolverOptions& options) {
  double bytes = 0.0;
  WithResolvedPlan(problem, options, [&](const SolverOptions& resolved, const Scheme& scheme,
                                         std::size_t num_steps, const NewtonJacobianPlan& newton) {
    bytes = EstimateBytes(problem, resolved, scheme, num_steps, newton);
  });
  return bytes >= 1.8e19 ? std::numeric_limits<std::size_t>::max()
                         : static_cast<std::size_t>(bytes);
}

double EstimateSolveWork(const Problem& problem, const SolverOptions& options) {
  double work = 0.0;
  WithResolvedPlan(problem, options, [&](const SolverOptions& resolved, const Scheme&,
                                         std::size_t num_steps, const NewtonJacobianPlan& newton) {
    work = EstimateWork(problem, resolved, num_steps, newton);
  });
  return work;
}

namespace {

Solution SolveUnguarded(const Problem& problem, const SolverOptions& user_options) {
  const auto start = std::chrono::steady_clock::now();
  SolvePlan plan;
  if (auto refused = Plan(problem, user_options, &plan)) return std::move(*refused);
  const SolverOptions& options = plan.options;
  Scheme& scheme = *plan.scheme;
  const std::size_t num_steps = plan.num_steps;
  const char* scheme_name = ToString(options.scheme);

  Solution solution;
  solution.history = options.history;
  CostWarnings(problem, plan, &solution);
  SolverStats& stats = solution.stats;
  const int d = problem.dimension();
  Mesh mesh;
  // Adaptive solves keep every point while stepping (their error estimates look back two
  // steps) and are thinned at the end.
  StepStore store(&solution, options.output_every, !options.adaptive);
  try {
    mesh = options.adaptive ? Mesh::Growing(problem.t0, problem.T, num_steps)
                            : FixedMesh(problem, options, num_steps);
    store.Allocate(problem, num_steps, mesh.t(0));
  } catch (const std::bad_alloc&) {
    return Refuse(SolverStatus::kInsufficientMemory,
                  "allocating the solution storage failed (" + std::to_string(num_steps) +
                      " steps x " + std::to_string(d) + " components)");
  }

  auto finish = [&](SolverStatus status, std::string message) {
    solution.status = status;
    solution.message = std::move(message);
    store.Finish();
    stats.steps = store.newest();
    if (options.adaptive) Thin(solution, options.output_every);
    stats.seconds_total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(solution);
  };
  auto step_failure = [&](std::size_t n, const StepOutcome& outcome) {
    std::ostringstream msg;
    msg << "step " << n << " (t = " << mesh.t(n) << "): " << outcome.message;
    // An explicit scheme outside its stability region grows geometrically until f or the
    // result overflows: say so, since the cause is the step size, not the problem.
    const double last = store.Value(store.newest()).cwiseAbs().maxCoeff();
    if (!scheme.IsImplicit() &&
        (outcome.status == SolverStatus::kNonFiniteSolution ||
         (outcome.status == SolverStatus::kNonFiniteRhs && last > kBlowUpMagnitude)))
      msg << "; the solution had grown to |y| = " << last << ": '" << scheme_name
          << "' is explicit and is likely unstable at this step size; use a smaller h or an "
             "implicit scheme";
    solution.failed_step = n;
    solution.failed_time = mesh.t(n);
    return finish(outcome.status, msg.str());
  };
  // Runs one stage of the solve that may call the user's code; every exception becomes an
  // outcome, so that nothing escapes Solve().
  // `what` names the allocation for an out-of-memory message.
  auto guarded = [&](const char* what, auto&& stage) -> StepOutcome {
    try {
      return stage();
    } catch (const CallbackError& e) {
      return {SolverStatus::kCallbackFailed, e.what()};
    } catch (const std::bad_alloc&) {
      return {SolverStatus::kInsufficientMemory,
              std::string("out of memory while ") + what + " (" + std::to_string(d) +
                  " components, " + std::to_string(num_steps) + " steps; the estimate was " +
                  std::to_string(static_cast<long long>(plan.bytes / 1e6)) + " MB)"};
    } catch (const std::exception& e) {
      return {SolverStatus::kInternalError, std::string("exception: ") + e.what()};
    } catch (...) {
      return {SolverStatus::kInternalError, "an exception not derived from std::exception"};
    }
  };

  RhsEvaluator rhs(problem, &stats);
  std::optional<double> instability_bound;
  StepOutcome outcome = guarded("probing the stability of the scheme", [&] {
    StabilityProbeResult probe = ProbeLinearStability(problem, options, num_steps, &rhs);
    for (std::string& w : probe.warnings) solution.warnings.push_back(std::move(w));
    instability_bound = probe.instability_bound;
    return StepOutcome{};
  });
  if (!outcome.ok()) {
    outcome.message = "stability probe: " + outcome.message;
    return step_failure(0, outcome);
  }

  std::string error;
  std::unique_ptr<NonlinearSolver> nonlinear;
  if (scheme.IsImplicit()) {
    nonlinear = CreateNonlinearSolver(options.nonlinear, d, &error);
    if (!nonlinear) return Refuse(SolverStatus::kUnavailable, error);
  }

  SchemeContext context;
  context.problem = &problem;
  context.mesh = &mesh;
  context.options = &options;
  context.rhs = &rhs;
  context.stats = &stats;
  context.nonlinear = nonlinear.get();
  context.values = store.values();

  outcome = guarded("allocating the scheme's history and weights",
                    [&] { return scheme.Initialize(context); });
  if (!outcome.ok()) return step_failure(0, outcome);

  // The observer sees step n; false when it (or its exception) ends the solve.
  auto observe = [&](std::size_t n) -> std::optional<Solution> {
    if (!options.observer) return std::nullopt;
    ObserverAction action = ObserverAction::kContinue;
    const StepOutcome seen = guarded("calling the observer", [&] {
      GuardCallback("the observer", mesh.t(n), [&] {
        action = options.observer(n, mesh.t(n), store.Value(n));
      });
      return StepOutcome{};
    });
    if (!seen.ok()) return step_failure(n, seen);
    if (action == ObserverAction::kStop) {
      solution.failed_step = n;
      solution.failed_time = mesh.t(n);
      return finish(SolverStatus::kStoppedByObserver,
                    "step " + std::to_string(n) + " (t = " + std::to_string(mesh.t(n)) +
                        "): the observer stopped the solve");
    }
    return std::nullopt;
  };
  if (auto stopped = observe(0)) return std::move(*stopped);

  auto last_report = std::chrono::steady_clock::now();
  // Step n has been computed into column n: check it, keep it, show it to the observer
  // and report progress; a Solution when that ends the solve.
  auto record = [&](std::size_t n, bool last) -> std::optional<Solution> {
    const auto y_n = store.Value(n);
    if (!y_n.allFinite())
      return step_failure(n, {SolverStatus::kNonFiniteSolution, "the computed solution is not finite"});
    if (instability_bound && y_n.cwiseAbs().maxCoeff() > *instability_bound) {
      std::ostringstream msg;
      msg << "max |y_i| = " << y_n.cwiseAbs().maxCoeff() << " grew past the stability probe's bound "
          << *instability_bound << ": explicit scheme '" << scheme_name
          << "' is unstable at this step size (see the probe's warning); use a smaller h or an "
             "implicit scheme that damps the mode";
      return step_failure(n, {SolverStatus::kUnstable, msg.str()});
    }
    store.Accept(n, mesh.t(n));
    if (auto stopped = observe(n)) return std::move(*stopped);
    if (options.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (last ||
          std::chrono::duration<double>(now - last_report).count() >= options.progress_interval_seconds) {
        const StepOutcome reported = guarded("reporting progress", [&] {
          GuardCallback("the progress callback", mesh.t(n),
                        [&] { options.progress(n, num_steps, mesh.t(n)); });
          return StepOutcome{};
        });
        if (!reported.ok()) return step_failure(n, reported);
        last_report = now;
      }
    }
    return std::nullopt;
  };

  if (options.adaptive) {
    AdaptiveStepper stepper(problem, options, scheme, &mesh, &stats);
    outcome = guarded("choosing the first step", [&] { return stepper.Start(rhs, solution.y.col(0)); });
    if (!outcome.ok()) return step_failure(0, outcome);
    for (std::size_t n = 1;; ++n) {
      AdaptiveStepper::Result result;
      outcome = guarded("stepping", [&] {
        return stepper.Step(n, solution.y, &result);
      });
      if (!outcome.ok()) {
        if (outcome.status != SolverStatus::kStepSizeTooSmall) return step_failure(n, outcome);
        solution.failed_step = n;
        solution.failed_time = mesh.t(n - 1);
        return finish(outcome.status, outcome.message);
      }
      if (auto ended = record(n, result.last)) return std::move(*ended);
      if (result.last) break;
      if (result.limit_reached) {
        solution.failed_step = n + 1;
        solution.failed_time = mesh.t(n);
        return finish(result.limit.status, result.limit.message);
      }
    }
    return finish(SolverStatus::kSuccess, "");
  }

  for (std::size_t n = 1; n <= num_steps; ++n) {
    Eigen::Ref<Eigen::VectorXd> y_n = store.Slot(n);
    outcome = guarded("stepping", [&] { return scheme.Step(n, y_n); });
    if (!outcome.ok()) return step_failure(n, outcome);
    if (auto ended = record(n, n == num_steps)) return std::move(*ended);
  }
  return finish(SolverStatus::kSuccess, "");
}

}  // namespace

Solution Solve(const Problem& problem, const SolverOptions& options) {
  // Every stage that runs user code catches its exceptions itself and keeps the points
  // computed; this is the last line for anything else (an allocation in the set-up).
  try {
    return SolveUnguarded(problem, options);
  } catch (const std::bad_alloc&) {
    return Refuse(SolverStatus::kInsufficientMemory, "out of memory while setting up the solve");
  } catch (const std::exception& e) {
    return Refuse(SolverStatus::kInternalError, std::string("exception: ") + e.what());
  } catch (...) {
    return Refuse(SolverStatus::kInternalError, "an exception not derived from std::exception");
  }
}

}  // namespace frode
