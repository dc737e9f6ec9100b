// frode solve: one solve of a catalog problem, with its error against the exact solution.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>

#include "frode/cli/adaptive_flags.h"
#include "frode/cli/atomic_file.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"
#include "frode/cli/grid_error.h"
#include "frode/cli/plot.h"
#include "frode/cli/problem_file_command.h"
#include "frode/cli/progress.h"
#include "frode/solvers/memory.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode::cli {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string G(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

struct SolveArgs {
  std::string problem = "relaxation";
  std::string alpha = "0.5";
  double lambda = -1.0;
  int nx = 100;
  std::string y0;
  std::optional<double> dy0;
  std::string scheme = "abm";
  std::string history = "auto";
  double soe_tolerance = 1e-12;
  std::string h = "2^-8";
  double T = 1.0;
  int corrector_iterations = 1;
  double grading = 1.0;
  std::string nonlinear = "newton";
  std::string jacobian = "auto";
  std::string out_csv;
  std::string plot_png;
  std::string memory_limit;
  std::string max_work;
  bool json = false;
  bool quiet = false;
  bool no_error_max = false;
  std::string error_max_thread = "auto";
  std::size_t output_every = 1;  // --output-every
  std::size_t fold_from = GridError::kMaxPrecomputedValues;  // --error-max-fold-from (tests)
  bool out_given = false;   // --out '' is refused, not taken as "no file"
  bool plot_given = false;
  ProblemFileArgs file;     // --problem-file, --param
  AdaptiveFlags adaptive;
};

// Each entry of a --alpha or --y0 list checked like a numeric flag: "--alpha[1]: ...".
bool CheckList(const std::string& flag, const std::vector<double>& values, NumberRule rule,
               std::string* error) {
  std::vector<NumberRule> rules;
  for (std::size_t i = 0; i < values.size(); ++i) {
    rule.flag = values.size() == 1 ? flag : flag + "[" + std::to_string(i) + "]";
    rule.value = values[i];
    rules.push_back(rule);
  }
  return CheckNumbers(rules, error);
}

// The largest byte count a size_t holds, as a double (the cast of anything above is
// undefined behaviour).
constexpr double kMaxByteCount = 1.8e19;

// Output paths, checked before the solve so that a bad one costs no computation.
bool CheckOutputs(const SolveArgs& a, std::string* error) {
  if (a.out_given && !CheckOutputFile(a.out_csv, error)) {
    *error = "--out: " + *error;
    return false;
  }
  if (a.plot_given) {
    if (!CheckOutputFile(a.plot_png, error)) {
      *error = "--plot: " + *error;
      return false;
    }
    if (!a.out_given) {
      *error = "--plot needs --out FILE.csv for its data";
      return false;
    }
  }
  return true;
}

