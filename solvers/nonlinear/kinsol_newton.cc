// The only translation unit of frode that includes SUNDIALS headers (see kinsol_newton.h).

#include "frode/solvers/nonlinear/kinsol_newton.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

namespace frode {
namespace {

static_assert(sizeof(realtype) == sizeof(double), "frode needs SUNDIALS in double precision");

// The linear algebra of one Newton iteration, resolved from JacobianType and the system.
enum class NewtonMatrix { kNone, kDense, kSparse, kFiniteDifference };

const char* ToString(NewtonMatrix m) {
  switch (m) {
    case NewtonMatrix::kNone: return "none";
    case NewtonMatrix::kDense: return "dense";
    case NewtonMatrix::kSparse: return "sparse";
    case NewtonMatrix::kFiniteDifference: return "fd";
  }
  return "unknown";
}

// KINSOL's SUNLinSolInitialize runs at the start of every KINSol call, and the KLU module's
// initialize throws away the symbolic analysis so that the next setup re-analyses the
// pattern. The implicit steps of a solve share one pattern, so frode keeps the analysis
// and calls SUNLinSol_KLUReInit itself when the pattern changes (SparseJacobianCallback);
// this is how CVODE uses KLU across its steps too.
int KeepKluAnalysis(SUNLinearSolver) { return SUNLS_SUCCESS; }

// KLU's ordering: AMD on A + A^T. The Newton matrices of implicit steps have the symmetric
// pattern of a discretised operator (J_f plus the diagonal), where AMD gives less fill than
// KLU's default COLAMD: 3.5x faster refactorisations on the 100 x 100 reaction-diffusion
// system (docs/performance.md).
constexpr int kKluOrderingAmd = 0;

// Modified Newton across steps (NonlinearSolverOptions::max_steps_between_jacobians).
constexpr long kReusedMaxSetupCalls = 10;                  // KINSOL's default msbset
constexpr int kMaxIterationsWithReusedJacobian = 3;        // CVODE's NLS_MAXCOR
constexpr double kSlowConvergenceRate = 0.3;               // CVODE's CRDOWN
constexpr double kMaxWeightChange = 0.3;                   // CVODE's DGMAX

class KinsolNewtonSolver;
// The solver whose KINSol call is running on this thread, for KluSetupUnlessUnchanged (a
// SUNLinearSolver carries no user data). Set for the duration of KINSol only.
thread_local KinsolNewtonSolver* active_solver = nullptr;

class KinsolNewtonSolver final : public NonlinearSolver {
 public:
  KinsolNewtonSolver(const NonlinearSolverOptions& options, int dimension)
      : options_(options),
        dimension_(dimension),
        y_(dimension),
        f_(dimension) {}
  ~KinsolNewtonSolver() override;
  KinsolNewtonSolver(const KinsolNewtonSolver&) = delete;
  KinsolNewtonSolver& operator=(const KinsolNewtonSolver&) = delete;

  // Creates the context, the KINSOL memory and the vectors, and sets the options.
  bool Initialize(std::string* error);

  NonlinearSolveResult Solve(NonlinearSystem& system, Eigen::VectorXd& y) override;

  // KLU's setup, skipped when the matrix has the values of the factorization KLU holds: a
  // linear f (constant Jacobian and weights) is factored once per solve, whatever KINSOL's
  // safeguards ask for.
  static int KluSetupUnlessUnchanged(SUNLinearSolver solver, SUNMatrix a);

 private:
  // One KINSol call from u_: with the factorization the solver holds (fresh = false) or a
  // fresh Jacobian at the first iteration; refreshed every max_setup_calls iterations, or
  // (modified) every max(max_setup_calls, 10) (kReusedMaxSetupCalls). Adds its iterations
  // to *iterations.
  int RunKinsol(bool fresh, bool modified, long int* iterations);
  // max_steps_between_jacobians resolved for `matrix` (0 = automatic).
  int StepsBetweenJacobians(NewtonMatrix matrix) const;
  // Whether the next step must start from a fresh Jacobian (modified Newton's rules (a)-(d)
  // in nonlinear_options.h).
  bool NeedsFreshJacobian(const NonlinearSystem& system, int steps_between) const;
  // After a step: keep or drop the factorization, and ask for a fresh one if the step
  // converged slowly.
  void UpdateReuseState(const NonlinearSystem& system, int flag, bool converged,
                        bool formed_jacobian);
  static int ResidualCallback(N_Vector u, N_Vector f, void* user_data);
  static int DenseJacobianCallback(N_Vector u, N_Vector fu, SUNMatrix jac, void* user_data,
                                   N_Vector tmp1, N_Vector tmp2);
  static int SparseJacobianCallback(N_Vector u, N_Vector fu, SUNMatrix jac, void* user_data,
                                    N_Vector tmp1, N_Vector tmp2);
  static void ErrorHandler(int error_code, const char* module, const char* function, char* msg,
                           void* user_data);

