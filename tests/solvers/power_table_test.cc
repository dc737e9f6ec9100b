#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

#include "frode/solvers/schemes/power_differences.h"
#include "frode/solvers/schemes/product_integration_weights.h"

namespace frode {
namespace {

// The table path (PowerTable, ToeplitzWeights) promises the bits of the scalar
// functions, which evaluate pow themselves: compared with memcmp, not with a tolerance,
// so a changed rounding (a contracted multiply-add, a reordered product) fails here.
bool SameBits(double x, double y) { return std::memcmp(&x, &y, sizeof(double)) == 0; }

constexpr double kOrders[] = {0.1, 0.5, 0.9, 1.3, 1.9};
constexpr std::size_t kCapacity = 4097;  // past 2^12, and every k < 8 of the closed forms

TEST(PowerTable, AreStdPowAtEveryIndex) {
  for (double a : kOrders) {
    const PowerTable powers(a, kCapacity);
    ASSERT_EQ(powers.max_index(), kCapacity);
    EXPECT_EQ(powers.exponent(), a);
    for (std::size_t k = 0; k <= kCapacity; ++k)
      ASSERT_TRUE(SameBits(powers[k], std::pow(static_cast<double>(k), a))) << a << " " << k;
  }
}

TEST(PowerTable, DifferencesAndGapsHaveTheScalarBits) {
  for (double a : kOrders) {
    const PowerTable powers(a, kCapacity);
    for (std::size_t k = 1; k <= kCapacity; ++k) {
      const double x = static_cast<double>(k);
      ASSERT_TRUE(SameBits(PowerDifference(powers, k), PowerDifference(a, x))) << a << " " << k;
      const SecondDifferenceAndGap both = PowerSecondDifferenceAndGap(powers, k);
      ASSERT_TRUE(SameBits(both.second_difference, PowerSecondDifference(a, x))) << a << " " << k;
      ASSERT_TRUE(SameBits(both.gap_plus, PowerTangentGap(a, x, 1))) << a << " " << k;
    }
  }
}

// Every lag and node-0 correction of the three rules against the per-k scalar forms the
// history used before the tables (and that RectangleLagWeights documents).
TEST(ToeplitzWeights, EveryWeightAndCorrectionHasTheScalarBits) {
  for (double a : kOrders) {
    for (double h : {1.0 / 4096, 0.3}) {
      PowerTable powers(a, kCapacity + 1);
      const double rect_scale = std::pow(h, a) / std::tgamma(a + 1.0);
      const double trap_scale = std::pow(h, a) / std::tgamma(a + 2.0);
      const ToeplitzWeights left = LeftRectangleWeights(powers, h, kCapacity);
      const ToeplitzWeights right = RightRectangleWeights(powers, h, kCapacity);
      // Last use, as in the history: the node-0 table is built in the powers' storage.
      const ToeplitzWeights trap = TrapezoidWeights(std::move(powers), h, kCapacity);
      ASSERT_EQ(left.lag.size(), kCapacity + 1);
      ASSERT_EQ(right.lag.size(), kCapacity + 1);
      ASSERT_EQ(trap.lag.size(), kCapacity + 1);
      ASSERT_TRUE(left.node_zero.empty());
      ASSERT_EQ(right.node_zero.size(), kCapacity + 1);
      ASSERT_EQ(trap.node_zero.size(), kCapacity + 1);
      EXPECT_EQ(left.lag[0], 0.0);
      EXPECT_TRUE(SameBits(trap.lag[0], trap_scale));
      for (std::size_t k = 1; k <= kCapacity; ++k) {
        const double x = static_cast<double>(k);
        ASSERT_TRUE(SameBits(left.lag[k], rect_scale * PowerDifference(a, x))) << a << " " << k;
        const double second = trap_scale * PowerSecondDifference(a, x);
        ASSERT_TRUE(SameBits(trap.lag[k], second)) << a << " " << k;
        const double correction = TrapezoidFirstNodeCorrection(a, k);
        ASSERT_TRUE(SameBits(trap.node_zero[k], correction)) << a << " " << k;
      }
      for (std::size_t n = 0; n <= kCapacity; ++n) {
        const double next = static_cast<double>(n) + 1.0;
        ASSERT_TRUE(SameBits(right.lag[n], rect_scale * PowerDifference(a, next))) << a << " " << n;
        ASSERT_TRUE(SameBits(right.node_zero[n], -PowerDifference(a, next))) << a << " " << n;
      }
    }
  }
}

TEST(ToeplitzWeights, ATableTooShortIsAnErrorNotAReadPastItsEnd) {
  const PowerTable powers(0.5, 100);
  EXPECT_THROW(LeftRectangleWeights(powers, 0.01, 101), std::invalid_argument);
  EXPECT_THROW(RightRectangleWeights(powers, 0.01, 100), std::invalid_argument);  // needs 101
  EXPECT_THROW(TrapezoidWeights(powers, 0.01, 101), std::invalid_argument);
  EXPECT_EQ(RightRectangleWeights(powers, 0.01, 99).lag.size(), 100u);
}

}  // namespace
}  // namespace frode
