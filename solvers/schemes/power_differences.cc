#include "frode/solvers/schemes/power_differences.h"

#include <cmath>

namespace frode {
namespace {

// Below this index the series in 1/k would converge slowly and the closed form in long
// double is used instead (see PowerTangentGap).
constexpr double kSeriesIndex = 8.0;
constexpr int kSeriesTerms = PowerTable::kSeriesTerms;

// The terms C(1+a, i) y^i, i = 2, 3, ..., of R(a, y) = sum_{i>=2} C(1+a, i) y^i, |y| <= 1/8.
// |C(1+a, i+1) / C(1+a, i)| = |a + 1 - i| / (i + 1) <= 1 for a in (0, 2], so each term is
// at most |y| <= 1/8 of the one before and the tail after a term is at most 1/7 of it.
double FirstBinomial(double a) { return 0.5 * (1.0 + a) * a; }  // C(1+a, 2), exact for small a
// C(1+a, i+1) from C(1+a, i): the ratio (1 + a - i) / (i + 1).
double NextBinomial(double a, int i, double binom) { return binom * ((a - (i - 1)) / (i + 1.0)); }

class RemainderTerms {
 public:
  RemainderTerms(double a, double y) : a_(a), y_(y), binom_(FirstBinomial(a)), power_(y * y) {}
  // With the coefficients of PowerTable::binomials() instead of the recurrence.
  RemainderTerms(const double* binomials, double y)
      : y_(y), binomials_(binomials), binom_(binomials[2]), power_(y * y) {}
  int index() const { return i_; }
  double term() const { return binom_ * power_; }
  void Next() {
    binom_ = binomials_ != nullptr ? binomials_[i_ + 1] : NextBinomial(a_, i_, binom_);
    power_ *= y_;
    ++i_;
  }

 private:
  double a_ = 0.0, y_;
  const double* binomials_ = nullptr;
  double binom_, power_;
  int i_ = 2;
};

// A partial sum of such terms that stops once a term is below 1e-17 of it: by the bound
// above the truncation is below eps / 10.
struct StoppingSum {
  void Add(double term) {
    if (done) return;
    sum += term;
    done = std::abs(term) <= 1e-17 * std::abs(sum);
  }
  double sum = 0.0;
  bool done = false;
};

// sum_{i>=2} C(1+a, i) y^i, or only its even terms (the odd ones cancel in
// R(a, y) + R(a, -y)).
double RemainderSeries(double a, double y, bool even_terms_only) {
  StoppingSum sum;
  for (RemainderTerms t(a, y); t.index() < kSeriesTerms && !sum.done; t.Next())
    if (!even_terms_only || t.index() % 2 == 0) sum.Add(t.term());
  return sum.sum;
}

// Both sums of RemainderSeries from one run of the terms.
struct SeriesPair {
  double all_terms, even_terms;
};
SeriesPair RemainderSeriesPair(const double* binomials, double y) {
  StoppingSum all, even;
  for (RemainderTerms t(binomials, y); t.index() < kSeriesTerms && !(all.done && even.done);
       t.Next()) {
    all.Add(t.term());
    if (t.index() % 2 == 0) even.Add(t.term());
  }
  return {all.sum, even.sum};
}

// R(a, y) = (1 + y) expm1(a log1p(y)) - a y in long double, for |y| > 1/8, y >= -1: the
// two terms exceed R by at most 31 there (docs/schemes.md); at y = -1 the first is
// 0 * (-1) = 0 and R = a exactly.
long double RemainderClosedForm(long double a, long double y) {
  return (1.0L + y) * std::expm1(a * std::log1p(y)) - a * y;
}

// The series forms, given k^p or k^a: each is written once here, whether the power comes
// from pow or from a PowerTable.
// k^p - (k-1)^p for k > 1: k^p (1 - (1 - 1/k)^p) with no cancellation.
double DifferenceAbove1(double p, double k, double k_power) {
  return -k_power * std::expm1(p * std::log1p(-1.0 / k));
}
// x^{a+1} R(a, s) from x^a and the series R.
double GapFromSeries(double x, double x_power, double series) { return x * x_power * series; }
// G(a, k, 1) + G(a, k, -1) = 2 k^{a+1} (even part of R(a, 1/k)).
double SecondDifferenceFromSeries(double k, double k_power, double even_series) {
  return 2.0 * k * k_power * even_series;
}

}  // namespace

double PowerDifference(double p, double k) {
  if (k <= 1.0) return std::pow(k, p) - std::pow(k - 1.0, p);
  return DifferenceAbove1(p, k, std::pow(k, p));
}

double PowerIncrement(double p, double b, double tau) {
  if (b <= 0.0) return std::pow(tau, p);
  return std::pow(b, p) * std::expm1(p * std::log1p(tau / b));
}

double PowerTangentGap(double a, double k, int s) { return PowerGap(a, k, s); }

double PowerGap(double a, double x, double tau) {
  if (x <= 0.0) return tau * std::pow(tau, a);  // tau^{a+1} without rounding 1 + a
  const double x_power = std::pow(x, a);
  if (std::abs(tau) * kSeriesIndex <= x)
    return GapFromSeries(x, x_power, RemainderSeries(a, tau / x, false));
  const long double y = static_cast<long double>(tau) / static_cast<long double>(x);
  return static_cast<double>(static_cast<long double>(x) *
                             std::pow(static_cast<long double>(x), static_cast<long double>(a)) *
                             RemainderClosedForm(a, y));
}

double PowerSecondDifference(double a, double k) {
  // G(a, k, 1) + G(a, k, -1); for k >= 8 as one series of the even terms (one pow, not two).
  if (k >= kSeriesIndex)
    return SecondDifferenceFromSeries(k, std::pow(k, a), RemainderSeries(a, 1.0 / k, true));
  return PowerTangentGap(a, k, 1) + PowerTangentGap(a, k, -1);
}

PowerTable::PowerTable(double a, std::size_t max_index) : a_(a), powers_(max_index + 1) {
  for (std::size_t k = 0; k <= max_index; ++k) powers_[k] = std::pow(static_cast<double>(k), a);
  binomials_[2] = FirstBinomial(a);
  for (int i = 2; i < kSeriesTerms; ++i) binomials_[i + 1] = NextBinomial(a, i, binomials_[i]);
}

double PowerDifference(const PowerTable& powers, std::size_t k) {
  if (k <= 1) return powers[k] - powers[k - 1];
  return DifferenceAbove1(powers.exponent(), static_cast<double>(k), powers[k]);
}

SecondDifferenceAndGap PowerSecondDifferenceAndGap(const PowerTable& powers, std::size_t k) {
  return PowerSecondDifferenceAndGap(powers, k, powers[k]);
}

SecondDifferenceAndGap PowerSecondDifferenceAndGap(const PowerTable& powers, std::size_t k,
                                                   double k_power) {
  const double a = powers.exponent(), x = static_cast<double>(k);
  // The closed forms below the series index (seven k): nothing there to share.
  if (x < kSeriesIndex) return {PowerSecondDifference(a, x), PowerTangentGap(a, x, 1)};
  const SeriesPair series = RemainderSeriesPair(powers.binomials(), 1.0 / x);
  return {SecondDifferenceFromSeries(x, k_power, series.even_terms),
          GapFromSeries(x, k_power, series.all_terms)};
}

}  // namespace frode
