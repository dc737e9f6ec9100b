#include "frode/special/mittag_leffler.h"

#include "frode/special/complex_exp.h"
#include "frode/special/reciprocal_gamma.h"

#if FRODE_WITH_MULTIPRECISION
#include "frode/special/mittag_leffler_multiprecision.h"
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace frode {
namespace {

using Complex = std::complex<double>;

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// log(eps) for IEEE double.
constexpr double kLogEps = -36.043653389117154;
// log(DBL_MAX): beyond this a magnitude is not representable.
constexpr double kLogMax = 709.782712893384;
// Garrappa's target accuracy, log(1e-15).
constexpr double kLogTolerance = -34.538776394910684;
// Estimates above this fraction of |E| are reported as kReducedAccuracy. The estimates are
// conservative (round-off is bounded by the root-sum-square of the terms, which overstates
// the correlated rounding of near-cancelling terms by up to ~100x, see
// docs/mittag-leffler.md), so the threshold sits above the 1e-13 the tests demand.
constexpr double kReportedRelativeTolerance = 1e-10;
// Estimates above this fraction of |E| leave no trustworthy digit (the estimate is at most
// ~100x pessimistic): the value is withheld as NaN with kInaccurate rather than returned.
constexpr double kWithheldRelativeError = 1e-2;
// The trapezoidal rule is used with at most this many nodes on each half of the contour;
// beyond it the tolerance is relaxed by a factor 10 (Garrappa 2015, Sec. 4).
constexpr int kMaxHalfNodes = 200;
// Singularity distances are rounded to the grid 2^(n / kGridPerOctave) so that contours
// can be shared between arguments (see MittagLefflerEvaluator).
constexpr double kGridPerOctave = 8.0;
constexpr std::size_t kMaxCachedContours = 512;
// The Taylor series is tried for |z| below this radius.
constexpr double kSeriesRadius = 1.0;
// The asymptotic expansion is tried only where |z|^{1/alpha} reaches this.
constexpr double kAsymptoticMinScaledModulus = 30.0;
constexpr int kMaxSeriesTerms = 1200;
// alpha > 2: the series is tried wherever |z|^{1/alpha} is at most this (see
// SeriesConvergesFast).
constexpr double kLargeAlphaSeriesScaledModulus = 2.0;
constexpr int kMaxAsymptoticTerms = 400;

bool IsInteger(double x) { return std::isfinite(x) && x == std::floor(x); }

// 1/Gamma(x), an entire function: exactly zero at the poles x = 0, -1, -2, ...
double ReciprocalGamma(double x) {
  if (x <= 0.0 && IsInteger(x)) return 0.0;
  if (x > -170.0 && x < 171.0) {
    // Accurate to a few ulp in this range (as glibc's tgamma, at a third of its cost; see
    // reciprocal_gamma.h) without the cancellation of exp(-lgamma) for large |lgamma|.
    return internal::ReciprocalGammaFast(x);
  }
  int sign = 1;
  const double lg = lgamma_r(x, &sign);
  return sign * std::exp(-lg);
}

// Infinity in the direction of `direction` (componentwise sign; zero parts stay zero).
// A direction that is itself not finite (a pole so large that exp(s - top) is inf - inf)
// has no known phase: Inf in each part.
Complex DirectedInfinity(Complex direction) {
  if (!std::isfinite(direction.real()) || !std::isfinite(direction.imag())) {
    const bool real_only = direction.imag() == 0.0 && !std::isnan(direction.real());
    return {std::isnan(direction.real()) ? kInf : std::copysign(kInf, direction.real()),
            real_only ? 0.0 : kInf};
  }
  const double scale = std::abs(direction);
  auto part = [scale](double x) {
    if (!(scale > 0.0) || std::abs(x) <= 1e-14 * scale) return 0.0;
    return std::copysign(kInf, x);
  };
  return {part(direction.real()), part(direction.imag())};
}

// Marks a value already infinite in some part as an overflow, naming what overflowed.
void MarkOverflow(MittagLefflerResult* result, const std::string& what) {
  result->value = DirectedInfinity(result->value);
  result->status = MittagLefflerStatus::kOverflow;
  result->error_estimate = kInf;
  result->message = what + " exceeds the largest double";
}

// The last line of defence for the header's contract: a value reported ok or
// reduced_accuracy is finite with a finite estimate. An infinite part that a method did not
// classify is an overflow; anything else not finite is withheld as inaccurate.
MittagLefflerResult WithStatusContract(MittagLefflerResult result) {
  if (result.status != MittagLefflerStatus::kOk &&
      result.status != MittagLefflerStatus::kReducedAccuracy) {
    return result;
  }
  const bool finite_value = std::isfinite(result.value.real()) && std::isfinite(result.value.imag());
  if (finite_value && std::isfinite(result.error_estimate)) return result;
  const bool has_nan = std::isnan(result.value.real()) || std::isnan(result.value.imag());
  if (!finite_value && !has_nan) {
    MarkOverflow(&result, "E");
    return result;
  }
  result.status = MittagLefflerStatus::kInaccurate;
  result.message = "no accurate value: the evaluation (method " +
                   std::string(ToString(result.method)) + ") gave no finite value or estimate";
  result.value = {kNaN, kNaN};
  result.error_estimate = kInf;
  return result;
}

// A complex number m * exp(log_scale), so that terms whose magnitude exceeds a double can
// be combined before the overflow is decided.
struct ScaledComplex {
  Complex mantissa{0.0, 0.0};
  double log_scale = 0.0;
};

// |c| as sqrt(norm c) wherever the squares neither overflow nor underflow (within an ulp
// of std::abs, whose hypot costs ~50 instructions and ran ~12 times per value of a time
// grid), otherwise std::abs. For error estimates, stopping tests and decisions between
// methods; the pole locations, which set values, keep std::abs.
inline double Modulus(Complex c) {
  const double n = std::norm(c);
  return n >= std::numeric_limits<double>::min() && n <= std::numeric_limits<double>::max()
             ? std::sqrt(n)
             : std::abs(c);
}

// |mantissa| e^{log_scale} without overflowing in e^{log_scale} alone when the product is
// representable (values near DBL_MAX keep a finite error estimate).
double Magnitude(const ScaledComplex& x) {
  const double m = Modulus(x.mantissa);
  return m == 0.0 ? 0.0 : std::exp(std::log(m) + x.log_scale);
}

// a * b as std::complex computes it, (ac - bd, ad + bc), without its recovery of
// infinities where both parts come out NaN (a test and a branch per product): for the
// finite weights and node terms of the contour loops, where nothing is recovered.
inline Complex MultiplyFinite(Complex a, Complex b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

ScaledComplex ExpScaled(Complex exponent) {
  // exp(exponent) = exp(i Im) * exp(Re): keep Re in the scale when it is large.
  ScaledComplex out;
  if (exponent.real() > 600.0) {
    out.log_scale = exponent.real();
    out.mantissa = std::polar(1.0, exponent.imag());
  } else {
    out.mantissa = internal::ExpComplex(exponent);
  }
  return out;
}

// Parameters of one trapezoidal rule on the parabola s(u) = mu (1 + i u)^2, u = h k,
// k = -n..n (Garrappa 2015, Eq. (3.2)).
struct ContourParameters {
  double mu = 0.0;
  double h = 0.0;
  int n = std::numeric_limits<int>::max();  // "infinite": region not usable
  bool usable() const { return n < std::numeric_limits<int>::max() && mu > 0.0 && h > 0.0; }
};

// Optimal parabola in a region bounded by singularities at parabola levels phi_left <
// phi_right, whose strengths (order of the singularity seen along the contour) are p and
// q. Garrappa (2015), Sec. 3.1: the discretisation error exp(-2 pi d / h) of the strip of
// analyticity is balanced against the truncation error exp(mu (1 - (h n)^2)), and the
// level of the right singularity is capped so that exp(mu) eps stays below the target
// (round-off control, Sec. 3.3). f_bar is the amplification the singularities cause.
// log_eps is the log of the working precision's unit round-off (kLogEps for double).
ContourParameters OptimalParametersBounded(double phi_left, double phi_right, double p,
                                           double q, double log_tolerance, double log_eps) {
  constexpr double kSafety = 1.01;
  constexpr double kTiny = 1e-14;
  ContourParameters out;
  const double f_max = std::exp(log_tolerance - log_eps);
  const double sq_left = std::sqrt(phi_left);
  const double threshold = 2.0 * std::sqrt(log_tolerance - log_eps);
  const double sq_right = std::min(std::sqrt(phi_right), threshold - sq_left);
  if (!(sq_right > sq_left)) return out;

  double sq_left_bar = sq_left;
  double sq_right_bar = sq_right;
  double f_bar = 1.0;
  if (p < kTiny && q < kTiny) {
    // Neither end is singular: the region is used as it is.
  } else if (p < kTiny) {
    // Only the right end is singular: shrink the region from the right.
    const double f_min =
        sq_left > 0.0 ? kSafety * std::pow(sq_left / (sq_right - sq_left), q) : kSafety;
    if (!(f_min < f_max)) return out;
    f_bar = f_min + f_min / f_max * (f_max - f_min);
    const double fq = std::pow(f_bar, -1.0 / q);
    sq_right_bar = (2.0 * sq_right - fq * sq_left) / (2.0 + fq);
  } else if (q < kTiny) {
    // Only the left end is singular: shrink the region from the left.
    const double f_min = kSafety * std::pow(sq_right / (sq_right - sq_left), p);
    if (!(f_min < f_max)) return out;
    f_bar = f_min + f_min / f_max * (f_max - f_min);
    const double fp = std::pow(f_bar, -1.0 / p);
    sq_left_bar = (2.0 * sq_left + fp * sq_right) / (2.0 - fp);
  } else {
    // Both ends are singular.
    double f_min = kSafety * (sq_left + sq_right) / std::pow(sq_right - sq_left, std::max(p, q));
    if (!(f_min < f_max)) return out;
    f_min = std::max(f_min, 1.5);
    f_bar = f_min + f_min / f_max * (f_max - f_min);
    const double fp = std::pow(f_bar, -1.0 / p);
    const double fq = std::pow(f_bar, -1.0 / q);
    const double w = -phi_right / log_tolerance;
    const double den = 2.0 + w - (1.0 + w) * fp + fq;
    sq_left_bar = ((2.0 + w + fq) * sq_left + fp * sq_right) / den;
    sq_right_bar = (-(1.0 + w) * fq * sq_left + (2.0 + w - (1.0 + w) * fp) * sq_right) / den;
  }
  if (!(sq_right_bar > sq_left_bar)) return out;
  const double log_eps_bar = log_tolerance - std::log(f_bar);
  const double w = -sq_right_bar * sq_right_bar / log_eps_bar;
  const double centre = (1.0 + w) * sq_left_bar + sq_right_bar;
  out.mu = centre * centre / ((2.0 + w) * (2.0 + w));
  out.h = -2.0 * kPi / log_eps_bar * (sq_right_bar - sq_left_bar) / centre;
  const double n = std::ceil(std::sqrt(1.0 - log_eps_bar / out.mu) / out.h);
  if (!(n < 1e6)) return ContourParameters{};
  out.n = static_cast<int>(n);
  return out;
}

// Optimal parabola in the unbounded region to the right of the singularity at level
// phi_left with strength p (Garrappa 2015, Sec. 3.2): the level of the parabola is moved
// right of the singularity until the amplification f_bar is in [1, 10], then mu, h, n
// follow from the balance of discretisation and truncation errors (as for Weideman &
// Trefethen's parabola). When exp(mu) eps would exceed the target, mu is lowered to the
// round-off threshold if the singularity allows it; otherwise, unless
// `allow_roundoff_growth`, the region is rejected.
ContourParameters OptimalParametersUnbounded(double phi_left, double p, double log_tolerance,
                                             bool allow_roundoff_growth, double log_eps) {
  constexpr double kTiny = 1e-14;
  constexpr double kFMin = 1.0, kFMax = 10.0, kFTarget = 5.0;
  ContourParameters out;
  const double sq_phi = std::sqrt(phi_left);
  double phi_bar = phi_left > 0.0 ? phi_left * 1.01 : 0.01;
  double sq_phi_bar = std::sqrt(phi_bar);
  double a = 0.0, sq_mu = 0.0, n = 0.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double log_eps_phi = log_tolerance / phi_bar;
    n = std::ceil(phi_bar / kPi *
                  (1.0 - 1.5 * log_eps_phi + std::sqrt(1.0 - 2.0 * log_eps_phi)));
    a = kPi * n / phi_bar;
    sq_mu = sq_phi_bar * std::abs(4.0 - a) / std::abs(7.0 - std::sqrt(1.0 + 12.0 * a));
    const double f_bar = std::pow((sq_phi_bar - sq_phi) / sq_mu, -p);
    if (p < kTiny || (kFMin < f_bar && f_bar < kFMax)) break;
    sq_phi_bar = std::pow(kFTarget, -1.0 / p) * sq_mu + sq_phi;
    phi_bar = sq_phi_bar * sq_phi_bar;
  }
  out.mu = sq_mu * sq_mu;
  out.h = (-3.0 * a - 2.0 + 2.0 * std::sqrt(1.0 + 12.0 * a)) / (4.0 - a) / n;
  const double threshold = log_tolerance - log_eps;
  if (out.mu > threshold) {
    const double shift = p < kTiny ? 0.0 : std::pow(kFTarget, -1.0 / p) * std::sqrt(out.mu);
    const double phi_low = (shift + sq_phi) * (shift + sq_phi);
    if (phi_low < threshold) {
      // Lower the parabola to mu = threshold, still right of the singularity.
      const double w = std::sqrt(log_eps / (log_eps - log_tolerance));
      const double u = std::sqrt(-phi_low / log_eps);
      out.mu = threshold;
      n = std::ceil(w * log_tolerance / (2.0 * kPi * (u * w - 1.0)));
      out.h = w / n;
    } else if (!allow_roundoff_growth) {
      return ContourParameters{};
    }
  }
  if (!(n >= 1.0 && n < 1e6) || !(out.h > 0.0)) return ContourParameters{};
  out.n = static_cast<int>(n);
  return out;
}

// log(1 + i u)^2 = (log(1 + u^2), 2 atan u) at u = h k, k = 0..n: the shape of the
// parabola s = mu (1 + i u)^2 in log form, independent of mu and of (alpha, beta, gamma).
// Contours come in few shapes (the levels are on a grid), so one table per step h is kept
// per thread: evaluators with new parameters, as for mixed arguments, reuse it. The table
// of h serves every n (node k is the same for all), and grows when a longer one is asked
// for; the returned table holds at least n + 1 nodes.
const std::vector<std::complex<double>>& ParabolaLogShape(double h, int n) {
  thread_local std::map<double, std::vector<std::complex<double>>> shapes;
  auto it = shapes.find(h);
  if (it == shapes.end()) {
    if (shapes.size() >= 256) shapes.clear();
    it = shapes.emplace(h, std::vector<std::complex<double>>()).first;
  }
  std::vector<std::complex<double>>& shape = it->second;
  for (int k = static_cast<int>(shape.size()); k <= n; ++k) {
    const double u = h * k;
    shape.emplace_back(std::log1p(u * u), 2.0 * std::atan(u));
  }
  return shape;
}

// The exponents of the contour nodes k = 0..n (u = h k, log s = log mu + shape[k]): of
// s^{s_exponent} into re/im[k] and of e^{s - shift} s^{power} into re/im[n + 1 + k].
// Compiled for wider vectors where the CPU has them (the same bits: complex_exp.h).
FRODE_INTERNAL_WIDE_VECTOR_CLONES
void ContourNodeExponents(const std::complex<double>* shape, int n, double mu, double h,
                          double s_exponent, double power, double shift, double* re,
                          double* im) {
  const double log_mu = std::log(mu);
  const int count = n + 1;
  for (int k = 0; k <= n; ++k) {
    const double u = h * k;
    const double log_re = log_mu + shape[k].real(), log_im = shape[k].imag();
    const double s_re = mu * (1.0 - u * u), s_im = 2.0 * mu * u;
    re[k] = s_exponent * log_re;
    im[k] = s_exponent * log_im;
    re[count + k] = (s_re - shift) + power * log_re;
    im[count + k] = s_im + power * log_im;
  }
}

// The nodes -n..n (index k + n) from the exponentials of ContourNodeExponents: s_pow and
// the weight (h / pi) mu (1 + i u) e^{s - shift} s^{power}; the node at -u is the conjugate
// of the node at u.
FRODE_INTERNAL_WIDE_VECTOR_CLONES
void ContourNodes(const std::complex<double>* exponentials, int n, double mu, double h,
                  std::complex<double>* s_pow, std::complex<double>* weight) {
  const int count = n + 1;
  const double scale = (h / kPi) * mu;
  auto weight_at = [&](int k) {
    const double jr = scale * 1.0, ji = scale * (h * k);
    const std::complex<double> e = exponentials[count + k];
    return std::complex<double>(jr * e.real() - ji * e.imag(), jr * e.imag() + ji * e.real());
  };
  // u = 0 on its own: its node is stored once, as the conjugate, as it always was.
  s_pow[n] = std::conj(exponentials[0]);
  weight[n] = std::conj(weight_at(0));
  for (int k = 1; k <= n; ++k) {
    const std::complex<double> w = weight_at(k);
    s_pow[n + k] = exponentials[k];
    weight[n + k] = w;
    s_pow[n - k] = std::conj(exponentials[k]);
    weight[n - k] = std::conj(w);
  }
}

// A trapezoidal contour sum with what its error estimate needs: the sum of |terms|, the
// scale of its round-off (near-cancelling terms round alike, so the sum and not the
// root-sum-square of |terms|: measured against the reference, the error stays below
// ~1.6 eps sum|terms|); the rule with step 2h (the even nodes), whose difference from the
// full rule measures the discretisation error, which falls like exp(-2 pi d / h), so the
// step-h error is about the square of the step-2h error over the scale; and the last two
// terms at each end, whose ratio bounds the terms left out (they decay like exp(-mu u^2),
// each ratio smaller than the one before). Garrappa's parameters aim at a tolerance
// relative to the integrand's scale, not to a value that is small beside it, so these
// measures are taken as well. Real is double or, for the extended contour, long double.
template <typename Real>
struct ContourRule {
  std::complex<Real> sum;
  std::complex<Real> coarse_sum;  // step 2h
  Real l1 = 0;
  Real end_terms = 0;          // |t_n| (+ |t_-n|)
  Real next_to_end_terms = 0;  // |t_{n-1}| (+ |t_{1-n}|); none for n = 1

  Real Discretisation() const { return l1 > 0 ? std::norm(sum - coarse_sum) / l1 : Real(0); }
  Real Truncation() const {
    if (!(next_to_end_terms > end_terms)) return end_terms;
    const Real ratio = end_terms / next_to_end_terms;
    return end_terms * ratio / (1 - ratio);
  }
  // Round-off at unit round-off eps plus the largest of the quadrature measures.
  Real Error(Real eps, Real tolerance) const {
    return 2 * eps * l1 + std::max({tolerance * std::abs(sum), Discretisation(), Truncation()});
  }
};

// Geometric grid for the singularity levels.
int GridIndexDown(double phi) {
  return static_cast<int>(std::floor(kGridPerOctave * std::log2(phi)));
}
int GridIndexUp(double phi) {
  return static_cast<int>(std::ceil(kGridPerOctave * std::log2(phi)));
}
double GridValue(int index) { return std::exp2(index / kGridPerOctave); }

// A singularity of the Laplace transform away from the origin: s^alpha = z.
struct Pole {
  Complex s;
  double phi;  // level of the parabola through s: (Re s + |s|) / 2
  int branch;  // s = |z|^{1/alpha} exp(i (arg z + 2 pi branch) / alpha)
};

using ComplexExtended = std::complex<long double>;

// The pole of branch k in x87 extended precision (64-bit significand). A double pole
// location carries an absolute error of about eps |s| (|log z| / alpha + 1), which e^s
// turns into a relative error of the same size: for |s| = 1e6 that is 1e-10, far above
// the function's own rounding when residues cancel each other or the contour part.
ComplexExtended ExtendedPole(Complex z, double alpha, int branch) {
  constexpr long double kPiExtended = 3.141592653589793238462643383279502884L;
  const long double radius =
      powl(hypotl(z.real(), z.imag()), 1.0L / static_cast<long double>(alpha));
  const long double angle =
      (atan2l(z.imag(), z.real()) + 2.0L * kPiExtended * branch) / alpha;
  return {radius * cosl(angle), radius * sinl(angle)};
}

// e^w in x87 extended precision for the extended contour's nodes, where std::exp's
// cexpl and its argument reduction (glibc's sincosl reduces every |Im w| > pi/4 with the
// multiword __kernel_rem_pio2) were a fifth of a certified real evaluation with new
// parameters. Here Im w is reduced modulo pi/2 with pi/2 in two parts (40 + 64 bits, the
// product with the quadrant number exact for |Im w| <= 1e5, the reduced argument within
// an ulp), so sincosl runs its kernels only; the quadrant rotates the result. Other
// arguments go to std::exp.
ComplexExtended ExpExtended(ComplexExtended w) {
  constexpr long double kTwoOverPi = 0.63661977236758134307553505349L;
  constexpr long double kPiOver2Hi = 0x1.921fb54442p+0L;  // 40 significant bits
  constexpr long double kPiOver2Lo = 7.443547480486623123588639735846996875529e-13L;
  const long double x = w.imag();
  if (!(std::fabs(x) <= 1e5L) || !(w.real() <= 11000.0L)) return std::exp(w);
  // Rounded to an integer by adding and subtracting 1.5 * 2^(digits - 1) (nearbyintl saves
  // and restores the floating-point environment, a third of this function's cost).
  constexpr long double kRoundShift = [] {
    long double shift = 1.5L;
    for (int i = 1; i < std::numeric_limits<long double>::digits; ++i) shift *= 2.0L;
    return shift;
  }();
  const long double n = (x * kTwoOverPi + kRoundShift) - kRoundShift;
  const long double r = (x - n * kPiOver2Hi) - n * kPiOver2Lo;
  // Where long double arithmetic is not what its type says (valgrind runs x87 code in
  // double precision), the reduction is checked rather than trusted.
  if (!(std::fabs(r) <= 0.7854L)) return std::exp(w);
  long double sin_r, cos_r;
  sincosl(r, &sin_r, &cos_r);
  const long double e = expl(w.real());
  const int quadrant = static_cast<int>(static_cast<long long>(n) & 3);
  switch (quadrant) {
    case 0: return {e * cos_r, e * sin_r};
    case 1: return {-e * sin_r, e * cos_r};
    case 2: return {-e * cos_r, -e * sin_r};
    default: return {e * sin_r, -e * cos_r};
  }
}

// Extended precision carries log2(2^-63 / eps) = 11 more bits.
constexpr double kExtendedEpsilonRatio = 1.0 / 2048.0;
// Relative residue rounding above which the poles are located in extended precision.
constexpr double kExtendedResidueTrigger = 5e-14;
// Estimated relative error above which the Laplace inversion tries its other regions.
constexpr double kOtherRegionsTrigger = 5e-14;
// Estimated relative error above which the multiprecision series is tried: the double
// result cannot certify the 1e-13 the accuracy tests demand.
constexpr double kMultiprecisionTrigger = 1e-13;
// Limits of that fallback: its cost grows with the terms (~ e |z|^{1/alpha} / alpha) and
// the bits (~ |z|^{1/alpha} / ln 2 where the series cancels); beyond these a value keeps
// its double-precision estimate and status.
constexpr double kMultiprecisionMaxScaledModulus = 400.0;
constexpr int kMultiprecisionMaxBits = 1024;
constexpr int kMultiprecisionMaxTerms = 6000;
// An evaluator tries the extended-precision contour before the multiprecision series for
// this many fallbacks, and the series first after that (its coefficients are cached).
constexpr int kExtendedContourFallbacks = 2;

}  // namespace

const char* ToString(MittagLefflerStatus status) {
  switch (status) {
    case MittagLefflerStatus::kOk: return "ok";
    case MittagLefflerStatus::kOverflow: return "overflow";
    case MittagLefflerStatus::kReducedAccuracy: return "reduced_accuracy";
    case MittagLefflerStatus::kInaccurate: return "inaccurate";
    case MittagLefflerStatus::kInvalidArgument: return "invalid_argument";
  }
  return "unknown";
}

const char* ToString(MittagLefflerMethod method) {
  switch (method) {
    case MittagLefflerMethod::kNone: return "none";
    case MittagLefflerMethod::kSeries: return "series";
    case MittagLefflerMethod::kAsymptotic: return "asymptotic";
    case MittagLefflerMethod::kLaplace: return "laplace";
    case MittagLefflerMethod::kResidues: return "residues";
    case MittagLefflerMethod::kMultiprecisionSeries: return "multiprecision_series";
    case MittagLefflerMethod::kLaplaceExtended: return "laplace_extended";
  }
  return "unknown";
}

// Quadrature nodes of one contour, independent of z. For integer gamma = m the term of
// node k is weight[k] / (s_pow[k] - z)^m with s_pow = s^alpha and
// weight = (h / pi) mu (1 + i u) e^{s - shift} s^{alpha m - beta}; for other gamma it is
// weight[k] (1 - z s_pow[k])^{-gamma} with s_pow = s^{-alpha} and
// weight = (h / pi) mu (1 + i u) e^{s - shift} s^{-beta}. The factor (h/pi) mu (1 + i u)
// is h/(2 pi i) ds/du, so the sum over k = -n..n is the contour integral times
// exp(-shift). Index k + n stores node k.
struct Contour {
  ContourParameters parameters;
  double log_tolerance = kLogTolerance;
  double shift = 0.0;
  std::vector<Complex> s_pow;
  std::vector<Complex> weight;
};

struct MittagLefflerEvaluator::Impl {
  double alpha, beta, gamma;
  bool integer_gamma = false;
  int m = 1;                      // gamma when integer_gamma
  bool rational = false;          // Laplace transform is a rational function of s
  double origin_strength = 0.0;   // p of the origin (Garrappa 2015, Sec. 4)

  // Residue of e^s F(s) at a pole s of order m, as e^s s^e sum_j c_j s^j (see
  // ResiduePolynomial below).
  double residue_exponent = 0.0;
  std::vector<double> residue_coefficients;

  // Coefficients of the Taylor series and of the asymptotic expansion, each computed when
  // a sum first reaches its index (a tgamma each, ~0.1 us): an evaluator made for one
  // value, as for mixed arguments, pays for the terms its sum uses, not for a block.
  struct CoefficientTable {
    std::vector<double> values;
    double log_rising = 0.0;  // log((gamma)_k / k!) of the last value
    bool complete = false;    // no further values (all underflow, or the term limit)
  };
  CoefficientTable series;      // (gamma)_k / (k! Gamma(alpha k + beta))
  CoefficientTable asymptotic;  // (gamma)_k / (k! Gamma(beta - alpha(gamma + k)))

  // MittagLefflerAccuracy::kCertified: the multiprecision fallback is allowed. Created
  // on the first value the double algorithms cannot certify.
  bool certified = true;
#if FRODE_WITH_MULTIPRECISION
  std::unique_ptr<internal::MultiprecisionSeries> multiprecision;
#endif
  int fallbacks = 0;  // values the double-precision algorithms could not certify

  std::unordered_map<std::uint64_t, Contour> contours;
  std::unordered_map<std::uint64_t, ContourParameters> parameter_cache;
  std::vector<Pole> poles;  // scratch
  std::vector<ScaledComplex> parts_scratch;  // of CombineWithResidues

  Impl(double a, double b, double g) : alpha(a), beta(b), gamma(g) {
    integer_gamma = IsInteger(gamma) && gamma >= 1.0 && gamma <= 64.0;
    m = integer_gamma ? static_cast<int>(gamma) : 0;
    origin_strength = std::max(0.0, -2.0 * (alpha * gamma - beta + 1.0));
    const double n = alpha * gamma - beta;
    rational = integer_gamma && (alpha == 1.0 || alpha == 2.0) && IsInteger(n) && n >= 0.0;
    if (integer_gamma) BuildResiduePolynomial();
  }

  // The state of a new Impl(a, b, g) in this one, keeping the storage of its tables,
  // caches and scratch vectors: the free functions' cache recycles its least recently used
  // evaluator this way when parameters change on every call, which saves ~20 allocations
  // per call (a tenth of such a call). Everything that depends on the parameters is
  // rebuilt or cleared, so a recycled evaluator gives what a fresh one gives, bit for bit.
  void Reset(double a, double b, double g) {
    Impl fresh(a, b, g);
    auto recycle = [](auto& from, auto& to) {
      from.clear();
      to.swap(from);
    };
    recycle(series.values, fresh.series.values);
    recycle(asymptotic.values, fresh.asymptotic.values);
    recycle(contours, fresh.contours);
    recycle(parameter_cache, fresh.parameter_cache);
    recycle(poles, fresh.poles);
    recycle(parts_scratch, fresh.parts_scratch);
    *this = std::move(fresh);
  }

  // E^m_{alpha,beta} = (1/(m-1)!) d^{m-1}/dz^{m-1} E_{alpha,beta'} with
  // beta' = beta - alpha (m - 1) (Prabhakar's function with integer gamma). The residue of
  // the simple pole of E_{alpha,beta'} is (1/alpha) s^{1-beta'} e^s with s = z^{1/alpha};
  // since dz = alpha s^{alpha-1} ds, d/dz = (s^{1-alpha}/alpha) d/ds and
  //   d/dz [s^q e^s] = (q s^{q-alpha} + s^{q+1-alpha}) e^s / alpha.
  // After k steps the residue is e^s sum_{j=0}^{k} c_{k,j} s^{e_k + j}, e_k = e_0 - k alpha.
  void BuildResiduePolynomial() {
    const double beta_prime = beta - alpha * (m - 1);
    double exponent = 1.0 - beta_prime;
    std::vector<double> c = {1.0 / alpha};
    for (int k = 1; k < m; ++k) {
      std::vector<double> next(c.size() + 1, 0.0);
      for (std::size_t j = 0; j < c.size(); ++j) {
        next[j] += (exponent + j) * c[j] / alpha;
        next[j + 1] += c[j] / alpha;
      }
      c = std::move(next);
      exponent -= alpha;
    }
    double factorial = 1.0;
    for (int k = 2; k < m; ++k) factorial *= k;
    for (double& x : c) x /= factorial;
    residue_exponent = exponent;
    residue_coefficients = std::move(c);
  }

  // The residue at pole s, as a scaled complex.
  ScaledComplex Residue(Complex s) const {
    ScaledComplex r = ExpScaled(s + residue_exponent * std::log(s));
    r.mantissa *= ResiduePolynomial(s);
    return r;
  }

  // sum_j c_j s^j, in the precision of s (double, or long double for the extended contour).
  template <typename ComplexT>
  ComplexT ResiduePolynomial(ComplexT s) const {
    using RealT = typename ComplexT::value_type;
    ComplexT poly = 0;
    for (std::size_t j = residue_coefficients.size(); j-- > 0;) {
      poly = poly * s + static_cast<RealT>(residue_coefficients[j]);
    }
    return poly;
  }

  // The same residue with e^s taken from the extended-precision pole: only the factor e^s
  // amplifies the pole's rounding; s^e and the polynomial are well conditioned.
  ScaledComplex ResidueExtended(ComplexExtended s) const {
    const Complex s_double(static_cast<double>(s.real()), static_cast<double>(s.imag()));
    ScaledComplex r = ExpScaled(residue_exponent * std::log(s_double));
    // e^{Re s} = e^{log_scale} e^{rest} with log_scale a double and the rest exact-ish.
    const double log_scale = static_cast<double>(s.real());
    const long double rest = s.real() - static_cast<long double>(log_scale);
    const long double im = s.imag();
    const Complex phase(static_cast<double>(cosl(im) * expl(rest)),
                        static_cast<double>(sinl(im) * expl(rest)));
    r.mantissa *= phase * ResiduePolynomial(s_double);
    r.log_scale += log_scale;
    return r;
  }

  // Appends the residues of poles[first..] to parts and returns their rounding (absolute).
  // In double precision the pole's rounding makes that about |residue| |s| eps (the
  // conditioning of e^s); `extended` locates the poles in long double, which removes it
  // where the residues cancel, e.g. cos(sqrt(200)) = E_2(-200) near its zero.
  double AddResidues(Complex z, std::size_t first, bool extended,
                     std::vector<ScaledComplex>* parts) const {
    double rounding = 0.0;
    const double log_term = std::abs(std::log(std::abs(z))) / alpha + 2.0;
    for (std::size_t i = first; i < poles.size(); ++i) {
      const Pole& pole = poles[i];
      const double abs_s = Modulus(pole.s);
      ScaledComplex r;
      double relative;
      if (extended) {
        r = ResidueExtended(ExtendedPole(z, alpha, pole.branch));
        relative = (4.0 + abs_s * log_term * kExtendedEpsilonRatio) * kEps;
      } else {
        r = Residue(pole.s);
        relative = (4.0 + abs_s) * kEps;
      }
      parts->push_back(r);
      rounding += Magnitude(r) * relative;
    }
    return rounding;
  }

  // Residues in double precision first; again in extended precision when their rounding
  // would dominate the value's error and exceed kExtendedResidueTrigger of it (the long
  // double pole costs ~1 us, more than a whole time-grid evaluation). Returns the combined
  // value of `other` (the contour or expansion part, if any) and the residues, with
  // `other_error` (the absolute error of `other`) plus the residue rounding as its
  // estimate. The parts go into a scratch vector of the evaluator: no allocation per value.
  MittagLefflerResult CombineWithResidues(Complex z, const ScaledComplex* other,
                                          std::size_t first_pole, MittagLefflerMethod method,
                                          double other_error) {
    std::vector<ScaledComplex>& parts = parts_scratch;
    parts.clear();
    if (other != nullptr) parts.push_back(*other);
    const std::size_t fixed = parts.size();
    double rounding = AddResidues(z, first_pole, false, &parts);
    MittagLefflerResult result = Combine(parts, method, 0.0);
    if (result.status == MittagLefflerStatus::kOverflow) return result;
    if (rounding > std::max(kExtendedResidueTrigger * Modulus(result.value), other_error)) {
      parts.resize(fixed);
      rounding = AddResidues(z, first_pole, true, &parts);
      result = Combine(parts, method, 0.0);
      if (result.status == MittagLefflerStatus::kOverflow) return result;
    }
    result.error_estimate = other_error + rounding;
    return result;
  }

  // ---- Taylor series ---------------------------------------------------------------
  // (gamma)_k / k! by its recurrence, kept in logs beyond the double range: advances
  // table->log_rising to index k = table->values.size().
  void AdvanceLogRising(CoefficientTable* table) const {
    const std::size_t k = table->values.size();
    // gamma = 1: (1)_k / k! = 1, log 1 = 0 exactly, without a log per coefficient.
    if (k > 0 && gamma != 1.0) {
      table->log_rising += std::log((gamma + k - 1.0) / static_cast<double>(k));
    }
  }

  // Appends the next series coefficient; false when the table is complete.
  bool NextSeriesCoefficient() {
    if (series.complete) return false;
    AdvanceLogRising(&series);
    const std::size_t k = series.values.size();
    const double x = alpha * k + beta;
    double c;
    if (x <= 0.0 && IsInteger(x)) {
      c = 0.0;
    } else if (x < 171.0 && series.log_rising < 700.0) {
      // gamma = 1: (1)_k / k! = 1 exactly, without an exp per coefficient.
      const double recip_gamma = internal::ReciprocalGammaFast(x);
      c = series.log_rising == 0.0 ? recip_gamma : std::exp(series.log_rising) * recip_gamma;
    } else {
      int sign = 1;
      const double lg = lgamma_r(x, &sign);
      c = sign * std::exp(series.log_rising - lg);
    }
    if (series.values.empty()) series.values.reserve(32);  // one allocation, not six
    series.values.push_back(c);
    // Past x = 2 a zero coefficient means all further terms underflow.
    series.complete = (c == 0.0 && x > 2.0) ||
                      series.values.size() >= static_cast<std::size_t>(kMaxSeriesTerms);
    return true;
  }

  // Sums the series; returns false if it does not converge or cancels too much.
  bool Series(Complex z, Complex* value, double* error) {
    const double az = Modulus(z);
    Complex sum = 0.0, power = 1.0;
    double abs_sum = 0.0;
    int small_in_a_row = 0;
    std::size_t k = 0;
    for (;; ++k) {
      if (k == series.values.size() && !NextSeriesCoefficient()) break;
      const Complex term = series.values[k] * power;
      sum += term;
      const double abs_term = std::abs(term.real()) + std::abs(term.imag());
      abs_sum += abs_term;
      // Stop once the terms are negligible and past the hump of (gamma)_k / Gamma. On the
      // real axis |sum| is |Re sum| without the hypot (hypot(x, 0) = |x| exactly, C11
      // F.10.4.3): 41 % of the instructions of an exact solution on a grid (issue 21).
      const double x = alpha * k + beta;
      const double abs_sum_now = sum.imag() == 0.0 ? std::abs(sum.real()) : Modulus(sum);
      if (abs_term <= 0.25 * kEps * abs_sum_now && x > 1.0 && k > gamma) {
        if (++small_in_a_row >= 2) break;
      } else {
        small_in_a_row = 0;
      }
      power *= z;
      // power == 0 exactly when |power| == 0, without the hypot per term.
      if (az > 0.0 && power == Complex(0.0, 0.0)) break;
    }
    if (k >= static_cast<std::size_t>(kMaxSeriesTerms) - 1) return false;
    *value = sum;
    // Each term carries a relative rounding of a few eps (Gamma function, powers, the
    // additions); the sum inherits that in absolute terms of the sum of |terms|.
    *error = 4.0 * kEps * abs_sum;
    return true;
  }

  // ---- Asymptotic expansion --------------------------------------------------------
  // Appends the next expansion coefficient; false when the table is complete.
  bool NextAsymptoticCoefficient() {
    if (asymptotic.complete) return false;
    AdvanceLogRising(&asymptotic);
    const double x = beta - alpha * (gamma + asymptotic.values.size());
    if (asymptotic.values.empty()) asymptotic.values.reserve(32);
    asymptotic.values.push_back(std::exp(asymptotic.log_rising) * ReciprocalGamma(x));
    asymptotic.complete =
        asymptotic.values.size() >= static_cast<std::size_t>(kMaxAsymptoticTerms);
    return true;
  }

  // Hankel-contour part of the inverse Laplace transform for large |z|:
  //   (-z)^{-gamma} sum_k (gamma)_k / k! z^{-k} / Gamma(beta - alpha gamma - alpha k),
  // from (s^alpha - z)^{-gamma} = (-z)^{-gamma} (1 - s^alpha / z)^{-gamma} and Hankel's
  // 1/Gamma(x) = (1/2 pi i) int_Ha e^s s^{-x} ds. The remainder after the smallest term is
  // exponentially small, O(exp(-|z|^{1/alpha})) (Gorenflo, Kilbas, Mainardi & Rogosin,
  // "Mittag-Leffler Functions", Thm. 4.3 for gamma = 1). Returns false if the terms do not
  // fall below eps before they start to grow.
  bool AsymptoticAlgebraic(Complex z, Complex* value, double* error) {
    const Complex w = 1.0 / z;
    const double aw = Modulus(w);
    Complex sum = 0.0, power = 1.0;
    double abs_sum = 0.0, previous = kInf;
    bool converged = false;
    int growing = 0, negligible = 0;
    std::size_t terms_used = 0;
    for (std::size_t k = 0;; ++k) {
      if (k == asymptotic.values.size() && !NextAsymptoticCoefficient()) break;
      const Complex term = asymptotic.values[k] * power;
      const double abs_term = Modulus(term);
      sum += term;
      abs_sum += abs_term;
      // Converged after two negligible terms in a row: 1/Gamma(beta - alpha(gamma + k))
      // vanishes for isolated k (beta = alpha makes the first term zero).
      if (k >= 1 && abs_term < previous && abs_term <= 0.25 * kEps * Modulus(sum)) {
        if (++negligible >= 2) {
          converged = true;
          terms_used = k + 1;
          break;
        }
      } else {
        negligible = 0;
      }
      // 1/Gamma of a negative argument can vanish or be small for isolated k, so a single
      // small term does not prove convergence; growth for several terms proves divergence.
      if (abs_term > previous && abs_term > 0.0) {
        if (++growing >= 3) break;
      } else {
        growing = 0;
      }
      if (abs_term > 0.0) previous = abs_term;
      power *= w;
      if (aw == 0.0) {
        converged = true;
        terms_used = k + 1;
        break;
      }
    }
    if (!converged) return false;
    const Complex prefactor =
        integer_gamma ? std::pow(-z, -m) : std::exp(-gamma * std::log(-z));
    *value = prefactor * sum;
    // Remainder after K terms: the integrand of the Hankel integral is the next term times
    // (1 - s^alpha/z)^{-gamma-...}. On Hankel rays arg s = +-(pi - psi),
    // s^alpha / z = x e^{i phi} and |1 - x e^{i phi}| >= c with c = |sin phi| if
    // cos phi > 0, else 1; with int |e^s s^{-x}| |ds| = Gamma(1 - x) / cos(psi)^{1 - x} the
    // remainder is bounded by the next term with its 1/Gamma replaced by
    // Gamma(1-x) / (pi c^gamma cos(psi)^{1-x}). On the negative axis (psi = 0) c vanishes
    // when a pole lies on the cut (arg z = +-alpha pi, where the expansion's exponential
    // terms switch on): rays turned by psi avoid it, at the price of the residues of the
    // poles they sweep over, which are added to the bound (for integer gamma; the branch
    // points of other gamma have no such simple bound).
    const double theta = std::arg(z);
    const double next = static_cast<double>(terms_used);
    double log_rising = 0.0;  // log (gamma)_{K} / K!
    for (double j = 0; j < next && gamma != 1.0; ++j) {
      log_rising += std::log((gamma + j) / (j + 1.0));
    }
    const double x = beta - alpha * (gamma + next);
    const double log_next_term =
        log_rising + std::lgamma(1.0 - x) - std::log(kPi) + next * std::log(aw);
    const double radius = std::pow(Modulus(z), 1.0 / alpha);
    const int k_min = static_cast<int>(std::floor(-alpha / 2.0 - theta / (2.0 * kPi)));
    const int k_max = static_cast<int>(std::ceil(alpha / 2.0 - theta / (2.0 * kPi)));
    double remainder = kInf;
    for (double psi : {0.0, 0.2, 0.4, 0.6, 0.8}) {
      double c = 1.0;
      for (double sign : {1.0, -1.0}) {
        const double phi = std::remainder(sign * alpha * (kPi - psi) - theta, 2.0 * kPi);
        if (std::cos(phi) > 0.0) c = std::min(c, std::abs(std::sin(phi)));
      }
      if (!(c > 0.0)) continue;
      double swept = 0.0;
      bool bounded = true;
      for (int k = k_min; k <= k_max && bounded; ++k) {
        const double angle = std::abs((theta + 2.0 * kPi * k) / alpha);
        const bool on_cut = std::abs(angle - kPi) <= 1e-12 * kPi;
        if (!(on_cut || (angle > kPi - psi && angle < kPi))) continue;
        if (!integer_gamma) {
          bounded = false;
        } else {
          swept += Magnitude(Residue(std::polar(radius, angle)));
        }
      }
      if (!bounded) continue;
      const double log_bound = log_next_term - std::max(1.0, gamma) * std::log(c) +
                               (x - 1.0) * std::log(std::cos(psi));
      remainder = std::min(remainder, Modulus(prefactor) * std::exp(log_bound) + swept);
      if (psi == 0.0 && c >= 0.25) break;  // turning the rays cannot gain much more
    }
    *error = remainder + 4.0 * kEps * Modulus(prefactor) * abs_sum;
    return true;
  }

  // ---- Singularities ---------------------------------------------------------------
  // Poles s with s^alpha = z in the principal sheet |arg s| < pi, sorted by level phi.
  void FindPoles(Complex z, bool all_roots) {
    poles.clear();
    const double theta = std::arg(z);
    const double radius = std::pow(std::abs(z), 1.0 / alpha);
    if (all_roots) {
      // Rational transform (integer alpha): every root, the negative axis included.
      const int count = static_cast<int>(alpha);
      for (int k = 0; k < count; ++k) {
        const Complex s = std::polar(radius, (theta + 2.0 * kPi * k) / alpha);
        poles.push_back({s, 0.5 * (s.real() + radius), k});
      }
      return;
    }
    const int k_min = static_cast<int>(std::ceil(-alpha / 2.0 - theta / (2.0 * kPi)));
    const int k_max = static_cast<int>(std::floor(alpha / 2.0 - theta / (2.0 * kPi)));
    for (int k = k_min; k <= k_max; ++k) {
      const double angle = (theta + 2.0 * kPi * k) / alpha;
      const Complex s = std::polar(radius, angle);
      const double phi = 0.5 * (s.real() + radius);
      // Poles on the negative axis lie on the branch cut, inside every parabola: they are
      // not poles of the principal branch (Garrappa 2015, Sec. 4).
      if (phi > 1e-15 * std::max(1.0, radius) && std::abs(angle) < kPi) {
        poles.push_back({s, phi, k});
      }
    }
    std::sort(poles.begin(), poles.end(),
              [](const Pole& a, const Pole& b) { return a.phi < b.phi; });
  }


  // ---- Laplace transform inversion -------------------------------------------------
  // Region kinds, for the cache key.
  enum RegionKind : std::uint64_t {
    kBoundedFromOrigin = 0,
    kBoundedBetweenPoles = 1,
    kUnboundedFromOrigin = 2,
    kUnboundedFromPole = 3,
    kUnboundedRoundoffGrowth = 4,
  };

  static std::uint64_t Key(RegionKind kind, int left, int right, int relax) {
    constexpr std::uint64_t kMask = (1ULL << 27) - 1;
    auto pack = [](int v) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + (1LL << 26)) & kMask;
    };
    return (static_cast<std::uint64_t>(kind) << 60) |
           (static_cast<std::uint64_t>(relax & 0x3f) << 54) | (pack(left) << 27) | pack(right);
  }

  struct Region {
    std::uint64_t key = 0;
    bool cacheable = true;
    ContourParameters parameters;
    double log_tolerance = kLogTolerance;
    std::size_t first_pole_right = 0;  // residues of poles[first_pole_right..] are added
    bool forced = false;               // round-off growth accepted (no admissible region)
  };

  // Parameters of region j (between level j and j+1; level 0 is the origin, level i > 0
  // is poles[i-1]). The levels are rounded to the grid towards the inside of the region.
  // log_eps other than kLogEps (the extended-precision contour) is never cached: its
  // tolerance is set per argument.
  Region RegionParameters(std::size_t j, int relax, double log_tolerance, bool force_growth,
                          double log_eps = kLogEps) {
    Region region;
    region.cacheable = log_eps == kLogEps;
    region.first_pole_right = j;
    region.log_tolerance = log_tolerance;
    const bool unbounded = j == poles.size();
    const double exact_left = j == 0 ? 0.0 : poles[j - 1].phi;
    const double exact_right = unbounded ? kInf : poles[j].phi;
    int left_index = std::numeric_limits<int>::min() / 4;
    int right_index = std::numeric_limits<int>::max() / 4;
    double left = 0.0, right = kInf;
    if (j > 0) {
      left_index = GridIndexUp(exact_left);
      left = GridValue(left_index);
    }
    if (!unbounded) {
      right_index = GridIndexDown(exact_right);
      right = GridValue(right_index);
    }
    if (!(left < right) || !region.cacheable) {
      // The cell is too narrow for the grid, or the parameters are not for the cache:
      // exact levels.
      region.cacheable = false;
      left = exact_left;
      right = exact_right;
    }
    RegionKind kind;
    if (unbounded) {
      kind = force_growth ? kUnboundedRoundoffGrowth
                          : (j == 0 ? kUnboundedFromOrigin : kUnboundedFromPole);
    } else {
      kind = j == 0 ? kBoundedFromOrigin : kBoundedBetweenPoles;
    }
    region.key = Key(kind, left_index, right_index, relax);
    if (region.cacheable) {
      auto it = parameter_cache.find(region.key);
      if (it != parameter_cache.end()) {
        region.parameters = it->second;
        return region;
      }
    }
    const double p = j == 0 ? origin_strength : gamma;
    if (unbounded) {
      region.parameters =
          OptimalParametersUnbounded(left, p, log_tolerance, force_growth, log_eps);
    } else {
      region.parameters =
          OptimalParametersBounded(left, right, p, gamma, log_tolerance, log_eps);
    }
    if (region.cacheable) {
      if (parameter_cache.size() > 8 * kMaxCachedContours) parameter_cache.clear();
      parameter_cache.emplace(region.key, region.parameters);
    }
    return region;
  }

  // Region j if it is admissible (it starts left of the round-off threshold, is not empty,
  // and has usable parameters). For non-integer gamma the singularities are branch points,
  // so only the region right of all of them (j = poles.size()) qualifies.
  bool AdmissibleRegion(std::size_t j, int relax, double log_tolerance, Region* region,
                        double log_eps = kLogEps) {
    if (!integer_gamma && j < poles.size()) return false;
    const double left = j == 0 ? 0.0 : poles[j - 1].phi;
    const double right = j == poles.size() ? kInf : poles[j].phi;
    if (!(left < log_tolerance - log_eps) || !(left < right)) return false;
    *region = RegionParameters(j, relax, log_tolerance, false, log_eps);
    return region->parameters.usable();
  }

  // Chooses the admissible region with the fewest nodes (Garrappa 2015, Sec. 4); if every
  // choice needs more than kMaxHalfNodes nodes the tolerance is relaxed by 10.
  bool ChooseRegion(Region* chosen) {
    for (int relax = 0; relax <= 6; ++relax) {
      const double log_tolerance = kLogTolerance + relax * std::log(10.0);
      bool found = false;
      Region best;
      for (std::size_t j = 0; j <= poles.size(); ++j) {
        Region region;
        if (!AdmissibleRegion(j, relax, log_tolerance, &region)) continue;
        if (!found || region.parameters.n < best.parameters.n) {
          best = region;
          found = true;
        }
      }
      if (found && best.parameters.n <= kMaxHalfNodes) {
        *chosen = best;
        return true;
      }
    }
    // No admissible region: integrate right of every singularity and accept the growth
    // of round-off exp(mu) eps; the error estimate reports it.
    Region region = RegionParameters(poles.size(), 0, kLogTolerance, true);
    region.forced = true;
    if (!region.parameters.usable()) return false;
    *chosen = region;
    return true;
  }

  void BuildContour(const ContourParameters& parameters, double log_tolerance,
                    Contour* contour) {
    contour->parameters = parameters;
    contour->log_tolerance = log_tolerance;
    const double mu = parameters.mu, h = parameters.h;
    const int n = parameters.n;
    contour->shift = mu > 600.0 ? mu : 0.0;
    contour->s_pow.resize(2 * n + 1);
    contour->weight.resize(2 * n + 1);
    const double power = integer_gamma ? alpha * m - beta : -beta;
    const double s_exponent = integer_gamma ? alpha : -alpha;
    const std::vector<Complex>& shape = ParabolaLogShape(h, n);
    // The parabola is symmetric about the real axis and the parameters are real, so the
    // node at -u is the conjugate of the node at u: half the complex exponentials. The
    // exponents of s^alpha (nodes 0..n) and of e^s s^power (n+1..2n+1) first, then their
    // exponentials in one vectorised pass.
    // Per thread, not per evaluator: an evaluator for one value would allocate them anew.
    thread_local std::vector<double> exponent_re, exponent_im;
    thread_local std::vector<Complex> exponential;
    const int count = n + 1;
    exponent_re.resize(2 * count);
    exponent_im.resize(2 * count);
    exponential.resize(2 * count);
    ContourNodeExponents(shape.data(), n, mu, h, s_exponent, power, contour->shift,
                         exponent_re.data(), exponent_im.data());
    internal::ExpComplexMany(exponent_re.data(), exponent_im.data(), exponential.data(),
                             2 * count);
    ContourNodes(exponential.data(), n, mu, h, contour->s_pow.data(), contour->weight.data());
    if (count > 4096) {  // a rare huge contour does not keep its scratch for the thread
      std::vector<double>().swap(exponent_re);
      std::vector<double>().swap(exponent_im);
      std::vector<Complex>().swap(exponential);
    }
  }

  const Contour& GetContour(const Region& region, Contour* scratch) {
    if (region.cacheable) {
      auto it = contours.find(region.key);
      if (it != contours.end()) return it->second;
      if (contours.size() >= kMaxCachedContours) contours.clear();
      Contour& contour = contours[region.key];
      BuildContour(region.parameters, region.log_tolerance, &contour);
      return contour;
    }
    BuildContour(region.parameters, region.log_tolerance, scratch);
    return *scratch;
  }

  // Real z and gamma = 1 (the time grids): the terms w_k / (s_pow_k - z), k = 1..n, of the
  // upper half (the lower half holds their conjugates), summed over the even and the odd k
  // separately: two independent sums the compiler keeps in the two lanes of a vector
  // register (one division and one square root for both), and the even one is the
  // step-2h rule the error estimate needs anyway. Returns {sum Re t, sum |t|} per parity.
  struct ParitySums {
    double re[2] = {0.0, 0.0};  // [0]: even k, [1]: odd k
    double abs[2] = {0.0, 0.0};
  };
  static ParitySums FirstPowerParitySums(const Contour& contour, double zr) {
    const int n = contour.parameters.n;
    const Complex* sp = contour.s_pow.data() + n;
    const Complex* w = contour.weight.data() + n;
    ParitySums sums;
    auto add = [&](int k, int lane) {
      const double dr = sp[k].real() - zr, di = sp[k].imag();
      const double inv = 1.0 / (dr * dr + di * di);
      const double qr = dr * inv, qi = -di * inv;
      const double wr = w[k].real(), wi = w[k].imag();
      const double tr = wr * qr - wi * qi, ti = wr * qi + wi * qr;
      sums.re[lane] += tr;
      sums.abs[lane] += std::sqrt(tr * tr + ti * ti);
    };
    int k = 1;
    for (; k + 1 <= n; k += 2) {
      add(k + 1, 0);
      add(k, 1);
    }
    if (k == n) add(k, 1);
    return sums;
  }

  // |w_k / (s_pow_k - z)^m|, for the end terms of the real-z rule.
  double AbsTerm(const Contour& contour, int k, double zr) const {
    const int n = contour.parameters.n;
    const Complex d = contour.s_pow[k + n] - zr;
    return std::sqrt(std::norm(contour.weight[k + n])) / std::pow(std::sqrt(std::norm(d)), m);
  }

  ContourRule<double> ContourSum(const Contour& contour, Complex z) {
    const int n = contour.parameters.n;
    const Complex* sp = contour.s_pow.data() + n;
    const Complex* w = contour.weight.data() + n;
    const bool real_z = z.imag() == 0.0;
    const double zr = z.real(), zi = z.imag();
    double re = 0.0, im = 0.0, even_re = 0.0, even_im = 0.0, l1 = 0.0;
    auto term = [&](int k) -> Complex {
      if (integer_gamma) {
        // w / (s^alpha - z)^m with the division written out: std::complex division
        // guards against overflow that cannot happen here (|z| <= 1e100 on this path).
        const double dr = sp[k].real() - zr, di = sp[k].imag() - zi;
        const double inv = 1.0 / (dr * dr + di * di);
        Complex q(dr * inv, -di * inv);  // 1 / d
        Complex t = MultiplyFinite(w[k], q);
        for (int i = 1; i < m; ++i) t = MultiplyFinite(t, q);
        return t;
      }
      // w (1 - z s^{-alpha})^{-gamma}: principal branch, continuous right of all
      // singularities since the cuts are the segments from 0 to each singularity.
      return w[k] * internal::ExpComplex(-gamma * std::log(1.0 - z * sp[k]));
    };
    ContourRule<double> out;
    if (real_z) {
      const Complex t0 = term(0);
      re = even_re = t0.real();
      l1 = std::abs(t0);
      // |t| as sqrt(norm): std::abs (hypot) guards against an overflow that cannot happen
      // for these terms, and cost a third of a time-grid evaluation.
      if (integer_gamma && m == 1) {
        const ParitySums sums = FirstPowerParitySums(contour, zr);
        re += 2.0 * (sums.re[0] + sums.re[1]);
        even_re += 2.0 * sums.re[0];
        l1 += 2.0 * (sums.abs[0] + sums.abs[1]);
        out.end_terms = 2.0 * AbsTerm(contour, n, zr);
        if (n >= 2) out.next_to_end_terms = 2.0 * AbsTerm(contour, n - 1, zr);
      } else {
        for (int k = 1; k <= n; ++k) {
          const Complex t = term(k);
          const double abs_t = std::sqrt(std::norm(t));
          re += 2.0 * t.real();
          if ((k & 1) == 0) even_re += 2.0 * t.real();
          l1 += 2.0 * abs_t;
          if (k == n) out.end_terms = 2.0 * abs_t;
          if (k == n - 1) out.next_to_end_terms = 2.0 * abs_t;
        }
      }
    } else {
      for (int k = -n; k <= n; ++k) {
        const Complex t = term(k);
        re += t.real();
        im += t.imag();
        if ((k & 1) == 0) {
          even_re += t.real();
          even_im += t.imag();
        }
        const double abs_t = std::sqrt(std::norm(t));
        l1 += abs_t;
        if (k == n || k == -n) out.end_terms += abs_t;
        if (k == n - 1 || k == 1 - n) out.next_to_end_terms += abs_t;
      }
    }
    out.sum = {re, im};
    out.coarse_sum = 2.0 * Complex(even_re, even_im);
    out.l1 = l1;
    return out;
  }

  // ---- Combination of the parts ----------------------------------------------------
  // Adds scaled parts and decides overflow. `exact_abs` is the sum of |part| used for the
  // rounding estimate.
  static MittagLefflerResult Combine(const std::vector<ScaledComplex>& parts,
                                     MittagLefflerMethod method, double method_error) {
    MittagLefflerResult result;
    result.method = method;
    double top = -kInf;
    for (const ScaledComplex& p : parts) {
      if (Modulus(p.mantissa) > 0.0) top = std::max(top, p.log_scale);
    }
    if (top == -kInf) {
      result.value = 0.0;
      result.error_estimate = method_error;
      return result;
    }
    Complex sum = 0.0;
    for (const ScaledComplex& p : parts) sum += p.mantissa * std::exp(p.log_scale - top);
    const double magnitude = Modulus(sum);
    if (magnitude > 0.0 && std::log(magnitude) + top > kLogMax) {
      result.value = DirectedInfinity(sum);
      result.status = MittagLefflerStatus::kOverflow;
      result.error_estimate = kInf;
      char log_e[32];
      std::snprintf(log_e, sizeof log_e, "%.6g", std::log(magnitude) + top);
      result.message = std::string("|E| exceeds the largest double (log|E| = ") + log_e + ")";
      return result;
    }
    result.value = sum * std::exp(top);
    result.error_estimate = method_error * std::exp(top);
    return result;
  }

  MittagLefflerResult Laplace(Complex z) {
    FindPoles(z, false);
    Region region;
    if (!ChooseRegion(&region)) {
      MittagLefflerResult result;
      result.value = kNaN;
      result.status = MittagLefflerStatus::kReducedAccuracy;
      result.method = MittagLefflerMethod::kLaplace;
      result.error_estimate = kInf;
      result.message = "no usable integration contour";
      return result;
    }
    MittagLefflerResult result = LaplaceInRegion(z, region);
    if (result.status == MittagLefflerStatus::kOverflow ||
        result.error_estimate <= kOtherRegionsTrigger * Modulus(result.value)) {
      return result;
    }
    // The region with the fewest nodes can leave the value as a small difference of the
    // contour part and the residues: E_{a,a}(z) = O(z^-2) near the negative axis, where
    // a pole left of the contour contributes O(1). Another admissible region, right of
    // that pole, integrates the small value directly; its estimate decides.
    for (std::size_t j = 0; j <= poles.size(); ++j) {
      Region other;
      if (j == region.first_pole_right ||
          !AdmissibleRegion(j, 0, kLogTolerance, &other) ||
          other.parameters.n > 4 * kMaxHalfNodes) {
        continue;
      }
      MittagLefflerResult candidate = LaplaceInRegion(z, other);
      if (candidate.error_estimate < result.error_estimate) result = candidate;
    }
    return result;
  }

  MittagLefflerResult LaplaceInRegion(Complex z, const Region& region) {
    Contour scratch;
    const Contour& contour = GetContour(region, &scratch);
    const ContourRule<double> rule = ContourSum(contour, z);
    const double contour_error =
        Magnitude({rule.Error(kEps, std::exp(contour.log_tolerance)), contour.shift});
    const ScaledComplex contour_part{rule.sum, contour.shift};
    return CombineWithResidues(z, &contour_part, region.first_pole_right,
                               MittagLefflerMethod::kLaplace, contour_error);
  }

  // ---- Laplace inversion in extended precision ---------------------------------------
  // Where the double-precision contour cannot certify 1e-13 |E|, the cause is mostly
  // cancellation: sum |terms| (and the residues) exceed |E| by 1e2-1e4, and Garrappa's
  // tolerance is relative to that scale, not to |E|. In x87 long double (eps 2^-64, 2048x
  // smaller) the same contour family can aim at a tolerance relative to |E|: the round-off
  // threshold exp(mu) eps < tolerance moves by log 2048. Nodes, sum, residues and their
  // combination are all long double; the estimate decides whether the value is kept.
  // Integer gamma only (the residues of branch points have no closed form); ~20-40 us
  // against 0.4-2.4 ms for the multiprecision series on a parameter set's first call.
  bool LaplaceExtended(Complex z, const MittagLefflerResult& double_result,
                       MittagLefflerResult* out) {
    using Real = long double;
    using ComplexX = std::complex<long double>;
    constexpr double kLogEpsExtended = -44.3614195558365;  // log(2^-64)
    constexpr Real kEpsExtended = 1.0842021724855044340e-19L;
    if (!integer_gamma) return false;
    const double magnitude = Modulus(double_result.value);
    if (!(magnitude > 0.0) || !std::isfinite(double_result.error_estimate)) return false;
    // How far the double pass cancelled: its estimate is about 2 eps sum|terms|.
    const double cancellation =
        std::max(1.0, double_result.error_estimate / (2.0 * kEps * magnitude));
    // Aim the quadrature at 5e-15 |E|: Garrappa's tolerance is relative to the scale
    // sum|terms| ~ cancellation |E|, and 5e-15 leaves room inside the 1e-13 to certify.
    const double log_tolerance =
        std::max(std::log(5e-15 / cancellation), kLogEpsExtended + 2.0);
    FindPoles(z, false);
    Region region;
    bool found = false;
    for (std::size_t j = 0; j <= poles.size(); ++j) {
      Region candidate;
      if (!AdmissibleRegion(j, 0, log_tolerance, &candidate, kLogEpsExtended) ||
          candidate.parameters.n > 4 * kMaxHalfNodes || candidate.parameters.mu > 600.0) {
        continue;
      }
      if (!found || candidate.parameters.n < region.parameters.n) {
        region = candidate;
        found = true;
      }
    }
    if (!found) return false;
    const Real mu = region.parameters.mu;
    const Real log_mu = logl(mu);
    const Real power = alpha * m - beta;
    const ComplexX zx(z.real(), z.imag());
    // The rule with step h on nodes -n..n (the nodes at -u are the conjugates of those at
    // u: half the transcendentals). The exponentials of node k are kept: the rule with step
    // h/2 has node 2k at the same u (h/2 * 2k and h * k round alike), so a refinement
    // computes only its odd nodes.
    struct NodeExponentials {
      ComplexX weight_exp;  // e^{s + power log s}
      ComplexX s_pow;       // s^alpha
    };
    std::vector<NodeExponentials> previous, current;
    auto rule = [&](Real h, int n) {
      ContourRule<Real> out;
      ComplexX even_sum = 0.0L;
      current.resize(n + 1);
      for (int k = 0; k <= n; ++k) {
        const Real u = h * k;
        if (!previous.empty() && (k & 1) == 0) {
          current[k] = previous[k / 2];
        } else {
          const ComplexX log_s(log_mu + log1pl(u * u), 2.0L * atanl(u));
          const ComplexX s(mu * (1.0L - u * u), 2.0L * mu * u);
          current[k] = {ExpExtended(s + power * log_s),
                        ExpExtended(static_cast<Real>(alpha) * log_s)};
        }
        const ComplexX jacobian = (h / static_cast<Real>(kPi)) * mu * ComplexX(1.0L, u);
        const ComplexX weight = jacobian * current[k].weight_exp;
        const ComplexX s_pow = current[k].s_pow;
        for (int sign : {1, -1}) {
          if (k == 0 && sign < 0) break;
          const ComplexX d = (sign > 0 ? s_pow : std::conj(s_pow)) - zx;
          ComplexX term = sign > 0 ? weight : std::conj(weight);
          for (int i = 0; i < m; ++i) term /= d;
          out.sum += term;
          if ((k & 1) == 0) even_sum += term;
          const Real abs_term = std::sqrt(std::norm(term));
          out.l1 += abs_term;
          if (k == n) out.end_terms += abs_term;
          if (k == n - 1) out.next_to_end_terms += abs_term;
        }
      }
      out.coarse_sum = 2.0L * even_sum;
      std::swap(previous, current);
      return out;
    };
    // Garrappa's step comes from the strip of analyticity the singularity analysis
    // predicts; where the step-2h comparison says the rule is still discretisation-bound
    // (beta < 0, say, near the tolerance floor), the step is halved over the same range.
    Real h = region.parameters.h;
    int n = region.parameters.n;
    ContourRule<Real> contour = rule(h, n);
    for (int refine = 0; refine < 2 && contour.Discretisation() > 1e-15L * magnitude; ++refine) {
      h /= 2.0L;
      n *= 2;
      contour = rule(h, n);
    }
    ComplexX sum = contour.sum;
    Real error = contour.Error(kEpsExtended, static_cast<Real>(std::exp(log_tolerance)));
    // Residues of the poles right of the contour, from the extended-precision pole.
    const double log_term = std::abs(std::log(std::abs(z))) / alpha + 2.0;
    for (std::size_t i = region.first_pole_right; i < poles.size(); ++i) {
      const ComplexX pole = ExtendedPole(z, alpha, poles[i].branch);
      if (!(std::abs(pole.real()) < 11000.0L)) return false;
      const ComplexX residue =
          std::exp(pole + static_cast<Real>(residue_exponent) * std::log(pole)) *
          ResiduePolynomial(pole);
      sum += residue;
      error += std::abs(residue) * kEpsExtended * (4.0L + std::abs(pole) * log_term);
    }
    const Complex value(static_cast<double>(sum.real()), static_cast<double>(sum.imag()));
    if (!std::isfinite(value.real()) || !std::isfinite(value.imag())) return false;
    out->value = value;
    out->error_estimate = static_cast<double>(error) + kEps * std::abs(value);
    out->method = MittagLefflerMethod::kLaplaceExtended;
    out->status = MittagLefflerStatus::kOk;
    out->message.clear();
    return true;
  }

  MittagLefflerResult ResidueSum(Complex z) {
    FindPoles(z, true);
    return CombineWithResidues(z, nullptr, 0, MittagLefflerMethod::kResidues, 0.0);
  }

  // The expansion, if it converges; *algebraic_error is the error of its algebraic part
  // alone (out->error_estimate adds the residues' rounding).
  bool Asymptotic(Complex z, MittagLefflerResult* out, double* algebraic_error) {
    FindPoles(z, false);
    if (!integer_gamma && !poles.empty()) return false;
    Complex algebraic;
    if (!AsymptoticAlgebraic(z, &algebraic, algebraic_error)) return false;
    const ScaledComplex algebraic_part{algebraic, 0.0};
    *out = CombineWithResidues(z, &algebraic_part, 0, MittagLefflerMethod::kAsymptotic,
                               *algebraic_error);
    return true;
  }

  // The Taylor series at a working precision raised by its own cancellation, where the
  // double-precision result's estimate misses the target: near-cancelling contour parts
  // and residues (E_{1.5,-0.5}(-200) = 9e-5 from terms of size 1e-2), and the branch
  // points of non-integer gamma, which no contour left of them can avoid. Replaces the
  // result only if its estimate is smaller.
  static bool MultiprecisionApplies(double alpha, Complex z) {
    return std::pow(Modulus(z), 1.0 / alpha) <= kMultiprecisionMaxScaledModulus;
  }
