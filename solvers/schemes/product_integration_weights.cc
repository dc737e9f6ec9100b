#include "frode/solvers/schemes/product_integration_weights.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace frode {

std::vector<double> RectangleLagWeights(double alpha, double h, std::size_t capacity) {
  return LeftRectangleWeights(PowerTable(alpha, capacity), h, capacity).lag;
}

std::vector<double> TrapezoidLagWeights(double alpha, double h, std::size_t capacity) {
  return TrapezoidWeights(PowerTable(alpha, capacity), h, capacity).lag;
}

double TrapezoidFirstNodeWeight(double alpha, std::size_t n) {
  return PowerTangentGap(alpha, static_cast<double>(n), -1);
}

double TrapezoidFirstNodeCorrection(double alpha, std::size_t n) {
  return -PowerTangentGap(alpha, static_cast<double>(n), 1);
}

namespace {

// A table too short would read past its end (or, released, give 0 for k^a): say so.
void RequireTableTo(const PowerTable& powers, std::size_t last) {
  if (powers.max_index() < last)
    throw std::invalid_argument("PowerTable holds k^a up to k = " +
                                std::to_string(powers.max_index()) + ", the weights need " +
                                std::to_string(last));
}

// scale (k^a - (k-1)^a) for k = 1..last, lag[0] = 0: the rectangle lags.
std::vector<double> RectangleLags(const PowerTable& powers, double scale, std::size_t last) {
  RequireTableTo(powers, last);
  std::vector<double> lag(last + 1, 0.0);
  for (std::size_t k = 1; k <= last; ++k) lag[k] = scale * PowerDifference(powers, k);
  return lag;
}

double RectangleScale(double alpha, double h) {
  return std::pow(h, alpha) / std::tgamma(alpha + 1.0);
}

}  // namespace

ToeplitzWeights LeftRectangleWeights(const PowerTable& powers, double h, std::size_t capacity) {
  return {RectangleLags(powers, RectangleScale(powers.exponent(), h), capacity), {}};
}

ToeplitzWeights RightRectangleWeights(const PowerTable& powers, double h, std::size_t capacity) {
  // The unscaled differences once: node 0's correction is the negated shifted lag.
  const std::vector<double> differences = RectangleLags(powers, 1.0, capacity + 1);
  const double scale = RectangleScale(powers.exponent(), h);
  ToeplitzWeights w{std::vector<double>(capacity + 1), std::vector<double>(capacity + 1)};
  for (std::size_t k = 0; k <= capacity; ++k) w.lag[k] = scale * differences[k + 1];
  // The convolution gave node 0 the shifted lag (n+1)^a - n^a; its true weight is 0.
  for (std::size_t n = 0; n <= capacity; ++n) w.node_zero[n] = -differences[n + 1];
  return w;
}

ToeplitzWeights TrapezoidWeights(PowerTable powers, double h, std::size_t capacity) {
  RequireTableTo(powers, capacity);
  const double alpha = powers.exponent();
  std::vector<double> lag(capacity + 1, 0.0);
  // k^a at index k until step k below replaces it by node 0's correction.
  std::vector<double> node_zero = std::move(powers).ReleasePowers();
  node_zero.resize(capacity + 1);
  const double scale = std::pow(h, alpha) / std::tgamma(alpha + 2.0);
  lag[0] = scale;
  node_zero[0] = 0.0;
  for (std::size_t k = 1; k <= capacity; ++k) {
    // The convolution gave node 0 the interior weight; DFF eq. (3.7) has its own.
    const SecondDifferenceAndGap weights = PowerSecondDifferenceAndGap(powers, k, node_zero[k]);
    lag[k] = scale * weights.second_difference;
    node_zero[k] = -weights.gap_plus;
  }
  return {std::move(lag), std::move(node_zero)};
}

}  // namespace frode