  // The matrix the options ask for with this system, or kNone (and *why) if unavailable.
  NewtonMatrix Choose(const NonlinearSystem& system, std::string* why) const;
  // Attaches the linear solver and Jacobian callback of `matrix` to KINSOL, creating them
  // the first time.
  bool UseMatrix(NewtonMatrix matrix, std::string* error);
  // Copies KINSOL's iterate u into y_ (the Eigen vector the system's methods take).
  void LoadIterate(N_Vector u);
  // Records the first exception of a callback, which must not unwind through KINSOL.
  int CatchException();
  // Copies sparse_jacobian_ into the CSC matrix `jac`; false if SUNDIALS cannot allocate.
  bool CopySparseJacobian(SUNMatrix jac);
  // After KIN_LINESEARCH_NONCONV: is the Newton step from KINSOL's final iterate, solved
  // with the factorization left in the linear solver, within function_tolerance in max
  // norm? *step = that max norm (HUGE_VAL if it could not be computed).
  bool NewtonStepWithinTolerance(double* step);
  // The part of y that roundoff in F leaves undetermined, max norm of M^{-1} (8 eps |M| |y|)
  // at the iterate y_ (the last residual's); 0 when it cannot be estimated.
  double RoundoffFloorOfStep(SUNLinearSolver solver, SUNMatrix a);
  const std::string& FlagName(int flag);
  std::string FailureMessage(int flag, double newton_step);

  const NonlinearSolverOptions options_;
  const int dimension_;

  SUNContext context_ = nullptr;
  void* kinsol_ = nullptr;
  N_Vector u_ = nullptr;      // KINSOL's iterate
  N_Vector scale_ = nullptr;  // ones, for both uscale and fscale
  N_Vector step_rhs_ = nullptr;  // -F(y) and the Newton step, for NewtonStepWithinTolerance
  N_Vector step_ = nullptr;
  SUNMatrix dense_matrix_ = nullptr;
  SUNLinearSolver dense_solver_ = nullptr;
  SUNMatrix sparse_matrix_ = nullptr;
  SUNLinearSolver klu_solver_ = nullptr;
  NewtonMatrix matrix_ = NewtonMatrix::kNone;

  // The pattern KLU analysed last (column pointers, row indices), valid once has_klu_pattern_.
  bool has_klu_pattern_ = false;
  std::vector<sunindextype> klu_colptr_;
  std::vector<sunindextype> klu_rowval_;

  // State of the Solve() in progress; the callbacks reach it through KINSOL's user data.
  NonlinearSystem* system_ = nullptr;
  bool system_has_dense_ = false;
  bool system_has_sparse_ = false;
  Eigen::VectorXd y_;
  Eigen::VectorXd f_;
  // Allocated at the first dense Jacobian only: a sparse or fixed-point solve of a large
  // system must not hold d x d doubles.
  Eigen::MatrixXd dense_jacobian_;
  Eigen::SparseMatrix<double> sparse_jacobian_;
  int residual_calls_ = 0;
  int jacobian_calls_ = 0;
  int factorizations_ = 0;  // KLU factorizations of this Solve()
  std::string residual_failure_;  // the last failed residual of this solve
  std::string jacobian_failure_;  // why the last Jacobian failed (cleared by the next one)
  std::string kinsol_message_;    // the last error KINSOL reported
  std::exception_ptr exception_;
  double roundoff_floor_ = 0.0;  // RoundoffFloorOfStep of the last NewtonStepWithinTolerance

  // Modified Newton across steps. The linear solver holds a usable factorization of the
  // Newton matrix of last_system_ formed steps_since_jacobian_ steps ago at weights
  // weights_at_jacobian_, while have_factorization_.
  bool have_factorization_ = false;
  bool refresh_requested_ = false;
  int steps_since_jacobian_ = 0;
  const NonlinearSystem* last_system_ = nullptr;
  Eigen::VectorXd weights_at_jacobian_;
  Eigen::VectorXd guess_;          // the step's guess, for the retry with a fresh Jacobian
  double first_fnorm_ = 0.0;       // ||F||_2 at the guess of the current KINSol call
  bool record_first_fnorm_ = false;
  long int attempt_iterations_ = 0;  // iterations of the last KINSol call
  // The values KLU factored last (valid while factored_valid_; the pattern is klu_*_).
  std::vector<double> factored_values_;
  bool factored_valid_ = false;
  // A fresh Jacobian had the values KLU factored (saw_unchanged_matrix_, per KINSol call) and
  // no factorization has been needed since: the Newton matrix is constant (a linear f), so a
  // fresh Jacobian costs only its evaluation, and steps run as exact Newton (a kept matrix
  // would only add KINSOL's stale-matrix retries at the roundoff floor).
  bool saw_unchanged_matrix_ = false;
  bool matrix_constant_ = false;

