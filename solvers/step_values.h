#ifndef FRODE_SOLVERS_STEP_VALUES_H_
#define FRODE_SOLVERS_STEP_VALUES_H_

#include <cstddef>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace frode {

// The computed values a scheme may read while stepping (SchemeContext::values). Step(n)
// reads y_0 = col(0) and y_{n-1} = col(n - 1); an adaptive solve's TryStep may look further
// back through all(). Solve() keeps every point when the solution keeps them (the default,
// and every adaptive solve) and otherwise only y_0 and the newest two steps
// (SolverOptions::output_every > 1): the storage then is d x (N / k + 4) doubles instead of
// d x (N + 1).
class StepValues {
 public:
  using Column = Eigen::MatrixXd::ConstColXpr;

  // Every point: column n of *all is y_n.
  explicit StepValues(const Eigen::MatrixXd* all) : all_(all) {}
  // Only y_0 (column 0 of *initial) and the newest steps (column n % 2 of *recent is y_n
  // for n >= 1); newest() is the last step that may be read.
  StepValues(const Eigen::MatrixXd* initial, const Eigen::MatrixXd* recent)
      : initial_(initial), recent_(recent) {}

  // y_n. Without every point only n = 0 and n = newest() exist; asking for another is a
  // scheme bug, reported (std::logic_error) rather than answered with a wrong column.
  Column col(Eigen::Index n) const {
    if (all_) return all_->col(n);
    if (n == 0) return initial_->col(0);
    if (static_cast<std::size_t>(n) != newest_)
      throw std::logic_error("StepValues: y_" + std::to_string(n) +
                             " is not kept (only y_0 and y_" + std::to_string(newest_) +
                             " are, SolverOptions::output_every > 1)");
    return recent_->col(n % 2);
  }
  // Every point, for adaptive solves; std::logic_error when only the newest are kept.
  const Eigen::MatrixXd& all() const {
    if (!all_) throw std::logic_error("StepValues: the solve keeps only y_0 and the newest step");
    return *all_;
  }
  bool keeps_all() const { return all_ != nullptr; }
  std::size_t newest() const { return newest_; }
  void set_newest(std::size_t n) { newest_ = n; }

 private:
  const Eigen::MatrixXd* all_ = nullptr;
  const Eigen::MatrixXd* initial_ = nullptr;
  const Eigen::MatrixXd* recent_ = nullptr;
  std::size_t newest_ = 0;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_STEP_VALUES_H_
