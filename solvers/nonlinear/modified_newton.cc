// frode's modified Newton iteration on a sparse Newton matrix, with KLU called directly
// (modified_newton.h). KINSOL serves the other Jacobian types and rescues failed steps.

#include "frode/solvers/nonlinear/modified_newton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <klu.h>

#include "frode/solvers/nonlinear/kinsol_newton.h"
#include "frode/solvers/nonlinear/klu_factors.h"

namespace frode {
namespace {

// CVODE's NLS_MAXCOR is 3, for a tolerance of a tenth of its local error test; frode's
// default is an absolute 1e-12 on y, which a kept matrix at rate ~0.003 reaches from a
// predictor error of 1e-3 in 4 corrections: 5 before a refresh.
constexpr int kMaxCorrectionsWithKeptMatrix = 5;
constexpr double kSlowRate = 0.3;                    // CVODE's CRDOWN
constexpr double kDivergenceRatio = 2.0;             // CVODE's RDIV
constexpr double kMaxWeightChange = 0.3;             // CVODE's DGMAX
// Roundoff in F_i is about eps (|M| |y|)_i times the few operations per entry
// (the same model as kinsol_newton.cc's floor).
constexpr double kRoundoffUnit = 8.0 * std::numeric_limits<double>::epsilon();
// A refactorization keeps KLU's old pivot order; when the crude reciprocal condition
// estimate falls below eps^(2/3) and the accurate one confirms it, the matrix is factored
// with fresh pivoting instead (the rule of SUNDIALS' KLU module).
const double kPivotLimit = std::pow(std::numeric_limits<double>::epsilon(), 2.0 / 3.0);

// KLU on an Eigen CSC matrix (int indices, as KLU's int interface takes them), ordered by
// AMD like the KINSOL path (kinsol_newton.cc): the symbolic analysis is redone only when
// the pattern changes, and the values factored last are kept to recognise an unchanged
// matrix. Every factorization is copied into KluFactors, which solves 3x faster than
// klu_solve on heat's tridiagonal matrix and 1.3x on a 2D grid's (klu_factors.h); klu_solve
// remains for factors whose reciprocals overflow.
class KluFactorization {
 public:
  KluFactorization() {
    klu_defaults(&common_);
    common_.ordering = 0;  // AMD
  }
  ~KluFactorization() { Free(); }
  KluFactorization(const KluFactorization&) = delete;
  KluFactorization& operator=(const KluFactorization&) = delete;

  // True if the factorization held is that of `a` (same pattern, same values).
  bool Holds(const Eigen::SparseMatrix<double>& a) const {
    return numeric_ && SamePattern(a) &&
           std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), values_.begin());
  }
  // Factors the compressed matrix a; false if KLU cannot (structurally or numerically
  // singular).
  bool Factor(const Eigen::SparseMatrix<double>& a);
  // b <- a^{-1} b with the factorization held.
  bool Solve(Eigen::VectorXd& b) {
    if (!numeric_) return false;
    if (!extracted_)
      return klu_solve(symbolic_, numeric_, static_cast<int>(b.size()), 1, b.data(),
                       &common_) == 1;
    factors_.Solve(b.data());
    return true;
  }

 private:
  bool SamePattern(const Eigen::SparseMatrix<double>& a) const {
    const int n = static_cast<int>(a.cols());
    return symbolic_ && static_cast<int>(colptr_.size()) == n + 1 &&
           static_cast<Eigen::Index>(rowval_.size()) == a.nonZeros() &&
           std::equal(colptr_.begin(), colptr_.end(), a.outerIndexPtr()) &&
           std::equal(rowval_.begin(), rowval_.end(), a.innerIndexPtr());
  }
  void FreeNumeric() {
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    numeric_ = nullptr;
    extracted_ = false;
  }
  void Free() {
    FreeNumeric();
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
    symbolic_ = nullptr;
  }
  // klu_refactor with the old pivots; false if it fails or the pivots have gone bad.
  bool Refactor(int* p, int* i, double* x) {
    if (klu_refactor(p, i, x, symbolic_, numeric_, &common_) != 1) return false;
    if (klu_rcond(symbolic_, numeric_, &common_) != 1) return false;
    if (common_.rcond >= kPivotLimit) return true;
    return klu_condest(p, x, symbolic_, numeric_, &common_) == 1 &&
           common_.condest <= 1.0 / kPivotLimit;
  }

