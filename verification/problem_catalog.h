#ifndef FRODE_VERIFICATION_PROBLEM_CATALOG_H_
#define FRODE_VERIFICATION_PROBLEM_CATALOG_H_

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/problem.h"
#include "frode/solvers/regularity.h"

namespace frode {

// The exact solution on a time grid, walked in pieces in increasing t: column j of
// `values` (dimension x count) becomes exact(t[j]) for j < count.
using ExactOnGrid =
    std::function<void(const double* t, std::size_t count, Eigen::Ref<Eigen::MatrixXd> values)>;

// A problem with a known exact solution: the same objects drive the tests, `frode solve`
// and `frode verify`.
struct CatalogProblem {
  Problem problem;
  std::function<Eigen::VectorXd(double t)> exact;
  // Makes an ExactOnGrid for `exact`, at a fraction of the cost per point for the
  // Mittag-Leffler solutions (one evaluator per parameter set, the real-axis series, no
  // VectorXd per point; the grid error of `frode solve`, issue 21). Its values are, bit
  // for bit, those of `exact` evaluating the same times in the same order on a thread that
  // has not evaluated these Mittag-Leffler functions before. (An evaluator's values depend
  // on its history in one way only: after its first two certified fallbacks it tries the
  // multiprecision series before the extended contour, docs/mittag-leffler.md, so near
  // zeros of an oscillating E a value can differ in its last bits between a fresh
  // evaluator and a used one.) Each function it makes keeps its own evaluators: use one
  // per thread; any number may run at once, beside `exact`, on other threads (the
  // catalog's exact solutions share no mutable state). Set for every problem
  // MakeCatalogProblem makes (by MakeRelaxation and MakeHeat for theirs); empty elsewhere
  // (problem files, whose exact solutions are not thread-safe): MakeExactOnGrid then
  // falls back to `exact` point by point.
  std::function<ExactOnGrid()> exact_on_grid;
  Regularity regularity = Regularity::kSmooth;
  std::string description;
};

// D^alpha y = lambda y, y(0) = y0 (and y'(0) = dy0 when alpha > 1), 0 < alpha <= 2.
// Exact: y(t) = E_alpha(lambda t^alpha) y0 + t E_{alpha,2}(lambda t^alpha) dy0.
// Regularity: singular (y - y0 ~ t^alpha).
CatalogProblem MakeRelaxation(double alpha, double lambda, double y0, double dy0, double T);

// The nonlinear benchmark of Diethelm, Ford and Freed (Numer. Algorithms 36, 2004, eq. (5.1)):
//   D^a y = 40320/Gamma(9-a) t^{8-a} - 3 Gamma(5+a/2)/Gamma(5-a/2) t^{4-a/2}
//           + 9/4 Gamma(a+1) + (3/2 t^{a/2} - t^4)^3 - y^{3/2},   y(0) = 0, 0 < a < 1,
// with exact solution y = t^8 - 3 t^{4+a/2} + 9/4 t^a. Regularity: singular y (the t^a
// term), smooth f(t, y(t)) = D^a y (powers t^{8-a}, t^{4-a/2} and a constant).
CatalogProblem MakeDiethelm(double alpha, double T);

// A forced nonlinear problem with the polynomial solution y = t^3, for any 0 < alpha < 2:
//   D^a y = 6/Gamma(4-a) t^{3-a} + t^6 - y^2,   y(0) = 0 (and y'(0) = 0 if a > 1).
// Regularity: smooth (y and D^a y = 6/Gamma(4-a) t^{3-a} have integrable second derivatives).
CatalogProblem MakePolynomial(double alpha, double T);

// Bagley-Torvik: y'' + a D^{3/2} y + b y = f(t), y(0) = y'(0) = 0, with f chosen so that
// the exact solution is y = t^{7/2}: f = 35/4 t^{3/2} + a Gamma(9/2)/2 t^2 + b t^{7/2} (the
// construction of Diethelm and Ford, BIT 42, 2002, with a non-polynomial y, which the
// trapezoidal scheme would otherwise integrate exactly).
// A multi-term equation {orders {2, 3/2}, coefficients {1, a}}, with b y in f. Smooth.
CatalogProblem MakeBagleyTorvik(double a, double b, double T);

// The shape of the FOGPSS closed loop (../shared/paper/NOTES.md, form A):
//   eps y' + D^alpha y + delta y = f(t),  y(0) = 0, with exact solution y = t^3.
// A multi-term equation {orders {1, alpha}, coefficients {eps, 1}}. Regularity: smooth.
CatalogProblem MakeFirstOrderPlusFractional(double eps, double alpha, double delta, double T);

// D^alpha y = A y, y(0) = y0, with the non-normal 3x3 matrix
//   A = [[-1, 4, 0], [0, -2, 4], [0, 0, -3]] (scaled by `scale`),
// exact y(t) = E_alpha(A t^alpha) y0 by the matrix Mittag-Leffler function (Schur-Parlett).
// 0 < alpha <= 1 (y'(0) = 0 otherwise). Regularity: singular.
CatalogProblem MakeLinearSystem(double alpha, double scale, double T);

// The time-fractional heat equation D^alpha u = u_xx on (0, 1), u(0) = u(1) = 0,
// u(x, 0) = sin(pi x), by second-order finite differences on nx interior points, with a
// sparse (tridiagonal) Jacobian. sin(pi x_i) is an eigenvector of the discrete Laplacian
// with eigenvalue -lambda_h, lambda_h = 4/dx^2 sin^2(pi dx/2), so the semi-discrete system
// has the exact solution E_alpha(-lambda_h t^alpha) sin(pi x_i): `exact` is that, and the
// time error is measured alone. The PDE's own solution E_alpha(-pi^2 t^alpha) sin(pi x)
// differs by the space error, O(dx^2), reported by HeatSpaceError. Regularity: singular.
CatalogProblem MakeHeat(double alpha, int nx, double T);
double HeatSpaceError(double alpha, int nx, double t);

// A two-component nonlinear multi-order system with exact solution y1 = t^2, y2 = t^3:
//   D^{a1} y1 = 2/Gamma(3-a1) t^{2-a1} + y2 - t^3,
//   D^{a2} y2 = 6/Gamma(4-a2) t^{3-a2} + y1^2 - t^4,   y1(0) = y2(0) = 0 (y2'(0) = 0 if a2 > 1).
// Regularity: smooth.
CatalogProblem MakeMultiOrderPolynomial(double alpha1, double alpha2, double T);

// The parameters a user can set on a catalog problem (CLI flags, config files). Each
// problem reads the ones it needs and rejects values it cannot take.
struct ProblemParameters {
  std::vector<double> alpha;    // one order, or one per component (multi-order)
  double lambda = -1.0;         // relaxation rate
  std::vector<double> y0;       // y(0) per component; empty = the problem's default
  std::optional<double> dy0;    // y'(0), only for orders > 1
  double T = 1.0;
  int nx = 100;                 // heat: interior grid points
  double scale = 1.0;           // linear-system: A is multiplied by this
};

// problem.exact_on_grid() where it is set, otherwise `exact` point by point (for the
// calling thread only). Needs problem.exact.
ExactOnGrid MakeExactOnGrid(const CatalogProblem& problem);

// Names accepted by MakeCatalogProblem, in the order `frode solve --help` lists them.
std::vector<std::string> CatalogProblemNames();

// Builds a catalog problem by name, or returns nullopt and names the bad parameter.
std::optional<CatalogProblem> MakeCatalogProblem(const std::string& name,
                                                 const ProblemParameters& parameters,
                                                 std::string* error);

}  // namespace frode

#endif  // FRODE_VERIFICATION_PROBLEM_CATALOG_H_