#if FRODE_WITH_MULTIPRECISION
  void MultiprecisionFallback(Complex z, MittagLefflerResult* result) {
    if (!MultiprecisionApplies(alpha, z)) return;
    if (!multiprecision) {
      multiprecision = std::make_unique<internal::MultiprecisionSeries>(alpha, beta, gamma);
    }
    const internal::MultiprecisionSeriesResult series =
        multiprecision->Evaluate(z, kMultiprecisionMaxBits, kMultiprecisionMaxTerms);
    if (!series.ok || !(series.error_estimate < result->error_estimate)) return;
    MittagLefflerResult replaced;
    replaced.value = series.value;
    replaced.error_estimate = series.error_estimate;
    replaced.method = MittagLefflerMethod::kMultiprecisionSeries;
    *result = replaced;
  }
#else
  // Built without GNU MPC (FRODE_WITH_MULTIPRECISION=OFF): no series to fall back on;
  // Evaluate reports the certified accuracy as unavailable instead.
  void MultiprecisionFallback(Complex, MittagLefflerResult*) {}
#endif

  // alpha > 2 (outside the tested range (0, 2], where the series radius stays 1): the
  // terms z^k / Gamma(alpha k + beta) fall like (|z|^{1/alpha} / (alpha k))^{alpha k}, so
  // wherever |z|^{1/alpha} <= kLargeAlphaSeriesScaledModulus the series converges in a
  // few terms with at most e^{2 |z|^{1/alpha}} cancellation, which its own estimate
  // checks. The contour's parabola degenerates there (E_{1000,1}(2) came out 0, with a
  // NaN estimate; E_{1e10,1}(2) NaN).
  bool SeriesConvergesFast(double az) const {
    return alpha > 2.0 && std::log(az) / alpha <= std::log(kLargeAlphaSeriesScaledModulus);
  }

  // |z|^{1/alpha} beyond the largest double (|z| > 1.34e154 for alpha = 1/2): the poles
  // s = |z|^{1/alpha} e^{i theta} are not representable and the residues e^s would be
  // dropped, leaving the algebraic part (E_{1/2}(1e300) came out -5.6e-301 instead of
  // overflowing). Decided here in logarithms: a principal-sheet pole with Re s > 0 makes
  // |E| overflow; one whose Re s is zero within the rounding of its angle leaves |E| of
  // unknown size (no digit of it is computable); poles with Re s < 0 contribute e^{-huge}
  // = 0 and the expansion without residues is exact to double precision. Returns true
  // when *out is decided.
  bool UnrepresentablePoles(Complex z, MittagLefflerResult* out) {
    const double log_radius = std::log(std::abs(z)) / alpha;
    if (!(log_radius > kLogMax)) return false;
    const double theta = std::arg(z);
    const int k_min = static_cast<int>(std::ceil(-alpha / 2.0 - theta / (2.0 * kPi)));
    const int k_max = static_cast<int>(std::floor(alpha / 2.0 - theta / (2.0 * kPi)));
    // The angle (theta + 2 pi k) / alpha carries a rounding of a few eps relative.
    const double angle_rounding =
        8.0 * kEps * (std::abs(theta) + 2.0 * kPi * (std::abs(k_min) + std::abs(k_max)) + 1.0) / alpha;
    bool overflow = false, unresolved = false, real_infinity = true;
    for (int k = k_min; k <= k_max; ++k) {
      const double angle = (theta + 2.0 * kPi * k) / alpha;
      if (!(std::abs(angle) < kPi)) continue;
      const double c = std::cos(angle);
      if (c > angle_rounding) {
        overflow = true;
        // On the positive axis e^s is real and positive; elsewhere its phase, Im s mod
        // 2 pi, is lost with Im s, and every part is reported infinite.
        real_infinity = real_infinity && angle == 0.0;
      } else if (c >= -angle_rounding) {
        unresolved = true;
      }
    }
    if (!overflow && !unresolved) return false;  // every residue underflows: expansions
    out->method = MittagLefflerMethod::kAsymptotic;
    std::ostringstream msg;
    msg.precision(6);
    if (overflow) {
      out->status = MittagLefflerStatus::kOverflow;
      out->value = real_infinity ? Complex(kInf, 0.0) : Complex(kInf, kInf);
      out->error_estimate = kInf;
      msg << "|E| exceeds the largest double: |z|^(1/alpha) = e^" << log_radius
          << " is itself beyond it, and E grows like exp(|z|^(1/alpha))";
    } else {
      out->status = MittagLefflerStatus::kInaccurate;
      out->value = Complex(kNaN, kNaN);
      out->error_estimate = kInf;
      msg << "no accurate value: |z|^(1/alpha) = e^" << log_radius
          << " exceeds the largest double and a pole lies on the imaginary axis within "
             "the rounding of its angle, so neither the size nor the phase of its residue "
             "exp(s) is computable";
    }
    out->message = msg.str();
    return true;
  }

  static bool IsFinite(Complex v) { return std::isfinite(v.real()) && std::isfinite(v.imag()); }

  MittagLefflerResult Evaluate(Complex z) {
    MittagLefflerResult result;
    if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) {
      result.value = {kNaN, kNaN};
      result.status = MittagLefflerStatus::kInvalidArgument;
      result.error_estimate = kNaN;
      result.message = "z is not finite";
      return result;
    }
    if (z == Complex(0.0, 0.0)) {
      // Computed here, not with the evaluator: most evaluators never see z = 0.
      const double recip_gamma_beta = ReciprocalGamma(beta);
      result.value = recip_gamma_beta;
      result.error_estimate = 2.0 * kEps * std::abs(recip_gamma_beta);
      // 1/Gamma(beta) exceeds the double range for beta below about -171.
      if (std::isinf(recip_gamma_beta)) MarkOverflow(&result, "E(0) = 1/Gamma(beta)");
      return result;
    }
    // Near 0 the residues of the rational case cancel (they grow like |z|^{-k/alpha} for
    // the k-th derivative): the series is tried first there, as in the general case.
    bool series_done = false;
    if (rational && Modulus(z) <= kSeriesRadius) {
      Complex value;
      double error;
      if (Series(z, &value, &error) && error <= 1e-14 * Modulus(value)) {
        result.value = value;
        result.error_estimate = error;
        result.method = MittagLefflerMethod::kSeries;
        series_done = true;
      }
    }
    if (series_done) {
    } else if (UnrepresentablePoles(z, &result)) {
      return result;
    } else if (rational) {
      result = ResidueSum(z);
    } else {
      const double az = Modulus(z);
      bool done = false;
      if (az <= kSeriesRadius || SeriesConvergesFast(az)) {
        Complex value;
        double error;
        if (Series(z, &value, &error) && error <= 1e-14 * Modulus(value)) {
          result.value = value;
          result.error_estimate = error;
          result.method = MittagLefflerMethod::kSeries;
          done = true;
        }
      }
      // The expansion's smallest term is about exp(-|z|^{1/alpha}), so below ~34.5 it cannot
      // reach 1e-15 and is only computed to be rejected (measured: it never won below 33).
      if (!done && az > 1.0 && std::pow(az, 1.0 / alpha) >= kAsymptoticMinScaledModulus) {
        MittagLefflerResult expansion;
        double algebraic_error;
        if (Asymptotic(z, &expansion, &algebraic_error)) {
          // Accepted at once when its algebraic part meets Garrappa's 1e-15 (the Laplace
          // inversion would carry the same residue rounding). Otherwise the two compete on
          // their estimates: where the residues nearly cancel the algebraic part, e.g.
          // E_{1.75,1.75}(-1000) = 1e-7, the expansion rounds at eps relative to the parts
          // but the contour's quadrature error is 1e-15 relative to its own integral.
          done = expansion.status == MittagLefflerStatus::kOverflow ||
                 algebraic_error <= 1e-15 * Modulus(expansion.value);
          if (!done) {
            result = Laplace(z);
            if (!(result.error_estimate <= expansion.error_estimate)) result = expansion;
            done = true;
          } else {
            result = expansion;
          }
        }
      }
      if (!done) result = Laplace(z);
    }
    // A NaN estimate (a degenerate contour) is no estimate: infinite, so that the
    // fallbacks below compete with it and the final check withholds it if none wins.
    if (std::isnan(result.error_estimate)) result.error_estimate = kInf;
    if (certified && result.status != MittagLefflerStatus::kOverflow &&
        !(result.error_estimate <= kMultiprecisionTrigger * Modulus(result.value))) {
      // The extended contour first, while the series has no cached coefficients: it costs
      // 30-300 us, the series' first call 0.4-2.4 ms, but a cached series call 15-190 us,
      // so an evaluator that keeps falling back (a time grid through zeros of E) turns to
      // the series after its first few.
      const bool series_first = ++fallbacks > kExtendedContourFallbacks;
      if (series_first) MultiprecisionFallback(z, &result);
      if (!(result.error_estimate <= kMultiprecisionTrigger * Modulus(result.value))) {
        MittagLefflerResult extended;
        if (LaplaceExtended(z, result, &extended) &&
            extended.error_estimate < result.error_estimate) {
          result = extended;
        }
      }
      if (!series_first &&
          !(result.error_estimate <= kMultiprecisionTrigger * Modulus(result.value))) {
        MultiprecisionFallback(z, &result);
      }
#if !FRODE_WITH_MULTIPRECISION
      // Where a full build would have run the series, the certified 1e-13 is not reached:
      // say so, with the estimate, rather than return kOk.
      if (result.status == MittagLefflerStatus::kOk && MultiprecisionApplies(alpha, z) &&
          !(result.error_estimate <= kMultiprecisionTrigger * Modulus(result.value))) {
        std::ostringstream msg;
        msg << "certified accuracy unavailable: frode was built without the multiprecision "
               "series (FRODE_WITH_MULTIPRECISION=OFF); estimated relative error "
            << std::setprecision(2) << result.error_estimate / std::abs(result.value);
        result.status = MittagLefflerStatus::kReducedAccuracy;
        result.message = msg.str();
      }
#endif
    }
    // Real parameters and real z: the series has real coefficients, so the value is real;
    // the imaginary part is round-off of complex residues (e.g. polar(r, pi)).
    if (z.imag() == 0.0) result.value.imag(0.0);
    if (result.status == MittagLefflerStatus::kOk &&
        !(result.error_estimate <= kReportedRelativeTolerance * Modulus(result.value)) &&
        Modulus(result.value) > 1e-290) {
      result.status = MittagLefflerStatus::kReducedAccuracy;
      result.message = std::string("estimated relative error ") +
                       std::to_string(result.error_estimate / std::abs(result.value)) +
                       " (method " + ToString(result.method) + ")";
    }
    if ((result.status == MittagLefflerStatus::kOk ||
         result.status == MittagLefflerStatus::kReducedAccuracy) &&
        !(IsFinite(result.value) && std::isfinite(result.error_estimate))) {
      // No algorithm may return a value it cannot vouch for: a NaN or an infinite value,
      // or a finite one whose error estimate is NaN, is no value at all.
      std::ostringstream msg;
      msg << "no value: the " << ToString(result.method) << " evaluation gave "
          << result.value.real() << (result.value.imag() < 0 ? " - " : " + ")
          << std::abs(result.value.imag()) << "i with error estimate "
          << result.error_estimate << " (alpha = " << alpha << ", beta = " << beta
          << ", gamma = " << gamma << ")";
      result.status = MittagLefflerStatus::kInaccurate;
      result.message = msg.str();
      result.value = Complex(kNaN, kNaN);
      result.error_estimate = kInf;
      return result;
    }
    if (result.status == MittagLefflerStatus::kReducedAccuracy &&
        !(result.error_estimate <= kWithheldRelativeError * Modulus(result.value))) {
      std::ostringstream msg;
      msg << "no accurate value: the estimated error " << result.error_estimate
          << " exceeds 1e-2 of the computed magnitude " << std::abs(result.value)
          << " (method " << ToString(result.method) << ")";
      result.status = MittagLefflerStatus::kInaccurate;
      result.message = msg.str();
      result.value = Complex(kNaN, kNaN);
    }
    return result;
  }
};

