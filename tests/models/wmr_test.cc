// The wheeled mobile robot (models/wmr/, docs/wmr.md) against independent checks: the
// reference paths' kinematics by differences, the exact arc against RK4, the straight-line
// case that reduces to the scalar FOGPSS loop (an L1 recurrence written here), first-order
// convergence in h, claims that hold on every path and claims made to fail.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "frode/models/wmr/config.h"
#include "frode/models/wmr/metrics.h"
#include "frode/models/wmr/reference.h"
#include "frode/models/wmr/simulate.h"

namespace frode::wmr {
namespace {

const fogpss::ClaimVerdict& Claim(const std::vector<fogpss::ClaimVerdict>& claims, int number) {
  return claims.at(static_cast<std::size_t>(number - 1));
}

TEST(WmrConfig, DefaultFileEqualsTheDefaults) {
  std::string error;
  const auto loaded = LoadWmrConfig(std::string(FRODE_SOURCE_DIR) + "/models/wmr/default.yaml", &error);
  ASSERT_TRUE(loaded.has_value()) << error;
  EXPECT_TRUE(*loaded == WmrConfig{});
}

TEST(WmrConfig, BadFieldsAreNamed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"reference: {path: spiral}", "reference.path: unknown name 'spiral' (known: circle, figure8, line)"},
      {"reference: {speed: -1}", "reference.speed: must be a finite number > 0"},
      {"reference: {step: 4}", "reference.step: must lie in (-pi, pi)"},
      {"controller: {alpha: 1}", "controller.alpha: must lie in (0, 1)"},
      {"controller: {delta: [1]}", "controller.delta: expected 2 values"},
      {"controller: {beta_bar: [1, 0]}", "controller.beta_bar[1]: must be a finite number > 0"},
      {"actuator: {saturation: soft}", "actuator.saturation: unknown name 'soft'"},
      {"actuator: {v_max: 0}", "actuator.v_max: must be a finite number > 0"},
      {"claims: {deadline: -1}", "claims.deadline: must be >= 0"},
      {"simulation: {h: 1.0e-12}", "simulation.h: T / h"},
      {"wheels: 2", "wheels"},
      {"initial: {dx: .nan}", "initial.dx"},
  };
  for (const auto& [yaml, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseWmrConfig(yaml, "t.yaml", &error).has_value()) << yaml;
    EXPECT_NE(error.find("t.yaml: " + expected), std::string::npos) << yaml << " -> " << error;
  }
}

// x_r' = v_r cos th_r, y_r' = v_r sin th_r, th_r' = w_r by central differences.
TEST(WmrReference, EveryPathIsAUnicycleDrivenByItsInputs) {
  for (PathType path : {PathType::kCircle, PathType::kFigureEight, PathType::kLine}) {
    ReferenceConfig p;
    p.path = path;
    const double d = 1e-5;
    for (double t : {0.3, 2.0, 4.2, 7.7, 13.1}) {
      const ReferenceSample s = Reference(p, t), a = Reference(p, t - d), b = Reference(p, t + d);
      EXPECT_NEAR((b.pose.x - a.pose.x) / (2 * d), s.v * std::cos(s.pose.theta), 1e-8) << ToString(path) << " " << t;
      EXPECT_NEAR((b.pose.y - a.pose.y) / (2 * d), s.v * std::sin(s.pose.theta), 1e-8) << ToString(path) << " " << t;
      EXPECT_NEAR(WrapAngle(b.pose.theta - a.pose.theta) / (2 * d), s.w, 1e-7) << ToString(path) << " " << t;
      EXPECT_GT(s.v, 0.0);
    }
  }
  ReferenceConfig line;
  line.path = PathType::kLine;
  EXPECT_NEAR(Reference(line, 6.0).pose.theta - Reference(line, 4.0).pose.theta, line.step, 1e-15);
}