  klu_common common_;
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
  KluFactors factors_;      // numeric_'s factors, for Solve()
  bool extracted_ = false;  // factors_ holds numeric_
  std::vector<int> colptr_;  // the pattern symbolic_ was computed for
  std::vector<int> rowval_;
  std::vector<double> values_;  // the values numeric_ factors
};

bool KluFactorization::Factor(const Eigen::SparseMatrix<double>& a) {
  // KLU's interface takes non-const pointers but does not write through them.
  int* p = const_cast<int*>(a.outerIndexPtr());
  int* i = const_cast<int*>(a.innerIndexPtr());
  double* x = const_cast<double*>(a.valuePtr());
  const int n = static_cast<int>(a.cols());
  const int nnz = static_cast<int>(a.nonZeros());
  values_.clear();
  if (!SamePattern(a)) {
    Free();
    symbolic_ = klu_analyze(n, p, i, &common_);
    if (!symbolic_) return false;
    colptr_.assign(p, p + n + 1);
    rowval_.assign(i, i + nnz);
  } else if (numeric_ && !Refactor(p, i, x)) {
    FreeNumeric();
  }
  if (!numeric_) numeric_ = klu_factor(p, i, x, symbolic_, &common_);
  if (!numeric_) return false;
  extracted_ = factors_.Extract(symbolic_, numeric_, &common_);
  values_.assign(x, x + nnz);
  return true;
}

class ModifiedNewtonSolver final : public NonlinearSolver {
 public:
  ModifiedNewtonSolver(const NonlinearSolverOptions& options, int dimension)
      : options_(options),
        dimension_(dimension),
        residual_(dimension),
        correction_(dimension),
        scale_(dimension),
        guess_(dimension) {}

  NonlinearSolveResult Solve(NonlinearSystem& system, Eigen::VectorXd& y) override;

 private:
  enum class Outcome { kConverged, kAtRoundoffFloor, kFailed };

  // Whether `system` gets the sparse loop (else KINSOL).
  bool UsesSparseMatrix(const NonlinearSystem& system) const;
  // KINSOL with the caller's options, for dense and fd Newton matrices.
  NonlinearSolveResult SolveWithKinsol(NonlinearSystem& system, Eigen::VectorXd& y);
  // Whether the step may start from the kept matrix (the rules in modified_newton.h).
  bool MayKeepMatrix(const NonlinearSystem& system);
  int StepsBetweenJacobians() const {
    return options_.max_steps_between_jacobians > 0 ? options_.max_steps_between_jacobians
                                                    : kAutomaticStepsBetweenSparseJacobians;
  }
  // The Newton loop from y, starting with a fresh matrix or the kept one.
  Outcome Iterate(NonlinearSystem& system, Eigen::VectorXd& y, bool fresh);
  // A poor rate (ratio of successive corrections above kSlowRate) at iterate y: accept y at
  // the roundoff floor, fail, restart from the guess or refresh the matrix. Returns false
  // when the loop must stop with *outcome.
  // formed_here: M was formed at this iterate already.
  bool HandlePoorRate(NonlinearSystem& system, Eigen::VectorXd& y, double ratio,
                      bool formed_here, bool* matrix_current, double* norm, Outcome* outcome);
  // M = dF/dy at y, factored unless KLU holds exactly its values.
  bool RefreshMatrix(NonlinearSystem& system, const Eigen::VectorXd& y);
  bool EvaluateResidual(NonlinearSystem& system, const Eigen::VectorXd& y);
  // correction_ = -M^{-1} residual_; *norm = its max norm.
  bool Correct(double* norm);
  // residual_ passes |F_i| <= max(function_tolerance, 8 eps (|M| |y|)_i); sets at_floor_.
  bool ResidualAccepted(const Eigen::VectorXd& y);
  // scale_ = |M| |y|.
  void RoundoffScale(const Eigen::VectorXd& y);
  // max|M^{-1} (8 eps |M| |y|)|, 0 if it cannot be computed.
  double RoundoffFloorOfY(const Eigen::VectorXd& y);
  // Keeps or drops the matrix after a step.
  void AfterStep(bool converged);
  // Reruns the step from guess_ with KINSOL's exact Newton and line search.
  NonlinearSolveResult Rescue(NonlinearSystem& system, Eigen::VectorXd& y,
                              NonlinearSolveResult loop);
  std::string FloorMessage() const;

