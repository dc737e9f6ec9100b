#ifndef FRODE_PROBLEMS_PROBLEM_FILE_H_
#define FRODE_PROBLEMS_PROBLEM_FILE_H_

// Problem files: a Caputo initial-value problem written as a YAML file of expressions,
// turned into a frode::Problem with a symbolic Jacobian, an optional exact solution and the
// defaults `frode solve` and `frode verify` start from. The schema is docs/problem-files.md;
// examples/problems/ holds one file per catalog problem, the Brusselator and two
// delay equations.
//
//   name: brusselator
//   parameters: {a: 1, b: 3}
//   states:
//     - {name: x, order: 0.8, initial: 1.2, rhs: "a - (b + 1)*x + x^2*y"}
//     - {name: y, order: 0.7, initial: 2.8, rhs: "b*x - x^2*y"}
//   time: {t0: 0, T: 100}
//   defaults: {scheme: pi2-implicit, history: fft, h: 2^-10}
//   exact: none
//
// A state called like a function is its lagged value, x(t - tau) with a constant tau > 0
// (a number or parameters), and a state's `history: "cos(t)"` is phi on [t0 - max tau, t0)
// (default: its initial value). Such a file is a delay equation (solvers/delay.h): it is
// loaded into ProblemFile::delay and solved by Solve(ProblemFile, SolverOptions).
//
// Expressions are parsed and differentiated by GiNaC and evaluated from a compiled flat
// form (problems/internal/tape.h): f, the Jacobian (dense for small systems, sparse with
// the pattern of its symbolic nonzeros for large ones) and the exact solution. Every
// callback of the returned Problem is safe to call from concurrent solves.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/delay.h"
#include "frode/solvers/history_type.h"
#include "frode/solvers/problem.h"
#include "frode/solvers/regularity.h"
#include "frode/solvers/scheme_type.h"
#include "frode/solvers/solution.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {

// How the symbolic Jacobian is handed to Newton.
enum class ProblemFileJacobian {
  kAuto,    // dense for d <= kDenseJacobianMaxDimension, sparse above
  kDense,   // Problem::dense_jacobian, only the symbolic nonzeros written
  kSparse,  // Problem::sparse_jacobian, pattern = the symbolic nonzeros (KLU)
  kNone,    // no Jacobian: Newton differences f (for comparisons and tests)
};
// "auto", "dense", "sparse", "none".
const char* ToString(ProblemFileJacobian jacobian);
std::optional<ProblemFileJacobian> ProblemFileJacobianFromString(const std::string& name);

// Up to this dimension kAuto gives a dense Jacobian (docs/problem-files.md: KLU's
// analysis and its per-factorisation overhead only pay off beyond a few dozen unknowns).
inline constexpr int kDenseJacobianMaxDimension = 32;

// What the caller overrides in the file (the command line's --param, --T).
struct ProblemFileOptions {
  // name -> value; each name must be a parameter the file declares.
  std::vector<std::pair<std::string, double>> parameters;
  std::optional<double> T;
  // Overrides the file's `jacobian:` key when set.
  std::optional<ProblemFileJacobian> jacobian;
};

// The file's `defaults:`, each unset when the file does not name it.
struct ProblemFileDefaults {
  std::optional<SchemeType> scheme;
  std::optional<HistoryType> history;
  std::optional<double> step_size;  // h; the file may write 2^-10
};

// A loaded problem file.
struct ProblemFile {
  std::string source;       // the path, or the source name given to ParseProblemFile
  std::string name;         // the file's `name:`, also problem.name
  std::string description;  // the file's `description:`, or one generated from the equations

  // Ready for Solve(): orders, initial values, f, Jacobian, multi-term. For a file with
  // lagged states, only its orders, initial values, t0, T and multi-term are meaningful: its
  // rhs throws a std::logic_error saying to solve `delay` (a Problem has no lagged states).
  Problem problem;
  // Set when an rhs uses a lagged state x(t - tau): the delay problem, with the file's lags
  // (distinct values, in the order they first appear in states[0].rhs, states[1].rhs, ...),
  // its history phi, f(t, y, lagged) and the symbolic Jacobian df/dy with the lagged states
  // held fixed, dense or sparse as for `problem`.
  std::optional<DelayProblem> delay;
  bool has_delay() const { return delay.has_value(); }
  // phi_i as written in states[i].history, "" for the default phi_i = y_i(t0); filled for a
  // delay problem only.
  std::vector<std::string> history_expressions;
  std::vector<std::string> state_names;                       // one per component, in order
  std::vector<std::pair<std::string, double>> parameters;     // resolved values, file order
  std::vector<std::string> rhs_expressions;                   // f_i as written in the file

  // The user's exact solution y(t), all components; empty for `exact: none` (or no key).
  std::function<Eigen::VectorXd(double t)> exact;
  bool has_exact() const { return static_cast<bool>(exact); }

  // The solution's regularity near t0: from `regularity: smooth | singular |
  // singular-y-smooth-f`, or derived from the declared leading exponents of y - T(t) and of
  // f(t, y(t)) (`regularity: {y: 0.5, f: 0.5}`; docs/problem-files.md gives the rule).
  // Undeclared: kSingular, the conservative choice (a Caputo solution generically has a
  // (t - t0)^alpha term), with regularity_declared false.
  Regularity regularity = Regularity::kSingular;
  bool regularity_declared = false;
  std::optional<double> y_exponent, f_exponent;

  ProblemFileDefaults defaults;
  ProblemFileJacobian jacobian = ProblemFileJacobian::kAuto;  // what was built (never kAuto)
  std::size_t jacobian_nonzeros = 0;                          // symbolic nonzeros of df/dy

  // Doubts that did not stop the load, e.g. an exact solution that misses the initial
  // values at t0.
  std::vector<std::string> warnings;

  // The problem with its exact solution and regularity, for the verification library
  // (convergence studies, RunVerification, RunCrossCheck). exact stays empty for
  // `exact: none`. Not for a file with lagged states (its `problem` cannot be solved).
  // Inline, as Solve(ProblemFile) below: the frode executable uses a loaded file without
  // linking this library (GiNaC), which it loads only for --problem-file (cli/cli_modules.h).
  CatalogProblem ToCatalogProblem() const {
    CatalogProblem c;
    c.problem = problem;
    c.exact = exact;
    c.regularity = regularity;
    c.description = description;
    return c;
  }
};

// Solves the file's problem: Solve(*file.delay, options) for a file with lagged states,
// Solve(file.problem, options) otherwise, with every promise of those (never throws).
inline Solution Solve(const ProblemFile& file, const SolverOptions& options) {
  return file.delay ? Solve(*file.delay, options) : Solve(file.problem, options);
}

// Reads and compiles the problem file at `path`. On failure returns nullopt and *error
// names the file, the key path (states[1].rhs) and, for an expression, the column, e.g.
//   "bruss.yaml: states[0].rhs, column 7: unknown symbol 'z' (known: t, x, y, a, b)".
// Never throws.
std::optional<ProblemFile> LoadProblemFile(const std::string& path,
                                           const ProblemFileOptions& options,
                                           std::string* error);

// The same from YAML text; `source_name` stands for the file name in messages.
std::optional<ProblemFile> ParseProblemFile(const std::string& yaml_text,
                                            const std::string& source_name,
                                            const ProblemFileOptions& options,
                                            std::string* error);

}  // namespace frode

#endif  // FRODE_PROBLEMS_PROBLEM_FILE_H_