  std::map<int, std::string> flag_names_;  // KINGetReturnFlagName allocates; cache it
};

KinsolNewtonSolver::~KinsolNewtonSolver() {
  // KINFree releases KINSOL's linear-solver interface but not the solvers and matrices
  // frode created, which are freed after it.
  if (kinsol_) KINFree(&kinsol_);
  if (dense_solver_) SUNLinSolFree(dense_solver_);
  if (dense_matrix_) SUNMatDestroy(dense_matrix_);
  if (klu_solver_) SUNLinSolFree(klu_solver_);
  if (sparse_matrix_) SUNMatDestroy(sparse_matrix_);
  if (u_) N_VDestroy(u_);
  if (scale_) N_VDestroy(scale_);
  if (step_rhs_) N_VDestroy(step_rhs_);
  if (step_) N_VDestroy(step_);
  if (context_) SUNContext_Free(&context_);
}

bool KinsolNewtonSolver::NewtonStepWithinTolerance(double* step) {
  // In a stiff step, roundoff in F, about eps |I - diag(mu) J| |y|, can exceed
  // function_tolerance; the line search then cannot decrease ||F|| and gives up although y
  // is converged. The Newton step from y is Newton's estimate of y's error, so y is good
  // when that step is within function_tolerance: the bound on y that the residual test
  // itself gives when I - diag(mu) J is near I.
  *step = HUGE_VAL;
  roundoff_floor_ = 0.0;
  if (matrix_ == NewtonMatrix::kNone) return false;
  if (!step_rhs_) {
    step_rhs_ = N_VClone(u_);
    step_ = N_VClone(u_);
    if (!step_rhs_ || !step_) return false;
  }
  // KINSOL gave up at the iterate where it last formed and factored the Jacobian (it
  // refreshes a stale one before giving up), but its line search left fval at a trial
  // point: evaluate F(y) again, then solve with the factorization in the linear solver.
  if (ResidualCallback(u_, step_rhs_, this) != 0) return false;
  N_VScale(-1.0, step_rhs_, step_rhs_);
  SUNLinearSolver solver = matrix_ == NewtonMatrix::kSparse ? klu_solver_ : dense_solver_;
  SUNMatrix a = matrix_ == NewtonMatrix::kSparse ? sparse_matrix_ : dense_matrix_;
  if (SUNLinSolSolve(solver, a, step_, step_rhs_, 0.0) != SUNLS_SUCCESS) return false;
  *step = N_VMaxNorm(step_);
  if (!std::isfinite(*step)) return false;
  if (*step <= options_.function_tolerance) return true;
  roundoff_floor_ = RoundoffFloorOfStep(solver, a);
  return *step <= roundoff_floor_;
}

double KinsolNewtonSolver::RoundoffFloorOfStep(SUNLinearSolver solver, SUNMatrix a) {
  // F_i sums terms whose magnitudes add up to about (|M| |y|)_i, M = dF/dy = I - diag(mu) J,
  // so F carries roundoff of about eps (|M| |y|)_i even at the exact solution, and y is
  // determined only to about M^{-1} (eps |M| |y|): for an ill-conditioned M (a fine
  // spatial grid: cond(M) ~ mu / dx^2) that is far above an absolute 1e-12. The factor 8
  // covers the few operations per entry of F. Needs the Eigen copy of M, so not for fd.
  const Eigen::VectorXd abs_y = y_.cwiseAbs();
  Eigen::VectorXd magnitude;
  if (matrix_ == NewtonMatrix::kDense && system_has_dense_) {
    magnitude = dense_jacobian_.cwiseAbs() * abs_y;
  } else if (matrix_ == NewtonMatrix::kSparse || matrix_ == NewtonMatrix::kDense) {
    magnitude = sparse_jacobian_.cwiseAbs() * abs_y;
  } else {
    return 0.0;
  }
  constexpr double kRoundoffOperations = 8.0;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(step_rhs_), dimension_) =
      kRoundoffOperations * std::numeric_limits<double>::epsilon() * magnitude;
  N_Vector floor = N_VClone(u_);
  if (!floor) return 0.0;
  double bound = 0.0;
  if (SUNLinSolSolve(solver, a, floor, step_rhs_, 0.0) == SUNLS_SUCCESS) {
    bound = N_VMaxNorm(floor);
    if (!std::isfinite(bound)) bound = 0.0;
  }
  N_VDestroy(floor);
  return bound;
}

bool KinsolNewtonSolver::Initialize(std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error) *error = "KINSOL Newton solver: " + what;
    return false;
  };
  if (SUNContext_Create(nullptr, &context_) != 0) return fail("SUNContext_Create failed");
  u_ = N_VNew_Serial(dimension_, context_);
  scale_ = N_VNew_Serial(dimension_, context_);
  if (!u_ || !scale_) return fail("cannot allocate vectors of dimension " +
                                  std::to_string(dimension_));
  N_VConst(1.0, scale_);
  N_VConst(0.0, u_);

  kinsol_ = KINCreate(context_);
  if (!kinsol_) return fail("KINCreate failed");
  // Before anything else, so that no KINSOL message reaches stderr.
  KINSetErrHandlerFn(kinsol_, &KinsolNewtonSolver::ErrorHandler, this);
  if (KINInit(kinsol_, &KinsolNewtonSolver::ResidualCallback, u_) != KIN_SUCCESS)
    return fail("KINInit failed: " + kinsol_message_);

  int flag = KINSetUserData(kinsol_, this);
  if (flag == KIN_SUCCESS) flag = KINSetFuncNormTol(kinsol_, options_.function_tolerance);
  if (flag == KIN_SUCCESS) flag = KINSetScaledStepTol(kinsol_, options_.step_tolerance);
  if (flag == KIN_SUCCESS) flag = KINSetNumMaxIters(kinsol_, options_.max_iterations);
  if (flag == KIN_SUCCESS) flag = KINSetMaxSetupCalls(kinsol_, options_.max_setup_calls);
  if (flag == KIN_SUCCESS && options_.max_newton_step > 0.0)
    flag = KINSetMaxNewtonStep(kinsol_, options_.max_newton_step);
  if (flag != KIN_SUCCESS) return fail("setting an option failed: " + kinsol_message_);
  return true;
}

