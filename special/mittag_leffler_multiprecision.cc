#include "frode/special/mittag_leffler_multiprecision.h"

#include <mpc.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "frode/special/double_double.h"

// Error model (u = 2^-p at working precision p, every MPFR/MPC operation correctly rounded,
// so each one has relative error <= u, for complex values in modulus):
//  * z^k by repeated multiplication: <= 1.01 k u relative (k u < 0.01 always holds);
//  * term c_k z^k: one more rounding; partial sums: <= u |s_k| <= u S_k each, with S_k the
//    running sum of |terms|;
//  * coefficient c_k: <= ops_k 2^-P relative at the cache precision P = p + guard, with
//    ops_k counted while it is built (for 1/Gamma without the recurrence: the bound stated
//    by ReciprocalGammaStirling or ReciprocalGammaDoubleDouble below, or one rounding of
//    mpfr_gamma);
//  * the tail past the last term: the ratio bound rho of |t_{j+1} / t_j| for all j >= K
//    (Gamma(x) / Gamma(x + alpha) decreases for x > 0 because psi increases there, and
//    (gamma + j) / (j + 1) <= max(1, (gamma + K) / (K + 1))), so tail <= |t_K| rho / (1 - rho).
// Term magnitudes for these bounds are taken in log2 space from the multiprecision
// coefficients, with a 1 % safety factor for the double-precision logarithms.

namespace frode::internal {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLn2 = 0.693147180559945309417232121458176568;
constexpr double kPi = 3.141592653589793238462643383279502884;
// log2 of a bound below which a sum rounds to 0 in double (half the smallest subnormal is
// 2^-1075), with room for the rounding of the planning pass.
constexpr double kLog2BelowDoubleRange = -1100.0;
// The multiprecision sum must be this accurate relative to |E| before it is rounded to a
// double: 11 bits below the double's own rounding, so the result is correctly rounded
// except in rare ties.
constexpr int kTargetBits = 64;
constexpr int kMarginBits = 16;
// Coefficients carry more bits than the sum, so their rounding is a minor error term.
constexpr int kGuardBits = 32;
// Coefficients needing at most this many bits come from double-double arithmetic
// (verification/double_double.h, >= 78 bits for x <= 1e6) instead of MPFR.
constexpr int kDoubleDoubleBits = 76;
// The recurrence Gamma(x + p) = Gamma(x) x...(x+p-1) costs p multiplications; mpfr_gamma
// costs roughly as much as 200 of them at 256 bits, so larger p is not worth it.
constexpr int kMaxRecurrenceNumerator = 192;
constexpr int kMaxRecurrenceDenominator = 64;

class Real {
 public:
  explicit Real(mpfr_prec_t prec) { mpfr_init2(v_, prec); }
  ~Real() { mpfr_clear(v_); }
  Real(Real&& other) noexcept {
    mpfr_init2(v_, MPFR_PREC_MIN);
    mpfr_swap(v_, other.v_);
  }
  Real& operator=(Real&& other) noexcept {
    mpfr_swap(v_, other.v_);
    return *this;
  }
  Real(const Real&) = delete;
  Real& operator=(const Real&) = delete;
  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }

 private:
  mpfr_t v_;
};

class Complex {
 public:
  explicit Complex(mpfr_prec_t prec) { mpc_init2(v_, prec); }
  ~Complex() { mpc_clear(v_); }
  Complex(const Complex&) = delete;
  Complex& operator=(const Complex&) = delete;
  mpc_ptr get() { return v_; }
  mpc_srcptr get() const { return v_; }

 private:
  mpc_t v_;
};

mpfr_prec_t RoundUpToLimbs(double bits) {
  const double rounded = 64.0 * std::ceil(std::max(bits, 64.0) / 64.0);
  return static_cast<mpfr_prec_t>(std::min(rounded, 1e9));
}

// log2 |x|, -inf for 0 (MPFR's exponent range is far wider than a double's).
double Log2Abs(mpfr_srcptr x) {
  if (mpfr_zero_p(x)) return -kInf;
  if (!mpfr_number_p(x)) return kInf;
  long exponent = 0;
  const double mantissa = mpfr_get_d_2exp(&exponent, x, MPFR_RNDN);
  return std::log2(std::fabs(mantissa)) + static_cast<double>(exponent);
}

double Log2Abs(mpc_srcptr z) {
  const double re = Log2Abs(mpc_realref(z)), im = Log2Abs(mpc_imagref(z));
  const double hi = std::max(re, im), lo = std::min(re, im);
  if (hi == -kInf || hi == kInf) return hi;
  return hi + 0.5 * std::log2(1.0 + std::exp2(2.0 * (lo - hi)));
}

// A cheap lower bound on log2 |z| from the exponents alone (stopping test of every term).
double Log2AbsLowerBound(mpc_srcptr z) {
  double best = -kInf;
  for (mpfr_srcptr part : {mpc_realref(z), mpc_imagref(z)}) {
    if (mpfr_regular_p(part)) best = std::max(best, static_cast<double>(mpfr_get_exp(part) - 1));
  }
  return best;
}

// log2(2^a + 2^b)
double Log2Sum(double a, double b) {
  const double hi = std::max(a, b), lo = std::min(a, b);
  if (hi == -kInf) return -kInf;
  return hi + std::log2(1.0 + std::exp2(lo - hi));
}

// out = a k + b exactly: the precision is set from the exponents, and the widest possible
// span of two doubles (2^1024 down to 2^-1074) plus 64 bits of k fits in 2300 bits.
void ExactAffine(double a, std::int64_t k, double b, Real& out) {
  auto exponent = [](double v) {
    int e = 0;
    std::frexp(v, &e);
    return e;
  };
  const int k_bits = k == 0 ? 0 : 64 - __builtin_clzll(static_cast<unsigned long long>(k));
  int top = std::numeric_limits<int>::min(), bottom = std::numeric_limits<int>::max();
  if (a != 0.0 && k != 0) {
    top = std::max(top, exponent(a) + k_bits);
    bottom = std::min(bottom, exponent(a) - 53);
  }
  if (b != 0.0) {
    top = std::max(top, exponent(b));
    bottom = std::min(bottom, exponent(b) - 53);
  }
  const long bits = top < bottom ? 64 : std::max<long>(64, top - bottom + 4);
  mpfr_set_prec(out.get(), bits);
  mpfr_set_d(out.get(), a, MPFR_RNDN);
  mpfr_mul_si(out.get(), out.get(), static_cast<long>(k), MPFR_RNDN);
  mpfr_add_d(out.get(), out.get(), b, MPFR_RNDN);
}


// ---- 1/Gamma(x) by Stirling's series with MPFR arithmetic only ---------------------------
// mpfr_gamma costs 9-18 us at 128-320 bits, ~ 300-600 multiplications; this evaluation
// needs a table logarithm (TableLog), one mpfr_exp and ~ 20-60 multiplications (plus one per
// unit of the upward shift), ~3x less. With y = x + n >= Y (n >= 0 integer),
//   1/Gamma(x) = x (x+1) ... (x+n-1) exp(-L),
//   L = (y - 1/2) ln y - y + ln(2 pi) / 2 + sum_{j=1}^{m} b_j y^{1-2j}, b_j = B_2j / (2j (2j-1)),
// and for real y > 0 the remainder of the truncated Stirling sum has at most the modulus of
// the first omitted term (DLMF 5.11.ii). Error bound (u_w = 2^-w, every MPFR operation
// correctly rounded): the n - 1 products and the conversion of x are <= (n + 1) u_w
// relative (each factor x + i is exact); L is summed at precision wl with every
// intermediate at most M = |(y - 1/2) ln y| + y + 2 in modulus, so its absolute error is
// <= (8 M + 3 m + 10) 2^-wl + |y - 1/2| (error of ln y) + (first omitted term); exp(-L)
// adds u_w relative and turns the absolute error e_L of L into a relative error
// e^{e_L} - 1 <= 1.01 e_L.

