// The automobile's continuous loop with adaptive steps (config.simulation.adaptive): it
// agrees with a fine uniform run to within its tolerance, takes far fewer steps than the
// uniform mesh at the same error, refines in the initial layer and coarsens after it, gives
// the paper's verdicts as the uniform run does, and the metrics read its non-uniform mesh
// correctly. The numbers asserted were measured (docs/automobile.md, "Adaptive steps").
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "frode/models/automobile/metrics.h"
#include "frode/models/automobile/simulate.h"
#include "frode/models/automobile/theorem1.h"
#include "frode/models/fogpss/claims.h"

namespace frode::automobile {
namespace {

AutomobileTrajectory Uniform(double h, double T) {
  AutomobileConfig c;
  c.simulation.history = HistoryType::kFft;
  return SimulateAutomobile(c, Formulation::kContinuous, h, T);
}

AutomobileTrajectory Adaptive(double rtol, double T) {
  AutomobileConfig c;
  c.simulation.adaptive = true;
  c.simulation.rtol = rtol;
  c.simulation.atol = 1e-3 * rtol;
  return SimulateAutomobile(c, Formulation::kContinuous, 1e-3, T);
}

// max |x_e(run) - x_e(reference)| over the run's samples (the reference interpolated).
double MaxError(const AutomobileTrajectory& run, const AutomobileTrajectory& reference) {
  return MaxAbsDifference(run, reference, &AutomobileTrajectory::x_e);
}

// T = 1: the initial layer (time constant ~5 ms) and the slow t^-alpha tail after it.
constexpr double kT = 1.0;

const AutomobileTrajectory& Reference() {
  // Second order: its error is ~2.6e-3 (h / 1e-3)^2 in the layer, 1e-7 at h = 2e-5.
  static const AutomobileTrajectory reference = Uniform(2e-5, kT);
  return reference;
}

TEST(AutomobileAdaptive, AgreesWithAFineUniformRunWithinItsTolerance) {
  ASSERT_TRUE(Reference().ok()) << Reference().message;
  for (double rtol : {1e-3, 1e-5}) {
    const AutomobileTrajectory tr = Adaptive(rtol, kT);
    ASSERT_TRUE(tr.ok()) << tr.message;
    EXPECT_TRUE(tr.adaptive);
    EXPECT_EQ(tr.h, 0.0);
    EXPECT_DOUBLE_EQ(tr.t.back(), kT);
    EXPECT_EQ(tr.accepted_steps + 1, tr.size());
    EXPECT_EQ(tr.history, HistoryType::kSoe);  // auto with adaptive
    // The error is a global one (the local estimate controls each step): measured 0.5
    // rtol |x_e(0)| at 1e-3 and 1.4 rtol |x_e(0)| at 1e-5; 5 rtol |x_e(0)| = 10 rtol allows
    // the accumulation but not a controller that ignores the tolerance (a factor 100).
    const double error = MaxError(tr, Reference());
    EXPECT_LT(error, 10.0 * rtol) << "rtol " << rtol;
    EXPECT_GT(error, 0.01 * rtol) << "rtol " << rtol << ": the reference is not fine enough";
    EXPECT_LT(std::abs(tr.x_e.back() - Reference().x_e.back()), 10.0 * rtol * std::abs(tr.x_e.back()) + 1e-6);
  }
}

TEST(AutomobileAdaptive, FarFewerStepsThanUniformAtTheSameError) {
  // h = 1e-3 is the default step; rtol 1e-3 reaches a smaller error (measured 5e-4 against
  // 2.6e-3) in about 1/8 of the steps on [0, 1]. Asserted: no larger error in at most 1/4 of
  // the steps (margin for a controller change).
  const AutomobileTrajectory uniform = Uniform(1e-3, kT);
  const AutomobileTrajectory adaptive = Adaptive(1e-3, kT);
  ASSERT_TRUE(uniform.ok() && adaptive.ok());
  EXPECT_EQ(uniform.accepted_steps, 1000u);
  EXPECT_EQ(uniform.rejected_steps, 0u);
  EXPECT_LE(MaxError(adaptive, Reference()), MaxError(uniform, Reference()));
  EXPECT_LE(4 * (adaptive.accepted_steps + adaptive.rejected_steps), uniform.accepted_steps)
      << adaptive.accepted_steps << " accepted, " << adaptive.rejected_steps << " rejected";
}

TEST(AutomobileAdaptive, RefinesInTheInitialLayerAndCoarsensAfter) {
  const AutomobileTrajectory tr = Adaptive(1e-4, kT);
  ASSERT_TRUE(tr.ok()) << tr.message;
  double first_ms = 0.0, last = tr.t.back() - tr.t[tr.size() - 2];
  for (std::size_t n = 1; n < tr.size() && tr.t[n] <= 1e-3; ++n) first_ms = std::max(first_ms, tr.t[n] - tr.t[n - 1]);
  EXPECT_LT(first_ms, 2e-4);  // u decays by ~20 % per ms there
  EXPECT_GT(last, 50.0 * first_ms);
}

TEST(AutomobileAdaptive, ControlIsExactOnTheMeshAndMatchesTheUniformRun) {
  const AutomobileTrajectory tr = Adaptive(1e-5, kT);
  ASSERT_TRUE(tr.ok()) << tr.message;
  // u(0+) = beta_bar (delta x_e(0) - omega(0)) = 12 (20 + 0.045).
  EXPECT_NEAR(tr.u.front(), 240.54, 1e-12);
  // After the layer u is smooth; the reference's u comes from differences of x_e.
  EXPECT_LT(MaxAbsDifference(tr, Reference(), &AutomobileTrajectory::u, 0.05), 2e-3);
}

TEST(AutomobileAdaptive, ThePaperVerdictsAreTheUniformRunsAndTheMetricsAgree) {
  AutomobileConfig c;
  const AutomobileTrajectory uniform = Uniform(1e-3, 50.0);
  // rtol = atol = 1e-4 (Adaptive()'s atol = 1e-3 rtol over T = 50 takes 48,717 steps: the
  // controller bounds the global error without counting the loop's damping,
  // docs/adaptive.md "Error control"; 9,052 here).
  AutomobileConfig ca;
  ca.simulation.adaptive = true;
  ca.simulation.rtol = ca.simulation.atol = 1e-4;
  const AutomobileTrajectory adaptive = SimulateAutomobile(ca, Formulation::kContinuous, 1e-3, 50.0);
  ASSERT_TRUE(uniform.ok() && adaptive.ok()) << adaptive.message;
  const Theorem1Quantities theorem = ComputeTheorem1(c);
  const AutomobileMetrics mu = ComputeMetrics(uniform, c), ma = ComputeMetrics(adaptive, c);
  const auto vu = EvaluateClaims(uniform, mu, c, theorem), va = EvaluateClaims(adaptive, ma, c, theorem);
  ASSERT_EQ(vu.size(), va.size());
  for (std::size_t i = 0; i < vu.size(); ++i) {
    EXPECT_EQ(va[i].evaluated, vu[i].evaluated) << va[i].Line();
    EXPECT_EQ(va[i].holds, vu[i].holds) << va[i].Line() << " vs " << vu[i].Line();
    EXPECT_TRUE(va[i].holds) << va[i].Line();
  }
  // Every metric on the non-uniform mesh (window maxima, entry times by interpolation,
  // the control's maxima) against the uniform run's.
  EXPECT_NEAR(ma.max_abs_xe_30_50, mu.max_abs_xe_30_50, 2e-4);
  EXPECT_NEAR(ma.max_abs_xtilde_20_50, mu.max_abs_xtilde_20_50, 2e-4);
  EXPECT_NEAR(ma.settle_time_eps0, mu.settle_time_eps0, 2e-4);
  EXPECT_NEAR(ma.radius_entry_time, mu.radius_entry_time, 1e-4);
  // u(0) = 240.54; the resolved layer peaks 0.012 higher just after t = 0 (measured).
  EXPECT_NEAR(ma.max_abs_u, 240.55, 0.02);
  EXPECT_NEAR(ma.max_abs_u_after_1s, mu.max_abs_u_after_1s, 5e-3);
  EXPECT_NEAR(ma.max_abs_i_alpha_omega, mu.max_abs_i_alpha_omega, 1e-4);
  EXPECT_DOUBLE_EQ(ma.final_time, 50.0);
  EXPECT_LT(5 * adaptive.accepted_steps, uniform.accepted_steps);
}

TEST(AutomobileAdaptive, TheSampledFormulationRefusesAdaptiveNamingTheField) {
  AutomobileConfig c;
  c.simulation.adaptive = true;
  const AutomobileTrajectory tr = SimulateAutomobile(c, Formulation::kSampled, 1e-3, 1.0);
  EXPECT_EQ(tr.status, SolverStatus::kInvalidInput);
  EXPECT_TRUE(tr.t.empty());
  EXPECT_NE(tr.message.find("simulation.adaptive: the sampled formulation is a digital controller "
                            "with the fixed sample time simulation.h"),
            std::string::npos)
      << tr.message;
  c.simulation.rtol = 0.0;
  EXPECT_NE(SimulateAutomobile(c, Formulation::kContinuous, 1e-3, 1.0).message.find("simulation.rtol: must lie in"),
            std::string::npos);
}

TEST(AutomobileAdaptive, MaxAbsDifferenceInterpolatesBetweenNonNestedSamples) {
  // a: the samples of a line on a non-uniform mesh; b: the same line on a uniform one.
  AutomobileTrajectory a, b;
  a.adaptive = true;
  a.t = {0.0, 0.01, 0.3, 1.0};
  for (double t : a.t) a.x_e.push_back(1.0 + 2.0 * t);
  b.h = 0.25;
  for (int n = 0; n <= 4; ++n) {
    b.t.push_back(0.25 * n);
    b.x_e.push_back(1.0 + 2.0 * b.t.back() + (n == 2 ? 0.1 : 0.0));  // one bad sample at 0.5
  }
  // At a's samples (the fewer), b interpolated: 0.3 sits 1/5 of the way to the bad 0.5.
  EXPECT_NEAR(MaxAbsDifference(a, b, &AutomobileTrajectory::x_e), 0.02, 1e-14);
  EXPECT_NEAR(MaxAbsDifference(b, a, &AutomobileTrajectory::x_e), 0.02, 1e-14);
  EXPECT_NEAR(MaxAbsDifference(a, b, &AutomobileTrajectory::x_e, 0.5), 0.0, 1e-14);
}

TEST(AutomobileAdaptive, RmsWeighsEachSampleByTheStepItIsHeldOver) {
  // A dense burst must not count as much as the rest: 10 held for 0.01, then 1 held for
  // 0.99 + 1 + 1 and, the last sample, for the step before it (1): (100 0.01 + 3.99) / 4.
  const std::vector<double> t = {0.0, 0.01, 1.0, 2.0, 3.0}, v = {10.0, 1.0, 1.0, 1.0, 1.0};
  EXPECT_NEAR(fogpss::RmsFrom(t, v, 0.0), std::sqrt(4.99 / 4.0), 1e-14);
  // On a uniform mesh it is the RMS of the samples.
  const std::vector<double> tu = {0.0, 0.5, 1.0, 1.5}, vu = {1.0, 2.0, 3.0, 4.0};
  EXPECT_NEAR(fogpss::RmsFrom(tu, vu, 0.0), std::sqrt(30.0 / 4.0), 1e-14);
  EXPECT_NEAR(fogpss::RmsFrom(tu, vu, 0.6), std::sqrt(25.0 / 2.0), 1e-14);
}

}  // namespace
}  // namespace frode::automobile