const std::string& KinsolNewtonSolver::FlagName(int flag) {
  auto it = flag_names_.find(flag);
  if (it != flag_names_.end()) return it->second;
  char* name = KINGetReturnFlagName(flag);
  std::string s = name ? name : "NONE";
  std::free(name);
  // SUNDIALS 6.4.1 has no names for the flags below (it answers "NONE").
  if (s == "NONE") {
    switch (flag) {
      case KIN_SYSFUNC_FAIL: s = "KIN_SYSFUNC_FAIL"; break;
      case KIN_FIRST_SYSFUNC_ERR: s = "KIN_FIRST_SYSFUNC_ERR"; break;
      case KIN_REPTD_SYSFUNC_ERR: s = "KIN_REPTD_SYSFUNC_ERR"; break;
      case KIN_VECTOROP_ERR: s = "KIN_VECTOROP_ERR"; break;
      case KIN_CONTEXT_ERR: s = "KIN_CONTEXT_ERR"; break;
      default: s = "KIN_UNKNOWN_FLAG_" + std::to_string(flag); break;
    }
  }
  return flag_names_.emplace(flag, std::move(s)).first->second;
}

void KinsolNewtonSolver::ErrorHandler(int error_code, const char* module, const char* function,
                                      char* msg, void* user_data) {
  auto* self = static_cast<KinsolNewtonSolver*>(user_data);
  // Warnings (KIN_WARNING) are not failures; keep only errors for the failure message.
  if (error_code == KIN_WARNING) return;
  self->kinsol_message_ = std::string(function ? function : "KINSOL") + ": " + (msg ? msg : "");
}

int KinsolNewtonSolver::CatchException() {
  if (!exception_) exception_ = std::current_exception();
  return -1;  // unrecoverable: KINSOL returns at once and Solve() rethrows
}

void KinsolNewtonSolver::LoadIterate(N_Vector u) {
  y_ = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(u), dimension_);
}

int KinsolNewtonSolver::ResidualCallback(N_Vector u, N_Vector f, void* user_data) {
  auto* self = static_cast<KinsolNewtonSolver*>(user_data);
  if (self->exception_) return -1;
  ++self->residual_calls_;
  self->LoadIterate(u);
  bool evaluated;
  try {
    evaluated = self->system_->Residual(self->y_, self->f_);
  } catch (...) {
    return self->CatchException();
  }
  if (!evaluated || self->f_.size() != self->dimension_ || !self->f_.allFinite()) {
    self->residual_failure_ =
        !evaluated ? "the residual F(y) could not be evaluated (non-finite f)"
        : self->f_.size() != self->dimension_
            ? "the residual has " + std::to_string(self->f_.size()) + " entries, not " +
                  std::to_string(self->dimension_)
            : "the residual F(y) is not finite";
    // Recoverable: KINSOL's line search shortens the step and tries again.
    return 1;
  }
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(f), self->dimension_) = self->f_;
  if (self->record_first_fnorm_) {
    self->first_fnorm_ = self->f_.norm();
    self->record_first_fnorm_ = false;
  }
  return 0;
}

int KinsolNewtonSolver::KluSetupUnlessUnchanged(SUNLinearSolver solver, SUNMatrix a) {
  KinsolNewtonSolver* self = active_solver;
  if (!self || self->klu_solver_ != solver) return SUNLinSolSetup_KLU(solver, a);
  const sunindextype nnz = SUNSparseMatrix_IndexPointers(a)[self->dimension_];
  const double* values = SUNSparseMatrix_Data(a);
  if (self->factored_valid_ && static_cast<sunindextype>(self->factored_values_.size()) == nnz &&
      std::equal(values, values + nnz, self->factored_values_.begin())) {
    self->saw_unchanged_matrix_ = true;
    return SUNLS_SUCCESS;
  }
  const int flag = SUNLinSolSetup_KLU(solver, a);
  ++self->factorizations_;
  self->matrix_constant_ = false;
  self->factored_valid_ = flag == SUNLS_SUCCESS;
  if (self->factored_valid_) self->factored_values_.assign(values, values + nnz);
  return flag;
}