  const NonlinearSolverOptions options_;
  const int dimension_;
  std::unique_ptr<NonlinearSolver> kinsol_;  // dense and fd systems, created on first use
  std::unique_ptr<NonlinearSolver> rescue_;  // exact Newton for failed steps, ditto

  KluFactorization klu_;
  Eigen::SparseMatrix<double> matrix_;  // M, the matrix klu_ factors
  Eigen::MatrixXd dense_;               // a dense Jacobian of a system with no sparse one
  Eigen::VectorXd residual_;
  Eigen::VectorXd correction_;
  Eigen::VectorXd scale_;
  Eigen::VectorXd guess_;
  double matrix_row_sum_max_ = 0.0;  // ||M||_inf of the matrix formed last

  // The kept matrix: valid for last_system_ while have_matrix_, formed
  // steps_since_jacobian_ steps ago at weights_at_jacobian_.
  bool have_matrix_ = false;
  bool matrix_constant_ = false;
  int steps_since_jacobian_ = 0;
  const NonlinearSystem* last_system_ = nullptr;
  Eigen::VectorXd weights_at_jacobian_;

  // The Solve() in progress.
  int corrections_ = 0;
  int residual_calls_ = 0;
  int jacobian_calls_ = 0;
  int factorizations_ = 0;
  bool refreshed_in_step_ = false;
  bool at_floor_ = false;
  double floor_ = 0.0;  // the bound the accepted residual or correction met
  std::string why_;     // why the loop failed
};

bool ModifiedNewtonSolver::UsesSparseMatrix(const NonlinearSystem& system) const {
  switch (options_.jacobian) {
    case JacobianType::kAutomatic: return system.HasSparseJacobian();
    case JacobianType::kSparse: return system.HasSparseJacobian() || system.HasDenseJacobian();
    default: return false;
  }
}

NonlinearSolveResult ModifiedNewtonSolver::SolveWithKinsol(NonlinearSystem& system,
                                                           Eigen::VectorXd& y) {
  if (!kinsol_) {
    std::string error;
    kinsol_ = CreateKinsolNewtonSolver(options_, dimension_, &error);
    if (!kinsol_) {
      NonlinearSolveResult result;
      result.flag_name = "FRODE_LINEAR_SOLVER_SETUP_FAIL";
      result.message = error;
      return result;
    }
  }
  return kinsol_->Solve(system, y);
}

bool ModifiedNewtonSolver::MayKeepMatrix(const NonlinearSystem& system) {
  if (!have_matrix_ || &system != last_system_) return false;
  if (const Eigen::VectorXd* weights = system.NewtonMatrixWeights()) {
    if (weights->size() != weights_at_jacobian_.size()) return false;
    if (*weights != weights_at_jacobian_) {
      matrix_constant_ = false;  // M = I - diag(mu) J moved with mu
      if (((weights->array() - weights_at_jacobian_.array()).abs() >
           kMaxWeightChange * weights_at_jacobian_.array().abs())
              .any())
        return false;
    }
  }
  // A constant M outlives the automatic age limit, not one the caller set.
  const bool ageless = matrix_constant_ && options_.max_steps_between_jacobians == 0;
  return ageless || steps_since_jacobian_ + 1 < StepsBetweenJacobians();
}

bool ModifiedNewtonSolver::EvaluateResidual(NonlinearSystem& system, const Eigen::VectorXd& y) {
  ++residual_calls_;
  if (!system.Residual(y, residual_)) {
    why_ = "the residual F(y) could not be evaluated (non-finite f) after " +
           std::to_string(corrections_) + " corrections";
    return false;
  }
  if (residual_.size() != dimension_ || !residual_.allFinite()) {
    why_ = "the residual F(y) is not finite or has the wrong size after " +
           std::to_string(corrections_) + " corrections";
    return false;
  }
  return true;
}