namespace {
bool ValidParameters(double alpha, double beta, double gamma) {
  return alpha > 0.0 && std::isfinite(alpha) && std::isfinite(beta) && gamma > 0.0 &&
         std::isfinite(gamma);
}
}  // namespace

MittagLefflerEvaluator::MittagLefflerEvaluator(double alpha, double beta, double gamma,
                                               MittagLefflerAccuracy accuracy)
    : alpha_(alpha), beta_(beta), gamma_(gamma), accuracy_(accuracy) {
  if (ValidParameters(alpha, beta, gamma)) {
    impl_ = std::make_unique<Impl>(alpha, beta, gamma);
    impl_->certified = accuracy == MittagLefflerAccuracy::kCertified;
  }
}

void MittagLefflerEvaluator::Reset(double alpha, double beta, double gamma,
                                   MittagLefflerAccuracy accuracy) {
  if (!impl_ || !ValidParameters(alpha, beta, gamma)) {
    *this = MittagLefflerEvaluator(alpha, beta, gamma, accuracy);
    return;
  }
  alpha_ = alpha;
  beta_ = beta;
  gamma_ = gamma;
  accuracy_ = accuracy;
  impl_->Reset(alpha, beta, gamma);
  impl_->certified = accuracy == MittagLefflerAccuracy::kCertified;
}
MittagLefflerEvaluator::~MittagLefflerEvaluator() = default;
MittagLefflerEvaluator::MittagLefflerEvaluator(MittagLefflerEvaluator&&) noexcept = default;
MittagLefflerEvaluator& MittagLefflerEvaluator::operator=(MittagLefflerEvaluator&&) noexcept =
    default;

