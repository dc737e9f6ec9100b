#ifndef FRODE_SOLVERS_SCHEMES_PRODUCT_INTEGRATION_WEIGHTS_H_
#define FRODE_SOLVERS_SCHEMES_PRODUCT_INTEGRATION_WEIGHTS_H_

#include <cstddef>
#include <vector>

#include "frode/solvers/schemes/power_differences.h"

namespace frode {

// Weights of product integration of I^alpha g on a uniform mesh, shared by ABM and the
// product-integration schemes (Diethelm, Ford and Freed, Nonlinear Dyn. 29, 2002, eqs.
// (3.5)-(3.8); Garrappa, Mathematics 6(2), 2018, Sec. 3).
//
// Every weight is a difference of powers that cancels catastrophically when evaluated
// naively for large k; they are built from power_differences.h, accurate to a few ulps
// relative at every index.

// Rectangle (product Euler) weights, as lags: lag[k] = h^a / Gamma(a+1) (k^a - (k-1)^a),
// k = 1..capacity, so that I^a g(t_n) ~ sum_{j<n} lag[n-j] g_j. lag[0] = 0.
std::vector<double> RectangleLagWeights(double alpha, double h, std::size_t capacity);

// Trapezoidal (product trapezium) weights for the interior nodes, as lags:
// lag[k] = h^a / Gamma(a+2) ((k+1)^{a+1} - 2 k^{a+1} + (k-1)^{a+1}), k >= 1; lag[0] is the
// weight of the newest node, h^a / Gamma(a+2).
std::vector<double> TrapezoidLagWeights(double alpha, double h, std::size_t capacity);

// The trapezoidal weight of node 0 in I^a g(t_n), n >= 1, without the h^a / Gamma(a+2)
// factor: (n-1)^{a+1} - (n-1-a) n^a = PowerTangentGap(a, n, -1).
double TrapezoidFirstNodeWeight(double alpha, std::size_t n);

// The first-node weight minus the interior weight lag[n] a Toeplitz convolution gives
// node 0, without the h^a / Gamma(a+2) factor: -((n+1)^{a+1} - (n+1+a) n^a)
// = -PowerTangentGap(a, n, +1), n >= 1 (the hat's missing left half). Evaluated as one
// gap, not as the difference of the two weights.
double TrapezoidFirstNodeCorrection(double alpha, std::size_t n);

// One rule's weights on a uniform mesh as the Toeplitz history and its node-0 correction
// use them, built from one table of k^alpha shared by the rules of an order
// (PowerTable): every entry has the bits of the functions above, for about a third
// of their pow calls and none per step.
struct ToeplitzWeights {
  // lag[k], k = 0..capacity: the convolution's kernel, h^alpha / Gamma included.
  std::vector<double> lag;
  // node_zero[n], n = 0..capacity: true weight of node 0 at step n minus the lag the
  // convolution gave it, in units of the rule's local weight (empty: no correction).
  std::vector<double> node_zero;
};
// powers.max_index() >= capacity for the left rectangle and the trapezoid, capacity + 1 for
// the right rectangle (std::invalid_argument otherwise).
// Left rectangle: lag as RectangleLagWeights; node 0 is Toeplitz (node_zero empty).
ToeplitzWeights LeftRectangleWeights(const PowerTable& powers, double h, std::size_t capacity);
// Right rectangle: lag[k] = RectangleLagWeights' lag[k + 1] (node j < n weighs like the left
// rule's node j - 1); node 0's true weight is 0: node_zero[n] = -PowerDifference(alpha, n + 1).
ToeplitzWeights RightRectangleWeights(const PowerTable& powers, double h, std::size_t capacity);
// Trapezoid: lag as TrapezoidLagWeights, node_zero[n] = TrapezoidFirstNodeCorrection(alpha, n)
// (n >= 1; node_zero[0] = 0). node_zero is built in the table's storage (each k^a is
// overwritten once used): pass the table's last use with std::move, not a copy.
ToeplitzWeights TrapezoidWeights(PowerTable powers, double h, std::size_t capacity);

}  // namespace frode

#endif  // FRODE_SOLVERS_SCHEMES_PRODUCT_INTEGRATION_WEIGHTS_H_
