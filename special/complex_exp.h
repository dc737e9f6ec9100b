#ifndef FRODE_SPECIAL_COMPLEX_EXP_H_
#define FRODE_SPECIAL_COMPLEX_EXP_H_

// Internal: e^w for complex w.
//
// ExpComplex(w) is the value std::exp(std::complex<double>) gives, bit for bit, at less
// cost. For finite w with Re w <= 709 and DBL_MIN < |Im w| < Inf, glibc's cexp is
// exp(Re w) times the sine and cosine of Im w from one sincos call; calling those directly
// skips its classification of special values, ~100 instructions a call. Everything else
// (and every other C library) goes to std::exp. The equality is tested in
// tests/special/complex_exp_test.cc.
//
// ExpComplexMany(re, im, out, n) fills out[k] = e^{re[k] + i im[k]} for the nodes of a
// Mittag-Leffler contour (two exponentials per node were ~60% of building a contour, the
// cost of every evaluation with new parameters). Within its range (-1400 <= Re <= 709,
// |Im| <= 1e5) it uses straight-line polynomial kernels the compiler vectorises: exp by
// Cody-Waite reduction modulo ln 2 and its Taylor polynomial of degree 13, sine and cosine
// by reduction modulo pi/2 (pi/2 in two parts, 33 + 53 bits) and fdlibm's kernel
// polynomials. Each part is within 2 ulp of |e^w| of the correctly rounded value (tested
// against std::exp): the same size as the rounding of the exponent itself, which carries
// eps |w| and which the contour's error estimate 2 eps sum|terms| already covers for
// |w| of a few. Outside that range each element goes to ExpComplex. It is compiled
// (special/complex_exp.cc) for x86-64's baseline and, chosen at load time where the CPU has
// them, for AVX2 and AVX-512, which run the same loop on 4 and 8 elements per instruction
// instead of 2: every operation is an IEEE operation on doubles or a bit operation, with
// no contraction into fused multiply-adds, so every version gives the same bits
// (ExpComplexManyPortable is the reference, tested against each).

#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>

// Marks a function that GCC compiles for x86-64's baseline, AVX2 and AVX-512 and picks
// one of at load time by the CPU (target_clones: an IFUNC resolver reading CPUID). Only
// for loops of IEEE double operations in files compiled with -ffp-contract=off, where
// every version gives the same bits. Elsewhere (other compilers and architectures) empty.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
#define FRODE_INTERNAL_WIDE_VECTOR_CLONES \
  __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define FRODE_INTERNAL_WIDE_VECTOR_CLONES
#endif