bool ModifiedNewtonSolver::RefreshMatrix(NonlinearSystem& system, const Eigen::VectorXd& y) {
  ++jacobian_calls_;
  refreshed_in_step_ = true;
  const int d = dimension_;
  bool ok;
  if (system.HasSparseJacobian()) {
    ok = system.SparseJacobian(y, matrix_);
  } else {
    dense_.resize(d, d);
    ok = system.DenseJacobian(y, dense_) && dense_.rows() == d && dense_.cols() == d;
    if (ok) matrix_ = dense_.sparseView();
  }
  ok = ok && matrix_.rows() == d && matrix_.cols() == d;
  if (ok) {
    matrix_.makeCompressed();  // KLU needs plain CSC
    ok = Eigen::Map<const Eigen::VectorXd>(matrix_.valuePtr(), matrix_.nonZeros()).allFinite();
  }
  if (!ok) {
    why_ = "the Jacobian dF/dy could not be evaluated (non-finite entry, or not " +
           std::to_string(d) + " x " + std::to_string(d) + ")";
    return false;
  }
  if (const Eigen::VectorXd* weights = system.NewtonMatrixWeights())
    weights_at_jacobian_ = *weights;
  // max_i sum_j |M_ij|, for ResidualAccepted's quick rejection.
  scale_.setZero();
  for (int j = 0; j < d; ++j)
    for (int k = matrix_.outerIndexPtr()[j]; k < matrix_.outerIndexPtr()[j + 1]; ++k)
      scale_[matrix_.innerIndexPtr()[k]] += std::abs(matrix_.valuePtr()[k]);
  matrix_row_sum_max_ = scale_.maxCoeff();
  // A refresh that finds the values KLU factored: M does not depend on y (a linear f).
  matrix_constant_ = klu_.Holds(matrix_);
  if (matrix_constant_) return true;
  ++factorizations_;
  if (!klu_.Factor(matrix_)) {
    why_ = "KLU could not factor the Newton matrix I - diag(mu) J (singular?)";
    return false;
  }
  return true;
}

bool ModifiedNewtonSolver::Correct(double* norm) {
  correction_ = -residual_;
  if (!klu_.Solve(correction_) || !correction_.allFinite()) {
    why_ = "the KLU solve gave a non-finite Newton correction";
    return false;
  }
  *norm = correction_.lpNorm<Eigen::Infinity>();
  return true;
}

void ModifiedNewtonSolver::RoundoffScale(const Eigen::VectorXd& y) {
  scale_.setZero();
  const int* outer = matrix_.outerIndexPtr();
  const int* inner = matrix_.innerIndexPtr();
  const double* values = matrix_.valuePtr();
  for (int j = 0; j < dimension_; ++j) {
    const double abs_y = std::abs(y[j]);
    for (int k = outer[j]; k < outer[j + 1]; ++k) scale_[inner[k]] += std::abs(values[k]) * abs_y;
  }
}

bool ModifiedNewtonSolver::ResidualAccepted(const Eigen::VectorXd& y) {
  const double tolerance = options_.function_tolerance;
  at_floor_ = false;
  floor_ = residual_.lpNorm<Eigen::Infinity>();
  if (floor_ <= tolerance) return true;
  // (|M| |y|)_i <= ||M||_inf ||y||_inf: a largest |F_i| above that roundoff bound fails the
  // componentwise test below for sure, so it is decided without forming |M| |y| (the
  // common case at a step's first residual, 10^4 entries for heat).
  // The factor covers the rounding of both sides, so the decision is the full test's.
  if (floor_ > 1.0001 * kRoundoffUnit * matrix_row_sum_max_ * y.lpNorm<Eigen::Infinity>())
    return false;
  RoundoffScale(y);
  for (int i = 0; i < dimension_; ++i)
    if (std::abs(residual_[i]) > std::max(tolerance, kRoundoffUnit * scale_[i])) return false;
  at_floor_ = true;
  return true;
}