int KinsolNewtonSolver::DenseJacobianCallback(N_Vector u, N_Vector, SUNMatrix jac,
                                              void* user_data, N_Vector, N_Vector) {
  auto* self = static_cast<KinsolNewtonSolver*>(user_data);
  if (self->exception_) return -1;
  const int d = self->dimension_;
  ++self->jacobian_calls_;
  self->jacobian_failure_.clear();
  self->LoadIterate(u);
  Eigen::Map<Eigen::MatrixXd> out(SUNDenseMatrix_Data(jac), d, d);  // both column-major
  bool ok;
  try {
    if (self->system_has_dense_) {
      self->dense_jacobian_.resize(d, d);
      ok = self->system_->DenseJacobian(self->y_, self->dense_jacobian_);
      ok = ok && self->dense_jacobian_.rows() == d && self->dense_jacobian_.cols() == d;
      if (ok) out = self->dense_jacobian_;
    } else {
      ok = self->system_->SparseJacobian(self->y_, self->sparse_jacobian_);
      ok = ok && self->sparse_jacobian_.rows() == d && self->sparse_jacobian_.cols() == d;
      if (ok) {
        out.setZero();
        const Eigen::SparseMatrix<double>& a = self->sparse_jacobian_;
        for (int j = 0; j < a.outerSize(); ++j)
          for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
            out(it.row(), it.col()) = it.value();
      }
    }
  } catch (...) {
    return self->CatchException();
  }
  if (!ok || !out.allFinite()) {
    self->jacobian_failure_ = "the Jacobian dF/dy could not be evaluated (non-finite entry, or "
                              "not " + std::to_string(d) + " x " + std::to_string(d) + ")";
    return 1;
  }
  return 0;
}

bool KinsolNewtonSolver::CopySparseJacobian(SUNMatrix jac) {
  const Eigen::SparseMatrix<double>& a = sparse_jacobian_;
  const sunindextype nnz = a.nonZeros();
  const int d = dimension_;
  // The first Jacobian tells the pattern; storage only grows.
  if (nnz > SUNSparseMatrix_NNZ(jac) && SUNSparseMatrix_Reallocate(jac, nnz) != 0) return false;

  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const bool same_pattern =
      has_klu_pattern_ && static_cast<sunindextype>(klu_rowval_.size()) == nnz &&
      std::equal(outer, outer + d + 1, klu_colptr_.begin()) &&
      std::equal(inner, inner + nnz, klu_rowval_.begin());
  // KINSOL zeroes the whole matrix, index arrays included, before each Jacobian call, so
  // the pattern is written every time.
  std::copy(outer, outer + d + 1, SUNSparseMatrix_IndexPointers(jac));
  std::copy(inner, inner + nnz, SUNSparseMatrix_IndexValues(jac));
  std::copy(a.valuePtr(), a.valuePtr() + nnz, SUNSparseMatrix_Data(jac));
  if (!same_pattern) {
    // A new pattern needs a new symbolic analysis before KINSOL's setup factors it.
    if (has_klu_pattern_ &&
        SUNLinSol_KLUReInit(klu_solver_, jac, nnz, SUNKLU_REINIT_PARTIAL) != SUNLS_SUCCESS)
      return false;
    klu_colptr_.assign(outer, outer + d + 1);
    klu_rowval_.assign(inner, inner + nnz);
    has_klu_pattern_ = true;
    factored_valid_ = false;
    matrix_constant_ = false;
  }
  return true;
}

int KinsolNewtonSolver::SparseJacobianCallback(N_Vector u, N_Vector, SUNMatrix jac,
                                               void* user_data, N_Vector, N_Vector) {
  auto* self = static_cast<KinsolNewtonSolver*>(user_data);
  if (self->exception_) return -1;
  const int d = self->dimension_;
  ++self->jacobian_calls_;
  self->jacobian_failure_.clear();
  self->LoadIterate(u);
  Eigen::SparseMatrix<double>& a = self->sparse_jacobian_;
  bool ok;
  try {
    if (self->system_has_sparse_) {
      ok = self->system_->SparseJacobian(self->y_, a);
    } else {
      self->dense_jacobian_.resize(d, d);
      ok = self->system_->DenseJacobian(self->y_, self->dense_jacobian_);
      ok = ok && self->dense_jacobian_.rows() == d && self->dense_jacobian_.cols() == d;
      if (ok) a = self->dense_jacobian_.sparseView();
    }
  } catch (...) {
    return self->CatchException();
  }
  ok = ok && a.rows() == d && a.cols() == d;
  if (ok) {
    // KLU needs plain CSC: a system that filled the matrix with insert() leaves it
    // uncompressed (with gaps between columns).
    a.makeCompressed();
    ok = Eigen::Map<const Eigen::VectorXd>(a.valuePtr(), a.nonZeros()).allFinite();
  }
  if (!ok) {
    self->jacobian_failure_ = "the sparse Jacobian dF/dy could not be evaluated (non-finite "
                              "entry, or not " + std::to_string(d) + " x " +
                              std::to_string(d) + ")";
    return 1;
  }
  if (!self->CopySparseJacobian(jac)) {
    self->jacobian_failure_ = "SUNDIALS could not reallocate the sparse matrix or "
                              "reinitialise KLU for a Jacobian with " +
                              std::to_string(a.nonZeros()) + " nonzeros";
    return -1;
  }
  return 0;
}