int RunSolve(const SolveArgs& a) {
  const std::string cmd = "solve";
  std::string error;

  ProblemParameters params;
  const auto alpha = ParseNumberList(a.alpha, &error);
  if (!alpha) return Fail(cmd, "--alpha: " + error, kExitUsage);
  if (!CheckList("--alpha", *alpha, {"", 0.0, 0.0, 2.0, true, false}, &error))
    return Fail(cmd, error, kExitUsage);
  params.alpha = *alpha;
  params.lambda = a.lambda;
  if (!a.y0.empty()) {
    const auto y0 = ParseNumberList(a.y0, &error);
    if (!y0) return Fail(cmd, "--y0: " + error, kExitUsage);
    if (!CheckList("--y0", *y0, {}, &error)) return Fail(cmd, error, kExitUsage);
    params.y0 = *y0;
  }
  params.dy0 = a.dy0;
  params.T = a.T;
  params.nx = a.nx;
  if (!CheckOutputs(a, &error)) return Fail(cmd, error, kExitUsage);
  std::optional<CatalogProblem> catalog;
  {
    ScopedActivity activity("building problem '" + a.problem + "' (--nx " + std::to_string(a.nx) + ")");
    catalog = a.file.loaded ? a.file.loaded->ToCatalogProblem()
                            : MakeCatalogProblem(a.problem, params, &error);
  }
  if (!catalog) return Fail(cmd, error, kExitUsage);

  SolverOptions options;
  const auto scheme = ParseSchemeName(a.scheme, &error);
  if (!scheme) return Fail(cmd, error, kExitUsage);
  const auto history = ParseHistoryName(a.history, &error);
  if (!history) return Fail(cmd, error, kExitUsage);
  const auto h = ParseNumber(a.h);
  if (!h) return Fail(cmd, "--h: '" + a.h + "' is not a number", kExitUsage);
  // h <= T - t0: a larger h used to be silently cut to one step of T - t0.
  const double interval = catalog->problem.T - catalog->problem.t0;
  if (!CheckNumbers({{"--h", *h, 0.0, interval, true, false}}, &error))
    return Fail(cmd, error + " (the interval [0, --T] has length " + G(interval) + ")", kExitUsage);
  options.scheme = *scheme;
  options.history = *history;
  options.soe_tolerance = a.soe_tolerance;
  options.step_size = *h;
  options.corrector_iterations = a.corrector_iterations;
  options.output_every = a.output_every;
  options.mesh_grading = a.grading;
  if (a.adaptive.adaptive && a.grading != 1.0)
    return Fail(cmd, "--grading is not used with --adaptive, which builds its own mesh", kExitUsage);
  ApplyAdaptiveFlags(a.adaptive, &options);
  const auto nonlinear = NonlinearSolverTypeFromString(a.nonlinear);
  if (!nonlinear) return Fail(cmd, "--nonlinear: unknown solver '" + a.nonlinear + "' (known: newton, fixed-point, kinsol)", kExitUsage);
  options.nonlinear.type = *nonlinear;
  const auto jacobian = JacobianTypeFromString(a.jacobian);
  if (!jacobian) return Fail(cmd, "--jacobian: unknown Jacobian '" + a.jacobian + "' (known: auto, dense, sparse, fd)", kExitUsage);
  options.nonlinear.jacobian = *jacobian;
  if (!a.memory_limit.empty()) {
    const auto bytes = ParseNumber(a.memory_limit);
    if (!bytes) return Fail(cmd, "--memory-limit: '" + a.memory_limit + "' is not a byte count", kExitUsage);
    if (!CheckNumbers({{"--memory-limit", *bytes, 1.0, kMaxByteCount}}, &error))
      return Fail(cmd, error + " (bytes)", kExitUsage);
    options.memory_limit_bytes = static_cast<std::size_t>(*bytes);
  }
  if (!a.max_work.empty()) {
    const auto work = ParseNumber(a.max_work);
    if (!work || !std::isfinite(*work) || *work < 0)
      return Fail(cmd, "--max-work: '" + a.max_work + "' is not a number >= 0 (0 = no ceiling)", kExitUsage);
    options.max_work = *work;
  }
  ProgressReporter progress("frode solve", a.quiet || a.json);
  options.progress = [&](std::size_t n, std::size_t total, double t) {
    char detail[64];
    std::snprintf(detail, sizeof detail, "t = %.6g", t);
    progress.Update(n, total, detail);
  };

  // The grid error's exact values, on a second thread while the solve runs (grid_error.h).
  std::optional<GridError> grid_error;
  if (!a.no_error_max && catalog->exact) {
    // A fold forced below its threshold (the tests' --error-max-fold-from) must not lose its
    // grid to the worker thread, which a free core would otherwise start (and then y is kept).
    const bool forced_fold = !a.out_given && a.fold_from < GridError::kMaxPrecomputedValues;
    const bool off = a.file.loaded || a.error_max_thread == "off" || forced_fold;
    const GridErrorThread thread = off                           ? GridErrorThread::kOff
                                   : a.error_max_thread == "on" ? GridErrorThread::kOn
                                                                : GridErrorThread::kAuto;
    grid_error.emplace(*catalog, catalog->problem, options, thread);
  }
  // Without --out nothing reads the trajectory (--json and the text print its last point):
  // the solve stores t_0 and t_N only, a large grid's error folded as it goes (heat with
  // 10^4 components and 2^12 steps: 328 MB of y never touched, docs/performance.md).
  const bool stores_last_only =
      !a.out_given &&
      StoreOnlyReportedPoints(catalog->problem, grid_error ? &*grid_error : nullptr, &options, a.fold_from);
  Solution solution;
  {
    ScopedActivity activity("solving '" + a.problem + "' (" +
                            std::to_string(catalog->problem.dimension()) + " components, " +
                            std::to_string(NumSteps(catalog->problem, options)) + " steps, scheme '" +
                            a.scheme + "', history '" + a.history + "', Jacobian '" + a.jacobian + "')");
    // A problem file is solved through its own Solve, which takes lagged states.
    solution = a.file.loaded ? Solve(*a.file.loaded, options) : Solve(catalog->problem, options);
  }
  progress.Finish();

  const bool refused = solution.t.empty();
  if (refused) {
    // Nothing was computed: the input was rejected before the first step.
    if (a.json) std::cout << SolutionJson(solution).dump(2) << "\n";
    // The library names its options; say which flags they are.
    std::string hint;
    if (solution.status == SolverStatus::kWorkLimitExceeded)
      hint = " (flags: --history, --h, --max-work)";
    else if (solution.status == SolverStatus::kInsufficientMemory)
      hint = " (flags: --history, --h, --memory-limit)";
    return Fail(cmd, solution.message + hint, kExitUsage);
  }

  for (const std::string& warning : solution.warnings) Warn(cmd, warning);

  // Error against the exact solution at the final point and, unless --no-error-max, over the
  // grid: one exact evaluation per point (a Mittag-Leffler function for relaxation, stiff and
  // heat, ~0.1 us each on the real-axis series), evaluated during the solve where a second
  // core is free (grid_error.h).
  const std::size_t last = solution.t.size() - 1;
  const bool has_exact = static_cast<bool>(catalog->exact);  // a problem file may have none
  const double final_error =
      has_exact ? (solution.y.col(last) - catalog->exact(solution.t[last])).cwiseAbs().maxCoeff()
                : std::numeric_limits<double>::quiet_NaN();
  const double max_error = grid_error ? grid_error->Max(solution, final_error) : final_error;

  ScopedActivity writing("writing the results (" + std::to_string(solution.t.size()) + " points x " +
                         std::to_string(solution.y.rows()) + " components)");
  std::vector<std::string> output_errors;
  bool csv_written = false, plot_written = false;
  if (a.out_given) {
    csv_written = WriteSolutionCsv(a.out_csv, solution, catalog->exact, &error);
    if (!csv_written) output_errors.push_back(error);
  }
  if (a.plot_given && csv_written) {
    PlotSpec spec;
    spec.output_png = a.plot_png;
    spec.title = catalog->description + "  [" + a.scheme + ", h = " + a.h + "]";
    spec.x_label = "t";
    spec.y_label = "y(t)";
    for (Eigen::Index i = 0; i < solution.y.rows(); ++i) {
      const std::string c = std::to_string(i);
      if (has_exact)
        spec.series.push_back({a.out_csv, "t", "exact" + c, "exact y" + c, "lines", "lw 2"});
      spec.series.push_back({a.out_csv, "t", "y" + c, a.scheme + " y" + c, "lines",
                             "dashtype 2 lw 2"});
    }
    plot_written = RenderPlot(spec, &error);
    if (!plot_written) output_errors.push_back(error);
  } else if (a.plot_given) {
    output_errors.push_back("no plot written: its data file --out was not written");
  }

  if (a.json) {
    nlohmann::json j = SolutionJson(solution);
    j["problem"] = a.problem;
    j["scheme"] = a.scheme;
    j["history"] = a.history;
    j["history_used"] = ToString(solution.history);
    if (options.adaptive) j["mesh"] = AdaptiveSummary(options, solution);
    else j["h"] = (catalog->problem.T - catalog->problem.t0) / static_cast<double>(NumSteps(catalog->problem, options));
    j["output_every"] = a.output_every;  // error_max is over the kept points
    j["error_final"] = final_error;
    if (!a.no_error_max) j["error_max"] = max_error;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("problem   %s\n", catalog->description.c_str());
    const std::string history = a.history == ToString(solution.history)
                                    ? a.history
                                    : a.history + " (" + ToString(solution.history) + ")";
    if (options.adaptive)
      std::printf("scheme    %s, history %s\n", a.scheme.c_str(), history.c_str());
    else
    std::printf("scheme    %s, history %s, h = %.6g, %zu steps\n", a.scheme.c_str(),
                history.c_str(), (catalog->problem.T - catalog->problem.t0) /
                                       static_cast<double>(NumSteps(catalog->problem, options)),
                NumSteps(catalog->problem, options));
    if (options.adaptive) std::printf("mesh      %s\n", AdaptiveSummary(options, solution).c_str());
    std::printf("status    %s\n", ToString(solution.status));
    const Eigen::VectorXd exact_final =
        has_exact ? catalog->exact(solution.t.back())
                  : Eigen::VectorXd::Constant(solution.y.rows(), std::nan(""));
    const Eigen::Index shown = std::min<Eigen::Index>(solution.y.rows(), 5);
    for (Eigen::Index i = 0; i < shown; ++i)
      std::printf(has_exact ? "y%td(%.6g) = %.16g   exact %.16g\n" : "y%td(%.6g) = %.16g\n", i,
                  solution.t.back(), solution.y(i, solution.y.cols() - 1), exact_final[i]);
    if (shown < solution.y.rows())
      std::printf("...       (%td components; all in --out or --json)\n", solution.y.rows());
    if (!has_exact)
      std::printf("error     none: the problem file has no exact solution (exact: none)\n");
    else if (a.no_error_max)
      std::printf("error     %.3e at t = %.6g (max over grid skipped: --no-error-max)\n",
                  final_error, solution.t.back());
    else
      std::printf("error     %.3e at t = %.6g, max over grid %.3e\n", final_error,
                  solution.t.back(), max_error);
    std::printf("stats     %zu f evaluations, %.3f s (history %.3f s, f %.3f s)\n",
                solution.stats.rhs_evaluations, solution.stats.seconds_total,
                solution.stats.seconds_history, solution.stats.seconds_rhs);
    if (csv_written) std::printf("wrote     %s\n", EscapeForTerminal(a.out_csv).c_str());
    if (plot_written) std::printf("wrote     %s\n", EscapeForTerminal(a.plot_png).c_str());
  }
  std::fflush(stdout);
  for (const std::string& e : output_errors)
    Fail(cmd, e + (a.json ? "; the summary is on stdout" : "; the summary above is all that was kept"),
         kExitFailure);
  if (!solution.IsUsable()) {
    const std::string message =
        a.file.loaded ? NameStatesInMessage(*a.file.loaded, solution.message) : solution.message;
    // The points the user's --output-every keeps, whether or not the solve stored them.
    const std::size_t kept =
        stores_last_only ? KeptPoints(solution.stats.steps, a.output_every) : solution.t.size();
    Fail(cmd, message + " (" + std::to_string(kept) + " points kept" +
                  (csv_written ? " in " + a.out_csv : "") + ")", kExitFailure);
    return kExitFailure;
  }
  return output_errors.empty() ? kExitSuccess : kExitFailure;
}