// Table constants and their copies rounded to whole limbs on demand: MPFR's additions and
// multiplications cost as much as their widest operand, and the tables are kept at the
// highest precision any call needed. A copy at 64 l >= the precision it is combined
// with adds one rounding of relative 2^-(64 l) to the value; the error bounds below
// count the table values as rounded at the working precision for that reason.
struct TieredValues {
  std::vector<Real> master;
  std::vector<std::vector<Real>> tiers;  // tiers[l - 1][i]: master[i] at 64 l bits
  void Clear() {
    master.clear();
    tiers.clear();
  }
  mpfr_srcptr At(std::size_t i, mpfr_prec_t prec) {
    const std::size_t l = static_cast<std::size_t>((prec + 63) / 64);
    if (static_cast<mpfr_prec_t>(64 * l) >= mpfr_get_prec(master[i].get())) return master[i].get();
    if (tiers.size() < l) tiers.resize(l);
    std::vector<Real>& tier = tiers[l - 1];
    while (tier.size() <= i) {
      Real r(static_cast<mpfr_prec_t>(64 * l));
      mpfr_set(r.get(), master[tier.size()].get(), MPFR_RNDN);
      tier.push_back(std::move(r));
    }
    return tier[i].get();
  }
};

// b_j = B_2j / (2j (2j-1)) from the exact tangent numbers, correctly rounded to the
// precision of the table; one table per thread (the cache is shared by every series object
// of the thread), grown on demand.
class BigInt {
 public:
  BigInt() { mpz_init(v_); }
  ~BigInt() { mpz_clear(v_); }
  BigInt(BigInt&& other) noexcept {
    mpz_init(v_);
    mpz_swap(v_, other.v_);
  }
  BigInt& operator=(BigInt&& other) noexcept {
    mpz_swap(v_, other.v_);
    return *this;
  }
  BigInt(const BigInt&) = delete;
  BigInt& operator=(const BigInt&) = delete;
  mpz_ptr get() { return v_; }

 private:
  mpz_t v_;
};

struct StirlingTable {
  mpfr_prec_t prec = 0;
  std::vector<BigInt> tangent;    // tangent[j] = T_j, exact
  TieredValues b;                 // b.master[j - 1] = b_j
  std::vector<double> log2_abs_b;
  std::vector<dd::DD> b_dd;       // b_j rounded to double-double (j <= 120: no overflow)
  TieredValues half_log_2pi;      // ln(2 pi) / 2, 1 rounding after 3 correctly rounded ops
};

// The tables are rebuilt from scratch when a call needs more bits than they have; the
// requests vary bit by bit (each coefficient at what its term needs), so they grow in
// steps of 1.5x, at least to 384 bits, and never for a few bits more.
mpfr_prec_t TablePrecision(mpfr_prec_t needed, mpfr_prec_t current) {
  if (needed <= current) return current;
  const double grown = std::max({static_cast<double>(needed), 1.5 * static_cast<double>(current),
                                 384.0});
  return static_cast<mpfr_prec_t>(128.0 * std::ceil(grown / 128.0));
}

StirlingTable& Stirling(mpfr_prec_t prec, int terms) {
  thread_local StirlingTable table;
  if (prec > table.prec) {
    prec = TablePrecision(prec, table.prec);
    table.prec = prec;
    table.b.Clear();
    table.log2_abs_b.clear();
    table.b_dd.clear();
    table.half_log_2pi.Clear();
    Real two_pi(prec + 16), half_log(prec);
    mpfr_const_pi(two_pi.get(), MPFR_RNDN);
    mpfr_mul_2ui(two_pi.get(), two_pi.get(), 1, MPFR_RNDN);
    mpfr_log(half_log.get(), two_pi.get(), MPFR_RNDN);
    mpfr_div_2ui(half_log.get(), half_log.get(), 1, MPFR_RNDN);
    table.half_log_2pi.master.push_back(std::move(half_log));
  }
  const mpfr_prec_t p = table.prec;
  if (static_cast<int>(table.tangent.size()) <= terms) {  // tangent[0..n], index terms needed
    // Tangent numbers T_1..T_n exactly (Brent and Harvey, "Fast computation of Bernoulli,
    // tangent and secant numbers", 2011): O(n^2) small multiples of integers, far cheaper
    // than mpfr_zeta_ui per term. b_j = (-1)^{j-1} T_j / (4^j (4^j - 1) (2j - 1)).
    const int n = std::max({terms, 2 * static_cast<int>(table.tangent.size()), 64});
    std::vector<BigInt> t(static_cast<std::size_t>(n + 1));
    mpz_set_ui(t[1].get(), 1);
    for (int k = 2; k <= n; ++k) mpz_mul_ui(t[k].get(), t[k - 1].get(), k - 1);
    for (int k = 2; k <= n; ++k) {
      for (int j = k; j <= n; ++j) {
        mpz_mul_ui(t[j].get(), t[j].get(), j - k + 2);
        mpz_addmul_ui(t[j].get(), t[j - 1].get(), j - k);
      }
    }
    table.tangent = std::move(t);
  }
  while (static_cast<int>(table.b.master.size()) < terms) {
    const unsigned long j = table.b.master.size() + 1;
    Real v(p);
    mpq_t q;
    mpq_init(q);
    mpz_set(mpq_numref(q), table.tangent[j].get());
    mpz_ui_pow_ui(mpq_denref(q), 4, j);                    // 4^j
    mpz_sub_ui(mpq_denref(q), mpq_denref(q), 1);           // 4^j - 1
    mpz_mul_2exp(mpq_denref(q), mpq_denref(q), 2 * j);     // 4^j (4^j - 1)
    mpz_mul_ui(mpq_denref(q), mpq_denref(q), 2 * j - 1);
    mpq_canonicalize(q);
    mpfr_set_q(v.get(), q, MPFR_RNDN);  // correctly rounded: one rounding of the exact b_j
    mpq_clear(q);
    if (j % 2 == 0) mpfr_neg(v.get(), v.get(), MPFR_RNDN);
    table.log2_abs_b.push_back(Log2Abs(v.get()));
    if (j <= 120) {
      Real rest(p);
      const double hi = mpfr_get_d(v.get(), MPFR_RNDN);
      mpfr_sub_d(rest.get(), v.get(), hi, MPFR_RNDN);
      table.b_dd.push_back(dd::FastTwoSum(hi, mpfr_get_d(rest.get(), MPFR_RNDN)));
    }
    table.b.master.push_back(std::move(v));
  }
  return table;
}

// ln y for y > 0 without mpfr_log (an AGM, ~ 3-4 us at 256-384 bits): y = 2^e f with
// f in [1, 2), c = c1 c2 with c1 = 1 + i/256 and c2 = 1 + j/2^16 (|j| <= 128) the nearest
// table points (c exact in 26 bits), u = (f - c) / (f + c) (|u| <= 2^-18) and
// ln f = ln c1 + ln c2 + 2 atanh u = ln c1 + ln c2 + 2 u sum_i u^{2i} / (2i + 1), Horner
// in u^2. Error (u_w = 2^-wl at the precision wl of out, tables at >= wl bits): u carries
// <= 3.1 u_w relative (f - c, f + c and the quotient round once each), the Horner sum
// <= 3 u_w (its terms after the first are below 2^-36), the truncation < 2^-(wl + 4)
// relative to 2u; e ln 2 <= 2 |e ln 2| u_w (ln 2 from the table, and the product);
// ln c1 + ln c2 <= 4 ln 2 u_w (table copies and two additions); the last addition
// <= |ln y| u_w. With |e ln 2| <= |ln y| + ln 2 the absolute error of ln y is
// <= (3.2 |ln y| + 5) 2^-wl.
struct LogTable {
  mpfr_prec_t prec = 0;
  TieredValues log_c;     // ln(1 + i/256), i = 0..256
  TieredValues log_c2;    // ln(1 + (j - 128)/2^16), j = 0..256
  TieredValues inv_odd;   // 1 / (2i + 1)
  TieredValues log2;
};

