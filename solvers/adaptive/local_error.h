#ifndef FRODE_SOLVERS_ADAPTIVE_LOCAL_ERROR_H_
#define FRODE_SOLVERS_ADAPTIVE_LOCAL_ERROR_H_

#include <algorithm>
#include <cstddef>

#include <Eigen/Core>

#include "frode/solvers/mesh.h"
#include "frode/solvers/schemes/nonuniform_weights.h"

namespace frode {

// The local error estimate of the product rules in adaptive solves (docs/adaptive.md,
// "Error control"), as the share of the tolerance the newest interval may spend on the
// global error. The rule integrates the kernel against an interpolant of f, so the error
// of y at any later t is sum_j (t - s_j)^{a-1} / Gamma(a) d_j, with d_j the integral of the
// interpolation defect over interval j. Its principal term, from divided differences of
// the f values the scheme has already computed (no extra evaluation of f), is
//
//   left rectangle   +tau^2 / 2 f[t_{n-1}, t_n]
//   right rectangle  -tau^2 / 2 f[t_{n-1}, t_n]
//   hat              -tau^3 / 6 f[t_{n-2}, t_{n-1}, t_n]
//
// (integrals of f - f_{n-1}, f - f_n, and of the quadratic through three points minus the
// linear interpolant). If every interval keeps |d_j| <= tol Phi_j with Phi_j the integral
// of the budget phi(s) = c (s - t0)^{-beta} over it, and c chosen so that
// I^a phi (T) = 1, the error at every t <= T is at most tol I^a phi (t) <= tol: error per
// unit step, with the kernel's mass in place of the step's length (for a = 1 it is the
// ODE codes' EPUS). The estimate is d_n / Phi_n, of power 2 in the step for the hat, 1 for
// the rectangles. beta = min(a, 1/2) (BudgetExponent): for a <= 1/2, I^a phi is 1 at every
// t (the bound is tight all along); above, it grows to 1 at T, and beta stays away from
// a -> 1, where c (s - t0)^{-a} would put the whole budget at t0. At n = 1 the hat has no
// t_{-1}; it takes the right rectangle's first-order term there, an overestimate that
// keeps the first step safe.
class LocalErrorEstimator {
 public:
  using Rule = NonuniformProductWeights::Rule;

  // alpha: the order of every component; f0 = f(t0, y0).
  void Initialize(Rule rule, const Eigen::VectorXd& alpha, const Eigen::VectorXd& f0);
  // The estimate for step n with f_n = f(t_n, y_n), into out.
  void Estimate(const Mesh& mesh, std::size_t n, const Eigen::VectorXd& f_n,
                Eigen::Ref<Eigen::VectorXd> out) const;
  // Step n was accepted with f_n.
  void Accept(const Eigen::VectorXd& f_n);
  // The power of the step in the estimate.
  static double Order(Rule rule, double) { return rule == Rule::kHat ? 2.0 : 1.0; }
  // beta of the budget c (s - t0)^{-beta} for order alpha, and kBudgetScale Phi_n, its
  // integral over step n of `mesh` (whose span is [t0, horizon()] for a growing mesh).
  static double BudgetExponent(double alpha) { return std::min(alpha, 0.5); }
  // The bound above counts every defect at full kernel weight; the equation's damping
  // (relaxation forgets early errors) makes the error a fraction of it: measured 0.15-0.9
  // of the tolerance for the max error and 0.03-0.2 at T on relaxation, T = 10. The budget
  // is therefore kBudgetScale times the tolerance, calibrated once so that both lie within
  // [tol/10, 10 tol] there (docs/adaptive.md, "Error control"); where nothing damps, the
  // max error may reach ~kBudgetScale tol.
  static constexpr double kBudgetScale = 4.0;
  // The smallest share of the whole budget a step gets. Where f jumps, the defect of a step
  // across the jump is ~ tau times the jump, like Phi_n, so the estimate would not fall as
  // the step shrinks; with this floor the step shrinks until its defect is 1e-7 of the
  // budget. Over the default max_steps = 10^5 the floors add up to at most 1 % of it.
  static constexpr double kMinimumShare = 1e-7;
  static double BudgetShare(const Mesh& mesh, std::size_t n, double alpha);

 private:
  Rule rule_ = Rule::kHat;
  Eigen::VectorXd alpha_;
  Eigen::VectorXd f_previous_, f_older_;  // f_{n-1}, f_{n-2}
  std::size_t accepted_ = 0;               // steps accepted so far (n - 1 at step n)
};

// The local error estimate of the L1 scheme (schemes/l1.h) in adaptive solves
// (docs/adaptive.md, "l1 on adaptive meshes"). L1 replaces y by its linear interpolant
// Pi y on every interval; its truncation error at t_n is (integrating by parts, y - Pi y
// vanishing at the nodes; Stynes, O'Riordan and Gracia, SIAM J. Numer. Anal. 55, 2017,
// Lemma 5.2; Liao, Li and Zhang, SIAM J. Numer. Anal. 56, 2018, Sec. 3 on any mesh)
//
//   r_n = -(a / Gamma(1-a)) sum_j integral_{I_j} (t_n - s)^{-a-1} (y - Pi y)(s) ds.
//
// On the newest interval, y - Pi y ~ -(y''/2)(s - t_{n-1})(t_n - s) gives the principal
// term r_n ~ a tau^{2-a} y'' / (2 Gamma(3-a)); the step's error in y is
// 1/d_{n,n} = tau^a Gamma(2-a) times that:
//
//   e_n = c tau^2 y[t_{n-2}, t_{n-1}, t_n],   c = a / (2 - a)   (n >= 2; y'' = 2 y[...]),
//
// backward Euler's tau^2 y''/2 at a = 1. The divided difference is of the computed y_n =
// y(t_n) + e_n, whose own error adds c e_n tau / (t_n - t_{n-2}) to it (a 1.5x overestimate
// for backward Euler on equal steps), so the estimate is that expression divided by
// 1 + c tau / (t_n - t_{n-2}). At n = 1 there is no t_{-1}: the estimate is the
// difference to the product trapezoid step over the same interval,
// e_1 = (y_1 - y_0) - tau^a (a f_0 + f_1) / Gamma(a+2) with f_1 = (y_1 - y_0) / (tau^a
// Gamma(2-a)) from L1's own equation, which is L1's exact first-step error for
// y = y0 + c t^a (the layer of Caputo solutions) and tau^2 y''/2 at a = 1.
class L1LocalErrorEstimator {
 public:
  // alpha: the order of every component (0 < alpha <= 1); f0 = f(t0, y0).
  void Initialize(const Eigen::VectorXd& alpha, const Eigen::VectorXd& f0);
  // The estimate for the trial y_n of step n, from the accepted y_{n-1} and (n >= 2)
  // y_{n-2} in values' columns n - 1 and n - 2.
  void Estimate(const Mesh& mesh, std::size_t n, const Eigen::MatrixXd& values,
                const Eigen::VectorXd& y_n, Eigen::Ref<Eigen::VectorXd> out) const;
  // The power of the step in the estimate (n >= 2).
  static constexpr double kOrder = 2.0;

 private:
  Eigen::VectorXd alpha_, f0_;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_ADAPTIVE_LOCAL_ERROR_H_