NewtonMatrix KinsolNewtonSolver::Choose(const NonlinearSystem& system, std::string* why) const {
  const bool dense = system.HasDenseJacobian();
  const bool sparse = system.HasSparseJacobian();
  switch (options_.jacobian) {
    case JacobianType::kAutomatic:
      return sparse ? NewtonMatrix::kSparse
             : dense ? NewtonMatrix::kDense
                     : NewtonMatrix::kFiniteDifference;
    case JacobianType::kDense:
    case JacobianType::kSparse:
      if (!dense && !sparse) {
        *why = std::string("NonlinearSolverOptions::jacobian = ") +
               frode::ToString(options_.jacobian) +
               " needs an analytic Jacobian, and the system has none (give the problem a "
               "Jacobian or use jacobian = auto or fd)";
        return NewtonMatrix::kNone;
      }
      return options_.jacobian == JacobianType::kDense ? NewtonMatrix::kDense
                                                       : NewtonMatrix::kSparse;
    case JacobianType::kFiniteDifference:
      return NewtonMatrix::kFiniteDifference;
  }
  *why = "unknown JacobianType";
  return NewtonMatrix::kNone;
}

bool KinsolNewtonSolver::UseMatrix(NewtonMatrix matrix, std::string* error) {
  SUNMatrix a = nullptr;
  SUNLinearSolver solver = nullptr;
  KINLsJacFn jacobian = nullptr;  // null: KINSOL's difference quotients
  if (matrix == NewtonMatrix::kSparse) {
    if (!sparse_matrix_) {
      // The pattern is unknown until the first Jacobian: start with room for the diagonal.
      sparse_matrix_ = SUNSparseMatrix(dimension_, dimension_, dimension_, CSC_MAT, context_);
      if (sparse_matrix_) klu_solver_ = SUNLinSol_KLU(u_, sparse_matrix_, context_);
      if (!klu_solver_) {
        *error = "cannot create the sparse matrix and KLU solver";
        return false;
      }
      klu_solver_->ops->initialize = &KeepKluAnalysis;
      klu_solver_->ops->setup = &KinsolNewtonSolver::KluSetupUnlessUnchanged;
      SUNLinSol_KLUSetOrdering(klu_solver_, kKluOrderingAmd);
    }
    a = sparse_matrix_;
    solver = klu_solver_;
    jacobian = &KinsolNewtonSolver::SparseJacobianCallback;
  } else {
    if (!dense_matrix_) {
      dense_matrix_ = SUNDenseMatrix(dimension_, dimension_, context_);
      if (dense_matrix_) dense_solver_ = SUNLinSol_Dense(u_, dense_matrix_, context_);
      if (!dense_solver_) {
        *error = "cannot create the dense matrix and LU solver";
        return false;
      }
    }
    a = dense_matrix_;
    solver = dense_solver_;
    if (matrix == NewtonMatrix::kDense) jacobian = &KinsolNewtonSolver::DenseJacobianCallback;
  }
  if (KINSetLinearSolver(kinsol_, solver, a) != KINLS_SUCCESS ||
      KINSetJacFn(kinsol_, jacobian) != KINLS_SUCCESS) {
    *error = "attaching the " + std::string(ToString(matrix)) +
             " linear solver failed: " + kinsol_message_;
    matrix_ = NewtonMatrix::kNone;
    return false;
  }
  matrix_ = matrix;
  have_factorization_ = false;
  matrix_constant_ = false;
  return true;
}

std::string KinsolNewtonSolver::FailureMessage(int flag, double newton_step) {
  std::ostringstream msg;
  msg << "KINSOL Newton failed with " << FlagName(flag);
  if (!kinsol_message_.empty()) msg << " (" << kinsol_message_ << ")";
  switch (flag) {
    case KIN_FIRST_SYSFUNC_ERR:
    case KIN_REPTD_SYSFUNC_ERR:
    case KIN_SYSFUNC_FAIL:
      if (!residual_failure_.empty()) msg << ": " << residual_failure_;
      break;
    case KIN_LSETUP_FAIL:
    case KIN_LSOLVE_FAIL:
    case KIN_LINSOLV_NO_RECOVERY:
      if (!jacobian_failure_.empty()) {
        msg << ": " << jacobian_failure_;
      } else if (matrix_ == NewtonMatrix::kFiniteDifference && !residual_failure_.empty()) {
        msg << ": a residual of the finite-difference Jacobian failed: " << residual_failure_;
      } else {
        long int lin_flag = 0;
        KINGetLastLinFlag(kinsol_, &lin_flag);
        msg << ": the " << ToString(matrix_) << " linear solver failed (flag " << lin_flag
            << "); the Newton matrix I - diag(mu) J is probably singular";
      }
      break;
    default:
      break;
  }
  long int iterations = 0;
  realtype fnorm = 0.0;
  KINGetNumNonlinSolvIters(kinsol_, &iterations);
  KINGetFuncNorm(kinsol_, &fnorm);
  msg << "; after " << iterations << " Newton iterations ||F(y)||_2 = " << fnorm
      << " (function_tolerance = " << options_.function_tolerance << ")";
  if (flag == KIN_LINESEARCH_NONCONV && std::isfinite(newton_step))
    msg << "; the Newton step from y is max|dy| = " << newton_step;
  return msg.str();
}

