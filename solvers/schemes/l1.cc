#include "frode/solvers/schemes/l1.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "frode/solvers/adaptive/local_error.h"
#include "frode/solvers/history/grouped_history.h"
#include "frode/solvers/schemes/implicit_step.h"
#include "frode/solvers/schemes/power_differences.h"

namespace frode {
namespace {

class L1Scheme final : public Scheme {
 public:
  SchemeType type() const override { return SchemeType::kL1; }
  bool IsImplicit() const override { return true; }
  double ExpectedOrder(double alpha, Regularity regularity) const override {
    return regularity == Regularity::kSmooth ? 2.0 - alpha : std::min(1.0, 2.0 - alpha);
  }
  double ExpectedOrder(double alpha, Regularity regularity, double grading) const override {
    if (regularity == Regularity::kSmooth || grading == 1.0) return ExpectedOrder(alpha, regularity);
    return std::min(grading * alpha, 2.0 - alpha);
  }

  bool Supports(const Problem& problem, const SolverOptions& options,
                std::string* why) const override {
    for (int i = 0; i < problem.dimension(); ++i) {
      if (problem.alpha[i] > 1.0) {
        std::ostringstream msg;
        msg << "scheme 'l1' needs orders 0 < alpha <= 1; component " << i << " has alpha = "
            << problem.alpha[i] << " (use pi2-implicit or a flmm scheme)";
        if (why) *why = msg.str();
        return false;
      }
    }
    return true;  // any mesh: the weights below are closed-form
  }

  std::size_t EstimateBytes(const Problem& problem, std::size_t num_steps,
                            HistoryType history) const override {
    return GroupedHistory::EstimateBytes(history, problem.alpha, num_steps, 1) +
           8 * sizeof(double) * static_cast<std::size_t>(problem.dimension());
  }

  StepOutcome Initialize(const SchemeContext& context) override {
    context_ = context;
    const Mesh& mesh = *context.mesh;
    const Eigen::VectorXd& alpha = context.problem->alpha;
    std::string error;
    // History entry m holds the increment y_{m+1} - y_m; at step n the sum runs over the
    // n - 1 increments before the newest, so W(n', m) = d_{n'+1, m+1}.
    const bool ok = history_.Initialize(
        context.options->history, mesh, alpha, mesh.reserved_steps(),
        [&](double a) {
          std::vector<HistoryKernel> kernels(1);
          const double scale = 1.0 / std::tgamma(2.0 - a);
          // d_{n,j} = (1/Gamma(1-a)) integral_{t_{j-1}}^{t_j} (t_n - s)^{-a} ds / tau_j, with
          // entry m = j - 1 summed at size n - 1: the quotient basis, evaluated one step on.
          // 1/Gamma(1-a) is 0 at a = 1 (tgamma(0) = inf), where the far weights vanish too.
          KernelForm& form = kernels[0].form;
          form.basis = KernelForm::Basis::kLeftIntervalAverage;
          form.exponent = -a;
          form.scale = 1.0 / std::tgamma(1.0 - a);
          form.evaluation_shift = 1;
          if (mesh.is_uniform()) {
            const double h = mesh.uniform_step();
            std::vector<double>& lag = kernels[0].lag;
            lag.assign(mesh.num_steps() + 1, 0.0);
            for (std::size_t k = 1; k <= mesh.num_steps(); ++k)
              lag[k] = scale * std::pow(h, -a) * PowerDifference(1.0 - a, k + 1.0);
          } else {
            kernels[0].weight = [&mesh, a, scale](std::size_t n_prev, std::size_t m) {
              const std::size_t n = n_prev + 1, j = m + 1;
              const double tn = mesh.t(n);
              const double tau = mesh.step(j);
              return scale * PowerIncrement(1.0 - a, tn - mesh.t(j), tau) / tau;
            };
          }
          return kernels;
        },
        context.stats, &error, HistoryParametersOf(*context.options));
    if (!ok) return {SolverStatus::kInvalidInput, error};
    implicit_.Initialize(context);
    mu_.resize(alpha.size());
    if (context.options->adaptive) {
      const Eigen::VectorXd y0 = context.values->col(0);
      Eigen::VectorXd f0;
      if (!context.rhs->Evaluate(mesh.t(0), y0, f0))
        return NonFiniteRhsOutcome(mesh.t(0), y0, f0, "initial evaluation f(t0, y0)");
      estimator_.Initialize(alpha, f0);
    }
    return {};
  }

  StepOutcome Step(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n) override {
    const StepOutcome outcome = Compute(n);
    if (!outcome.ok()) return outcome;
    y_n = y_;
    AcceptStep(n);
    return {};
  }

  // Adaptive solves: the step without storing its increment, and the principal term of
  // L1's error on the newest interval (adaptive/local_error.h).
  bool SupportsAdaptive() const override { return true; }
  double ErrorEstimateOrder(double) const override { return L1LocalErrorEstimator::kOrder; }
  StepOutcome TryStep(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n,
                      Eigen::Ref<Eigen::VectorXd> error_estimate) override {
    const StepOutcome outcome = Compute(n);
    if (!outcome.ok()) return outcome;
    y_n = y_;
    estimator_.Estimate(*context_.mesh, n, context_.values->all(), y_, error_estimate);
    return {};
  }
  // The history holds the increments of steps 1 .. N - 1 (the last one is never summed);
  // a growing mesh reserves its max_steps.
  void AcceptStep(std::size_t n) override {
    if (n < context_.mesh->reserved_steps()) history_.Append(y_ - previous_);
  }

 private:
  // y_ for step n at the mesh's current t_n; stores nothing.
  StepOutcome Compute(std::size_t n) {
    const Mesh& mesh = *context_.mesh;
    const double t = mesh.t(n), tau = mesh.step(n);
    previous_ = context_.values->col(static_cast<Eigen::Index>(n - 1));

    // d_{n,n} (y_n - y_{n-1}) + H_n = f(t_n, y_n)  <=>  y_n - mu f = y_{n-1} - mu H_n,
    // mu = 1 / d_{n,n} = tau_n^a Gamma(2 - a).
    history_.Sum(0, sum_);
    // One pow per order group, not per component (heat has 10^4 components).
    for (const OrderGroup& group : history_.groups()) {
      const double mu = std::pow(tau, group.alpha) * std::tgamma(2.0 - group.alpha);
      for (int i : group.components) mu_[i] = mu;
    }
    c_ = previous_ - mu_.cwiseProduct(sum_);
    y_ = previous_;
    return implicit_.Solve(t, mu_, c_, y_);
  }

  SchemeContext context_;
  GroupedHistory history_;
  ImplicitStep implicit_;
  L1LocalErrorEstimator estimator_;
  Eigen::VectorXd previous_, sum_, mu_, c_, y_;
};

}  // namespace

std::unique_ptr<Scheme> CreateL1Scheme() { return std::make_unique<L1Scheme>(); }

}  // namespace frode
