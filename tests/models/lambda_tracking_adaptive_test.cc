// lambda-tracking on error-controlled steps (config.simulation.adaptive, docs/lambda-tracking.md
// "Adaptive steps"): it agrees with a fine uniform run to within a multiple of its
// tolerance, refines in the t^alpha layer of k and coarsens after it, soe equals direct on
// the same loop, and the bad combinations are refused naming the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "frode/models/lambda_tracking/config.h"
#include "frode/models/lambda_tracking/simulate.h"
#include "frode/tests/models/trajectory_difference.h"

namespace frode::lambda_tracking {
namespace {

using frode::testing::ExpectAnAdaptiveRun;
using frode::testing::MaxInterpolatedDifference;
using frode::testing::Steps;

constexpr double kT = 2.0;

LambdaTrajectory Adaptive(double rtol, HistoryType history) {
  LambdaTrackingConfig c;
  c.simulation.adaptive = true;
  c.simulation.rtol = rtol;
  c.simulation.atol = 1e-3 * rtol;
  c.simulation.history = history;
  return SimulateLambdaTracking(c, c.adaptation.alpha, 1e-3, kT);
}

// abm at h = 2.5e-5 (80 000 steps, fft). Its own error, against h = 1e-5, is 7e-5 in k
// (k up to 24) and 8e-7 in y from t = 1e-3 on; before that its first steps cannot follow
// the layer k - k0 ~ t^0.8 by linear interpolation, so the comparison starts there (the
// adaptive run's layer: RefinesInTheLayerOfKAndCoarsensAfter).
const LambdaTrajectory& Reference() {
  static const LambdaTrajectory ref = [] {
    LambdaTrackingConfig c;
    c.simulation.history = HistoryType::kFft;
    return SimulateLambdaTracking(c, c.adaptation.alpha, 2.5e-5, kT);
  }();
  return ref;
}

constexpr double kFrom = 1e-3;

struct Errors {
  double y = 0.0, k = 0.0;
};
Errors MaxErrors(const LambdaTrajectory& tr) {
  std::size_t n = 0;
  while (tr.t[n] < kFrom) ++n;
  const auto tail = [n](const std::vector<double>& v) { return std::vector<double>(v.begin() + n, v.end()); };
  return {MaxInterpolatedDifference(tail(tr.t), tail(tr.y), Reference().t, Reference().y),
          MaxInterpolatedDifference(tail(tr.t), tail(tr.k), Reference().t, Reference().k)};
}

TEST(LambdaTrackingAdaptive, AgreesWithAFineUniformRunWithinItsTolerance) {
  ASSERT_TRUE(Reference().ok()) << Reference().message;
  const double k_scale = *std::max_element(Reference().k.begin(), Reference().k.end());
  for (double rtol : {1e-3, 1e-4}) {
    const LambdaTrajectory tr = Adaptive(rtol, HistoryType::kSoe);
    ASSERT_TRUE(tr.ok()) << tr.message;
    ExpectAnAdaptiveRun(tr, kT);
    // Measured 0.15 and 0.2 rtol in y (|y| ~ 1), 0.28 and 0.37 rtol max k in k: within
    // 2 rtol of each scale, and not far below it (a reference too coarse to tell).
    const Errors e = MaxErrors(tr);
    EXPECT_LT(e.y, 2.0 * rtol) << "rtol " << rtol;
    EXPECT_LT(e.k, 2.0 * rtol * k_scale) << "rtol " << rtol;
    EXPECT_GT(e.k, 0.02 * rtol * k_scale) << "rtol " << rtol;
  }
}

TEST(LambdaTrackingAdaptive, SmallerErrorsThanTheDefaultStepInFewerSteps) {
  // h = 1e-3 (2000 steps): measured 6.5e-4 in y, 5.5e-2 in k. The controller bounds the
  // global error, so rtol 3e-3 (~1680 step attempts) is the run that matches h = 1e-3.
  LambdaTrackingConfig c;
  const LambdaTrajectory uniform = SimulateLambdaTracking(c, c.adaptation.alpha, 1e-3, kT);
  const LambdaTrajectory adaptive = Adaptive(3e-3, HistoryType::kSoe);
  ASSERT_TRUE(uniform.ok() && adaptive.ok());
  EXPECT_EQ(uniform.accepted_steps, 2000u);
  EXPECT_EQ(uniform.rejected_steps, 0u);
  EXPECT_FALSE(uniform.adaptive);
  const Errors eu = MaxErrors(uniform), ea = MaxErrors(adaptive);
  EXPECT_LT(ea.y, eu.y);
  EXPECT_LT(ea.k, eu.k);
  EXPECT_LT(adaptive.accepted_steps + adaptive.rejected_steps, 1800u) << adaptive.accepted_steps;
}

TEST(LambdaTrackingAdaptive, RefinesInTheLayerOfKAndCoarsensAfter) {
  // D^0.8 k = f with f(0) = 900: k - k0 ~ t^0.8 near 0, whose layer the first steps
  // resolve (measured 3.3e-8 at rtol 1e-4), growing to ~1e-3 after it.
  const LambdaTrajectory tr = Adaptive(1e-4, HistoryType::kSoe);
  ASSERT_TRUE(tr.ok()) << tr.message;
  ASSERT_GT(tr.size(), 20u);
  const double first = tr.t[1] - tr.t[0];
  const auto later = Steps(tr.t, tr.size() / 2);
  EXPECT_LT(first, 1e-6);
  EXPECT_GT(later.smallest, 100.0 * first);
  EXPECT_GT(later.largest, 1e-4);
}

TEST(LambdaTrackingAdaptive, SoeEqualsDirect) {
  const LambdaTrajectory soe = Adaptive(1e-2, HistoryType::kSoe), direct = Adaptive(1e-2, HistoryType::kDirect);
  ASSERT_TRUE(soe.ok() && direct.ok()) << soe.message << direct.message;
  EXPECT_EQ(direct.history, HistoryType::kDirect);
  // The history sums differ at the kernel tolerance (1e-12); near err = 1 that flips a few
  // of the controller's accept/reject choices, so the meshes differ by a few steps (1062
  // and 1069 measured) and the values, compared by linear interpolation across the two
  // meshes, by that interpolation's error: measured 0.13 rtol in y, 0.09 rtol max k in k.
  const double steps_soe = soe.size(), steps_direct = direct.size();
  EXPECT_NEAR(steps_soe, steps_direct, 0.02 * steps_direct);
  EXPECT_LT(MaxInterpolatedDifference(soe.t, soe.y, direct.t, direct.y), 0.5 * 1e-2);
  EXPECT_LT(MaxInterpolatedDifference(soe.t, soe.k, direct.t, direct.k), 0.5 * 1e-2 * 24.0);  // k up to 24
}

TEST(LambdaTrackingAdaptive, BadCombinationsAreRefusedNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"simulation: {adaptive: true, history: fft}",
       "simulation.history: adaptive steps run with history soe, direct or auto, not 'fft'"},
      {"simulation: {adaptive: true, scheme: flmm-bdf2}", "simulation.scheme: 'flmm-bdf2' has no adaptive step"},
      {"simulation: {rtol: 0}", "simulation.rtol: must lie in [1e-14, 1), got 0"},
      {"simulation: {atol: -1}", "simulation.atol: must be a finite number > 0, got -1"},
      {"simulation: {adaptive: maybe}", "simulation.adaptive: expected true or false"},
  };
  for (const auto& [yaml, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseLambdaTrackingConfig(yaml, "t.yaml", &error).has_value()) << yaml;
    EXPECT_NE(error.find(std::string("t.yaml: ") + expected), std::string::npos) << yaml << " -> " << error;
  }
  // A uniform run keeps every scheme and history, and fft with adaptive off.
  std::string error;
  EXPECT_TRUE(ParseLambdaTrackingConfig("simulation: {scheme: l1, history: fft, rtol: 1e-3}", "t.yaml", &error))
      << error;
}

}  // namespace
}  // namespace frode::lambda_tracking
