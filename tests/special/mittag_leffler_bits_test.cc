// The values of the real-argument Mittag-Leffler function, bit for bit, against the ones
// computed before the series' stopping test lost its hypot on the real axis (issue 21: the
// grid error of `frode solve` evaluates the exact solution at every point). Any change to a
// value on these grids changes the hash. The golden hash was computed with the code of
// main at 85fe6ef on Debian 12 x86-64 (glibc 2.36 libm): an optimisation that keeps every
// bit keeps it; a change of algorithm that moves values by an ulp must say so here.
#include <cmath>
#include <cstdint>
#include <cstring>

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

}  // namespace
}  // namespace frode