// The table (514 logarithms, ~2.5 ms at 384 bits) once a thread has asked for this many
// logarithms: a one-off evaluation pays mpfr_log per coefficient instead.
constexpr long kLogTableAfterCalls = 400;

LogTable* Logs(mpfr_prec_t prec) {
  thread_local LogTable table;
  thread_local long calls = 0;
  if (prec > table.prec && ++calls < kLogTableAfterCalls) return nullptr;
  if (prec > table.prec) {
    prec = TablePrecision(prec, table.prec);
    table.prec = prec;
    table.log_c.Clear();
    table.log_c2.Clear();
    table.inv_odd.Clear();
    table.log2.Clear();
    Real c(64);
    for (int i = 0; i <= 256; ++i) {
      mpfr_set_ui(c.get(), 256 + i, MPFR_RNDN);
      mpfr_div_2ui(c.get(), c.get(), 8, MPFR_RNDN);  // exact
      Real v(prec);
      mpfr_log(v.get(), c.get(), MPFR_RNDN);
      table.log_c.master.push_back(std::move(v));
    }
    for (int j = 0; j <= 256; ++j) {
      mpfr_set_ui(c.get(), 65536 + j - 128, MPFR_RNDN);
      mpfr_div_2ui(c.get(), c.get(), 16, MPFR_RNDN);  // exact
      Real v(prec);
      mpfr_log(v.get(), c.get(), MPFR_RNDN);
      table.log_c2.master.push_back(std::move(v));
    }
    for (int i = 0; i < 64; ++i) {
      Real v(prec);
      mpfr_set_ui(v.get(), 1, MPFR_RNDN);
      mpfr_div_ui(v.get(), v.get(), static_cast<unsigned long>(2 * i + 1), MPFR_RNDN);
      table.inv_odd.master.push_back(std::move(v));
    }
    Real log2(prec);
    mpfr_const_log2(log2.get(), MPFR_RNDN);
    table.log2.master.push_back(std::move(log2));
  }
  return &table;
}

// Scratch variables of TableLog and ReciprocalGammaStirling, one set per thread: an
// mpfr_init2 / mpfr_clear pair per variable and call cost ~ 15 % of the evaluation.
struct Scratch {
  Real f{64}, c{64}, num{64}, den{64}, u{64}, u2{64}, series{64};
  Real y{64}, factor{64}, product{64}, log_y{64}, l{64}, t{64}, s{64}, e{64};
  std::vector<Real> t_at;
};

Scratch& GetScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// out = ln y at out's precision; false if y <= 0 or the series would need > 64 terms.
bool TableLog(mpfr_srcptr y, mpfr_ptr out, double* absolute_error) {
  if (!mpfr_regular_p(y) || mpfr_sgn(y) <= 0) return false;
  const mpfr_prec_t wl = mpfr_get_prec(out);
  const int terms = static_cast<int>(wl / 36) + 2;  // u^{2 terms} < 2^-(36 terms) < 2^-(wl+4)
  if (terms > 64) return false;
  LogTable* table_or_null = Logs(wl + 16);
  if (table_or_null == nullptr) {
    mpfr_log(out, y, MPFR_RNDN);  // correctly rounded: |ln y| 2^-wl
    *absolute_error =
        (std::fabs(mpfr_get_d(out, MPFR_RNDN)) + 1.0) * std::exp2(-static_cast<double>(wl));
    return true;
  }
  LogTable& table = *table_or_null;
  const long e = mpfr_get_exp(y) - 1;  // y = 2^e f, f in [1, 2)
  Scratch& sc = GetScratch();
  Real &f = sc.f, &c = sc.c, &num = sc.num, &den = sc.den, &u = sc.u, &u2 = sc.u2,
       &s = sc.series;
  mpfr_set_prec(f.get(), mpfr_get_prec(y));
  mpfr_div_2si(f.get(), y, e, MPFR_RNDN);  // exact
  const double fd = mpfr_get_d(f.get(), MPFR_RNDN);
  const int i = std::clamp(static_cast<int>(std::lround((fd - 1.0) * 256.0)), 0, 256);
  const double c1 = 1.0 + i / 256.0;
  const int j = std::clamp(static_cast<int>(std::lround((fd / c1 - 1.0) * 65536.0)), -128, 128);
  mpfr_set_prec(c.get(), 64);
  for (Real* v : {&num, &den, &u, &u2, &s}) mpfr_set_prec(v->get(), wl);
  mpfr_set_ui(c.get(), static_cast<unsigned long>((256 + i) * (65536 + j)), MPFR_RNDN);
  mpfr_div_2ui(c.get(), c.get(), 24, MPFR_RNDN);  // c1 c2, exact
  mpfr_sub(num.get(), f.get(), c.get(), MPFR_RNDN);
  mpfr_add(den.get(), f.get(), c.get(), MPFR_RNDN);
  mpfr_div(u.get(), num.get(), den.get(), MPFR_RNDN);
  mpfr_sqr(u2.get(), u.get(), MPFR_RNDN);
  mpfr_set(s.get(), table.inv_odd.At(terms - 1, wl), MPFR_RNDN);
  for (int j = terms - 2; j >= 0; --j) {
    mpfr_mul(s.get(), s.get(), u2.get(), MPFR_RNDN);
    mpfr_add(s.get(), s.get(), table.inv_odd.At(j, wl), MPFR_RNDN);
  }
  mpfr_mul(s.get(), s.get(), u.get(), MPFR_RNDN);
  mpfr_mul_2ui(s.get(), s.get(), 1, MPFR_RNDN);
  mpfr_add(s.get(), s.get(), table.log_c.At(i, wl), MPFR_RNDN);
  mpfr_add(s.get(), s.get(), table.log_c2.At(j + 128, wl), MPFR_RNDN);
  mpfr_mul_si(out, table.log2.At(0, wl), e, MPFR_RNDN);
  mpfr_add(out, out, s.get(), MPFR_RNDN);
  const double log_y = std::fabs(mpfr_get_d(out, MPFR_RNDN));
  *absolute_error = (3.2 * log_y + 5.0) * std::exp2(-static_cast<double>(wl));
  return true;
}

// Precision of x + i exactly, for 0 <= i <= n.
mpfr_prec_t ExactShiftPrecision(mpfr_srcptr x, long n) {
  if (mpfr_zero_p(x)) return 64;
  const long n_bits = 64 - __builtin_clzll(static_cast<unsigned long long>(n) | 1ULL);
  const long top = std::max<long>(mpfr_get_exp(x), n_bits) + 1;
  const long bottom =
      std::min<long>(0, mpfr_get_exp(x) - static_cast<long>(mpfr_get_prec(x)));
  return static_cast<mpfr_prec_t>(std::max<long>(64, top - bottom + 2));
}

