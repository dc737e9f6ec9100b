#ifndef FRODE_SPECIAL_RECIPROCAL_GAMMA_H_
#define FRODE_SPECIAL_RECIPROCAL_GAMMA_H_

// Internal: 1/Gamma(x) in double precision for the Mittag-Leffler series and asymptotic
// coefficients, 1/Gamma(alpha k + beta) and 1/Gamma(beta - alpha (gamma + k)).
//
// With new parameters on every call each evaluation computes ~15-20 of them, and glibc's
// tgamma (500-740 instructions, more for negative x) was a quarter of the instructions
// of a certified mixed-argument evaluation. ReciprocalGammaFast(x) for |x| <= 140:
//  - |x| < 8: 1/Gamma(x) = P(f) / ((f+1)(f+2)...(x-1)) for x >= 1 and
//    P(f) x (x+1)...(f) for x < 1, with f = x - floor(x) in [0, 1) and P(f) a polynomial
//    of degree 15 in f - 1/2 (Chebyshev fit of 1/Gamma(1 + f), error 5e-19, below an
//    ulp/200). Every factor f + i and x + i is exact in double arithmetic (a multiple of
//    ulp(x) no larger than |x|), so the only roundings are the polynomial's and one per
//    factor.
//  - 8 <= x <= 140: Stirling's series, 1/Gamma(x) = x^{1/2-x} e^x e^{-S(x)} / sqrt(2 pi)
//    with S(x) = sum_{j=1}^{9} B_{2j} / (2j (2j-1) x^{2j-1}) (the first term left out is
//    1e-17 relative at x = 8); x^{1/2-x} and e^x from pow and exp of exact arguments
//    (1/2 - x is exact), each within an ulp.
//  - -140 <= x <= -8: the reflection 1/Gamma(x) = -a Gamma(a) sin(pi a) / pi, a = -x,
//    with Gamma(a) by the same series and sin(pi a) reduced exactly to |t| <= 1/4
//    (a - 2 round(a/2) and 1/2 - |t| are exact), so it keeps its relative accuracy next
//    to the integers, where 1/Gamma(x) is small.
//  - non-positive integers: 0 exactly; elsewhere (|x| > 140, NaN): 1/std::tgamma(x).
// Measured against mpmath on 2e5 arguments in [-140, 140]: relative error at most 3.1 eps
// (mean 0.3-0.6 eps per branch), where glibc's 1/tgamma reaches 3.5 eps; the test
// (tests/special/reciprocal_gamma_test.cc) holds 417 mpmath values to ~32 digits. The
// Mittag-Leffler estimates count a few eps of relative rounding per coefficient (4 eps
// sum|terms|, docs/mittag-leffler.md), which this stays inside as tgamma did.

#include <cmath>

#include "frode/special/complex_exp.h"

namespace frode::internal {

namespace reciprocal_gamma_detail {

// 1/Gamma(1 + f) for f in [0, 1), as a polynomial in u = f - 1/2, highest power first.
inline double ReciprocalGammaOnePlus(double f) {
  constexpr double kCoefficients[] = {
      1.6830710938973937e-08,  -9.002261834603835e-08,  5.80540732549556e-08,
      2.1565577829270528e-06,  -1.3896829354060864e-05, 2.5355130539175535e-05,
      0.00015235762354157663,  -0.001110730245918119,   0.002120731442396242,
      0.006612897826273515,    -0.042155169368530074,   0.050966860247723254,
      0.1751020260439345,      -0.5266544355255447,     -0.0411745264452831,
      1.1283791670955126,
  };
  const double u = f - 0.5;
  double p = kCoefficients[0];
  for (int i = 1; i < 16; ++i) p = p * u + kCoefficients[i];
  return p;
}

// e^{S(x)} or e^{-S(x)} (sign +1 or -1) for x >= 8, S as in the header comment.
inline double StirlingCorrection(double x, double sign) {
  const double w = 1.0 / (x * x);
  double s = 0.17964437236883057;  // B_18 / (18 * 17)
  s = s * w - 0.029550653594771242;
  s = s * w + 0.00641025641025641;
  s = s * w - 0.0019175269175269176;
  s = s * w + 0.0008417508417508417;
  s = s * w - 0.0005952380952380953;
  s = s * w + 0.0007936507936507937;
  s = s * w - 0.002777777777777778;
  s = s * w + 0.08333333333333333;  // B_2 / 2
  s = sign * s / x;                 // |s| <= 1/96: e^s by its Taylor polynomial
  double e = 1.0 / 5040.0;
  e = e * s + 1.0 / 720.0;
  e = e * s + 1.0 / 120.0;
  e = e * s + 1.0 / 24.0;
  e = e * s + 1.0 / 6.0;
  e = e * s + 0.5;
  return 1.0 + s * (1.0 + s * e);
}

// sin(pi a) for 0 < a < 2^51, with its relative accuracy next to the integers.
inline double SinPi(double a) {
  constexpr double kPi = 3.141592653589793238462643383279502884;
  const double half = 0.5 * a;
  const double n = (half + complex_exp_detail::kRoundShift) - complex_exp_detail::kRoundShift;
  double t = a - 2.0 * n;                          // [-1, 1], exact
  if (std::abs(t) > 0.5) t = std::copysign(1.0, t) - t;  // sin(pi (+-1 - t)), exact
  double s, c;
  if (std::abs(t) <= 0.25) {
    complex_exp_detail::SinCosKernel(kPi * t, &s, &c);
    return s;
  }
  complex_exp_detail::SinCosKernel(kPi * (0.5 - std::abs(t)), &s, &c);  // exact argument
  return std::copysign(c, t);
}

}  // namespace reciprocal_gamma_detail

inline double ReciprocalGammaFast(double x) {
  using namespace reciprocal_gamma_detail;
  constexpr double kInvSqrtTwoPi = 0.3989422804014327;
  constexpr double kSqrtTwoOverPi = 0.7978845608028654;
  if (x > -8.0 && x < 8.0) {
    const double m = std::floor(x);
    const double f = x - m;
    if (x <= 0.0 && f == 0.0) return 0.0;  // the poles of Gamma (and 1/Gamma(0) = +0)
    const double p = ReciprocalGammaOnePlus(f);
    if (x >= 1.0) {
      double product = 1.0;
      for (double factor = f + 1.0; factor < x; factor += 1.0) product *= factor;
      return p / product;
    }
    double product = p;
    for (double factor = x; factor < 1.0; factor += 1.0) product *= factor;
    return product;
  }
  if (x >= 8.0 && x <= 140.0) {
    return std::pow(x, 0.5 - x) * std::exp(x) * StirlingCorrection(x, -1.0) * kInvSqrtTwoPi;
  }
  if (x <= -8.0 && x >= -140.0) {
    const double a = -x;
    const double sin_pi_a = SinPi(a);
    if (sin_pi_a == 0.0) return 0.0;  // a is an integer
    // -a Gamma(a) sin(pi a) / pi with sqrt(2 pi) / pi = sqrt(2 / pi) in one factor.
    return std::pow(a, a - 0.5) * std::exp(-a) * StirlingCorrection(a, 1.0) *
           (-a * kSqrtTwoOverPi) * sin_pi_a;
  }
  if (x <= 0.0 && x == std::floor(x)) return 0.0;
  return 1.0 / std::tgamma(x);
}

}  // namespace frode::internal

#endif  // FRODE_SPECIAL_RECIPROCAL_GAMMA_H_