double ModifiedNewtonSolver::RoundoffFloorOfY(const Eigen::VectorXd& y) {
  RoundoffScale(y);
  scale_ *= kRoundoffUnit;
  if (!klu_.Solve(scale_) || !scale_.allFinite()) return 0.0;
  return scale_.lpNorm<Eigen::Infinity>();
}

bool ModifiedNewtonSolver::HandlePoorRate(NonlinearSystem& system, Eigen::VectorXd& y,
                                          double ratio, bool formed_here, bool* matrix_current,
                                          double* norm, Outcome* outcome) {
  // Stagnation at the level the conditioning allows: the correction is roundoff.
  const double floor_of_y = RoundoffFloorOfY(y);
  if (*norm <= floor_of_y) {
    at_floor_ = true;
    floor_ = floor_of_y;
    *outcome = Outcome::kAtRoundoffFloor;
    return false;
  }
  if (ratio > kDivergenceRatio) {
    if (*matrix_current) {
      std::ostringstream msg;
      msg << "the corrections grew by " << ratio << " with a fresh Jacobian (diverging)";
      why_ = msg.str();
      *outcome = Outcome::kFailed;
      return false;
    }
    y = guess_;  // the kept matrix led the iterates astray: restart with a fresh one
  } else if (formed_here) {
    return true;  // exact Newton far from the root: nothing to refresh
  }
  *outcome = Outcome::kFailed;
  if (!RefreshMatrix(system, y)) return false;
  *matrix_current = true;
  if (ratio > kDivergenceRatio) {
    if (!EvaluateResidual(system, y)) return false;
    if (ResidualAccepted(y)) {
      *outcome = at_floor_ ? Outcome::kAtRoundoffFloor : Outcome::kConverged;
      return false;
    }
  }
  return Correct(norm);
}

ModifiedNewtonSolver::Outcome ModifiedNewtonSolver::Iterate(NonlinearSystem& system,
                                                            Eigen::VectorXd& y, bool fresh) {
  bool matrix_current = fresh;  // M formed in this run
  if (fresh && !RefreshMatrix(system, y)) return Outcome::kFailed;
  const int max_setup_calls = options_.max_setup_calls;
  double previous = 0.0;
  int kept_corrections = 0;
  for (int m = 0, run = 0;; ++m, ++run) {
    if (!EvaluateResidual(system, y)) return Outcome::kFailed;
    if (ResidualAccepted(y)) return at_floor_ ? Outcome::kAtRoundoffFloor : Outcome::kConverged;
    if (run >= options_.max_iterations) {
      std::ostringstream msg;
      msg << "max_iterations = " << options_.max_iterations
          << " corrections did not converge; max|F(y)| = " << floor_;
      why_ = msg.str();
      return Outcome::kFailed;
    }
    // Exact Newton in a step that started fresh (KINSOL's msbset rule), unless M is constant.
    const bool refresh_here =
        fresh && m > 0 && m % max_setup_calls == 0 && !matrix_constant_;
    if (refresh_here && !RefreshMatrix(system, y)) return Outcome::kFailed;
    double norm = 0.0;
    if (!Correct(&norm)) return Outcome::kFailed;
    const double ratio = m > 0 && previous > 0.0 ? norm / previous : 0.0;
    if (ratio > kSlowRate) {
      Outcome outcome;
      if (!HandlePoorRate(system, y, ratio, refresh_here, &matrix_current, &norm, &outcome))
        return outcome;
      if (ratio > kDivergenceRatio) m = 0;  // restarted from the guess
    } else if (!matrix_current && ++kept_corrections > kMaxCorrectionsWithKeptMatrix) {
      if (!RefreshMatrix(system, y) || !Correct(&norm)) return Outcome::kFailed;
      matrix_current = true;
    }
    y += correction_;
    previous = norm;
    ++corrections_;
  }
}

void ModifiedNewtonSolver::AfterStep(bool converged) {
  if (!converged) {
    have_matrix_ = false;
    matrix_constant_ = false;
    return;
  }
  have_matrix_ = true;
  steps_since_jacobian_ = refreshed_in_step_ ? 0 : steps_since_jacobian_ + 1;
  // A constant M solves a linear step in one correction; needing more means f is not
  // linear after all (or the matrix only happened to repeat): apply the age rule again.
  if (corrections_ > 1) matrix_constant_ = false;
}