// out = 1/Gamma(x) at out's precision p, relative error <= *relative_error. False (out
// untouched) where this method does not apply: p > 768, x < -2000, x > 2^40, or x a
// non-positive integer (the caller knows 1/Gamma = 0 there).
bool ReciprocalGammaStirling(mpfr_srcptr x, mpfr_ptr out, double* relative_error) {
  const mpfr_prec_t p = mpfr_get_prec(out);
  if (p > 768 || !mpfr_number_p(x)) return false;
  const double xd = mpfr_get_d(x, MPFR_RNDN);
  if (!(xd >= -2000.0 && xd <= 1099511627776.0)) return false;
  if (mpfr_integer_p(x) && mpfr_sgn(x) <= 0) return false;
  const mpfr_prec_t w = p + 16;
  // Larger Y: fewer Stirling terms, more shift products. Y ~ w / 6 minimised the
  // instruction count over the fallback arguments of the mixed benchmarks (w / 8 runs into
  // the m <= 1.5 y limit below).
  const double big_y = std::max(24.0, std::floor(static_cast<double>(w) / 6.0));
  const long n = xd >= big_y ? 0 : static_cast<long>(std::ceil(big_y - xd)) + 1;
  const mpfr_prec_t shift_prec = ExactShiftPrecision(x, n);
  Scratch& sc = GetScratch();
  Real &y = sc.y, &factor = sc.factor, &product = sc.product;
  mpfr_set_prec(y.get(), shift_prec);
  mpfr_set_prec(factor.get(), shift_prec);
  mpfr_set_prec(product.get(), w);
  if (mpfr_add_ui(y.get(), x, static_cast<unsigned long>(n), MPFR_RNDN) != 0) return false;
  const double yd = mpfr_get_d(y.get(), MPFR_RNDN);
  if (!(yd >= big_y - 1.0)) return false;
  double product_ops = 0.0;
  if (n > 0) {
    product_ops += mpfr_set(product.get(), x, MPFR_RNDN) != 0;
    for (long i = 1; i < n; ++i) {
      if (mpfr_add_ui(factor.get(), x, static_cast<unsigned long>(i), MPFR_RNDN) != 0) return false;
      mpfr_mul(product.get(), product.get(), factor.get(), MPFR_RNDN);
      product_ops += 1.0;
    }
  }
  // Terms: the first m with |b_{m+1}| y^{-2m-1} < 2^-(w + 8), while m <= 1.5 y: there the
  // terms decrease, and every Horner partial sum times its power of t is below |b_1| / y.
  const double log2_y = std::log2(yd);
  const double magnitude = std::fabs((yd - 0.5) * std::log(yd)) + yd + 2.0;
  const mpfr_prec_t wl = w + static_cast<mpfr_prec_t>(std::ceil(std::log2(magnitude))) + 8;
  int m = 0;
  double log2_omitted = 0.0;
  for (int j = 1;; ++j) {
    if (j > 1.5 * yd || j > 400) return false;  // |b_{j+1} / b_j| / y^2 < 0.23: decreasing
    StirlingTable& table = Stirling(wl + 16, j);
    log2_omitted = table.log2_abs_b[j - 1] - (2.0 * j - 1.0) * log2_y;
    if (log2_omitted < -static_cast<double>(w) - 8.0) {
      m = j - 1;
      break;
    }
  }
  StirlingTable& table = Stirling(wl + 16, m + 1);
  Real &log_y = sc.log_y, &l = sc.l, &t = sc.t, &s = sc.s;
  for (Real* v : {&log_y, &l, &t, &s}) mpfr_set_prec(v->get(), wl);
  double log_error = 0.0;
  if (!TableLog(y.get(), log_y.get(), &log_error)) return false;
  mpfr_sub_d(l.get(), y.get(), 0.5, MPFR_RNDN);
  mpfr_mul(l.get(), l.get(), log_y.get(), MPFR_RNDN);
  mpfr_sub(l.get(), l.get(), y.get(), MPFR_RNDN);
  mpfr_add(l.get(), l.get(), table.half_log_2pi.At(0, wl), MPFR_RNDN);
  if (m > 0) {
    // sum_{j=1}^{m} b_j y^{1-2j} = (b_1 + t (b_2 + t (... + t b_m))) / y, t = 1/y^2.
    // Step j of the Horner scheme is worth mag_j = |b_j| y^{1-2j} < 2^-9 in L, so it runs
    // at wl + log2(mag_j) + 2 bits (whole limbs, at most wl), with t rounded to the same precision:
    // its two roundings and the rounding of t then cost < 2^-wl each, 3 m 2^-wl in all.
    mpfr_sqr(t.get(), y.get(), MPFR_RNDN);
    mpfr_ui_div(t.get(), 1, t.get(), MPFR_RNDN);
    const int limbs = static_cast<int>((wl + 63) / 64);
    std::vector<Real>& t_at = sc.t_at;  // t at the step precisions, one per limb count
    while (static_cast<int>(t_at.size()) < limbs) t_at.emplace_back(64);
    char t_set[16] = {};  // limbs <= 14: wl <= 768 + 16 + 24 + 8
    auto step_prec = [&](int j) {
      const double log2_mag = table.log2_abs_b[j - 1] - (2.0 * j - 1.0) * log2_y;
      return std::clamp<mpfr_prec_t>(
          RoundUpToLimbs(static_cast<double>(wl) + std::ceil(log2_mag) + 2.0), 64, wl);
    };
    // The steps j >= top worth below 2^-(wl - 96) run in double-double: the partial sum
    // s_top = b_top + t (b_{top+1} + ...) then carries <= 400 u^2 relative (b_j and t
    // rounded to double-double, 2u^2 and 2 (j - top) u^2; two operations per step, 10u^2;
    // u^2 = 2^-106), worth < 2^-(wl - 96) 1.3 400 2^-106 < 2^-wl in L.
    int top = m;
    if (m <= 120) {
      while (top > 1 && table.log2_abs_b[top - 2] - (2.0 * top - 3.0) * log2_y <
                            -static_cast<double>(wl) + 96.0) {
        --top;
      }
    }
    if (top < m) {
      const double y_hi = mpfr_get_d(y.get(), MPFR_RNDN);
      Real& rest = sc.factor;  // free again: the shift products are done
      mpfr_set_prec(rest.get(), mpfr_get_prec(y.get()));
      mpfr_sub_d(rest.get(), y.get(), y_hi, MPFR_RNDN);  // exact
      const dd::DD y_dd = dd::FastTwoSum(y_hi, mpfr_get_d(rest.get(), MPFR_RNDN));
      const dd::DD inv_y = dd::Div(dd::DD{1.0, 0.0}, y_dd);
      const dd::DD t_dd = dd::Mul(inv_y, inv_y);
      dd::DD tail = table.b_dd[m - 1];
      for (int j = m - 1; j >= top; --j) tail = dd::Add(dd::Mul(tail, t_dd), table.b_dd[j - 1]);
      mpfr_set_prec(s.get(), std::max<mpfr_prec_t>(step_prec(top), 128));
      mpfr_set_d(s.get(), tail.hi, MPFR_RNDN);
      mpfr_add_d(s.get(), s.get(), tail.lo, MPFR_RNDN);  // 2^-128 relative at most
    } else {
      mpfr_set_prec(s.get(), step_prec(m));
      mpfr_set(s.get(), table.b.At(m - 1, step_prec(m)), MPFR_RNDN);
    }
    for (int j = top - 1; j >= 1; --j) {
      const mpfr_prec_t pj = step_prec(j);
      if (pj > mpfr_get_prec(s.get())) mpfr_prec_round(s.get(), pj, MPFR_RNDN);  // exact
      const std::size_t tier = static_cast<std::size_t>((pj + 63) / 64 - 1);
      Real& tj = t_at[tier];
      if (!t_set[tier] || mpfr_get_prec(tj.get()) != pj) {
        mpfr_set_prec(tj.get(), pj);
        mpfr_set(tj.get(), t.get(), MPFR_RNDN);
        t_set[tier] = 1;
      }
      mpfr_mul(s.get(), s.get(), tj.get(), MPFR_RNDN);
      mpfr_add(s.get(), s.get(), table.b.At(j - 1, pj), MPFR_RNDN);
    }
    if (mpfr_get_prec(s.get()) < wl) mpfr_prec_round(s.get(), wl, MPFR_RNDN);  // exact
    mpfr_div(s.get(), s.get(), y.get(), MPFR_RNDN);
    mpfr_add(l.get(), l.get(), s.get(), MPFR_RNDN);
  }
  mpfr_neg(l.get(), l.get(), MPFR_RNDN);
  Real& e = sc.e;
  mpfr_set_prec(e.get(), w);
  mpfr_exp(e.get(), l.get(), MPFR_RNDN);
  if (n > 0) {
    mpfr_mul(e.get(), e.get(), product.get(), MPFR_RNDN);
    product_ops += 1.0;
  }
  mpfr_set(out, e.get(), MPFR_RNDN);
  if (!mpfr_number_p(out) || mpfr_zero_p(out)) return false;  // outside MPFR's exponent range
  const double error_l = (8.0 * magnitude + 3.0 * m + 10.0) * std::exp2(-static_cast<double>(wl)) +
                         1.01 * std::fabs(yd - 0.5) * log_error + 1.01 * std::exp2(log2_omitted);
  *relative_error = std::exp2(-static_cast<double>(p)) +  // the final rounding to p bits
                    1.01 * ((product_ops + 1.0) * std::exp2(-static_cast<double>(w)) +
                            1.01 * error_l);
  return true;
}