CommandAction SetupSolve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* sub = app.add_subcommand("solve", "Solve a built-in Caputo problem and compare with its exact solution");
  std::string problems;
  for (const auto& n : CatalogProblemNames()) problems += (problems.empty() ? "" : ", ") + n;
  sub->add_option("--problem", args->problem, "Problem: " + problems)->capture_default_str()->check(NonEmpty());
  sub->add_option("--alpha", args->alpha, "Order(s) in (0, 2]; A1,A2 for multi-order")->capture_default_str()->check(NonEmpty());
  sub->add_option("--lambda", args->lambda, "relaxation, stiff: D^a y = lambda y (stiff defaults to -1e4)")
      ->check(FiniteIn())->capture_default_str();
  sub->add_option("--nx", args->nx, "heat: interior grid points")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()))->capture_default_str();
  sub->add_option("--y0", args->y0, "Initial value(s) y(0)")->check(NonEmpty());
  sub->add_option("--dy0", args->dy0, "Initial slope y'(0), for alpha > 1")->check(FiniteIn());
  std::string schemes;
  for (const auto& n : SchemeNames()) schemes += (schemes.empty() ? "" : ", ") + n;
  sub->add_option("--scheme", args->scheme, "Scheme: " + schemes)->capture_default_str()->check(NonEmpty());
  std::string histories;
  for (const auto& n : HistoryNames()) histories += (histories.empty() ? "" : ", ") + n;
  sub->add_option("--history", args->history,
                  "History strategy: auto (by N and memory), " + histories)
      ->capture_default_str()
      ->check(NonEmpty());
  sub->add_option("--soe-tolerance", args->soe_tolerance,
                  "--history soe: relative error of the exponential sum against the kernel")
      ->check(FiniteIn(0.0, 1.0, true, true))->capture_default_str();
  sub->add_option("--h", args->h, "Step size, 0 < h <= T (2^-k accepted)")->capture_default_str()->check(NonEmpty());
  sub->add_option("--T", args->T, "Final time > 0")->check(FiniteIn(0.0, kInfinity, true))->capture_default_str();
  sub->add_option("--corrector-iterations", args->corrector_iterations,
                  "ABM corrector applications per step")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  sub->add_option("--grading", args->grading,
                  "Graded mesh t_n = T (n/N)^r, 1 <= r <= 100 (pi1-*, pi2-implicit, abm, l1; 1 = uniform)")
      ->check(FiniteIn(1.0, 100.0))->capture_default_str();
  sub->add_option("--nonlinear", args->nonlinear, "Implicit steps: newton (frode's modified Newton on KLU for sparse Jacobians, KINSOL otherwise), kinsol (KINSOL for every Jacobian) or fixed-point")
      ->capture_default_str();
  sub->add_option("--jacobian", args->jacobian, "Newton Jacobian: auto, dense, sparse (KLU), fd")
      ->capture_default_str();
  auto* out = sub->add_option("--out", args->out_csv, "Write t, y, exact, error as CSV");
  auto* plot = sub->add_option("--plot", args->plot_png, "Write a PNG plot of y and the exact solution (needs --out)");
  sub->add_option("--memory-limit", args->memory_limit,
                  "Refuse solves estimated above this many bytes (default: available memory)")->check(NonEmpty());
  sub->add_option("--max-work", args->max_work,
                  "Refuse solves estimated above this many multiply-adds (default 1e13, about "
                  "1.5 h; 0 = no ceiling)")
      ->check(NonEmpty());
  AddProblemFileOptions(sub, &args->file);
  AddAdaptiveFlags(sub, &args->adaptive);
  sub->add_option("--output-every", args->output_every,
                  "Keep every K-th step and the last (SolverOptions::output_every): --out, "
                  "--json and error_max hold only those points, and a fixed-mesh solve stores "
                  "only them (d x N/K doubles instead of d x N; without --out only t_0 and "
                  "t_N, unless a small grid's error_max reads them after the solve)")
      ->check(CLI::Range(std::size_t{1}, std::numeric_limits<std::size_t>::max()))
      ->capture_default_str();
  sub->add_flag("--json", args->json, "Print a JSON summary on stdout");
  sub->add_flag("--quiet", args->quiet, "No progress output");
  sub->add_flag("--no-error-max", args->no_error_max,
                "Skip error_max, the error over every grid point (one exact evaluation per "
                "point: ~0.1 s of CPU at 2^20 steps for Mittag-Leffler solutions, on a second "
                "thread during the solve); error_final stays");
  sub->add_option("--error-max-thread", args->error_max_thread,
                  "Evaluate error_max's exact values on a second thread during the solve: auto "
                  "(where two cores and a load average below their number say one is free), on "
                  "(wherever safe), off (after the solve); the same values in every mode")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->default_str("auto");
  // Hidden, for the tests of the fold's code path on small grids (cli/grid_error.h).
  sub->add_option("--error-max-fold-from", args->fold_from,
                  "Without --out, fold error_max during the solve on grids of more than this "
                  "many values (d x kept points)")
      ->group("");
  return [args, out, plot, sub] {
    args->out_given = out->count() > 0;
    args->plot_given = plot->count() > 0;
    if (const int code = PrepareProblemFile("solve", sub, &args->file,
                                            {&args->problem, &args->scheme, &args->history,
                                             &args->h, &args->T, /*accepts_delay=*/true}))
      return code;
    return RunSolve(*args);
  };
}

}  // namespace

FRODE_REGISTER_COMMAND(solve, 10, SetupSolve);

}  // namespace frode::cli
