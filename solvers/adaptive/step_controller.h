#ifndef FRODE_SOLVERS_ADAPTIVE_STEP_CONTROLLER_H_
#define FRODE_SOLVERS_ADAPTIVE_STEP_CONTROLLER_H_

#include <cstddef>

#include <Eigen/Core>

namespace frode {

struct SolverOptions;

// The error test and the step-size choice of adaptive solves (SolverOptions::adaptive;
// docs/adaptive.md, "Error control").
//
// The scheme reports an estimate e of the error its newest step adds (for the product
// rules: the newest interval's interpolation defect over its share of the tolerance, so
// that accepted steps keep the global error below the tolerance; adaptive/local_error.h).
// The step is accepted when
//
//   err = max_i |e_i| / (atol_i + rtol_i max(|y_{n-1,i}|, |y_{n,i}|)) <= 1,
//
// and the next step is h_{n+1} = h_n * clamp(safety * err_n^{-k_I/k} * err_{n-1}^{k_P/k})
// (Gustafsson's PI controller, k the order of e in h), with the ratio bounded by
// [kMinShrink, kMaxGrowth] and no growth right after a rejection.
class StepController {
 public:
  static constexpr double kSafety = 0.9;
  static constexpr double kMaxGrowth = 2.0;
  static constexpr double kMinShrink = 0.2;
  static constexpr double kIntegralGain = 0.7;
  static constexpr double kProportionalGain = 0.4;

  // `estimate_order`: the power of h in the estimate (2 for the hat rule).
  StepController(const SolverOptions& options, int dimension, double estimate_order);

  // The weighted error of estimate e for the values before and after the step.
  double ErrorNorm(const Eigen::Ref<const Eigen::VectorXd>& estimate,
                   const Eigen::Ref<const Eigen::VectorXd>& y_previous,
                   const Eigen::Ref<const Eigen::VectorXd>& y_new) const;

  // The factor for the next step after an accepted step of error `err` (<= 1).
  double AcceptedRatio(double err);
  // The factor for retrying a rejected step of error `err` (> 1): < 1.
  double RejectedRatio(double err);

  // The weights atol_i + rtol_i |y_i|.
  double Weight(int i, double y) const { return atol_[i] + rtol_[i] * std::abs(y); }

 private:
  Eigen::VectorXd rtol_, atol_;
  double order_;
  double previous_error_ = 1.0;
  bool after_rejection_ = false;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_ADAPTIVE_STEP_CONTROLLER_H_