// out = 1/Gamma(x) from dd::ReciprocalGamma for 0.5 <= x <= 1e6 (else false), rounded to
// out's precision p <= 106. x is first rounded to a double-double, |error| <= u^2 |x|
// (u = 2^-53), which moves 1/Gamma by a relative <= |psi(x)| u^2 |x| <= (ln x + 2) u^2 x
// for x >= 0.5; the double-double result is exact in 128 bits up to 2^-128 relative.
bool ReciprocalGammaDoubleDouble(mpfr_srcptr x, mpfr_ptr out, double* relative_error) {
  const double hi = mpfr_get_d(x, MPFR_RNDN);
  if (!(hi >= 0.5 && hi <= 1e6) || mpfr_get_prec(out) > 106) return false;
  Real rest(mpfr_get_prec(x));
  if (mpfr_sub_d(rest.get(), x, hi, MPFR_RNDN) != 0) return false;  // exact: x - round(x)
  const double lo = mpfr_get_d(rest.get(), MPFR_RNDN);
  const dd::ReciprocalGammaResult r = dd::ReciprocalGamma(dd::FastTwoSum(hi, lo));
  if (!r.ok || !(r.relative_error < 0x1p-70)) return false;
  Real v(128);
  mpfr_set_d(v.get(), r.value.mantissa.hi, MPFR_RNDN);
  mpfr_add_d(v.get(), v.get(), r.value.mantissa.lo, MPFR_RNDN);
  mpfr_mul_2si(v.get(), v.get(), r.value.exponent, MPFR_RNDN);
  mpfr_set(out, v.get(), MPFR_RNDN);
  if (!mpfr_number_p(out) || mpfr_zero_p(out)) return false;  // outside MPFR's exponent range
  *relative_error = std::exp2(-static_cast<double>(mpfr_get_prec(out))) +
                    1.01 * (r.relative_error + (std::log(hi) + 2.0) * hi * dd::kU2 + 0x1p-128);
  return true;
}

// MPFR keeps caches per thread (the constants it computes, such as log 2 in mpfr_exp_2, and
// its pool of mpz limbs) that a thread's exit does not free: a worker thread that met a
// multiprecision fallback (the grid error's, a parallel sweep's) leaked them. Every entry
// point calls this first, so the guard is constructed before this file's thread_local
// tables and destroyed after them, when the thread ends.
namespace {
void ReleaseMpfrCachesAtThreadExit() {
  struct Release {
    ~Release() { mpfr_free_cache(); }
  };
  thread_local Release release;
  (void)release;
}
}  // namespace

}  // namespace

struct MultiprecisionSeries::Impl {
  double alpha, beta, gamma;
  std::string invalid_reason;  // non-empty: every Evaluate refuses
  // alpha = recurrence_p / recurrence_q exactly; recurrence_q == 0: one 1/Gamma per k.
  int recurrence_p = 0, recurrence_q = 0;

  // Multiprecision coefficients c_k = (gamma)_k / (k! Gamma(alpha k + beta)), c_k at
  // coef_bits[k] bits. With the recurrence all share coef_prec (the chain is sequential
  // and cheap); without it each has the precision its term needed so far, since most terms
  // lie far below sum |terms| and one 1/Gamma costs ~ prec^1.5.
  mpfr_prec_t coef_prec = 0;
  std::vector<Real> coef;
  std::vector<mpfr_prec_t> coef_bits;
  std::vector<double> coef_ops;        // relative error of c_k <= coef_ops[k] 2^-coef_bits[k]
  mpfr_prec_t max_coef_bits = 0;
  // Without the recurrence: (gamma)_k / k! for every k at rising_prec >= every coef_bits.
  std::vector<Real> rising_values;
  mpfr_prec_t rising_prec = 0;
  std::vector<double> log2_abs_coef;   // from the MP value; -inf for the exact zeros
  // State to extend the cache: (gamma)_k / k! for the last k, and Gamma(x_k) of the last k
  // in each residue class mod q (valid only while x_k > 0, where the product has no pole).
  Real rising{64};
  double rising_ops = 0.0;
  std::vector<Real> chain_gamma;
  std::vector<double> chain_ops;
  std::vector<char> chain_valid;

  // Double-precision estimates for the planning pass (x_k, log Gamma(x_k), its sign).
  std::vector<double> est_x, est_lgamma, est_log2_abs_coef;
  std::vector<int> est_sign;
  double est_log2_rising = 0.0;

  Impl(double a, double b, double g) : alpha(a), beta(b), gamma(g) {
    if (!(std::isfinite(a) && a > 0.0)) invalid_reason = "alpha must be finite and > 0";
    else if (!std::isfinite(b)) invalid_reason = "beta must be finite";
    else if (!(std::isfinite(g) && g > 0.0)) invalid_reason = "gamma must be finite and > 0";
    if (!invalid_reason.empty()) return;
    // Only an exact binary p/q qualifies: alpha * q is exact for q a power of two, and a
    // double like 0.1 or 1.9 is not 1/10 or 19/10. Using the recurrence for those would
    // evaluate the series for the rational neighbour, which changes term k by a relative
    // ~ k psi(alpha k + beta) * 1e-16, amplified by the cancellation S / |E|: far above
    // the working precision. They take one 1/Gamma per coefficient instead
    // (ReciprocalGammaStirling, else mpfr_gamma).
    for (int q = 1; q <= kMaxRecurrenceDenominator; q *= 2) {
      const double p = a * q;
      if (p == std::floor(p) && p >= 1.0 && p <= kMaxRecurrenceNumerator) {
        recurrence_p = static_cast<int>(p);
        recurrence_q = q;
        break;
      }
    }
  }

  void ExtendEstimates(int count) {
    while (static_cast<int>(est_x.size()) < count) {
      const int k = static_cast<int>(est_x.size());
      if (k > 0) est_log2_rising += std::log2((gamma + (k - 1)) / k);
      const double x = alpha * k + beta;
      int sign = 1;
      const double lg = lgamma_r(x, &sign);  // +inf at the poles: coefficient 0
      est_x.push_back(x);
      est_lgamma.push_back(lg);
      est_sign.push_back(sign);
      est_log2_abs_coef.push_back(est_log2_rising - lg / kLn2);
    }
  }

  // Upper bound of |t_{j+1} / t_j| for every j >= k, valid when x_k > 0.
  double Log2RatioBound(int k, double log2_abs_z) {
    ExtendEstimates(k + 2);
    const double rising_ratio = std::max(1.0, (gamma + k) / (k + 1));
    return log2_abs_z + std::log2(rising_ratio) + (est_lgamma[k] - est_lgamma[k + 1]) / kLn2 +
           1e-6;  // safety for the rounding of the double logarithms
  }

