#include "frode/solvers/schemes/product_integration_history.h"

#include <cmath>
#include <utility>

#include "frode/solvers/schemes/product_integration_weights.h"


namespace frode {

NonuniformProductWeights::Rule NonuniformRule(ProductIntegrationHistory::Rule rule) {
  using R = ProductIntegrationHistory::Rule;
  switch (rule) {
    case R::kLeftRectangle: return NonuniformProductWeights::Rule::kLeftRectangle;
    case R::kRightRectangle: return NonuniformProductWeights::Rule::kRightRectangle;
    case R::kTrapezoid: return NonuniformProductWeights::Rule::kHat;
  }
  return NonuniformProductWeights::Rule::kLeftRectangle;
}

bool ProductIntegrationHistory::Initialize(const Eigen::VectorXd& orders, const Mesh& mesh,
                                           HistoryType history, SolverStats* stats,
                                           const std::vector<Rule>& rules, std::string* error,
                                           const HistoryParameters& parameters) {
  rules_ = rules;
  mesh_ = &mesh;
  h_ = mesh.uniform_step();
  // g_0 .. g_N: schemes append the last value too, which keeps Step() uniform.
  const std::size_t capacity = mesh.reserved_steps() + 1;
  const int d = static_cast<int>(orders.size());

  node_zero_.assign(rules.size(), {});
  const bool ok = history_.Initialize(
      history, mesh, orders, capacity,
      [&](double alpha) {
        std::vector<HistoryKernel> kernels(rules.size());
        // k^alpha once for every rule of this order (k <= capacity + 1: the right rectangle's
        // shifted lags).
        PowerTable powers(alpha, mesh.is_uniform() ? capacity + 1 : 0);
        for (std::size_t r = 0; r < rules.size(); ++r) {
          std::vector<double>& lag = kernels[r].lag;
          // Every rule is (1/Gamma(a)) integral (t_n - s)^{a-1} phi_j(s) ds (DFF 2002): the
          // form lets the soe strategy approximate the kernel itself.
          KernelForm& form = kernels[r].form;
          form.exponent = alpha - 1.0;
          form.scale = 1.0 / std::tgamma(alpha);
          form.basis = BasisOf(rules[r]);
          if (!mesh.is_uniform()) {
            // Any other mesh: the closed-form weights, node 0 on the continued mesh as in
            // the Toeplitz case (Sum adds the correction).
            const NonuniformProductWeights w(&mesh, alpha, NonuniformRule(rules[r]));
            kernels[r].weight = [w](std::size_t n, std::size_t j) { return w.Weight(n, j); };
            continue;
          }
          const bool last_use = r + 1 == rules.size();
          ToeplitzWeights weights = UniformWeights(rules[r], powers, last_use, capacity);
          lag = std::move(weights.lag);
          // GroupedHistory builds the groups in groups() order, so the tables line up with them.
          node_zero_[r].push_back(std::move(weights.node_zero));
        }
        return kernels;
      },
      stats, error, parameters);
  if (!ok) return false;

  local_weight_.assign(rules.size(), Eigen::VectorXd::Zero(d));
  nonuniform_.assign(rules.size(), {});
  if (!mesh.is_uniform()) {
    for (std::size_t r = 0; r < rules.size(); ++r)
      for (const OrderGroup& group : history_.groups())
        nonuniform_[r].emplace_back(&mesh, group.alpha, NonuniformRule(rules[r]));
    return true;
  }
  for (std::size_t r = 0; r < rules.size(); ++r) {
    for (int i = 0; i < d; ++i) {
      const double a = orders[i];
      if (rules[r] == Rule::kRightRectangle) local_weight_[r][i] = std::pow(h_, a) / std::tgamma(a + 1.0);
      if (rules[r] == Rule::kTrapezoid) local_weight_[r][i] = std::pow(h_, a) / std::tgamma(a + 2.0);
    }
  }
  return true;
}

void ProductIntegrationHistory::Append(const Eigen::VectorXd& g) {
  if (history_.size() == 0) g0_ = g;
  history_.Append(g);
}

ToeplitzWeights ProductIntegrationHistory::UniformWeights(Rule rule, PowerTable& powers,
                                                          bool last_use,
                                                          std::size_t capacity) const {
  switch (rule) {
    case Rule::kLeftRectangle: return LeftRectangleWeights(powers, h_, capacity);
    case Rule::kRightRectangle: return RightRectangleWeights(powers, h_, capacity);
    case Rule::kTrapezoid:
      return last_use ? TrapezoidWeights(std::move(powers), h_, capacity)
                      : TrapezoidWeights(powers, h_, capacity);
  }
  return {};
}

KernelForm::Basis ProductIntegrationHistory::BasisOf(Rule rule) {
  switch (rule) {
    case Rule::kLeftRectangle: return KernelForm::Basis::kLeftInterval;
    case Rule::kRightRectangle: return KernelForm::Basis::kRightInterval;
    case Rule::kTrapezoid: return KernelForm::Basis::kHat;
  }
  return KernelForm::Basis::kNone;
}

void ProductIntegrationHistory::Sum(int rule, Eigen::VectorXd& out) {
  history_.Sum(rule, out);
  const std::size_t n = history_.size();
  if (rules_[rule] == Rule::kLeftRectangle) return;
  if (!mesh_->is_uniform()) {
    // The step tau_n changes from step to step: the local weight of this n, and the
    // node-0 correction in absolute terms.
    const std::vector<OrderGroup>& groups = history_.groups();
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const NonuniformProductWeights& w = nonuniform_[rule][g];
      const double local = w.LocalWeight(n), correction = w.NodeZeroCorrection(n);
      for (int i : groups[g].components) {
        local_weight_[rule][i] = local;
        out[i] += correction * g0_[i];
      }
    }
    return;
  }
  // One correction per order group (not per component: heat has 10^4 components).
  const std::vector<OrderGroup>& groups = history_.groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double correction = node_zero_[rule][g][n];
    for (int i : groups[g].components) out[i] += correction * local_weight_[rule][i] * g0_[i];
  }
}

std::size_t ProductIntegrationHistory::EstimateBytes(const Eigen::VectorXd& alpha,
                                                     std::size_t num_steps, HistoryType history,
                                                     int num_rules) {
  // The convolution's storage, plus g_0 and the local weights, plus (uniform mesh) each
  // rule's node-0 table per order group and the table of powers they are built from.
  const std::size_t groups = GroupByOrder(alpha).size();
  return GroupedHistory::EstimateBytes(history, alpha, num_steps + 1, num_rules) +
         sizeof(double) * static_cast<std::size_t>(alpha.size()) * (1 + num_rules) +
         sizeof(double) * (num_steps + 3) * (groups * num_rules + 1);
}

}  // namespace frode