int KinsolNewtonSolver::StepsBetweenJacobians(NewtonMatrix matrix) const {
  if (options_.max_steps_between_jacobians > 0) return options_.max_steps_between_jacobians;
  return matrix == NewtonMatrix::kSparse ? kAutomaticStepsBetweenSparseJacobians : 1;
}

bool KinsolNewtonSolver::NeedsFreshJacobian(const NonlinearSystem& system,
                                            int steps_between) const {
  if (!have_factorization_ || refresh_requested_ || &system != last_system_ ||
      steps_since_jacobian_ + 1 >= steps_between)
    return true;
  const Eigen::VectorXd* weights = system.NewtonMatrixWeights();
  if (!weights) return false;
  if (weights->size() != weights_at_jacobian_.size()) return true;
  return ((weights->array() - weights_at_jacobian_.array()).abs() >
          kMaxWeightChange * weights_at_jacobian_.array().abs())
      .any();
}

int KinsolNewtonSolver::RunKinsol(bool fresh, bool modified, long int* iterations) {
  KINSetNoInitSetup(kinsol_, fresh ? SUNFALSE : SUNTRUE);
  KINSetMaxSetupCalls(kinsol_, modified ? std::max<long>(options_.max_setup_calls,
                                                      kReusedMaxSetupCalls)
                                     : options_.max_setup_calls);
  const int jacobians_before = jacobian_calls_;
  saw_unchanged_matrix_ = false;
  record_first_fnorm_ = true;
  first_fnorm_ = 0.0;
  KinsolNewtonSolver* const outer = active_solver;
  active_solver = this;
  const int strategy = options_.line_search ? KIN_LINESEARCH : KIN_NONE;
  const int flag = KINSol(kinsol_, u_, strategy, scale_, scale_);
  active_solver = outer;
  if (saw_unchanged_matrix_ && factored_valid_) matrix_constant_ = true;
  long int its = 0;
  KINGetNumNonlinSolvIters(kinsol_, &its);  // KINSol resets it on entry
  *iterations += its;
  attempt_iterations_ = its;
  if (matrix_ == NewtonMatrix::kFiniteDifference) {
    // KINSOL's linear-solver counters restart when it initialises the linear solver, which
    // it does only after the guess has failed the tolerance, i.e. only in calls that
    // iterate; a call with no iteration formed no Jacobian but still shows the old count.
    long int jacobians = 0;
    KINGetNumJacEvals(kinsol_, &jacobians);
    jacobian_calls_ = jacobians_before + (its > 0 ? static_cast<int>(jacobians) : 0);
  }
  return flag;
}

void KinsolNewtonSolver::UpdateReuseState(const NonlinearSystem& system, int flag,
                                          bool converged, bool formed_jacobian) {
  const long int iterations = attempt_iterations_;
  last_system_ = &system;
  if (flag == KIN_LSETUP_FAIL || flag == KIN_LINIT_FAIL || !converged) {
    have_factorization_ = false;
    return;
  }
  if (formed_jacobian) {
    have_factorization_ = true;
    steps_since_jacobian_ = 0;
    const Eigen::VectorXd* weights = system.NewtonMatrixWeights();
    if (weights) weights_at_jacobian_ = *weights;
  } else {
    ++steps_since_jacobian_;
  }
  // A slow step asks for a fresh matrix at the next one: more iterations than CVODE allows a
  // kept matrix, or a residual that shrank by less than kSlowConvergenceRate per iteration
  // while it was still far above the tolerance (near the roundoff floor the ratio says
  // nothing about the matrix).
  double final_fnorm = 0.0;
  KINGetFuncNorm(kinsol_, &final_fnorm);
  const bool measurable = iterations > 0 && first_fnorm_ > 100.0 * options_.function_tolerance &&
                          final_fnorm > 0.0;
  const double rate =
      measurable ? std::pow(final_fnorm / first_fnorm_, 1.0 / static_cast<double>(iterations))
                 : 0.0;
  refresh_requested_ =
      iterations > kMaxIterationsWithReusedJacobian || rate > kSlowConvergenceRate;
}

