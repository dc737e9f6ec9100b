#include "frode/solvers/nonlinear/nonlinear_solver.h"

#include <cmath>
#include <sstream>

#include "frode/solvers/nonlinear/fixed_point.h"
#include "frode/solvers/nonlinear/kinsol_newton.h"
#include "frode/solvers/nonlinear/modified_newton.h"

namespace frode {

const char* ToString(NonlinearSolverType type) {
  switch (type) {
    case NonlinearSolverType::kNewton: return "newton";
    case NonlinearSolverType::kFixedPoint: return "fixed-point";
    case NonlinearSolverType::kKinsol: return "kinsol";
  }
  return "unknown";
}

std::optional<NonlinearSolverType> NonlinearSolverTypeFromString(std::string_view name) {
  for (auto t : {NonlinearSolverType::kNewton, NonlinearSolverType::kFixedPoint,
                 NonlinearSolverType::kKinsol})
    if (name == ToString(t)) return t;
  return std::nullopt;
}

const char* ToString(JacobianType type) {
  switch (type) {
    case JacobianType::kAutomatic: return "auto";
    case JacobianType::kDense: return "dense";
    case JacobianType::kSparse: return "sparse";
    case JacobianType::kFiniteDifference: return "fd";
  }
  return "unknown";
}

std::optional<JacobianType> JacobianTypeFromString(std::string_view name) {
  for (auto t : {JacobianType::kAutomatic, JacobianType::kDense, JacobianType::kSparse,
                 JacobianType::kFiniteDifference})
    if (name == ToString(t)) return t;
  return std::nullopt;
}

bool NonlinearSolverOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (!(function_tolerance > 0.0) || !std::isfinite(function_tolerance))
    msg << "NonlinearSolverOptions::function_tolerance = " << function_tolerance
        << " must be finite and > 0";
  else if (!(step_tolerance > 0.0) || !std::isfinite(step_tolerance))
    msg << "NonlinearSolverOptions::step_tolerance = " << step_tolerance
        << " must be finite and > 0";
  else if (max_iterations < 1)
    msg << "NonlinearSolverOptions::max_iterations = " << max_iterations << " must be >= 1";
  else if (max_setup_calls < 1)
    msg << "NonlinearSolverOptions::max_setup_calls = " << max_setup_calls << " must be >= 1";
  else if (max_steps_between_jacobians < 0)
    msg << "NonlinearSolverOptions::max_steps_between_jacobians = " << max_steps_between_jacobians
        << " must be >= 0 (0 = automatic)";
  else if (!(max_newton_step >= 0.0) || !std::isfinite(max_newton_step))
    msg << "NonlinearSolverOptions::max_newton_step = " << max_newton_step
        << " must be finite and >= 0 (0 = automatic)";
  else if (std::string_view(ToString(type)) == "unknown")
    msg << "NonlinearSolverOptions::type = " << static_cast<int>(type) << " is not a solver type";
  else if (std::string_view(ToString(jacobian)) == "unknown")
    msg << "NonlinearSolverOptions::jacobian = " << static_cast<int>(jacobian)
        << " is not a Jacobian type";
  if (msg.str().empty()) return true;
  if (error) *error = msg.str();
  return false;
}

// Each backend validates the options and the dimension itself, so a backend created
// directly (CreateModifiedNewtonSolver, CreateKinsolNewtonSolver, CreateFixedPointSolver) is checked the same way.
std::unique_ptr<NonlinearSolver> CreateNonlinearSolver(const NonlinearSolverOptions& options,
                                                       int dimension, std::string* error) {
  switch (options.type) {
    case NonlinearSolverType::kNewton:
      return CreateModifiedNewtonSolver(options, dimension, error);
    case NonlinearSolverType::kKinsol:
      return CreateKinsolNewtonSolver(options, dimension, error);
    case NonlinearSolverType::kFixedPoint:
      return CreateFixedPointSolver(options, dimension, error);
  }
  if (error) *error = "NonlinearSolverOptions::type = " +
                      std::to_string(static_cast<int>(options.type)) + " is not a solver type";
  return nullptr;
}

}  // namespace frode
