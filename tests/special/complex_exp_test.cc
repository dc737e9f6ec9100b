// internal::ExpComplex, the contour's and residues' e^w, against std::exp: the header
// promises the same value bit for bit, in the fast range and outside it. And
// internal::ExpComplexMany, the contour nodes' e^w: within 2 ulp of |e^w| in its range,
// std::exp's value outside it.
#include "frode/special/complex_exp.h"

#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace frode::internal {
namespace {

using Complex = std::complex<double>;

// Bitwise equality (NaN payloads and signed zeros included).
bool SameBits(Complex a, Complex b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ExpComplex, IsStdExpBitForBitOnContourArguments) {
  // The exponents the Mittag-Leffler contours use: Re up to the shift threshold 600 (and
  // down to the underflow of e^{-mu u^2}), Im from the small angles alpha * 2 atan(u) to
  // 2 mu u of a few thousand, where sincos reduces its argument.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> re(-800.0, 709.0), unit(0.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 200000; ++i) {
    const double im = std::copysign(std::pow(10.0, -12.0 + 16.0 * unit(rng)), unit(rng) - 0.5);
    const Complex w(re(rng), im);
    const Complex fast = ExpComplex(w), reference = std::exp(w);
    ASSERT_TRUE(SameBits(fast, reference)) << w << ": " << fast << " vs " << reference;
    ++compared;
  }
  EXPECT_EQ(compared, 200000);
}

TEST(ExpComplex, IsStdExpBitForBitAtTheEdgesOfItsRange) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kMin = std::numeric_limits<double>::min();
  const double reals[] = {0.0, -0.0, 1.0, 709.0, 709.78, 710.0, 1e300, -745.2, -1e300, -kInf,
                          kInf, kNaN};
  const double imags[] = {0.0, -0.0, kMin, -kMin, kMin / 4, 2 * kMin, 1e-300, 1.0, -3.0,
                          1e22, -1e300, kInf, -kInf, kNaN};
  for (double r : reals) {
    for (double i : imags) {
      const Complex w(r, i);
      const Complex fast = ExpComplex(w), reference = std::exp(w);
      // NaN results: both NaN in the same parts (payloads may differ between code paths).
      if (std::isnan(reference.real()) || std::isnan(reference.imag())) {
        EXPECT_EQ(std::isnan(fast.real()), std::isnan(reference.real())) << w;
        EXPECT_EQ(std::isnan(fast.imag()), std::isnan(reference.imag())) << w;
        continue;
      }
      EXPECT_TRUE(SameBits(fast, reference)) << w << ": " << fast << " vs " << reference;
    }
  }
}

// Largest difference of the parts from std::exp's, in units of eps |e^w|.
double WorstError(const std::vector<double>& re, const std::vector<double>& im) {
  std::vector<Complex> out(re.size());
  ExpComplexMany(re.data(), im.data(), out.data(), static_cast<int>(re.size()));
  double worst = 0.0;
  for (std::size_t k = 0; k < re.size(); ++k) {
    const Complex reference = std::exp(Complex(re[k], im[k]));
    const double modulus = std::abs(reference);
    if (!(modulus >= std::numeric_limits<double>::min())) {
      // Underflowed: no more than the smallest normal magnitude either way.
      EXPECT_LE(std::abs(out[k]), 2 * std::numeric_limits<double>::min()) << re[k];
      continue;
    }
    const double error = std::max(std::abs(out[k].real() - reference.real()),
                                  std::abs(out[k].imag() - reference.imag()));
    worst = std::max(worst, error / (std::numeric_limits<double>::epsilon() * modulus));
  }
  return worst;
}

TEST(ExpComplexMany, IsWithinTwoUlpOfStdExpOnContourArguments) {
  // Re over the whole fast range (and small |Re| densely, where most nodes are), Im from
  // 1e-12 to the range limit 1e5, both signs; odd lengths exercise the vector loop's tail.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> re, im;
  for (int i = 0; i < 100001; ++i) {
    re.push_back(i % 3 == 0 ? -2.0 + 4.0 * unit(rng) : -760.0 + 1469.0 * unit(rng));
    im.push_back(std::copysign(std::pow(10.0, -12.0 + 17.0 * unit(rng)), unit(rng) - 0.5));
  }
  const double worst = WorstError(re, im);
  EXPECT_LE(worst, 2.0);
  EXPECT_GT(worst, 0.0);  // it is not std::exp: the test measures the kernels
}

TEST(ExpComplexMany, NearMultiplesOfHalfPiAndAtTheEdgesOfTheRange) {
  // Im next to k pi/2, where the reduction cancels, and the ends of the exp range.
  std::vector<double> re, im;
  for (int k = -40000; k <= 40000; k += 7) {
    for (double offset : {-1e-9, 0.0, 3e-13, 1e-5}) {
      re.push_back(0.25);
      im.push_back(k * 1.5707963267948966 + offset);
    }
  }
  for (double x : {-1400.0, -745.0, -708.4, -1e-300, 0.0, 1e-300, 1.0, 700.0, 709.0}) {
    re.push_back(x);
    im.push_back(1.0);
  }
  EXPECT_LE(WorstError(re, im), 2.0);
}

TEST(ExpComplexMany, TheVersionForThisCpuGivesThePortableLoopsBits) {
  // ExpComplexMany runs a version compiled for the widest vectors the CPU has (AVX-512,
  // AVX2 or the baseline); it must give ExpComplexManyPortable's bits, which it would not
  // if a version fused multiplies and adds. Lengths 1..67 exercise every vector tail.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int n = 1; n <= 67; ++n) {
    std::vector<double> re(n), im(n);
    for (int k = 0; k < n; ++k) {
      re[k] = -760.0 + 1469.0 * unit(rng);
      im[k] = std::copysign(std::pow(10.0, -12.0 + 17.5 * unit(rng)), unit(rng) - 0.5);
    }
    if (n % 5 == 0) re[n / 2] = 800.0;  // one element outside the range
    std::vector<Complex> wide(n), portable(n);
    ExpComplexMany(re.data(), im.data(), wide.data(), n);
    ExpComplexManyPortable(re.data(), im.data(), portable.data(), n);
    for (int k = 0; k < n; ++k) {
      ASSERT_TRUE(SameBits(wide[k], portable[k]))
          << "n = " << n << ", k = " << k << ": " << wide[k] << " vs " << portable[k];
    }
  }
}

TEST(ExpComplexMany, OutsideItsRangeIsStdExp) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> re = {710.0, 1e300, -1401.0, -1e300, -kInf, kInf, kNaN, 0.5, 0.5, 0.5};
  const std::vector<double> im = {1.0, 2.0, 3.0, 0.5, 1.0, 0.0, 1.0, 1.1e5, -1e22, kNaN};
  std::vector<Complex> out(re.size());
  ExpComplexMany(re.data(), im.data(), out.data(), static_cast<int>(re.size()));
  for (std::size_t k = 0; k < re.size(); ++k) {
    const Complex reference = std::exp(Complex(re[k], im[k]));
    if (std::isnan(reference.real()) || std::isnan(reference.imag())) {
      EXPECT_EQ(std::isnan(out[k].real()), std::isnan(reference.real())) << k;
      EXPECT_EQ(std::isnan(out[k].imag()), std::isnan(reference.imag())) << k;
      continue;
    }
    EXPECT_TRUE(SameBits(out[k], reference)) << k << ": " << out[k] << " vs " << reference;
  }
}

}  // namespace
}  // namespace frode::internal