namespace frode::internal {

inline std::complex<double> ExpComplex(std::complex<double> w) {
#if defined(__GLIBC__)
  const double im = std::abs(w.imag());
  if (w.real() <= 709.0 && w.real() >= -std::numeric_limits<double>::max() &&
      im > std::numeric_limits<double>::min() && im < std::numeric_limits<double>::infinity()) {
    double sin_im, cos_im;
    sincos(w.imag(), &sin_im, &cos_im);
    const double e = std::exp(w.real());
    return {e * cos_im, e * sin_im};
  }
#endif
  return std::exp(w);
}

namespace complex_exp_detail {

// 1.5 * 2^52: x + kRoundShift - kRoundShift rounds x to an integer (|x| < 2^51), and the
// low bits of x + kRoundShift hold that integer in two's complement.
constexpr double kRoundShift = 6755399441055744.0;
constexpr double kMinExpRe = -1400.0;
constexpr double kMaxExpRe = 709.0;
constexpr double kMaxSinCosArgument = 1e5;  // quadrant numbers below 2^20: exact products

// In unsigned arithmetic: for arguments outside a kernel's range (whose results are
// discarded) the difference may leave the int64 range, which must not be undefined.
inline std::int64_t RoundedBits(double shifted) {
  return static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(shifted) -
                                   std::bit_cast<std::uint64_t>(kRoundShift));
}

// 2^n for -1022 <= n <= 1023.
inline double PowerOfTwo(std::int64_t n) {
  return std::bit_cast<double>((static_cast<std::uint64_t>(n) + 1023) << 52);
}

// e^x for kMinExpRe <= x <= kMaxExpRe; results below DBL_MIN gradually underflow to 0.
inline double ExpKernel(double x) {
  constexpr double kInvLn2 = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double shifted = x * kInvLn2 + kRoundShift;
  const double n = shifted - kRoundShift;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;  // |r| <= 0.347
  // Taylor polynomial of degree 13: the remainder r^14/14! < 5e-18 relative.
  double p = 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = 1.0 + (r + r * r * p);
  // 2^n in two factors, so that n down to -2044 scales without leaving the exponent range.
  // k1 = floor(k / 2) by a logical shift of k + 4096 (exact for k >= -4096): x86 vectors
  // below AVX-512 have no arithmetic shift of 64-bit lanes, which kept this loop scalar.
  // Both halves in unsigned (wrapping) arithmetic, like RoundedBits: outside the range k is
  // garbage whose result is discarded, and k - k1 must not be a signed overflow there.
  const std::uint64_t k = static_cast<std::uint64_t>(RoundedBits(shifted));
  const std::uint64_t k1 = ((k + 4096) >> 1) - 2048;
  return p * PowerOfTwo(static_cast<std::int64_t>(k1)) * PowerOfTwo(static_cast<std::int64_t>(k - k1));
}

// sin x and cos x for |x| <= kMaxSinCosArgument.
inline void SinCosKernel(double x, double* sin_x, double* cos_x) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPiOver2Hi = 1.57079632673412561417e+00;  // 33 significant bits
  constexpr double kPiOver2Lo = 6.07710050650619224932e-11;
  const double shifted = x * kTwoOverPi + kRoundShift;
  const double n = shifted - kRoundShift;
  const double r = (x - n * kPiOver2Hi) - n * kPiOver2Lo;  // |r| <= pi/4 + tiny
  const double z = r * r;
  // fdlibm's __kernel_sin and __kernel_cos polynomials (|error| < 1 ulp on [-pi/4, pi/4]).
  const double s_poly =
      -1.66666666666666324348e-01 +
      z * (8.33333333332248946124e-03 +
           z * (-1.98412698298579493134e-04 +
                z * (2.75573137070700676789e-06 +
                     z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10))));
  const double sin_r = r + r * z * s_poly;
  const double c_poly =
      4.16666666666666019037e-02 +
      z * (-1.38888888888741095749e-03 +
           z * (2.48015872894767294178e-05 +
                z * (-2.75573143513906633035e-07 +
                     z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11))));
  const double half_z = 0.5 * z;
  const double w = 1.0 - half_z;
  const double cos_r = w + (((1.0 - w) - half_z) + z * z * c_poly);
  // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s) for q = 0, 1, 2, 3.
  const std::uint64_t q = static_cast<std::uint64_t>(RoundedBits(shifted));
  const std::uint64_t swap = 0 - (q & 1);
  const std::uint64_t s_bits = std::bit_cast<std::uint64_t>(sin_r);
  const std::uint64_t c_bits = std::bit_cast<std::uint64_t>(cos_r);
  const std::uint64_t sin_bits = (c_bits & swap) | (s_bits & ~swap);
  const std::uint64_t cos_bits = (s_bits & swap) | (c_bits & ~swap);
  *sin_x = std::bit_cast<double>(sin_bits ^ ((q & 2) << 62));
  *cos_x = std::bit_cast<double>(cos_bits ^ (((q + 1) & 2) << 62));
}

}  // namespace complex_exp_detail

inline bool InExpComplexManyRange(double re, double im) {
  using namespace complex_exp_detail;
  return re >= kMinExpRe && re <= kMaxExpRe && std::abs(im) <= kMaxSinCosArgument;
}

// out[k] = e^{re[k] + i im[k]}, k < n; see the comment at the top for the accuracy. The
// loop ExpComplexMany runs, inline for the versions special/complex_exp.cc compiles.
inline void ExpComplexManyPortable(const double* re, const double* im,
                                   std::complex<double>* out, int n) {
  using namespace complex_exp_detail;
  double* parts = reinterpret_cast<double*>(out);
  // The kernels run on every element (they are defined for any input, if not accurate
  // outside the range) in a loop without branches; elements outside it are redone. (A
  // range flag accumulated in this loop would keep it from vectorising.)
  for (int k = 0; k < n; ++k) {
    const double e = ExpKernel(re[k]);
    double s, c;
    SinCosKernel(im[k], &s, &c);
    parts[2 * k] = e * c;
    parts[2 * k + 1] = e * s;
  }
  // Whether any element is outside, in a loop without branches (the loop below has one
  // per element and was a tenth of this function).
  bool outside = false;
  for (int k = 0; k < n; ++k) {
    outside |= !((re[k] >= kMinExpRe) & (re[k] <= kMaxExpRe) &
                 (std::abs(im[k]) <= kMaxSinCosArgument));
  }
  if (!outside) return;
  for (int k = 0; k < n; ++k) {
    if (!InExpComplexManyRange(re[k], im[k])) out[k] = ExpComplex({re[k], im[k]});
  }
}

// ExpComplexManyPortable in the widest vectors the CPU has (the same bits).
void ExpComplexMany(const double* re, const double* im, std::complex<double>* out, int n);

}  // namespace frode::internal

#endif  // FRODE_SPECIAL_COMPLEX_EXP_H_
