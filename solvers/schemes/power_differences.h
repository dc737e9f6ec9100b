#ifndef FRODE_SOLVERS_SCHEMES_POWER_DIFFERENCES_H_
#define FRODE_SOLVERS_SCHEMES_POWER_DIFFERENCES_H_

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace frode {

// Differences of powers from which every product-integration, ABM and L1 weight is built,
// evaluated without cancellation. Written naively they lose digits in proportion to the
// index: k^p - (k-1)^p loses ~log10 k digits, and the second-order forms below lose
// ~2 log10 k digits (m^{a+1} - (m-a)(m+1)^a at m = 2^18, a = 0.6, keeps 4 digits in
// double: issue 22). Each function is accurate to a few ulps relative, for every
// integer-valued index k >= 1 (tested against MPFR up to 2^24) and the stated exponents;
// docs/schemes.md ("Weights without cancellation") derives the bounds.

// k^p - (k-1)^p for k >= 1 and p in [0, 2] (the tested range): -k^p expm1(p log1p(-1/k)).
// No term of the form cancels, so the error is ~4 ulps (pow, log1p, the product and expm1, whose
// condition number |z e^z / expm1(z)| is <= 1 for z <= 0). The exponent is taken as given:
// a caller passing 1 - alpha rounds it once (exactly for alpha >= 1/2), a backward error
// below the representation error of alpha itself.
double PowerDifference(double p, double k);

// (b + tau)^p - b^p for b >= 0, tau > 0, p in [0, 1]: b^p expm1(p log1p(tau / b)), the
// same form on a non-uniform mesh (l1 on a graded mesh). The step is passed rather than
// b + tau: near t0 on a graded mesh (t_n - t_{j-1}) - (t_n - t_j) would lose
// ~eps t_n / tau_j relative (3e-7 for the first step at grading 3, N = 1200).
double PowerIncrement(double p, double b, double tau);

// The gap between k^{a+1} at k + s, s = +1 or -1, and its tangent at k:
//
//   G(a, k, s) = (k + s)^{a+1} - k^{a+1} - (a + 1) s k^a = k^{a+1} R(a, s / k),
//   R(a, y) = (1 + y)^{1+a} - 1 - (1 + a) y,      a in (0, 2], k >= 1,
//
// positive for every k >= 1 (strict convexity). The product-trapezoid weights are these
// gaps: the first-node weight (k-1)^{a+1} - (k-1-a) k^a is G(a, k, -1), the interior
// second difference is G(a, k, +1) + G(a, k, -1). Taking a rather than p = 1 + a keeps the
// small-a weights exact: 1 + a rounds a by eps / (2a) relative.
//
// For k >= 8, R is the binomial series sum_{i>=2} C(1+a, i) s^i k^{-i}, whose terms fall
// by a factor <= 1/8 each: the leading term dominates and ~3 ulps remain. For k < 8 it is
// (1 + y) expm1(a log1p(y)) - a y in long double, whose terms exceed R by at most 31
// (at a -> 0, k = 7; docs/schemes.md): ~0.05 ulp of double on x86-64 (x87 long double;
// where long double is double, the bound is ~30 ulps for these seven indices).
double PowerTangentGap(double a, double k, int s);

// The same gap at a real base point x >= 0 and a real increment tau >= -x, for
// non-uniform meshes (docs/adaptive.md, "Product-integration weights on any mesh"):
//
//   (x + tau)^{a+1} - x^{a+1} - (a + 1) tau x^a = x^{a+1} R(a, tau / x),   x > 0,
//
// and tau^{a+1} at x = 0. The same two branches as PowerTangentGap (the series for
// |tau / x| <= 1/8, the long-double closed form elsewhere), so PowerTangentGap(a, k, s)
// == PowerGap(a, k, s) bit for bit; the closed form is cancellation-free also for
// tau / x >> 1, where (1 + y) expm1(a log1p y) dominates a y.
double PowerGap(double a, double x, double tau);

// (k+1)^{a+1} - 2 k^{a+1} + (k-1)^{a+1} = G(a, k, +1) + G(a, k, -1) for k >= 1,
// a in (0, 2]: a sum of two positive terms, so it cancels at no k.
double PowerSecondDifference(double a, double k);

// What the uniform-mesh weights need that depends on a alone or on k alone: k^a =
// std::pow(k, a) for the integers k = 0..max_index, and the binomial coefficients
// C(1+a, i) of the gap series. The weight builders need the same k^a up to three times per
// k (the rectangle difference, the trapezoid second difference and its first-node gap),
// and pow is most of their cost; the series needs the same coefficients at every k. The
// overloads below take both from the table and otherwise evaluate the same expressions as
// the functions above, so their results have the same bits (tests/solvers/
// power_table_test.cc compares them with memcmp).
class PowerTable {
 public:
  // Enough for the series: its terms fall by 1/8 at least, so it stops long before.
  static constexpr int kSeriesTerms = 40;

  PowerTable(double a, std::size_t max_index);
  double exponent() const { return a_; }
  std::size_t max_index() const { return powers_.size() - 1; }
  double operator[](std::size_t k) const { return powers_[k]; }
  // C(1+a, i) for i = 2..kSeriesTerms, by the recurrence the scalar series uses.
  const double* binomials() const { return binomials_.data(); }
  // The powers' storage, for a builder that overwrites each k^a with a result once it has
  // used it (the trapezoid's node-0 table): a fresh array costs the first solve its page
  // faults (docs/performance.md). exponent() and binomials() stay valid, operator[] does not.
  std::vector<double> ReleasePowers() && { return std::move(powers_); }

 private:
  double a_;
  std::vector<double> powers_;
  std::array<double, kSeriesTerms + 1> binomials_{};
};

// PowerDifference(powers.exponent(), k), bit for bit, for 1 <= k <= powers.max_index().
double PowerDifference(const PowerTable& powers, std::size_t k);

// The trapezoid's interior weight and its first-node gap at one index k >= 1:
// PowerSecondDifference(a, k) and PowerTangentGap(a, k, +1), bit for bit, a =
// powers.exponent(). For k >= 8 both are series in 1/k with the same terms (the second
// difference keeps only the even ones), summed in one pass, each sum with its own stop.
struct SecondDifferenceAndGap {
  double second_difference;
  double gap_plus;
};
SecondDifferenceAndGap PowerSecondDifferenceAndGap(const PowerTable& powers, std::size_t k);
// The same with k^a = powers[k] passed in (taken from released storage).
SecondDifferenceAndGap PowerSecondDifferenceAndGap(const PowerTable& powers, std::size_t k,
                                                   double k_power);

}  // namespace frode

#endif  // FRODE_SOLVERS_SCHEMES_POWER_DIFFERENCES_H_
