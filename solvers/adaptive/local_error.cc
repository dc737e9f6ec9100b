#include "frode/solvers/adaptive/local_error.h"

#include <algorithm>
#include <cmath>

namespace frode {

double LocalErrorEstimator::BudgetShare(const Mesh& mesh, std::size_t n, double alpha) {
  const double t0 = mesh.t(0);
  const double span = (mesh.grows() ? mesh.horizon() : mesh.points().back()) - t0;
  const double beta = BudgetExponent(alpha);
  const double x = mesh.t(n) - t0, tau = mesh.step(n);
  // x^{1-beta} - (x - tau)^{1-beta} = x^{1-beta} (1 - (1 - tau/x)^{1-beta}), without
  // subtracting two close powers when tau << x.
  const double gap = -std::expm1((1.0 - beta) * std::log1p(-std::min(tau / x, 1.0)));
  const double scale =
      kBudgetScale * std::tgamma(1.0 + alpha - beta) / (std::tgamma(2.0 - beta) * std::pow(span, alpha - beta));
  // Every step may spend kMinimumShare of the whole budget (scale span^{1-beta}): at a jump of
  // f (a delayed input switching on) the defect and Phi_n both shrink like tau, and without
  // this floor no step would pass.
  return scale * std::max(std::pow(x, 1.0 - beta) * gap, kMinimumShare * std::pow(span, 1.0 - beta));
}

void LocalErrorEstimator::Initialize(Rule rule, const Eigen::VectorXd& alpha,
                                     const Eigen::VectorXd& f0) {
  rule_ = rule;
  alpha_ = alpha;
  f_previous_ = f0;
  f_older_ = f0;
  accepted_ = 0;
}

void LocalErrorEstimator::Estimate(const Mesh& mesh, std::size_t n, const Eigen::VectorXd& f_n,
                                   Eigen::Ref<Eigen::VectorXd> out) const {
  const double tau = mesh.step(n);
  const bool quadratic = rule_ == Rule::kHat && accepted_ >= 1 && n >= 2;
  const double span = quadratic ? mesh.t(n) - mesh.t(n - 2) : 0.0;
  const double previous_tau = quadratic ? mesh.step(n - 1) : 0.0;
  // The integral over [t_{n-1}, t_n] of the next interpolation term (header comment).
  const double factor = quadratic                          ? -tau * tau * tau / 6.0
                        : rule_ == Rule::kLeftRectangle ? 0.5 * tau * tau
                                                        : -0.5 * tau * tau;
  double last_alpha = NAN, share = 0.0;
  for (Eigen::Index i = 0; i < f_n.size(); ++i) {
    if (alpha_[i] != last_alpha) {  // one share per run of equal orders
      last_alpha = alpha_[i];
      share = BudgetShare(mesh, n, last_alpha);
    }
    const double newest = (f_n[i] - f_previous_[i]) / tau;
    const double defect =
        quadratic ? factor * (newest - (f_previous_[i] - f_older_[i]) / previous_tau) / span
                  : factor * newest;
    out[i] = defect / share;
  }
}

void LocalErrorEstimator::Accept(const Eigen::VectorXd& f_n) {
  f_older_ = f_previous_;
  f_previous_ = f_n;
  ++accepted_;
}

void L1LocalErrorEstimator::Initialize(const Eigen::VectorXd& alpha, const Eigen::VectorXd& f0) {
  alpha_ = alpha;
  f0_ = f0;
}

void L1LocalErrorEstimator::Estimate(const Mesh& mesh, std::size_t n, const Eigen::MatrixXd& values,
                                     const Eigen::VectorXd& y_n,
                                     Eigen::Ref<Eigen::VectorXd> out) const {
  const double tau = mesh.step(n);
  const auto previous = values.col(static_cast<Eigen::Index>(n - 1));
  if (n == 1) {
    double last_alpha = NAN, power = 0.0, increment_factor = 0.0;
    for (Eigen::Index i = 0; i < y_n.size(); ++i) {
      const double a = alpha_[i];
      if (a != last_alpha) {  // one pow and two Gammas per run of equal orders
        last_alpha = a;
        power = std::pow(tau, a) / std::tgamma(a + 2.0);
        increment_factor = 1.0 - 1.0 / (std::tgamma(2.0 - a) * std::tgamma(a + 2.0));
      }
      out[i] = increment_factor * (y_n[i] - previous[i]) - a * power * f0_[i];
    }
    return;
  }
  const auto older = values.col(static_cast<Eigen::Index>(n - 2));
  const double previous_tau = mesh.step(n - 1), span = tau + previous_tau;
  for (Eigen::Index i = 0; i < y_n.size(); ++i) {
    const double c = alpha_[i] / (2.0 - alpha_[i]);
    const double divided = ((y_n[i] - previous[i]) / tau - (previous[i] - older[i]) / previous_tau) / span;
    // The computed y_n = y(t_n) + e adds c e tau / span to c tau^2 y[...]: solved for e.
    out[i] = c * tau * tau * divided / (1.0 + c * tau / span);
  }
}

}  // namespace frode
