#ifndef FRODE_SOLVERS_SCHEMES_PRODUCT_INTEGRATION_HISTORY_H_
#define FRODE_SOLVERS_SCHEMES_PRODUCT_INTEGRATION_HISTORY_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/history/grouped_history.h"
#include "frode/solvers/scheme.h"
#include "frode/solvers/schemes/nonuniform_weights.h"
#include "frode/solvers/schemes/product_integration_weights.h"

namespace frode {

// Product-integration quadratures of I^alpha f (t_n) over the stored f_0 .. f_{n-1}, shared
// by ABM and the pi* schemes. On a uniform mesh each rule is a Toeplitz history kernel plus
// an exact correction for node 0, whose weight is not Toeplitz; on any other mesh the
// kernel is the closed-form weight function of nonuniform_weights.h, with the same kind of
// node-0 correction, and the local weight follows the step tau_n.
class ProductIntegrationHistory {
 public:
  enum class Rule {
    // sum_{j<n} h^a/Gamma(a+1) ((n-j)^a - (n-j-1)^a) f_j: f constant on [t_j, t_{j+1})
    // from its left end (explicit rectangle; ABM's predictor).
    kLeftRectangle,
    // sum_{0<j<n} h^a/Gamma(a+1) ((n-j+1)^a - (n-j)^a) f_j, local weight h^a/Gamma(a+1):
    // f constant on (t_{j-1}, t_j] from its right end (implicit rectangle).
    kRightRectangle,
    // h^a/Gamma(a+2) [a_{0,n} f_0 + sum_{0<j<n} a_{n-j} f_j], local weight h^a/Gamma(a+2):
    // f piecewise linear (product trapezoid; ABM's corrector).
    kTrapezoid,
  };

  // The rules to provide, in the order Sum() indexes them, for entries of the given orders
  // (the problem's alpha for the f history; other orders for multi-term y histories).
  bool Initialize(const Eigen::VectorXd& orders, const Mesh& mesh, HistoryType history,
                  SolverStats* stats, const std::vector<Rule>& rules, std::string* error,
                  const HistoryParameters& parameters = HistoryParameters());

  // Stores g_n (f_n, or a multi-term y entry); the first call stores g_0.
  void Append(const Eigen::VectorXd& g);
  // out = the history part of rule `rule` at n = size() (everything but the f_n term).
  void Sum(int rule, Eigen::VectorXd& out);
  // Per-entry weight of g_n in rule `rule` (zero for kLeftRectangle), for the n of the
  // last Sum(rule) (on a non-uniform mesh it changes with tau_n).
  const Eigen::VectorXd& LocalWeight(int rule) const { return local_weight_[rule]; }

  std::size_t size() const { return history_.size(); }
  static std::size_t EstimateBytes(const Eigen::VectorXd& alpha, std::size_t num_steps,
                                   HistoryType history, int num_rules);

 private:
  // One rule's lags and node-0 corrections on the uniform mesh.
  // last_use: the trapezoid may take the table's storage (TrapezoidWeights).
  ToeplitzWeights UniformWeights(Rule rule, PowerTable& powers, bool last_use,
                                 std::size_t capacity) const;

  static KernelForm::Basis BasisOf(Rule rule);

  std::vector<Rule> rules_;
  const Mesh* mesh_ = nullptr;
  // Non-uniform mesh: the weights of each rule, per order group.
  std::vector<std::vector<NonuniformProductWeights>> nonuniform_;
  // Uniform mesh: node_zero_[rule][group][n], (true weight - weight the convolution
  // applied) of node 0 at step n in units of the rule's local weight, tabulated with the
  // lags (ToeplitzWeights) rather than evaluated per step.
  std::vector<std::vector<std::vector<double>>> node_zero_;
  GroupedHistory history_;
  double h_ = 0.0;
  std::vector<Eigen::VectorXd> local_weight_;
  Eigen::VectorXd g0_;
};

// The same rule in nonuniform_weights.h's terms.
NonuniformProductWeights::Rule NonuniformRule(ProductIntegrationHistory::Rule rule);

}  // namespace frode

#endif  // FRODE_SOLVERS_SCHEMES_PRODUCT_INTEGRATION_HISTORY_H_
