#ifndef FRODE_VERIFICATION_TOLERANCE_STUDY_H_
#define FRODE_VERIFICATION_TOLERANCE_STUDY_H_

// Tolerance studies of adaptive solves (SolverOptions::adaptive, docs/adaptive.md,
// "Tolerance study"): what the h study of convergence.h is for a fixed mesh. A scheme
// solves a catalog problem with an exact solution once per tolerance of a list; each row
// has the achieved error against the exact solution, the work (accepted and rejected
// steps, f calls, seconds) and the ratio error / rtol. The study fits the slope of
// log(error) against log(rtol) (tolerance proportionality: ideally 1, an error that
// follows the tolerance) and flags a run whose error leaves [rtol / ratio_limit,
// rtol * ratio_limit] on some row (issue 19: "error within 10x of rtol"). `frode verify
// --adaptive` and the tests share this code.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "frode/solvers/options.h"
#include "frode/solvers/status.h"
#include "frode/verification/problem_catalog.h"

namespace frode {

struct ToleranceStudyOptions {
  // An adaptive scheme (pi1-explicit, pi1-implicit, pi2-implicit, abm, l1; SchemeAccepts and
  // AdaptiveAccepted say whether it takes the problem) and its history strategy: direct,
  // soe or auto (soe for adaptive solves: docs/adaptive.md).
  SchemeType scheme = SchemeType::kPi2Implicit;
  HistoryType history = HistoryType::kDirect;
  // The relative tolerances, one solve each, in the order given; each in [1e-14, 1) as
  // SolverOptions::rtol. The default is issue 19's range 1e-4 ... 1e-10.
  std::vector<double> rtol = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  // The absolute tolerances, > 0: empty takes atol = rtol on every row (the usual
  // "tol" of a work-precision study; with |y| <= 1 the error weight atol + rtol |y| is
  // then between tol and 2 tol), one value applies to every row, otherwise one per rtol.
  std::vector<double> atol;
  // A row is within the criterion when rtol / ratio_limit <= error_max <= ratio_limit *
  // rtol; > 1. 10 is the "error within 10x of rtol".
  double ratio_limit = 10.0;
  // Rows whose error_max is below floor_relative * max(1, max_i |exact_i(T)|) are
  // round-off, not tolerance-driven error, and are left out of the slopes.
  double floor_relative = 1e-13;
  // The rest of the solver's options (nonlinear solver, initial/min/max step, max_steps,
  // progress). Its scheme, history, tolerances and mesh fields are overwritten.
  SolverOptions solver;
};

struct ToleranceRow {
  double rtol = 0.0;
  double atol = 0.0;
  std::size_t accepted_steps = 0;  // SolverStats::accepted_steps: the mesh's steps
  std::size_t rejected_steps = 0;  // tries the error test (or Newton) refused
  std::size_t rhs_evaluations = 0;
  double h_min = 0.0, h_max = 0.0;  // the smallest and largest accepted step
  double error_final = 0.0;         // max_i |y_i(T) - exact_i(T)|; NaN for a failed row
  double error_max = 0.0;           // max over the accepted points and components
  double ratio = 0.0;               // error_max / rtol
  // log(e_prev / e) / log(rtol_prev / rtol) of error_max against the previous row (the
  // local tolerance proportionality); 0 on the first row and next to a failed one.
  double slope = 0.0;
  double seconds = 0.0;
  SolverStatus status = SolverStatus::kSuccess;
  std::string message;
  std::string warning;  // the solve's first warning, if any
  // A successful row with rtol / ratio_limit <= error_max <= ratio_limit * rtol.
  bool within = false;
};

enum class ToleranceVerdict {
  kWithin,   // every successful row: rtol / limit <= error_max <= limit * rtol
  kOutside,  // some successful row outside that band
  kNoRows,   // no successful row
};
const char* ToString(ToleranceVerdict verdict);

struct ToleranceStudy {
  std::string scheme;   // canonical names
  std::string history;
  std::vector<double> alpha;  // the problem's distinct orders
  std::vector<ToleranceRow> rows;
  // Least-squares slopes of log(error_final) and log(error_max) against log(rtol) over
  // the successful rows above the round-off floor; NaN with fewer than 2 such rows.
  double slope_final = 0.0;
  double slope_max = 0.0;
  // The smallest and largest error_max / rtol over the successful rows (NaN without one).
  double ratio_min = 0.0, ratio_max = 0.0;
  double ratio_limit = 10.0;
  ToleranceVerdict verdict = ToleranceVerdict::kNoRows;
  bool all_succeeded = true;
};

// Names the first bad field: an empty rtol list, an rtol outside [1e-14, 1), an atol not
// > 0 or a list of the wrong length, ratio_limit <= 1; and a problem without an exact
// solution (the study measures errors against it).
bool ValidateToleranceStudyOptions(const CatalogProblem& problem,
                                   const ToleranceStudyOptions& options, std::string* error);

// Whether the solver takes an adaptive solve of `options.scheme` and `options.history` on
// this problem: SchemeAccepts, then a probe solve that Solve() refuses before its first
// step (a scheme without adaptive steps, l1 or flmm-*, a history other than direct, a
// multi-term equation) makes it false with the solver's message, which names the scheme.
bool AdaptiveAccepted(const CatalogProblem& problem, const ToleranceStudyOptions& options,
                      std::string* why);

// Called after each row (index into the rows, number of rows).
using ToleranceRowCallback = std::function<void(const ToleranceRow& row, int index, int total)>;

// Runs the study: one adaptive solve per rtol, the errors at the accepted points against
// problem.exact, the slopes and the verdict. Check the input first with
// ValidateToleranceStudyOptions and AdaptiveAccepted; a failing solve (e.g.
// step_size_too_small) is recorded in its row and the study goes on.
ToleranceStudy RunToleranceStudy(const CatalogProblem& problem,
                                 const ToleranceStudyOptions& options,
                                 const ToleranceRowCallback& on_row = nullptr);

// Applies the slope and ratio rules to rows already computed (also used by the tests).
void FitTolerances(const CatalogProblem& problem, const ToleranceStudyOptions& options,
                   ToleranceStudy* study);

}  // namespace frode

#endif  // FRODE_VERIFICATION_TOLERANCE_STUDY_H_