NonlinearSolveResult ModifiedNewtonSolver::Rescue(NonlinearSystem& system, Eigen::VectorXd& y,
                                                  NonlinearSolveResult loop) {
  y = guess_;
  if (!rescue_) {
    NonlinearSolverOptions exact = options_;
    exact.jacobian = JacobianType::kSparse;
    exact.max_steps_between_jacobians = 1;  // a fresh Jacobian every step: exact Newton
    std::string error;
    rescue_ = CreateKinsolNewtonSolver(exact, dimension_, &error);
    if (!rescue_) {
      loop.flag_name = "FRODE_LINEAR_SOLVER_SETUP_FAIL";
      loop.message = "frode's modified Newton failed (" + why_ +
                     ") and KINSOL could not be set up to retry the step: " + error;
      return loop;
    }
  }
  NonlinearSolveResult result = rescue_->Solve(system, y);
  result.iterations += loop.iterations;
  result.residual_evaluations += loop.residual_evaluations;
  result.jacobian_evaluations += loop.jacobian_evaluations;
  result.factorizations += loop.factorizations;
  if (!result.converged) result.message += "; before it, frode's modified Newton failed: " + why_;
  return result;
}

std::string ModifiedNewtonSolver::FloorMessage() const {
  std::ostringstream msg;
  msg << "accepted at the roundoff floor: max|F(y)| = " << residual_.lpNorm<Eigen::Infinity>()
      << " is above function_tolerance = " << options_.function_tolerance
      << ", but within the roundoff of F (8 eps |M| |y| componentwise) or the last correction"
      << " within the roundoff floor of y (" << floor_ << ")";
  return msg.str();
}

NonlinearSolveResult ModifiedNewtonSolver::Solve(NonlinearSystem& system, Eigen::VectorXd& y) {
  if (system.dimension() != dimension_ || y.size() != dimension_) {
    NonlinearSolveResult result;
    std::ostringstream msg;
    msg << "Newton solver built for dimension " << dimension_ << " got a system of dimension "
        << system.dimension() << " and an initial guess of size " << y.size();
    result.flag_name = "FRODE_DIMENSION_MISMATCH";
    result.message = msg.str();
    return result;
  }
  if (!UsesSparseMatrix(system)) return SolveWithKinsol(system, y);

  corrections_ = residual_calls_ = jacobian_calls_ = factorizations_ = 0;
  refreshed_in_step_ = false;
  why_.clear();
  guess_ = y;
  const bool keep = MayKeepMatrix(system);
  last_system_ = &system;
  Outcome outcome;
  try {
    outcome = Iterate(system, y, !keep);
    if (outcome == Outcome::kFailed && keep) {
      // CVODE's rule: a convergence failure with a kept matrix is retried with a fresh one.
      y = guess_;
      outcome = Iterate(system, y, true);
    }
  } catch (...) {
    AfterStep(false);
    throw;
  }
  NonlinearSolveResult result;
  result.iterations = corrections_;
  result.residual_evaluations = residual_calls_;
  result.jacobian_evaluations = jacobian_calls_;
  result.factorizations = factorizations_;
  AfterStep(outcome != Outcome::kFailed);
  if (outcome == Outcome::kFailed) return Rescue(system, y, result);
  result.converged = true;
  if (outcome == Outcome::kAtRoundoffFloor) {
    result.flag_name = "NEWTON_ROUNDOFF_FLOOR";
    result.message = FloorMessage();
  } else {
    result.flag_name = "NEWTON_SUCCESS";
  }
  return result;
}

}  // namespace

std::unique_ptr<NonlinearSolver> CreateModifiedNewtonSolver(const NonlinearSolverOptions& options,
                                                            int dimension, std::string* error) {
  if (!options.IsValid(error)) return nullptr;
  if (dimension < 1) {
    if (error) *error = "Newton solver: dimension = " + std::to_string(dimension) + " must be >= 1";
    return nullptr;
  }
  return std::make_unique<ModifiedNewtonSolver>(options, dimension);
}

}  // namespace frode
