// The input-delay loop's continuous formulation on error-controlled steps
// (config.simulation.adaptive, docs/input-delay.md "Adaptive steps"): the delay FDE on the
// accepted mesh, the lagged states interpolated on it. It agrees with a fine uniform delay
// solve within a multiple of its tolerance, refines at t = 0 and where the delayed input
// switches on (t = tau), tends to the undelayed adaptive loop as tau -> 0, soe equals
// direct, and the sampled formulation and fft refuse it naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "frode/models/input_delay/config.h"
#include "frode/models/input_delay/simulate.h"
#include "frode/tests/models/trajectory_difference.h"

namespace frode::input_delay {
namespace {

using frode::testing::ExpectAnAdaptiveRun;
using frode::testing::MaxInterpolatedDifference;
using frode::testing::Steps;

constexpr double kT = 1.0;

InputDelayConfig Continuous() {
  InputDelayConfig c;
  c.simulation.formulation = Formulation::kContinuous;
  c.simulation.T = kT;
  return c;
}

DelayTrajectory Adaptive(InputDelayConfig c, Law law, double tau, double rtol, HistoryType history) {
  c.simulation.adaptive = true;
  c.simulation.rtol = rtol;
  c.simulation.atol = 1e-3 * rtol;
  c.simulation.history = history;
  return SimulateDelay(c, law, tau);
}
// The default loop (FOGPSS).
DelayTrajectory Adaptive(double tau, double rtol) {
  return Adaptive(Continuous(), Law::kFogpss, tau, rtol, HistoryType::kSoe);
}

// A start at which u(0) = 0 under PSS (y(0) = y_r'(0)/rho, omega = 0, as in
// input_delay_continuous_test.cc): u(t - tau) is continuous at t = tau, and the uniform
// run with tau = 1/64 on its mesh converges at pi2-implicit's second order, so a fine one
// is a reference. (The default start's u(0) = -30.2 makes u(t - tau) jump at t = tau,
// which costs every uniform run first order: RefinesAtTheStartAndWhereTheDelayedInputSwitchesOn.)
constexpr double kSmoothTau = 1.0 / 64;
InputDelayConfig SmoothStart() {
  InputDelayConfig c = Continuous();
  c.measurement.amplitude = 0.0;
  c.initial.y = c.reference.Derivative(1, 0.0) / c.controller.rho;
  return c;
}

DelayTrajectory SmoothAdaptive(double rtol, HistoryType history) {
  return Adaptive(SmoothStart(), Law::kPss, kSmoothTau, rtol, history);
}

const DelayTrajectory& Reference() {
  static const DelayTrajectory ref = [] {
    InputDelayConfig c = SmoothStart();
    c.simulation.h = std::ldexp(1.0, -13);
    c.simulation.history = HistoryType::kFft;
    return SimulateDelay(c, Law::kPss, kSmoothTau);
  }();
  return ref;
}

TEST(InputDelayAdaptive, AgreesWithAFineUniformDelaySolve) {
  ASSERT_TRUE(Reference().ok()) << Reference().message;
  for (double rtol : {1e-4, 1e-6}) {
    const DelayTrajectory tr = SmoothAdaptive(rtol, HistoryType::kSoe);
    ASSERT_TRUE(tr.ok()) << tr.message;
    ExpectAnAdaptiveRun(tr, kT);
    // |y| ~ 0.1 .. 1: the error within 5 rtol allows the accumulation of the local errors,
    // not a controller that ignores the tolerance.
    const double e = MaxInterpolatedDifference(tr.t, tr.y, Reference().t, Reference().y);
    EXPECT_LT(e, 5.0 * rtol) << "rtol " << rtol;
    // The applied input is the law at the lagged state: 0 before tau.
    for (std::size_t n = 0; n < tr.size() && tr.t[n] < kSmoothTau; ++n) EXPECT_EQ(tr.u_applied[n], 0.0) << tr.t[n];
  }
}

TEST(InputDelayAdaptive, RefinesAtTheStartAndWhereTheDelayedInputSwitchesOn) {
  const double tau = InputDelayConfig{}.delay.tau;
  const DelayTrajectory tr = Adaptive(tau, 1e-6);
  ASSERT_TRUE(tr.ok()) << tr.message;
  std::size_t at_tau = 0;
  while (tr.t[at_tau] < tau) ++at_tau;
  // The step ending at or just past tau is far below the steps around the middle of
  // [tau, T]: the jump of u(t - tau) at tau is met by shrinking the step there.
  const double around_tau = std::min(tr.t[at_tau] - tr.t[at_tau - 1], tr.t[at_tau + 1] - tr.t[at_tau]);
  const auto later = Steps(tr.t, (at_tau + tr.size()) / 2);
  EXPECT_LT(around_tau, 0.1 * later.smallest) << around_tau << " vs " << later.smallest;
  EXPECT_LT(tr.t[1], 1e-4);
  EXPECT_GT(tr.rejected_steps, 0u);
}

TEST(InputDelayAdaptive, AVanishingDelayGivesTheUndelayedAdaptiveLoop) {
  // y_tau - y_0 = O(tau) (as on the uniform mesh), each on its own adaptive mesh; the
  // lags below the first steps go through the provisional point of the step being solved.
  const DelayTrajectory undelayed = Adaptive(0.0, 1e-6);
  ASSERT_TRUE(undelayed.ok()) << undelayed.message;
  double previous = 0.0;
  for (double tau : {1.0 / 64, 1.0 / 256}) {
    const DelayTrajectory tr = Adaptive(tau, 1e-6);
    ASSERT_TRUE(tr.ok()) << tr.message;
    const double d = MaxInterpolatedDifference(tr.t, tr.y, undelayed.t, undelayed.y);
    if (previous > 0.0) {
      EXPECT_GT(std::log2(previous / d), 1.5) << previous << " -> " << d;  // 4x smaller tau
      EXPECT_LT(std::log2(previous / d), 2.6) << previous << " -> " << d;
    }
    previous = d;
  }
}

TEST(InputDelayAdaptive, SoeEqualsDirect) {
  const DelayTrajectory soe = SmoothAdaptive(1e-4, HistoryType::kSoe);
  const DelayTrajectory direct = SmoothAdaptive(1e-4, HistoryType::kDirect);
  ASSERT_TRUE(soe.ok() && direct.ok()) << soe.message << direct.message;
  EXPECT_EQ(direct.history, HistoryType::kDirect);
  // The same steps, their ends apart at round-off level (the sums differ at the kernel
  // tolerance, 1e-12), and on direct's mesh the same values to ~1e-10.
  ASSERT_EQ(soe.size(), direct.size());
  for (std::size_t n = 0; n < soe.size(); ++n) ASSERT_NEAR(soe.t[n], direct.t[n], 1e-8 * soe.t[n]) << n;
  EXPECT_LT(MaxInterpolatedDifference(soe.t, soe.y, direct.t, direct.y), 1e-10);
}

TEST(InputDelayAdaptive, TheSampledFormulationAndFftRefuseIt) {
  InputDelayConfig c;
  c.simulation.adaptive = true;
  DelayTrajectory tr = SimulateDelay(c, Law::kFogpss, 0.02);
  EXPECT_EQ(tr.status, SolverStatus::kInvalidInput);
  EXPECT_NE(tr.message.find("simulation.adaptive: the sampled formulation is a digital controller"),
            std::string::npos)
      << tr.message;
  c.simulation.formulation = Formulation::kContinuous;
  c.simulation.history = HistoryType::kFft;
  tr = SimulateDelay(c, Law::kFogpss, 0.02);
  EXPECT_EQ(tr.status, SolverStatus::kInvalidInput);
  EXPECT_NE(tr.message.find("simulation.history: adaptive steps run with history soe, direct or auto, not 'fft'"),
            std::string::npos)
      << tr.message;
  std::string error;
  EXPECT_FALSE(ParseInputDelayConfig("simulation: {rtol: -1}", "t.yaml", &error));
  EXPECT_NE(error.find("t.yaml: simulation.rtol: must lie in [1e-14, 1)"), std::string::npos) << error;
}

}  // namespace
}  // namespace frode::input_delay