MittagLefflerResult MittagLefflerEvaluator::Evaluate(std::complex<double> z) {
  if (!impl_) {
    MittagLefflerResult result;
    result.value = {kNaN, kNaN};
    result.status = MittagLefflerStatus::kInvalidArgument;
    result.error_estimate = kNaN;
    result.message = "invalid parameters: need alpha > 0, gamma > 0, finite beta (alpha = " +
                     std::to_string(alpha_) + ", beta = " + std::to_string(beta_) +
                     ", gamma = " + std::to_string(gamma_) + ")";
    return result;
  }
  return WithStatusContract(impl_->Evaluate(z));
}

double MittagLefflerEvaluator::EvaluateReal(double z) { return Evaluate({z, 0.0}).value.real(); }

MittagLefflerStatus MittagLefflerEvaluator::EvaluateMany(const std::vector<double>& z,
                                                         std::vector<double>* out) {
  out->resize(z.size());
  MittagLefflerStatus worst = MittagLefflerStatus::kOk;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const MittagLefflerResult r = Evaluate({z[i], 0.0});
    (*out)[i] = r.value.real();
    if (static_cast<int>(r.status) > static_cast<int>(worst)) worst = r.status;
  }
  return worst;
}

std::size_t MittagLefflerEvaluator::NumCachedContours() const {
  return impl_ ? impl_->contours.size() : 0;
}