  void ResetCoefficients(mpfr_prec_t prec) {
    coef.clear();
    coef_bits.clear();
    coef_ops.clear();
    log2_abs_coef.clear();
    coef_prec = prec;
    mpfr_set_prec(rising.get(), prec);
    chain_gamma.clear();
    chain_ops.assign(std::max(recurrence_q, 1), 0.0);
    chain_valid.assign(std::max(recurrence_q, 1), 0);
    for (int r = 0; r < std::max(recurrence_q, 1); ++r) chain_gamma.emplace_back(prec);
  }

  // Makes c_0 .. c_{count-1} available with at least min_prec bits.
  void EnsureCoefficients(int count, mpfr_prec_t min_prec) {
    if (min_prec > coef_prec) ResetCoefficients(min_prec);
    Real x(64), factor(64), g(coef_prec);
    for (int k = static_cast<int>(coef.size()); k < count; ++k) {
      if (k == 0) {
        mpfr_set_ui(rising.get(), 1, MPFR_RNDN);
        rising_ops = 0.0;
      } else {
        ExactAffine(1.0, k - 1, gamma, factor);  // gamma + k - 1, exact
        mpfr_mul(rising.get(), rising.get(), factor.get(), MPFR_RNDN);
        mpfr_div_ui(rising.get(), rising.get(), static_cast<unsigned long>(k), MPFR_RNDN);
        rising_ops += 2.0;
      }
      ExactAffine(alpha, k, beta, x);
      Real c(coef_prec);
      double ops = 0.0;
      const int residue = recurrence_q > 0 ? k % recurrence_q : 0;
      if (mpfr_integer_p(x.get()) && mpfr_sgn(x.get()) <= 0) {
        mpfr_set_zero(c.get(), 1);  // 1/Gamma vanishes at the poles
        chain_valid[residue] = 0;
      } else {
        mpfr_ptr gamma_x = recurrence_q > 0 ? chain_gamma[residue].get() : g.get();
        if (recurrence_q > 0 && k >= recurrence_q && chain_valid[residue]) {
          // x_{k-q} = x - p > 0: multiply by (x - p) (x - p + 1) ... (x - 1), each exact.
          mpfr_set_prec(factor.get(), mpfr_get_prec(x.get()) + 16);
          for (int j = recurrence_p; j >= 1; --j) {
            mpfr_sub_ui(factor.get(), x.get(), static_cast<unsigned long>(j), MPFR_RNDN);
            mpfr_mul(gamma_x, gamma_x, factor.get(), MPFR_RNDN);
          }
          chain_ops[residue] += recurrence_p;
        } else {
          mpfr_gamma(gamma_x, x.get(), MPFR_RNDN);
          chain_ops[residue] = 1.0;
          chain_valid[residue] = mpfr_sgn(x.get()) > 0;
        }
        mpfr_div(c.get(), rising.get(), gamma_x, MPFR_RNDN);  // 0 if Gamma overflowed
        ops = rising_ops + chain_ops[residue] + 1.0;
      }
      log2_abs_coef.push_back(Log2Abs(c.get()));
      coef.push_back(std::move(c));
      coef_bits.push_back(coef_prec);
      coef_ops.push_back(ops);
      max_coef_bits = std::max(max_coef_bits, coef_prec);
    }
  }

  // Without the recurrence: (gamma)_k / k! for k < count at >= prec bits (2 roundings each).
  void EnsureRising(int count, mpfr_prec_t prec) {
    if (prec > rising_prec) {
      rising_values.clear();
      rising_prec = prec;
    }
    Real factor(64);
    for (int k = static_cast<int>(rising_values.size()); k < count; ++k) {
      Real r(rising_prec);
      if (k == 0) {
        mpfr_set_ui(r.get(), 1, MPFR_RNDN);
      } else {
        ExactAffine(1.0, k - 1, gamma, factor);  // gamma + k - 1, exact
        mpfr_mul(r.get(), rising_values[k - 1].get(), factor.get(), MPFR_RNDN);
        mpfr_div_ui(r.get(), r.get(), static_cast<unsigned long>(k), MPFR_RNDN);
      }
      rising_values.push_back(std::move(r));
    }
  }

  // Without the recurrence: c_k with at least prec bits (k <= number cached). The rising
  // factorial has rising_prec >= prec bits and 2k roundings; with mpfr_gamma the Gamma
  // value and the division one each: relative error <= (2k + 2) 2^-prec; with
  // ReciprocalGammaStirling its stated bound plus one rounding for the product.
  void EnsureDirectCoefficient(int k, mpfr_prec_t prec) {
    if (k < static_cast<int>(coef.size()) && coef_bits[k] >= prec) return;
    EnsureRising(k + 1, RoundUpToLimbs(static_cast<double>(prec)));  // rebuilt per limb only
    Real x(64), c(prec);
    ExactAffine(alpha, k, beta, x);
    double ops = 0.0;
    if (mpfr_integer_p(x.get()) && mpfr_sgn(x.get()) <= 0) {
      mpfr_set_zero(c.get(), 1);  // 1/Gamma vanishes at the poles
    } else {
      Real r(prec);
      double recip_error = 0.0;
      if (prec <= kDoubleDoubleBits &&
          ReciprocalGammaDoubleDouble(x.get(), r.get(), &recip_error)) {
        // rising: 2k roundings at >= prec bits; 1/Gamma: recip_error; the product: one.
        mpfr_mul(c.get(), rising_values[k].get(), r.get(), MPFR_RNDN);
        ops = 1.01 * (2.0 * k + 1.0 + recip_error * std::exp2(static_cast<double>(prec)));
      } else if (ReciprocalGammaStirling(x.get(), r.get(), &recip_error)) {
        // rising: 2k roundings at >= prec bits; 1/Gamma: recip_error; the product: one.
        mpfr_mul(c.get(), rising_values[k].get(), r.get(), MPFR_RNDN);
        ops = 1.01 * (2.0 * k + 1.0 + recip_error * std::exp2(static_cast<double>(prec)));
      } else {
        Real g(prec);
        mpfr_gamma(g.get(), x.get(), MPFR_RNDN);
        mpfr_div(c.get(), rising_values[k].get(), g.get(), MPFR_RNDN);  // 0 if Gamma overflowed
        ops = 2.0 * k + 2.0;
      }
    }
    const double log2_abs = Log2Abs(c.get());
    if (k == static_cast<int>(coef.size())) {
      coef.push_back(std::move(c));
      coef_bits.push_back(prec);
      coef_ops.push_back(ops);
      log2_abs_coef.push_back(log2_abs);
    } else {
      coef[k] = std::move(c);
      coef_bits[k] = prec;
      coef_ops[k] = ops;
      log2_abs_coef[k] = log2_abs;
    }
    max_coef_bits = std::max(max_coef_bits, prec);
  }

  // c_k to at least prec bits, and to the full precision of the pass with the recurrence.
  void EnsureCoefficient(int k, mpfr_prec_t prec, mpfr_prec_t full_prec, int max_terms) {
    if (recurrence_q == 0) {
      EnsureDirectCoefficient(k, prec);
    } else if (k >= static_cast<int>(coef.size()) || coef_prec < full_prec) {
      // Grow in chunks: the set-up of the loop is paid once per chunk.
      EnsureCoefficients(std::min(max_terms, k + 16), full_prec);
    }
  }

  struct Plan {
    double log2_sum_abs = -kInf;   // log2 of S = sum |t_k|
    double log2_max_term = -kInf;  // reference scale for the error sums
    double log2_value_upper = -kInf;
    double log2_value_guess = -kInf;
    bool value_reliable = false;   // the double sum has at least a few correct bits
    int terms = 0;
  };

