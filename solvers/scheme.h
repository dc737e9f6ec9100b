#ifndef FRODE_SOLVERS_SCHEME_H_
#define FRODE_SOLVERS_SCHEME_H_

#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "frode/solvers/mesh.h"
#include "frode/solvers/nonlinear/nonlinear_solver.h"
#include "frode/solvers/options.h"
#include "frode/solvers/problem.h"
#include "frode/solvers/regularity.h"
#include "frode/solvers/rhs_evaluator.h"
#include "frode/solvers/scheme_type.h"
#include "frode/solvers/status.h"
#include "frode/solvers/step_values.h"

namespace frode {

// For which orders a scheme damps stiff modes: on D^alpha y = lambda y with lambda in the
// decaying sector (|arg lambda| > alpha pi / 2), its discrete solution decays for every
// step h as h^alpha |lambda| grows without bound, as the exact solution does, instead of
// oscillating (flmm-trapezoid's stiff limit (-1)^n n^{alpha-1}), blowing up (explicit
// schemes) or losing stability (flmm-newton-gregory and pi2-implicit above alpha = 1).
// Declared per scheme in scheme_list.def; the reasons are in the schemes' headers and
// docs/schemes.md.
enum class StiffDamping {
  kNone,           // at no order
  kOrderBelowOne,  // for alpha < 1 only
  kAnyOrder,       // for every order the scheme supports
};
StiffDamping StiffDampingOf(SchemeType type);
bool DampsStiffModes(SchemeType type, double alpha);

// What a step (or the scheme's set-up) reports. The driver adds the step and the time.
struct StepOutcome {
  SolverStatus status = SolverStatus::kSuccess;
  std::string message;
  bool ok() const { return status == SolverStatus::kSuccess; }
};

// Everything a scheme may use during a solve. Owned by Solve(); valid for its duration.
struct SchemeContext {
  const Problem* problem = nullptr;
  const Mesh* mesh = nullptr;
  const SolverOptions* options = nullptr;
  RhsEvaluator* rhs = nullptr;       // the only way to call f and its Jacobians
  SolverStats* stats = nullptr;
  NonlinearSolver* nonlinear = nullptr;  // set for implicit schemes only
  // The values computed so far: y_0 and y_{n-1} when Step(n) is called (step_values.h).
  const StepValues* values = nullptr;
};

// One discretisation of the Caputo problem. A scheme builds y_n from the history sums
// (through GroupedHistory / HistoryConvolution) plus its local term, and calls the
// nonlinear solver if it is implicit. It never sees how the history sums are computed.
class Scheme {
 public:
  virtual ~Scheme() = default;

  virtual SchemeType type() const = 0;
  virtual bool IsImplicit() const = 0;
  // Whether the scheme damps stiff modes at this order (StiffDamping, from the registry).
  bool DampsStiffModes(double alpha) const;
  // The convergence order the scheme reaches at the mesh points for order alpha and the
  // given solution regularity, as proved in its reference (docs/schemes.md).
  virtual double ExpectedOrder(double alpha, Regularity regularity) const = 0;
  // The same on the graded mesh t_n = t0 + (T - t0)(n/N)^r; schemes that accept only the
  // uniform mesh keep this default.
  virtual double ExpectedOrder(double alpha, Regularity regularity, double mesh_grading) const {
    return ExpectedOrder(alpha, regularity);
  }

  // Whether the scheme accepts this problem and these options (orders, mesh). Checked
  // before anything is allocated; on false, *why names the reason.
  virtual bool Supports(const Problem& problem, const SolverOptions& options,
                        std::string* why) const;
  // Whether the scheme solves multi-term equations (Problem::multi_term).
  virtual bool SupportsMultiTerm() const { return false; }
  // Bytes the scheme will hold (weights, history) beyond the solution itself.
  virtual std::size_t EstimateBytes(const Problem& problem, std::size_t num_steps,
                                    HistoryType history) const = 0;

  // Builds weights and history storage. Called once, after y_0 is stored.
  virtual StepOutcome Initialize(const SchemeContext& context) = 0;
  // Computes y_n (n >= 1) into y_n.
  virtual StepOutcome Step(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n) = 0;

  // Adaptive stepping (SolverOptions::adaptive, docs/adaptive.md). A scheme that supports
  // it computes step n at the mesh's current t_n without storing anything (TryStep; called
  // again for the same n after the driver moved t_n, so a rejected try leaves no trace),
  // with an estimate of the local error of the step, and stores the step on AcceptStep(n).
  virtual bool SupportsAdaptive() const { return false; }
  // The power of the step in the error estimate (the controller's k) for order alpha.
  virtual double ErrorEstimateOrder(double alpha) const { return 1.0 + alpha; }
  virtual StepOutcome TryStep(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n,
                              Eigen::Ref<Eigen::VectorXd> error_estimate);
  virtual void AcceptStep(std::size_t n) {}
};

// Creates a registered scheme; nullptr for a reserved name that is not built.
std::unique_ptr<Scheme> CreateScheme(SchemeType type);

// The outcome a scheme returns when f(t, y) was not finite; names the first bad entry and
// the size of the y it was evaluated at (an overflowing f on a huge y means instability;
// pass an empty y when it is not at hand).
StepOutcome NonFiniteRhsOutcome(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f,
                                const char* stage);

}  // namespace frode

#endif  // FRODE_SOLVERS_SCHEME_H_