// A few evaluators per thread, most recently used first, so that repeated free-function
// calls with the same parameters reuse coefficient tables and contours. (A friend of the
// evaluator, for Reset.)
MittagLefflerEvaluator& CachedMittagLefflerEvaluator(double alpha, double beta, double gamma,
                                                     MittagLefflerAccuracy accuracy) {
  constexpr std::size_t kSlots = 4;
  thread_local std::vector<MittagLefflerEvaluator> slots;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    MittagLefflerEvaluator& e = slots[i];
    // Bitwise comparison: NaN parameters never match and build a fresh (invalid) one.
    if (e.alpha() == alpha && e.beta() == beta && e.gamma() == gamma &&
        e.accuracy() == accuracy) {
      if (i > 0) std::rotate(slots.begin(), slots.begin() + i, slots.begin() + i + 1);
      return slots.front();
    }
  }
  if (slots.size() >= kSlots) {
    // The least recently used evaluator becomes the new one, its storage recycled.
    std::rotate(slots.begin(), slots.end() - 1, slots.end());
    slots.front().Reset(alpha, beta, gamma, accuracy);
  } else {
    slots.insert(slots.begin(), MittagLefflerEvaluator(alpha, beta, gamma, accuracy));
  }
  return slots.front();
}

const char* ToString(MittagLefflerAccuracy accuracy) {
  switch (accuracy) {
    case MittagLefflerAccuracy::kCertified: return "certified";
    case MittagLefflerAccuracy::kDoublePrecision: return "double_precision";
  }
  return "unknown";
}