  // The planning pass in double precision: S, the largest term, and the value as far as a
  // double sum can tell it (each term rescaled by the largest so far, so nothing overflows).
  bool PlanInDouble(std::complex<double> z, int max_terms, Plan* plan, std::string* why) {
    const double log2_abs_z = std::log2(std::abs(z));
    const std::complex<double> unit = z / std::abs(z);
    std::complex<double> phase = 1.0, value = 0.0;
    double scale = -kInf, sum_abs = 0.0, error = 0.0;
    for (int k = 0;; ++k) {
      if (k >= max_terms) {
        *why = "needs more than " + std::to_string(max_terms) + " terms (limit)";
        return false;
      }
      ExtendEstimates(k + 2);
      const double l = est_log2_abs_coef[k] + k * log2_abs_z;
      if (l > scale) {
        const double shrink = scale == -kInf ? 0.0 : std::exp2(scale - l);
        sum_abs *= shrink;
        value *= shrink;
        error *= shrink;
        scale = l;
      }
      if (l != -kInf) {  // -inf: a pole of Gamma, the term is exactly zero
        const double a = std::exp2(l - scale);
        sum_abs += a;
        value += static_cast<double>(est_sign[k]) * a * phase;
        error += a * 16.0 * kEps *
                 (k + 10.0 + std::fabs(est_log2_abs_coef[k]) + k * std::fabs(log2_abs_z) +
                  std::fabs(scale));
      }
      phase *= unit;
      const double log2_sum = scale + std::log2(sum_abs);
      if (est_x[k] > 0.0) {
        const double log2_rho = Log2RatioBound(k, log2_abs_z);
        if (log2_rho < 0.0) {
          const double rho = std::exp2(log2_rho);
          const double log2_tail = l + std::log2(rho / (1.0 - rho));
          if (l <= log2_sum - 60.0 && log2_tail <= log2_sum - 60.0) {
            plan->terms = k + 1;
            break;
          }
        }
      }
    }
    plan->log2_max_term = scale;
    plan->log2_sum_abs = scale + std::log2(sum_abs);
    const double magnitude = std::abs(value);
    plan->value_reliable = magnitude > 16.0 * error;
    plan->log2_value_upper = scale + std::log2(magnitude + error);
    if (plan->value_reliable) {
      plan->log2_value_guess = scale + std::log2(magnitude);
    } else {
      // Only an upper bound is known: guess from the asymptotics. In the growth sector
      // |arg z| < alpha pi / 2, |E| ~ exp(Re z^{1/alpha}) ~ S^{cos(arg z / alpha)}; outside
      // it |E| ~ |z|^-gamma, or less where that coefficient vanishes (exp), so also 128
      // bits below the bound; 16 bits to spare for the power-law factors. Never deeper than
      // |E| ~ 1 / S, the deepest cancellation seen in practice (exp on the negative axis);
      // an optimistic guess costs a second pass, found a posteriori.
      const double theta = std::fabs(std::arg(z));
      const double asymptotic =
          theta < alpha * kPi / 2
              ? plan->log2_sum_abs * std::cos(theta / alpha) - 16.0
              : std::min(plan->log2_value_upper - 2 * kTargetBits,
                         -gamma * std::max(0.0, log2_abs_z) - 16.0);
      plan->log2_value_guess =
          std::min(plan->log2_value_upper, std::max(-plan->log2_sum_abs, asymptotic));
    }
    return true;
  }

  struct Pass {
    Complex sum;
    double log2_error = -kInf;  // absolute bound on |sum - E|
    int terms = 0;
    explicit Pass(mpfr_prec_t prec) : sum(prec) {}
  };

  bool SumAtPrecision(std::complex<double> z, mpfr_prec_t prec, const Plan& plan, int max_terms,
                      Pass* pass, std::string* why) {
    const double log2_abs_z = std::log2(std::abs(z));
    const mpfr_prec_t needed_coef_prec = prec + kGuardBits;
    const mpfr_prec_t full_coef_prec = RoundUpToLimbs(static_cast<double>(needed_coef_prec));
    Complex z_mp(prec), power(prec), term(prec);
    mpc_set_d_d(z_mp.get(), z.real(), z.imag(), MPC_RNDNN);  // exact: prec >= 64
    mpc_set_ui(power.get(), 1, MPC_RNDNN);
    mpc_set_ui(pass->sum.get(), 0, MPC_RNDNN);
    const double ref = plan.log2_max_term;
    double running_abs = 0.0, round_weight = 0.0, coef_weight = 0.0;
    int small_in_a_row = 0;
    double log2_tail = -kInf;
    int k = 0;
    for (;; ++k) {
      if (k >= max_terms) {
        *why = "needs more than " + std::to_string(max_terms) + " terms (limit)";
        return false;
      }
      // A term 2^d below sum |terms| (d from the double estimate, 8 bits to spare) needs
      // d fewer bits in its coefficient; not near the poles of Gamma (x <= 0.5), where the
      // double estimate of 1/Gamma may be far off. Without the recurrence the bit count is
      // not rounded up to whole limbs: the cost of 1/Gamma follows the limbs of its
      // internal precision, a few dozen bits above the request.
      const double shortfall =
          est_x[k] > 0.5 ? plan.log2_sum_abs - (est_log2_abs_coef[k] + k * log2_abs_z) - 8.0
                         : 0.0;
      const double term_bits =
          static_cast<double>(needed_coef_prec) - std::clamp(shortfall, 0.0, 1e9);
      const mpfr_prec_t term_coef_prec =
          term_bits <= kDoubleDoubleBits
              ? kDoubleDoubleBits
              : std::min(full_coef_prec, static_cast<mpfr_prec_t>(std::ceil(term_bits)));
      EnsureCoefficient(k, term_coef_prec, full_coef_prec, max_terms);
      ExtendEstimates(k + 2);
      if (k > 0) mpc_mul(power.get(), power.get(), z_mp.get(), MPC_RNDNN);
      mpc_mul_fr(term.get(), power.get(), coef[k].get(), MPC_RNDNN);
      mpc_add(pass->sum.get(), pass->sum.get(), term.get(), MPC_RNDNN);

      const double l = log2_abs_coef[k] + k * log2_abs_z;
      const double a = std::exp2(l - ref);
      running_abs += a;
      round_weight += (k + 1.0) * a + running_abs;
      // ops 2^-bits relative, scaled by 2^-prec: the exponent stays below 2^-guard.
      coef_weight += coef_ops[k] * std::exp2(l - ref + static_cast<double>(prec - coef_bits[k]));

      const double log2_sum = Log2AbsLowerBound(pass->sum.get());
      const bool small = l <= log2_sum - static_cast<double>(prec);
      small_in_a_row = small ? small_in_a_row + 1 : 0;
      if (small_in_a_row >= 2 && est_x[k] > 0.0) {
        const double log2_rho = Log2RatioBound(k, log2_abs_z);
        if (log2_rho < 0.0) {
          const double rho = std::exp2(log2_rho);
          log2_tail = l + std::log2(rho / (1.0 - rho));
          if (log2_tail <= log2_sum - static_cast<double>(prec)) break;
        }
      }
    }
    pass->terms = k + 1;
    // 1 % covers the (1 + u)^k growth and the double logarithms of the term magnitudes.
    const double log2_round = ref + std::log2(1.01 * round_weight) - static_cast<double>(prec);
    const double log2_coef = ref + std::log2(1.01 * coef_weight) - static_cast<double>(prec);
    pass->log2_error = Log2Sum(Log2Sum(log2_round, log2_coef), log2_tail + std::log2(1.01));
    return true;
  }
};

