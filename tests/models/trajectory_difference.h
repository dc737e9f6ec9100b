#ifndef FRODE_TESTS_MODELS_TRAJECTORY_DIFFERENCE_H_
#define FRODE_TESTS_MODELS_TRAJECTORY_DIFFERENCE_H_

// The comparison of a model run on one mesh (an adaptive one) with a run on another (a
// fine uniform reference), shared by the models' adaptive tests.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/history_type.h"

namespace frode::testing {

// What every adaptive model run promises about itself: adaptive, no uniform h, history
// soe (auto with adaptive), one sample per accepted step plus t0, ending at T.
template <typename Trajectory>
void ExpectAnAdaptiveRun(const Trajectory& tr, double T) {
  EXPECT_TRUE(tr.adaptive);
  EXPECT_EQ(tr.h, 0.0);
  EXPECT_EQ(tr.history, HistoryType::kSoe);
  EXPECT_EQ(tr.accepted_steps + 1, tr.size());
  EXPECT_DOUBLE_EQ(tr.t.back(), T);
}

// max_i |v(t_i) - ref(t_i)| over the samples t_i of (t, v) within the reference's span,
// ref interpolated linearly between its samples (which adds at most h^2 max|ref''| / 8 of
// the reference's step h: choose it fine enough for that to be negligible).
inline double MaxInterpolatedDifference(const std::vector<double>& t, const std::vector<double>& v,
                                        const std::vector<double>& ref_t, const std::vector<double>& ref_v) {
  double worst = 0.0;
  std::size_t k = 0;  // ref_t[k] <= t_i < ref_t[k + 1]
  for (std::size_t i = 0; i < t.size(); ++i) {
    while (k + 2 < ref_t.size() && ref_t[k + 1] <= t[i]) ++k;
    const double s = std::clamp((t[i] - ref_t[k]) / (ref_t[k + 1] - ref_t[k]), 0.0, 1.0);
    worst = std::max(worst, std::abs(v[i] - (ref_v[k] + s * (ref_v[k + 1] - ref_v[k]))));
  }
  return worst;
}

// The smallest and the largest step of the mesh t.
struct StepRange {
  double smallest = INFINITY, largest = 0.0;
};
inline StepRange Steps(const std::vector<double>& t, std::size_t from = 0,
                       std::size_t to = static_cast<std::size_t>(-1)) {
  StepRange r;
  for (std::size_t n = std::max<std::size_t>(from, 1); n < std::min(to, t.size()); ++n) {
    r.smallest = std::min(r.smallest, t[n] - t[n - 1]);
    r.largest = std::max(r.largest, t[n] - t[n - 1]);
  }
  return r;
}

}  // namespace frode::testing

#endif  // FRODE_TESTS_MODELS_TRAJECTORY_DIFFERENCE_H_