MittagLefflerResult MittagLefflerWithStatus(double alpha, double beta, double gamma,
                                            std::complex<double> z,
                                            MittagLefflerAccuracy accuracy) {
  return CachedMittagLefflerEvaluator(alpha, beta, gamma, accuracy).Evaluate(z);
}

std::complex<double> MittagLeffler(double alpha, double beta, double gamma,
                                   std::complex<double> z) {
  return MittagLefflerWithStatus(alpha, beta, gamma, z).value;
}

double MittagLeffler(double alpha, double beta, double z) {
  return MittagLefflerWithStatus(alpha, beta, 1.0, {z, 0.0}).value.real();
}

MittagLefflerResult MittagLefflerDerivativeWithStatus(int k, double alpha, double beta,
                                                      std::complex<double> z,
                                                      MittagLefflerAccuracy accuracy) {
  if (k < 0) {
    MittagLefflerResult result;
    result.value = {kNaN, kNaN};
    result.status = MittagLefflerStatus::kInvalidArgument;
    result.error_estimate = kNaN;
    result.message = "derivative order must be >= 0, got " + std::to_string(k);
    return result;
  }
  // E^{(k)}_{alpha,beta}(z) = k! E^{k+1}_{alpha, alpha k + beta}(z).
  MittagLefflerResult result =
      MittagLefflerWithStatus(alpha, alpha * k + beta, k + 1.0, z, accuracy);
  double factorial = 1.0;
  for (int i = 2; i <= k; ++i) factorial *= i;
  if (result.status != MittagLefflerStatus::kOverflow) {
    result.value *= factorial;
    result.error_estimate *= factorial;
  }
  // k! (up to 64! ~ 1e89) can carry a finite E^{k+1} past the largest double.
  return WithStatusContract(std::move(result));
}

std::complex<double> MittagLefflerDerivative(int k, double alpha, double beta,
                                             std::complex<double> z) {
  return MittagLefflerDerivativeWithStatus(k, alpha, beta, z).value;
}

double MittagLefflerDerivative(int k, double alpha, double beta, double z) {
  return MittagLefflerDerivativeWithStatus(k, alpha, beta, {z, 0.0}).value.real();
}

}  // namespace frode
