#include "frode/solvers/schemes/abm.h"

#include <algorithm>

#include "frode/solvers/adaptive/local_error.h"
#include "frode/solvers/schemes/product_integration_history.h"

namespace frode {
namespace {

using Rule = ProductIntegrationHistory::Rule;
// The predictor is the left rectangle rule, the corrector the trapezoid rule, both over
// the one stored f history.
constexpr int kPredictor = 0;
constexpr int kCorrector = 1;

class AbmScheme final : public Scheme {
 public:
  SchemeType type() const override { return SchemeType::kAbm; }
  bool IsImplicit() const override { return false; }
  double ExpectedOrder(double alpha, Regularity) const override {
    return std::min(2.0, 1.0 + alpha);
  }
  // On any mesh: the predictor's error on the largest step, not the layer at t0, limits
  // the order, so grading leaves it at min(2, 1 + alpha) (docs/adaptive.md).
  bool Supports(const Problem&, const SolverOptions&, std::string*) const override { return true; }

  std::size_t EstimateBytes(const Problem& problem, std::size_t num_steps,
                            HistoryType history) const override {
    return ProductIntegrationHistory::EstimateBytes(problem.alpha, num_steps, history, 2) +
           8 * sizeof(double) * static_cast<std::size_t>(problem.dimension());
  }

  StepOutcome Initialize(const SchemeContext& context) override {
    context_ = context;
    std::string error;
    if (!history_.Initialize(context.problem->alpha, *context.mesh, context.options->history,
                             context.stats, {Rule::kLeftRectangle, Rule::kTrapezoid}, &error,
                             HistoryParametersOf(*context.options)))
      return {SolverStatus::kInvalidInput, error};
    const Eigen::VectorXd y0 = context.values->col(0);
    if (!context.rhs->Evaluate(context.mesh->t(0), y0, f_))
      return NonFiniteRhsOutcome(context.mesh->t(0), y0, f_, "initial evaluation f(t0, y0)");
    history_.Append(f_);
    if (context.options->adaptive)
      estimator_.Initialize(LocalErrorEstimator::Rule::kHat, context.problem->alpha, f_);
    return {};
  }

  StepOutcome Step(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n) override {
    const StepOutcome outcome = Compute(n);
    if (!outcome.ok()) return outcome;
    y_n = y_;
    AcceptStep(n);
    return {};
  }

  // Adaptive solves: the corrector's newest-interval quadrature error plus what using the
  // predicted value in the corrector cost, mu (f(t_n, y^P) - f(t_n, y_n)), the Milne-type
  // term that carries the predictor's order (docs/adaptive.md). Its power of the step is
  // the smaller of the two, min(alpha + 2, 2 alpha + 1).
  bool SupportsAdaptive() const override { return true; }
  double ErrorEstimateOrder(double alpha) const override {
    return std::min(LocalErrorEstimator::Order(LocalErrorEstimator::Rule::kHat, alpha), 2.0 * alpha + 1.0);
  }
  StepOutcome TryStep(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n,
                      Eigen::Ref<Eigen::VectorXd> error_estimate) override {
    const StepOutcome outcome = Compute(n);
    if (!outcome.ok()) return outcome;
    y_n = y_;
    estimator_.Estimate(*context_.mesh, n, f_, error_estimate);
    error_estimate += history_.LocalWeight(kCorrector).cwiseProduct(f_predicted_ - f_);
    return {};
  }
  void AcceptStep(std::size_t) override {
    history_.Append(f_);  // f(t_n, y_n), the final evaluation of PECE
    if (context_.options->adaptive) estimator_.Accept(f_);
  }

 private:
  // y_ and f_ = f(t_n, y_) for step n; stores nothing.
  StepOutcome Compute(std::size_t n) {
    const double t = context_.mesh->t(n);
    context_.problem->InitialTaylorPolynomial(t, taylor_);

    // Predictor (DFF 2002, eq. (3.8)): y^P = T(t_n) + sum_{j<n} b_{n-j} f_j.
    history_.Sum(kPredictor, predictor_sum_);
    y_ = taylor_ + predictor_sum_;
    if (!context_.rhs->Evaluate(t, y_, f_)) return NonFiniteRhsOutcome(t, y_, f_, "predictor");
    if (context_.options->adaptive) f_predicted_ = f_;

    // Corrector (eq. (3.7)): y = T(t_n) + sum_{j<n} a_{j,n} f_j + a_{n,n} f(t_n, y).
    history_.Sum(kCorrector, corrector_sum_);
    const Eigen::VectorXd& local = history_.LocalWeight(kCorrector);
    for (int k = 0; k < context_.options->corrector_iterations; ++k) {
      y_ = taylor_ + corrector_sum_ + local.cwiseProduct(f_);
      if (!context_.rhs->Evaluate(t, y_, f_)) return NonFiniteRhsOutcome(t, y_, f_, "corrector");
    }
    return {};
  }

  SchemeContext context_;
  ProductIntegrationHistory history_;
  LocalErrorEstimator estimator_;
  Eigen::VectorXd f_predicted_;
  Eigen::VectorXd f_, y_, taylor_, predictor_sum_, corrector_sum_;
};

}  // namespace

std::unique_ptr<Scheme> CreateAbmScheme() { return std::make_unique<AbmScheme>(); }

}  // namespace frode