ReciprocalGammaCheck CheckReciprocalGamma(double alpha, int k, double beta, int bits) {
  ReleaseMpfrCachesAtThreadExit();
  ReciprocalGammaCheck check;
  Real x(64), out(std::max(bits, 64)), exact(std::max(bits, 64) + 64);
  ExactAffine(alpha, k, beta, x);
  // The dispatch of EnsureDirectCoefficient: double-double first at low precision.
  if (!(bits <= kDoubleDoubleBits &&
        ReciprocalGammaDoubleDouble(x.get(), out.get(), &check.error_bound)) &&
      !ReciprocalGammaStirling(x.get(), out.get(), &check.error_bound)) {
    return check;
  }
  check.applicable = true;
  mpfr_gamma(exact.get(), x.get(), MPFR_RNDN);
  mpfr_ui_div(exact.get(), 1, exact.get(), MPFR_RNDN);
  Real difference(std::max(bits, 64) + 64);
  mpfr_sub(difference.get(), out.get(), exact.get(), MPFR_RNDN);
  mpfr_div(difference.get(), difference.get(), exact.get(), MPFR_RNDN);
  check.relative_error = std::fabs(mpfr_get_d(difference.get(), MPFR_RNDN));
  return check;
}

MultiprecisionSeries::MultiprecisionSeries(double alpha, double beta, double gamma)
    : alpha_(alpha), beta_(beta), gamma_(gamma),
      impl_(std::make_unique<Impl>(alpha, beta, gamma)) {}
MultiprecisionSeries::~MultiprecisionSeries() = default;
MultiprecisionSeries::MultiprecisionSeries(MultiprecisionSeries&&) noexcept = default;
MultiprecisionSeries& MultiprecisionSeries::operator=(MultiprecisionSeries&&) noexcept =
    default;

bool MultiprecisionSeries::UsesGammaRecurrence() const {
  return impl_ && impl_->recurrence_q > 0;
}
int MultiprecisionSeries::CachedCoefficients() const {
  return impl_ ? static_cast<int>(impl_->coef.size()) : 0;
}
int MultiprecisionSeries::CachedPrecisionBits() const {
  return impl_ ? static_cast<int>(impl_->max_coef_bits) : 0;
}

MultiprecisionSeriesResult MultiprecisionSeries::Evaluate(std::complex<double> z, int max_bits,
                                                          int max_terms) {
  ReleaseMpfrCachesAtThreadExit();
  MultiprecisionSeriesResult result;
  result.value = {kNaN, kNaN};
  auto refuse = [&](std::string why) {
    result.ok = false;
    result.message = std::move(why);
    return result;
  };
  if (!impl_) return refuse("moved-from MultiprecisionSeries");
  Impl& impl = *impl_;
  if (!impl.invalid_reason.empty()) return refuse(impl.invalid_reason);
  if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) return refuse("z is not finite");
  if (max_bits < kTargetBits + kMarginBits) {
    return refuse("max_bits " + std::to_string(max_bits) + " is below the minimum " +
                  std::to_string(kTargetBits + kMarginBits));
  }
  max_terms = std::max(max_terms, 1);

  auto finish = [&](mpc_srcptr sum, double log2_error) {
    const double re = mpfr_get_d(mpc_realref(sum), MPFR_RNDN);
    const double im = mpfr_get_d(mpc_imagref(sum), MPFR_RNDN);
    if (!std::isfinite(re) || !std::isfinite(im)) {
      result.value = {re, im};
      result.ok = false;
      result.error_estimate = kInf;
      result.message = "|E| overflows a double";
      return result;
    }
    result.ok = true;
    result.value = {re, im};
    // Rounding each part to double: half an ulp, or half the smallest subnormal.
    const double to_double = 0.5 * kEps * (std::fabs(re) + std::fabs(im)) + 1e-323;
    result.error_estimate = to_double + std::exp2(log2_error);
    return result;
  };

  if (z == std::complex<double>(0.0, 0.0)) {
    const mpfr_prec_t bits = RoundUpToLimbs(kTargetBits + kGuardBits);
    impl.EnsureCoefficient(0, bits, bits, max_terms);
    Complex sum(impl.coef_bits[0]);
    mpc_set_fr(sum.get(), impl.coef[0].get(), MPC_RNDNN);
    result.precision_bits = static_cast<int>(impl.coef_bits[0]);
    result.terms = 1;
    return finish(sum.get(), impl.log2_abs_coef[0] + std::log2(impl.coef_ops[0] + 1.0) -
                                 static_cast<double>(impl.coef_bits[0]));
  }

  Impl::Plan plan;
  std::string why;
  if (!impl.PlanInDouble(z, max_terms, &plan, &why)) return refuse(why);
  if (plan.log2_sum_abs == -kInf) {
    result.ok = true;  // every term is an exact zero (poles of 1/Gamma and z^k underflow)
    result.value = 0.0;
    return result;
  }
  if (plan.log2_sum_abs < kLog2BelowDoubleRange) {
    // |E| <= S, and S is below half the smallest subnormal: E is 0 in double, whatever the
    // precision. (MPFR's exponent range underflows such terms to 0 on the way, and the
    // error bookkeeping of a zero sum would be -inf - -inf.)
    result.ok = true;
    result.value = 0.0;
    result.error_estimate = 1e-323;
    return result;
  }
  // Bits lost to cancellation plus the growth of the rounding sum (~ 2 K S).
  auto bits_for = [&](double log2_value, int terms) {
    return kTargetBits + kMarginBits + (plan.log2_sum_abs - log2_value) +
           std::log2(2.0 * terms + 4.0);
  };
  const int terms_guess = 2 * plan.terms + 10;
  const double least_bits = bits_for(plan.log2_value_upper, terms_guess);
  const double guess_bits = bits_for(plan.log2_value_guess, terms_guess);
  if (least_bits > max_bits) {
    return refuse("needs at least " + std::to_string(static_cast<long>(std::ceil(least_bits))) +
                  " bits, limit " + std::to_string(max_bits));
  }
  if (plan.value_reliable && guess_bits > max_bits) {
    return refuse("needs " + std::to_string(static_cast<long>(std::ceil(guess_bits))) +
                  " bits, limit " + std::to_string(max_bits));
  }
  mpfr_prec_t prec = std::min<mpfr_prec_t>(RoundUpToLimbs(guess_bits), max_bits);

  for (int pass_count = 1;; ++pass_count) {
    Impl::Pass pass(prec);
    if (!impl.SumAtPrecision(z, prec, plan, max_terms, &pass, &why)) return refuse(why);
    result.precision_bits = static_cast<int>(prec);
    result.terms = pass.terms;
    result.passes = pass_count;
    const double log2_value = Log2Abs(pass.sum.get());
    // NaN (a sum that under- or overflowed MPFR's exponent range) counts as no good bits.
    const double difference = log2_value - pass.log2_error;
    const double correct_bits = std::isnan(difference) ? 0.0 : difference;
    if (correct_bits >= kTargetBits) return finish(pass.sum.get(), pass.log2_error);
    if (prec >= max_bits) {
      if (correct_bits < 2.0) {
        return refuse("needs more than " + std::to_string(max_bits) + " bits, limit " +
                      std::to_string(max_bits) + " (the sum at the limit is all round-off)");
      }
      const double needed = prec + kTargetBits + 8 - correct_bits;
      return refuse("needs " + std::to_string(static_cast<long>(std::ceil(needed))) +
                    " bits, limit " + std::to_string(max_bits));
    }
    // The sum has correct_bits good bits: raise by the shortfall.
    // With none (pure round-off noise, |E| below the error bound) the cancellation is
    // unknown: assume the deepest plausible one (|E| ~ 1 / S) if that is more, else double.
    const double next_bits =
        correct_bits >= 2.0
            ? prec + kTargetBits + 8 - correct_bits
            : std::max(2.0 * static_cast<double>(prec), bits_for(-plan.log2_sum_abs, pass.terms));
    if (correct_bits >= 2.0 && next_bits > max_bits) {
      return refuse("needs " + std::to_string(static_cast<long>(std::ceil(next_bits))) +
                    " bits, limit " + std::to_string(max_bits));
    }
    prec = std::min<mpfr_prec_t>(std::max(RoundUpToLimbs(next_bits), prec + 64), max_bits);
  }
}

}  // namespace frode::internal