NonlinearSolveResult KinsolNewtonSolver::Solve(NonlinearSystem& system, Eigen::VectorXd& y) {
  NonlinearSolveResult result;
  if (system.dimension() != dimension_ || y.size() != dimension_) {
    std::ostringstream msg;
    msg << "KINSOL Newton solver built for dimension " << dimension_
        << " got a system of dimension " << system.dimension() << " and an initial guess of size "
        << y.size();
    result.flag_name = "FRODE_DIMENSION_MISMATCH";
    result.message = msg.str();
    return result;
  }
  std::string why;
  const NewtonMatrix matrix = Choose(system, &why);
  if (matrix == NewtonMatrix::kNone) {
    result.flag_name = "FRODE_NO_JACOBIAN";
    result.message = why;
    return result;
  }
  if (matrix != matrix_ && !UseMatrix(matrix, &why)) {
    result.flag_name = "FRODE_LINEAR_SOLVER_SETUP_FAIL";
    result.message = "KINSOL Newton solver: " + why;
    return result;
  }

  system_ = &system;
  system_has_dense_ = system.HasDenseJacobian();
  system_has_sparse_ = system.HasSparseJacobian();
  residual_calls_ = 0;
  jacobian_calls_ = 0;
  factorizations_ = 0;
  residual_failure_.clear();
  jacobian_failure_.clear();
  kinsol_message_.clear();

  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(u_), dimension_) = y;
  if (options_.max_newton_step == 0.0) {
    KINSetMaxNewtonStep(kinsol_,
                        1000.0 * std::max(y.norm(), std::sqrt(static_cast<double>(dimension_))));
  }
  const int steps_between = StepsBetweenJacobians(matrix_);
  const bool reuse = steps_between > 1;
  const bool fresh = !reuse || matrix_constant_ || NeedsFreshJacobian(system, steps_between);
  if (!fresh) guess_ = y;
  long int iterations = 0;
  // A step that starts fresh runs exactly as without reuse; one that starts from the kept
  // matrix lags it within the step too (modified Newton).
  int flag = RunKinsol(fresh, !fresh, &iterations);
  // KINSOL leaves its last accepted iterate in u_, on success and on failure.
  y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(u_), dimension_);
  double newton_step = HUGE_VAL;
  auto converged = [&] {
    return flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK || flag == KIN_STEP_LT_STPTOL;
  };
  bool at_roundoff_floor = flag == KIN_LINESEARCH_NONCONV && !exception_ &&
                           NewtonStepWithinTolerance(&newton_step);
  if (!fresh && !converged() && !at_roundoff_floor && !exception_) {
    // The kept matrix may be what failed: rerun the step from its guess as without reuse
    // (a fresh Jacobian, refreshed every max_setup_calls iterations) before reporting a
    // failure (CVODE's rule).
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(u_), dimension_) = guess_;
    flag = RunKinsol(true, false, &iterations);
    y = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(u_), dimension_);
    at_roundoff_floor = flag == KIN_LINESEARCH_NONCONV && !exception_ &&
                        NewtonStepWithinTolerance(&newton_step);
  }
  system_ = nullptr;
  if (flag == KIN_LSETUP_FAIL && matrix_ == NewtonMatrix::kSparse && has_klu_pattern_) {
    // After a failed (e.g. singular) factorization, start the next step from a fresh
    // analysis and pivoting instead of refactoring with the pivot order that failed (the
    // KLU module's rcond fallback would usually catch it; this costs one analysis, on
    // failure only).
    SUNLinSol_KLUReInit(klu_solver_, sparse_matrix_, SUNSparseMatrix_NNZ(sparse_matrix_),
                        SUNKLU_REINIT_PARTIAL);
    factored_valid_ = false;
    matrix_constant_ = false;
  }

  if (exception_) {
    have_factorization_ = false;
    std::exception_ptr e = exception_;
    exception_ = nullptr;
    std::rethrow_exception(e);
  }

  result.iterations = static_cast<int>(iterations);
  result.residual_evaluations = residual_calls_;
  result.jacobian_evaluations = jacobian_calls_;
  result.factorizations =
      matrix_ == NewtonMatrix::kSparse ? factorizations_ : result.jacobian_evaluations;
  result.flag_name = FlagName(flag);
  result.converged = converged() || at_roundoff_floor;
  UpdateReuseState(system, flag, result.converged, result.jacobian_evaluations > 0);
  if (at_roundoff_floor) {
    std::ostringstream msg;
    msg << "accepted at the roundoff floor of F: max|F| did not reach function_tolerance = "
        << options_.function_tolerance << ", but the Newton step from y is max|dy| = "
        << newton_step;
    if (newton_step > options_.function_tolerance)
      msg << ", within the roundoff floor of y, " << roundoff_floor_;
    result.message = msg.str();
  } else if (!result.converged) {
    result.message = FailureMessage(flag, newton_step);
  }
  return result;
}

}  // namespace

std::unique_ptr<NonlinearSolver> CreateKinsolNewtonSolver(const NonlinearSolverOptions& options,
                                                          int dimension, std::string* error) {
  if (!options.IsValid(error)) return nullptr;
  if (dimension < 1) {
    if (error) *error = "KINSOL Newton solver: dimension = " + std::to_string(dimension) +
                        " must be >= 1";
    return nullptr;
  }
  auto solver = std::make_unique<KinsolNewtonSolver>(options, dimension);
  if (!solver->Initialize(error)) return nullptr;
  return solver;
}

}  // namespace frode
