#include "frode/solvers/schemes/product_integration.h"

#include <algorithm>

#include "frode/solvers/adaptive/local_error.h"
#include "frode/solvers/schemes/implicit_step.h"
#include "frode/solvers/schemes/product_integration_history.h"

namespace frode {
namespace {

using Rule = ProductIntegrationHistory::Rule;

// One lower-order term c D^beta y_i of a multi-term equation. Applying I^alpha to
// sum_k c_k D^{beta_k} y = f gives (Garrappa's MT_FDE_PI codes; Diethelm, "The Analysis of
// Fractional Differential Equations", Springer 2010, Sec. 8.2)
//   c_0 (y - T_alpha) + sum_{k>0} c_k I^{alpha - beta_k} (y - T_{beta_k}) = I^alpha f,
// so each term is a product-integration history of y - T_{beta_k} with order alpha - beta_k.
struct LowerTerm {
  int component;
  double order;        // beta_k
  double coefficient;  // c_k
};

// One class for the three rules: they differ only in the quadrature and in whether the
// local term makes the step implicit.
class ProductIntegrationScheme final : public Scheme {
 public:
  ProductIntegrationScheme(SchemeType type, Rule rule) : type_(type), rule_(rule) {}

  SchemeType type() const override { return type_; }
  bool IsImplicit() const override { return rule_ != Rule::kLeftRectangle; }
  bool SupportsMultiTerm() const override { return IsImplicit(); }
  double ExpectedOrder(double alpha, Regularity regularity) const override {
    if (rule_ != Rule::kTrapezoid) return 1.0;
    // The rules integrate f(t, y(t)) against the kernel: f's smoothness sets the order.
    return regularity == Regularity::kSingular ? std::min(2.0, 1.0 + alpha) : 2.0;
  }
  // Graded mesh t_n = t0 + (T - t0)(n/N)^r: the quadrature error of f ~ t^alpha summed over
  // the steps is N^{-r(1+alpha)} sum_j j^{r(1+alpha)-3} for the trapezoid, so the order is
  // min(2, r (1 + alpha)) (docs/adaptive.md); the rectangles stay at 1.
  double ExpectedOrder(double alpha, Regularity regularity, double grading) const override {
    if (rule_ != Rule::kTrapezoid || regularity != Regularity::kSingular)
      return ExpectedOrder(alpha, regularity);
    return std::min(2.0, grading * (1.0 + alpha));
  }
  // Every rule has closed-form weights on any mesh (nonuniform_weights.h).
  bool Supports(const Problem&, const SolverOptions&, std::string*) const override { return true; }

  std::size_t EstimateBytes(const Problem& problem, std::size_t num_steps,
                            HistoryType history) const override {
    std::size_t bytes =
        ProductIntegrationHistory::EstimateBytes(problem.alpha, num_steps, history, 1) +
        8 * sizeof(double) * static_cast<std::size_t>(problem.dimension());
    const Eigen::VectorXd term_orders = LowerTermOrders(problem);
    if (term_orders.size() > 0)
      bytes += ProductIntegrationHistory::EstimateBytes(term_orders, num_steps, history, 1);
    return bytes;
  }

  StepOutcome Initialize(const SchemeContext& context) override {
    context_ = context;
    const Problem& problem = *context.problem;
    std::string error;
    if (!f_history_.Initialize(problem.alpha, *context.mesh, context.options->history,
                               context.stats, {rule_}, &error,
                               HistoryParametersOf(*context.options)))
      return {SolverStatus::kInvalidInput, error};

    // Multi-term equations: one y history per lower-order term, and the leading coefficient.
    terms_.clear();
    leading_ = Eigen::VectorXd::Ones(problem.dimension());
    for (int i = 0; i < static_cast<int>(problem.multi_term.size()); ++i) {
      const MultiTermEquation& eq = problem.multi_term[i];
      leading_[i] = eq.coefficients[0];
      for (std::size_t k = 1; k < eq.orders.size(); ++k)
        terms_.push_back({i, eq.orders[k], eq.coefficients[k]});
    }
    if (!terms_.empty()) {
      if (!term_history_.Initialize(LowerTermOrders(problem), *context.mesh,
                                    context.options->history, context.stats, {rule_}, &error,
                                    HistoryParametersOf(*context.options)))
        return {SolverStatus::kInvalidInput, error};
      term_values_.resize(static_cast<Eigen::Index>(terms_.size()));
      AppendTermValues(context.mesh->t(0), context.values->col(0));
    }

    if (IsImplicit()) implicit_.Initialize(context);
    // With one initial value per component (every alpha_i <= 1) the Taylor term is y_0 at
    // every t: kept once instead of re-evaluated per step and component (10^4 for heat).
    constant_taylor_ = std::all_of(problem.initial_conditions.begin(),
                                   problem.initial_conditions.end(),
                                   [](const Eigen::VectorXd& ic) { return ic.size() == 1; });
    if (constant_taylor_) problem.InitialTaylorPolynomial(context.mesh->t(0), taylor_);
    const Eigen::VectorXd y0 = context.values->col(0);
    if (!context.rhs->Evaluate(context.mesh->t(0), y0, f_))
      return NonFiniteRhsOutcome(context.mesh->t(0), y0, f_, "initial evaluation f(t0, y0)");
    f_history_.Append(f_);
    if (context.options->adaptive) estimator_.Initialize(NonuniformRule(rule_), problem.alpha, f_);
    return {};
  }

