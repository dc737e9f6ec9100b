#ifndef FRODE_SOLVERS_HISTORY_GROUPED_HISTORY_H_
#define FRODE_SOLVERS_HISTORY_GROUPED_HISTORY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/mesh.h"
#include "frode/solvers/solution.h"
#include "frode/solvers/timer.h"

namespace frode {

struct SolverOptions;

// The strategy parameters of `options` (soe_tolerance, soe_local_window).
HistoryParameters HistoryParametersOf(const SolverOptions& options);

// Components of a multi-order system that share one order alpha, and so one set of
// convolution weights.
struct OrderGroup {
  double alpha = 0.0;
  std::vector<int> components;
};
std::vector<OrderGroup> GroupByOrder(const Eigen::VectorXd& alpha);

// The history of a whole d-dimensional system: one HistoryConvolution per order group,
// seen by the scheme as a single d-dimensional object. It also times every history
// operation into SolverStats::seconds_history, so no scheme has to.
class GroupedHistory {
 public:
  // The kernels of one group, given its order; every group gets the same number.
  using KernelBuilder = std::function<std::vector<HistoryKernel>(double alpha)>;

  // Returns false and says why (unavailable strategy, unsupported mesh) in *error.
  bool Initialize(HistoryType type, const Mesh& mesh, const Eigen::VectorXd& alpha,
                  std::size_t capacity, const KernelBuilder& build_kernels,
                  SolverStats* stats, std::string* error,
                  const HistoryParameters& parameters = HistoryParameters());

  // Stores g_n (full dimension d) with n = size().
  void Append(const Eigen::VectorXd& g);
  // out = sum_{j < size()} W_kernel(size(), j) g_j, each component with its group's weights.
  void Sum(int kernel, Eigen::VectorXd& out);

  std::size_t size() const { return size_; }
  const std::vector<OrderGroup>& groups() const { return groups_; }

  static std::size_t EstimateBytes(HistoryType type, const Eigen::VectorXd& alpha,
                                   std::size_t capacity, int num_kernels);

 private:
  std::vector<OrderGroup> groups_;
  std::vector<std::unique_ptr<HistoryConvolution>> histories_;
  bool single_group_ = true;  // one group holding every component in order: no gather needed
  Eigen::VectorXd gather_, partial_;
  std::size_t size_ = 0;
  SolverStats* stats_ = nullptr;
  CallSampler sum_sampler_;  // Sum is timed by sampling; Append (the squares) always
};

}  // namespace frode

#endif  // FRODE_SOLVERS_HISTORY_GROUPED_HISTORY_H_
