#include "frode/solvers/history/grouped_history.h"

#include <algorithm>

#include "frode/solvers/history/fft.h"
#include "frode/solvers/history/soe.h"
#include "frode/solvers/options.h"
#include "frode/solvers/timer.h"

namespace frode {

HistoryParameters HistoryParametersOf(const SolverOptions& options) {
  HistoryParameters parameters;
  parameters.soe_tolerance = options.soe_tolerance;
  if (options.adaptive) {
    // component_rtol replaces rtol when given.
    const double rtol = options.component_rtol.empty()
                            ? options.rtol
                            : *std::min_element(options.component_rtol.begin(),
                                                options.component_rtol.end());
    parameters.soe_tolerance = AdaptiveSoeTolerance(options.soe_tolerance, rtol);
  }
  parameters.soe_local_window = options.soe_local_window;
  return parameters;
}

std::vector<OrderGroup> GroupByOrder(const Eigen::VectorXd& alpha) {
  std::vector<OrderGroup> groups;
  for (int i = 0; i < alpha.size(); ++i) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const OrderGroup& g) { return g.alpha == alpha[i]; });
    if (it == groups.end()) {
      groups.push_back({alpha[i], {i}});
    } else {
      it->components.push_back(i);
    }
  }
  return groups;
}

bool GroupedHistory::Initialize(HistoryType type, const Mesh& mesh, const Eigen::VectorXd& alpha,
                                std::size_t capacity, const KernelBuilder& build_kernels,
                                SolverStats* stats, std::string* error,
                                const HistoryParameters& parameters) {
  stats_ = stats;
  groups_ = GroupByOrder(alpha);
  single_group_ = groups_.size() == 1;
  histories_.clear();
  // FFTW's set-up in the background while the weights are computed (fft.h).
  if (type == HistoryType::kFft) StartFftHistoryPlanning(capacity);
  for (const OrderGroup& group : groups_) {
    HistorySetup setup;
    setup.dimension = static_cast<int>(group.components.size());
    setup.capacity = capacity;
    setup.mesh = &mesh;
    setup.kernels = build_kernels(group.alpha);
    setup.parameters = parameters;
    auto history = CreateHistoryConvolution(type, setup, error);
    if (!history) return false;
    histories_.push_back(std::move(history));
  }
  size_ = 0;
  return true;
}

void GroupedHistory::Append(const Eigen::VectorXd& g) {
  ScopedTimer timer(&stats_->seconds_history);
  if (single_group_) {
    histories_[0]->Append(g);
  } else {
    for (std::size_t k = 0; k < groups_.size(); ++k) {
      const auto& comps = groups_[k].components;
      gather_.resize(static_cast<Eigen::Index>(comps.size()));
      for (std::size_t i = 0; i < comps.size(); ++i) gather_[i] = g[comps[i]];
      histories_[k]->Append(gather_);
    }
  }
  ++size_;
}

void GroupedHistory::Sum(int kernel, Eigen::VectorXd& out) {
  ScopedTimer timer(&stats_->seconds_history, sum_sampler_.NextWeight());
  if (single_group_) {
    out.resize(histories_[0]->dimension());
    histories_[0]->Sum(kernel, out);
    return;
  }
  int d = 0;
  for (const OrderGroup& group : groups_) d += static_cast<int>(group.components.size());
  out.resize(d);
  for (std::size_t k = 0; k < groups_.size(); ++k) {
    const auto& comps = groups_[k].components;
    partial_.resize(static_cast<Eigen::Index>(comps.size()));
    histories_[k]->Sum(kernel, partial_);
    for (std::size_t i = 0; i < comps.size(); ++i) out[comps[i]] = partial_[i];
  }
}

std::size_t GroupedHistory::EstimateBytes(HistoryType type, const Eigen::VectorXd& alpha,
                                          std::size_t capacity, int num_kernels) {
  std::size_t bytes = 0;
  for (const OrderGroup& group : GroupByOrder(alpha))
    bytes += EstimateHistoryBytes(type, static_cast<int>(group.components.size()), capacity,
                                  num_kernels);
  return bytes;
}

}  // namespace frode