  StepOutcome Step(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n) override {
    const StepOutcome outcome = Compute(n);
    if (!outcome.ok()) return outcome;
    y_n = y_;
    AcceptStep(n);
    return {};
  }

  // Adaptive solves (single-term equations): the step without storing it, and the
  // newest-interval quadrature error (adaptive/local_error.h).
  bool SupportsAdaptive() const override { return true; }
  double ErrorEstimateOrder(double alpha) const override {
    return LocalErrorEstimator::Order(NonuniformRule(rule_), alpha);
  }
  StepOutcome TryStep(std::size_t n, Eigen::Ref<Eigen::VectorXd> y_n,
                      Eigen::Ref<Eigen::VectorXd> error_estimate) override {
    const StepOutcome outcome = Compute(n);
    if (!outcome.ok()) return outcome;
    y_n = y_;
    estimator_.Estimate(*context_.mesh, n, f_, error_estimate);
    return {};
  }
  void AcceptStep(std::size_t n) override {
    f_history_.Append(f_);
    if (!terms_.empty()) AppendTermValues(context_.mesh->t(n), y_);
    if (context_.options->adaptive) estimator_.Accept(f_);
  }

 private:
  // y_ and f_ = f(t_n, y_) for step n; stores nothing.
  StepOutcome Compute(std::size_t n) {
    const double t = context_.mesh->t(n);
    const Problem& problem = *context_.problem;
    if (constant_taylor_) {
      c_ = taylor_;
    } else {
      problem.InitialTaylorPolynomial(t, c_);
    }
    f_history_.Sum(0, sum_);
    const Eigen::VectorXd* mu = &f_history_.LocalWeight(0);
    if (terms_.empty()) {
      c_ += sum_;  // y_n = c + mu ∘ f(t_n, y_n)
    } else {
      // c_0 (y - T) + sum_k c_k [H_k + w_k (y - T_k)] = H + w f   is solved as
      // y - (w / A) f = B / A,  A = c_0 + sum_k c_k w_k,  B = c_0 T + sum_k c_k (w_k T_k - H_k) + H.
      term_history_.Sum(0, term_sum_);
      const Eigen::VectorXd& term_weight = term_history_.LocalWeight(0);
      scale_ = leading_;
      c_ = leading_.cwiseProduct(c_) + sum_;
      for (std::size_t k = 0; k < terms_.size(); ++k) {
        const LowerTerm& term = terms_[k];
        const double taylor = problem.InitialTaylorPolynomial(term.component, term.order, t);
        scale_[term.component] += term.coefficient * term_weight[k];
        c_[term.component] += term.coefficient * (term_weight[k] * taylor - term_sum_[k]);
      }
      c_ = c_.cwiseQuotient(scale_);
      scaled_mu_ = mu->cwiseQuotient(scale_);
      mu = &scaled_mu_;
    }
    if (IsImplicit()) {
      y_ = context_.values->col(static_cast<Eigen::Index>(n - 1));  // guess: the last value
      const StepOutcome outcome = implicit_.Solve(t, *mu, c_, y_, &f_);
      if (!outcome.ok()) return outcome;
    } else {
      y_ = c_;
      if (!context_.rhs->Evaluate(t, y_, f_)) return NonFiniteRhsOutcome(t, y_, f_, "step");
    }
    return {};
  }

  static Eigen::VectorXd LowerTermOrders(const Problem& problem) {
    std::vector<double> orders;
    for (int i = 0; i < static_cast<int>(problem.multi_term.size()); ++i) {
      const MultiTermEquation& eq = problem.multi_term[i];
      for (std::size_t k = 1; k < eq.orders.size(); ++k) orders.push_back(problem.alpha[i] - eq.orders[k]);
    }
    return Eigen::Map<const Eigen::VectorXd>(orders.data(), static_cast<Eigen::Index>(orders.size()));
  }

  // Stores y_i - T_{beta_k}(t) for every lower-order term.
  void AppendTermValues(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
    for (std::size_t k = 0; k < terms_.size(); ++k) {
      const LowerTerm& term = terms_[k];
      term_values_[k] =
          y[term.component] - context_.problem->InitialTaylorPolynomial(term.component, term.order, t);
    }
    term_history_.Append(term_values_);
  }

  SchemeType type_;
  Rule rule_;
  SchemeContext context_;
  ProductIntegrationHistory f_history_;
  ProductIntegrationHistory term_history_;
  std::vector<LowerTerm> terms_;
  ImplicitStep implicit_;
  LocalErrorEstimator estimator_;
  Eigen::VectorXd leading_, scale_, scaled_mu_, term_values_, term_sum_;
  Eigen::VectorXd f_, y_, c_, sum_;
  bool constant_taylor_ = false;
  Eigen::VectorXd taylor_;  // the Taylor term when constant_taylor_
};

}  // namespace

std::unique_ptr<Scheme> CreatePi1ExplicitScheme() {
  return std::make_unique<ProductIntegrationScheme>(SchemeType::kPi1Explicit, Rule::kLeftRectangle);
}
std::unique_ptr<Scheme> CreatePi1ImplicitScheme() {
  return std::make_unique<ProductIntegrationScheme>(SchemeType::kPi1Implicit, Rule::kRightRectangle);
}
std::unique_ptr<Scheme> CreatePi2ImplicitScheme() {
  return std::make_unique<ProductIntegrationScheme>(SchemeType::kPi2Implicit, Rule::kTrapezoid);
}

}  // namespace frode