TEST(WmrAdvance, IsTheExactArcForHeldInputs) {
  for (const auto& [v, w] : std::vector<std::pair<double, double>>{{0.7, 1.3}, {0.5, 0.0}, {-0.4, 1e-9}, {0.0, 2.0}}) {
    const Pose p0{0.3, -0.2, 0.9};
    const double h = 0.05;
    Pose rk = p0;
    const int m = 2000;
    for (int i = 0; i < m; ++i) {  // RK4 on (x, y, th); th' = w is exact
      const double k = h / m, th = rk.theta;
      const double c1 = std::cos(th), c2 = std::cos(th + 0.5 * k * w), c4 = std::cos(th + k * w);
      const double s1 = std::sin(th), s2 = std::sin(th + 0.5 * k * w), s4 = std::sin(th + k * w);
      rk.x += k * v * (c1 + 4 * c2 + c4) / 6;
      rk.y += k * v * (s1 + 4 * s2 + s4) / 6;
      rk.theta += k * w;
    }
    const Pose p = Advance(p0, v, w, h);
    // RK4's own error is ~1e-20 here; 2000 steps of round-off are ~1e-13. A chord taken
    // at the start heading instead of the mid heading errs by v h^2 w / 2 ~ 1e-3.
    EXPECT_NEAR(p.x, rk.x, 1e-12) << v << " " << w;
    EXPECT_NEAR(p.y, rk.y, 1e-12) << v << " " << w;
    EXPECT_NEAR(p.theta, rk.theta, 1e-12);
  }
}

