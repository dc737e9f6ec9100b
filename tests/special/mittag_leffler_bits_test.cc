// The values of the real-argument Mittag-Leffler function, bit for bit, against the ones
// computed before the series' stopping test lost its hypot on the real axis (issue 21: the
// grid error of `frode solve` evaluates the exact solution at every point). Any change to a
// value on these grids changes the hash. The golden hash was computed with the code of
// main at 85fe6ef on Debian 12 x86-64 (glibc 2.36 libm): an optimisation that keeps every
// bit keeps it; a change of algorithm that moves values by an ulp must say so here.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "frode/special/mittag_leffler.h"

namespace frode {
namespace {

// FNV-1a over the bit patterns of E_{alpha,beta}(z) on real grids.
std::uint64_t MittagLefflerGridBits() {
  std::uint64_t hash = 1469598103934665603ull;
  auto add = [&](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int i = 0; i < 8; ++i) hash = (hash ^ ((bits >> (8 * i)) & 0xff)) * 1099511628211ull;
  };
  // The exact solution of `frode solve --problem relaxation --alpha 0.5 --h 2^-16` on its
  // grid, through the free function as the catalog calls it.
  for (int n = 0; n <= 65536; ++n)
    add(MittagLeffler(0.5, 1.0, -std::pow(n / 65536.0, 0.5)));
  // Other orders, beta and signs of z: the series, the asymptotic expansion, the contours.
  for (double alpha : {0.25, 0.5, 0.9, 1.0, 1.5, 1.9})
    for (double beta : {1.0, alpha, 2.0})
      for (int i = -400; i <= 100; ++i) add(MittagLeffler(alpha, beta, i / 8.0));
  return hash;
}

// The golden hash is of the values after the series and expansion coefficients' 1/Gamma
// moved from glibc's tgamma to internal::ReciprocalGammaFast (session 8, within the
// certified bound: 850 of the 74 555 values of this hash moved, by at most 9e-16 relative
// and 0.44 of their own error estimates; before it, 0x38d6ed5967c10b5a, the vectorised
// contour exponentials of session 7). A change that is meant to keep every bit must keep it.
TEST(MittagLefflerBits, RealGridValuesAreTheSameBitsAsBefore) {
  EXPECT_EQ(MittagLefflerGridBits(), 0xd20e8bf063abc71aull);
}

std::uint64_t Bits(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// The real-axis shortcut of the evaluator (EvaluateReal, EvaluateMany: the series in real
// arithmetic, no result struct where the series decides) against the full complex
// evaluation, value and status, at every z of grids through all methods: the series
// (|z| <= 1, accepted or rejected by its estimate), the contour, the expansion, the
// rational residue sums (alpha = 1, 2), the Prabhakar gamma and z = +-0.
TEST(MittagLefflerBits, RealAxisPathIsTheFullEvaluationBitForBit) {
  std::vector<double> z;
  for (int i = -1000; i <= 250; ++i) z.push_back(i / 1000.0);  // the series' disc, fine
  for (int i = -200; i <= 50; ++i) z.push_back(i / 4.0);
  z.push_back(-0.0);
  z.push_back(1e-300);
  z.push_back(-1e-170);
  int series_values = 0;
  for (double alpha : {0.5, 0.9, 1.0, 1.5, 2.0, 2.5})
    for (double beta : {1.0, alpha, -0.5})
      for (double gamma : {1.0, 2.5}) {
        MittagLefflerEvaluator full(alpha, beta, gamma), real(alpha, beta, gamma),
            many(alpha, beta, gamma);
        std::vector<double> many_values;
        const MittagLefflerStatus worst = many.EvaluateMany(z, &many_values);
        MittagLefflerStatus expected_worst = MittagLefflerStatus::kOk;
        for (std::size_t i = 0; i < z.size(); ++i) {
          const MittagLefflerResult r = full.Evaluate({z[i], 0.0});
          double value;
          const MittagLefflerStatus status = real.EvaluateRealWithStatus(z[i], &value);
          ASSERT_EQ(Bits(value), Bits(r.value.real()))
              << "E^" << gamma << "_{" << alpha << "," << beta << "}(" << z[i] << ")";
          ASSERT_EQ(status, r.status) << z[i];
          ASSERT_EQ(Bits(many_values[i]), Bits(r.value.real())) << z[i];
          if (static_cast<int>(r.status) > static_cast<int>(expected_worst)) expected_worst = r.status;
          series_values += r.method == MittagLefflerMethod::kSeries;
        }
        EXPECT_EQ(worst, expected_worst);
      }
  EXPECT_GT(series_values, 30000);  // the shortcut was taken, not only the full path
}

}  // namespace
}  // namespace frode