// On a straight line with the robot offset only along its heading, e2 = e3 = 0 forever
// (w = w_r = 0, sigma = 0) and e1_{n+1} = e1_n - h u_n with u_n the scalar FOGPSS law on
// e1: here written out with the L1 weights directly, O(N^2), no measurement error.
TEST(WmrStraightLine, ReducesToTheScalarSampledFogpssLoop) {
  WmrConfig c;
  c.reference.path = PathType::kLine;
  c.reference.step_time = 100.0;
  c.initial = {-0.3, 0.0, 0.0};
  c.measurement.amplitude = {0.0, 0.0};
  c.actuator.saturation = fogpss::Saturation::kNone;
  c.simulation.history = HistoryType::kDirect;
  const double h = 1e-2, T = 3.0;
  const WmrTrajectory tr = SimulateWmr(c, h, T);
  ASSERT_TRUE(tr.ok()) << tr.message;
  const double a = c.controller.alpha, beta = c.controller.beta_bar[0], delta = c.controller.delta[0];
  const std::size_t n_steps = tr.size() - 1;
  std::vector<double> e(n_steps + 1);
  e[0] = 0.3;
  const double scale = std::pow(h, -a) / std::tgamma(2.0 - a);
  double worst = 0.0;
  for (std::size_t n = 0; n <= n_steps; ++n) {
    double d = 0.0;  // L1: sum_k b_{n-k} (e_{k+1} - e_k), b_j = (j+1)^{1-a} - j^{1-a}
    for (std::size_t k = 0; k < n; ++k) {
      const double j = static_cast<double>(n - 1 - k);
      d += (std::pow(j + 1.0, 1.0 - a) - std::pow(j, 1.0 - a)) * (e[k + 1] - e[k]);
    }
    const double u = beta * (scale * d + delta * e[n]);
    worst = std::max(worst, std::abs(tr.e1[n] - e[n]));
    EXPECT_EQ(tr.e2[n], 0.0);
    EXPECT_EQ(tr.e3[n], 0.0);
    if (n < n_steps) e[n + 1] = e[n] - h * u;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(std::abs(e[n_steps]), 0.05);  // and it does track
}

// The sampled loop converges to its continuous-time limit at first order in h (ZOH):
// positions at h = 2^-8, 2^-9, 2^-10 against h = 2^-12, on the circle and the figure eight.
TEST(WmrSampled, ConvergesAtFirstOrderInH) {
  for (PathType path : {PathType::kCircle, PathType::kFigureEight}) {
    WmrConfig c;
    c.reference.path = path;
    c.simulation.history = HistoryType::kFft;
    const double T = 2.0, h_ref = 1.0 / 4096;
    const WmrTrajectory ref = SimulateWmr(c, h_ref, T);
    ASSERT_TRUE(ref.ok()) << ref.message;
    std::vector<double> err;
    for (double h : {1.0 / 256, 1.0 / 512, 1.0 / 1024}) {
      const WmrTrajectory tr = SimulateWmr(c, h, T);
      ASSERT_TRUE(tr.ok()) << tr.message;
      const auto stride = static_cast<std::size_t>(std::lround(h / h_ref));
      double e = 0.0;
      for (std::size_t n = 0; n < tr.size(); ++n)
        e = std::max(e, std::hypot(tr.x[n] - ref.x[n * stride], tr.y[n] - ref.y[n * stride]));
      err.push_back(e);
    }
    for (int k = 0; k + 1 < 3; ++k) {
      const double order = std::log2(err[k] / err[k + 1]);
      EXPECT_GT(order, 0.8) << ToString(path) << " " << err[k] << " " << err[k + 1];
      EXPECT_LT(order, 1.6) << ToString(path);
    }
  }
}

TEST(WmrClaims, HoldOnEveryPathWithTheDefaults) {
  WmrConfig c;
  c.simulation.h = 2e-3;
  const WmrBounds b = ComputeWmrBounds(c);
  EXPECT_TRUE(b.gain_condition);
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
  EXPECT_NEAR(b.channel[0].u_max, 3.5 * 0.4, 1e-12);
  EXPECT_NEAR(b.channel[1].u_max, 1.0 * (0.5 + 3.5 * 0.4), 1e-12);
  for (const PathCase& p : RunPathCases(c, 3)) {
    EXPECT_EQ(p.status, SolverStatus::kSuccess) << p.message;
    for (const auto& v : p.claims) EXPECT_TRUE(v.holds) << ToString(p.path) << ": " << v.Line();
    EXPECT_LT(p.metrics.steady_position_error, 0.05) << ToString(p.path);
  }
}

TEST(WmrClaims, FailWhenTheDesignDoesNot) {
  WmrConfig c;
  c.simulation.h = 2e-3;
  c.simulation.T = 12.0;
  {  // the reference alone needs v = 0.5 > v_max
    WmrConfig low = c;
    low.actuator.v_max = 0.4;
    const WmrBounds b = ComputeWmrBounds(low);
    EXPECT_FALSE(b.warnings.empty());
    const auto claims = EvaluateClaims(SimulateWmr(low), low, b);
    EXPECT_FALSE(Claim(claims, 3).holds) << Claim(claims, 3).Line();
  }
  {  // gains far below the thresholds (which are conservative: 0.2 still tracks): the
     // robot falls behind
    WmrConfig weak = c;
    weak.controller.beta_bar = {0.02, 0.02};
    const WmrBounds b = ComputeWmrBounds(weak);
    EXPECT_FALSE(b.gain_condition);
    const auto claims = EvaluateClaims(SimulateWmr(weak), weak, b);
    EXPECT_FALSE(Claim(claims, 1).holds) << Claim(claims, 1).Line();
  }
  {  // a sampling gain above 1: the corrective inputs chatter at their saturation level
    WmrConfig coarse = c;
    coarse.controller.alpha = 0.8;
    const WmrBounds b = ComputeWmrBounds(coarse);
    EXPECT_GT(b.sampling_gain[1], 1.0);
    const auto claims = EvaluateClaims(SimulateWmr(coarse), coarse, b);
    EXPECT_FALSE(Claim(claims, 10).holds) << Claim(claims, 10).Line();
  }
}

TEST(WmrSimulate, InvalidInputIsReportedNotThrown) {
  WmrConfig c;
  c.controller.alpha = 1.5;
  const WmrTrajectory tr = SimulateWmr(c);
  EXPECT_EQ(tr.status, SolverStatus::kInvalidInput);
  EXPECT_NE(tr.message.find("controller.alpha"), std::string::npos) << tr.message;
  EXPECT_TRUE(tr.t.empty());
}

// The wmr loop is only sampled: simulation.adaptive is read (not an unknown key) and refused
// with the reason; the tolerances are range-checked as every model's.
TEST(WmrSimulate, AdaptiveStepsAreRefusedWithTheReason) {
  std::string error;
  EXPECT_FALSE(ParseWmrConfig("simulation: {adaptive: true}", "t.yaml", &error));
  EXPECT_NE(error.find("t.yaml: simulation.adaptive: the wmr loop is only a digital controller with the fixed "
                       "sample time simulation.h"),
            std::string::npos)
      << error;
  EXPECT_FALSE(ParseWmrConfig("simulation: {rtol: 0}", "t.yaml", &error));
  EXPECT_NE(error.find("t.yaml: simulation.rtol: must lie in [1e-14, 1), got 0"), std::string::npos) << error;
  WmrConfig c;
  c.simulation.adaptive = true;
  const WmrTrajectory tr = SimulateWmr(c, 1e-3, 1.0);
  EXPECT_EQ(tr.status, SolverStatus::kInvalidInput);
  EXPECT_NE(tr.message.find("simulation.adaptive: the wmr loop is only"), std::string::npos) << tr.message;
  EXPECT_TRUE(tr.t.empty());
  EXPECT_TRUE(ParseWmrConfig("simulation: {adaptive: false, rtol: 1e-4, atol: 1e-7}", "t.yaml", &error)) << error;
}

}  // namespace
}  // namespace frode::wmr
