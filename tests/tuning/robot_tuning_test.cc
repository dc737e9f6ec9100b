// The generic tuner on a model with a known minimum, its finite-difference Jacobian against
// the analytic one, and the robot's instance: the reparametrisation keeps
// b_i > u_max,i / (rho_i eps) everywhere in the box, and tuning lowers the objective.
#include "frode/tuning/robot_tuning.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "frode/models/robot/theorem.h"
#include "frode/tuning/tune_model.h"

namespace frode::tuning {
namespace {

// r = (a (x - 1), b (y + 2), x y - c) with a box around the minimum: no simulation, an
// exact answer. With c = -2 the minimum is exactly (1, -2), cost 0.
class QuadraticModel final : public TunableModel {
 public:
  int num_variables() const override { return 2; }
  std::string VariableName(int k) const override { return k == 0 ? "x" : "y"; }
  double Lower(int k) const override { return k == 0 ? -3.0 : -5.0; }
  double Upper(int k) const override { return k == 0 ? 4.0 : 5.0; }
  std::size_t num_scenarios() const override { return 2; }
  std::string ScenarioLabel(std::size_t s) const override { return s == 0 ? "s0" : "s1"; }
  std::size_t residuals_per_scenario() const override { return 3; }
  bool Residuals(const Point& v, std::size_t s, double* out, std::string*) const override {
    const double a = 1.0 + s, b = 2.0;
    out[0] = a * (v[0] - 1.0);
    out[1] = b * (v[1] + 2.0);
    out[2] = v[0] * v[1] + 2.0;
    return true;
  }
  std::vector<std::pair<std::string, double>> GainsAt(const Point& v) const override {
    return {{"x", v[0]}, {"y", v[1]}};
  }
  double ConstraintMarginAt(const Point& v) const override { return v[0] + 3.0; }
};

TEST(GenericTuner, FindsTheKnownMinimumFromInsideAndOutsideTheBox) {
  const QuadraticModel model;
  ModelTuningOptions o;
  o.grid = {{0.0, 0.0}, {3.0, 3.0}};
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.max_iterations = 50;
  const ModelTuningResult r = TuneModel(model, {10.0, 4.0}, o);  // x = 10 is outside
  EXPECT_EQ(r.starts.front().origin, "config gains, moved into the box");
  EXPECT_EQ(r.starts.front().initial[0], 4.0);
  EXPECT_NEAR(r.tuned[0], 1.0, 1e-6);
  EXPECT_NEAR(r.tuned[1], -2.0, 1e-6);
  EXPECT_LT(r.objective_final, 1e-10);
  EXPECT_GT(r.objective_initial, r.objective_final);
  EXPECT_EQ(r.starts.size(), 2u);
}

TEST(GenericTuner, FiniteDifferenceJacobianMatchesTheAnalyticOne) {
  const QuadraticModel model;
  const Point v = {0.5, 1.5};
  for (Differentiation d : {Differentiation::kCentral, Differentiation::kForward, Differentiation::kRidders}) {
    std::vector<double> jac;
    EvaluateWithJacobian(model, v, d, 1e-5, &jac);
    ASSERT_EQ(jac.size(), 12u);
    for (std::size_t s = 0; s < 2; ++s) {
      const double a = 1.0 + s;
      const double* row = jac.data() + 6 * s;
      EXPECT_NEAR(row[0], a, 1e-6) << ToString(d);
      EXPECT_NEAR(row[1], 0.0, 1e-6);
      EXPECT_NEAR(row[2], 0.0, 1e-6);
      EXPECT_NEAR(row[3], 2.0, 1e-6);
      EXPECT_NEAR(row[4], v[1], 1e-5);
      EXPECT_NEAR(row[5], v[0], 1e-5);
    }
  }
  // At the upper edge the stencil turns one-sided and stays in the box.
  std::vector<double> jac;
  EvaluateWithJacobian(model, {4.0, 5.0}, Differentiation::kCentral, 1e-5, &jac);
  EXPECT_NEAR(jac[4], 5.0, 1e-4);
  EXPECT_TRUE(InBox(model, {4.0, 5.0}));
  EXPECT_FALSE(InBox(model, {4.0 + 1e-9, 5.0}));
}

robot::RobotConfig ShortRobot() {
  robot::RobotConfig c;
  c.simulation.h = 2e-3;
  return c;
}

TEST(RobotTuning, TheConstraintHoldsEverywhereInTheBoxAndTheMapInverts) {
  RobotTuningOptions o;
  o.T = 1.0;
  for (robot::Law law : {robot::Law::kPss, robot::Law::kFogpss}) {
    o.law = law;
    std::string error;
    const auto p = RobotTuningProblem::Create(ShortRobot(), o, &error);
    ASSERT_TRUE(p) << error;
    const int n = p->num_variables();
    EXPECT_EQ(n, law == robot::Law::kPss ? 4 : 5);
    // Every corner of the box: each joint's gain exceeds its threshold.
    for (int corner = 0; corner < (1 << n); ++corner) {
      Point v(n);
      for (int k = 0; k < n; ++k) v[k] = (corner >> k) & 1 ? p->Upper(k) : p->Lower(k);
      const robot::RobotConfig c = p->ConfigAt(v);
      const robot::RobotTheorem q = robot::ComputeRobotTheorem(c, law);
      EXPECT_TRUE(q.gain_condition) << q.Report();
      EXPECT_GT(p->ConstraintMarginAt(v), 0.0);
    }
    // The config's gains map to a point and back.
    const Point v = p->ConfigPoint();
    const robot::RobotConfig back = p->ConfigAt(v);
    const auto& k = back.controller;
    EXPECT_NEAR(law == robot::Law::kPss ? k.pss.b[0] : k.fogpss.beta_bar[0], 80.0, 1e-12);
    EXPECT_NEAR(law == robot::Law::kPss ? k.pss.b[1] : k.fogpss.beta_bar[1], 30.0, 1e-12);
  }
}

TEST(RobotTuning, LowersTheObjectiveAndStartsFromGainsBelowTheThresholdInsideTheBox) {
  robot::RobotConfig c = ShortRobot();
  c.controller.pss.b = {20.0, 30.0};  // joint 1 below its threshold 64
  ASSERT_FALSE(robot::ComputeRobotTheorem(c, robot::Law::kPss).gain_condition);
  RobotTuningOptions o;
  o.T = 2.0;
  o.ceres.max_iterations = 4;
  o.ceres.grid_starts = 0;
  std::string error;
  const auto r = TuneRobot(c, o, {}, &error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(r->starts.front().origin, "config gains, moved into the box");
  // Against the start moved into the box (the config's own point is cheaper in torque but
  // violates the condition: the admissible set costs something).
  EXPECT_LT(r->objective_final, r->starts.front().objective_initial);
  const auto p = RobotTuningProblem::Create(c, o, &error);
  EXPECT_GT(p->ConstraintMarginAt(r->tuned), 0.0);
  EXPECT_LT(p->ConstraintMarginAt(r->initial), 0.0);
  EXPECT_EQ(r->diverged_at_tuned, 0);
}

TEST(RobotTuning, AnAdaptiveConfigIsTunedOnTheUniformGrid) {
  // The residuals are one per uniform sample: a config's simulation.adaptive must not reach
  // the runs, or their sample count would change between evaluations.
  robot::RobotConfig c = ShortRobot();
  c.simulation.adaptive = true;
  RobotTuningOptions o;
  o.T = 1.0;
  std::string error;
  const auto p = RobotTuningProblem::Create(c, o, &error);
  ASSERT_TRUE(p) << error;
  EXPECT_FALSE(p->ConfigAt(p->ConfigPoint()).simulation.adaptive);
}

TEST(RobotTuning, BadOptionsAreRefusedByField) {
  RobotTuningOptions o;
  o.margin_min = 0.0;
  std::string error;
  EXPECT_FALSE(RobotTuningProblem::Create(ShortRobot(), o, &error));
  EXPECT_NE(error.find("tuning.margin_max"), std::string::npos) << error;
  o = {};
  o.residual_start = 10.0;
  EXPECT_FALSE(RobotTuningProblem::Create(ShortRobot(), o, &error));
  EXPECT_NE(error.find("tuning.residual_start"), std::string::npos) << error;
  robot::RobotConfig bad = ShortRobot();
  bad.controller.epsilon = 0.0;
  EXPECT_FALSE(RobotTuningProblem::Create(bad, {}, &error));
  EXPECT_NE(error.find("controller.epsilon"), std::string::npos) << error;
}

TEST(RobotTuningConfig, TheTuningSectionSitsNextToTheRobotConfig) {
  std::string error;
  const auto c = ParseRobotTuningConfig(
      "controller: {law: fogpss}\npayload: {max: 0.4}\n"
      "tuning: {payloads: [0.1, 0.4], T: 2, max_iterations: 7, differentiation: forward}\n",
      "t.yaml", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->robot.payload.max, 0.4);
  EXPECT_EQ(c->tuning.law, robot::Law::kFogpss);  // from controller.law
  EXPECT_EQ(c->tuning.payloads, (std::vector<double>{0.1, 0.4}));
  EXPECT_EQ(c->tuning.T, 2.0);
  EXPECT_EQ(c->tuning.ceres.max_iterations, 7);
  EXPECT_EQ(c->tuning.ceres.differentiation, Differentiation::kForward);
  const std::pair<const char*, const char*> bad[] = {
      {"tuning: {margin_min: -1}", "t.yaml: tuning.margin_max: must exceed margin_min > 0"},
      {"tuning: {law: pid}", "t.yaml: tuning.law: unknown law 'pid'"},
      {"tuning: {gain: 1}", "t.yaml: tuning.gain: unknown key"},
      {"tuning: {payloads: [0.1, x]}", "t.yaml: tuning.payloads[1]: expected a number"},
      {"arm: {gravity: -1}\ntuning: {T: 2}", "t.yaml: arm.gravity: must be >= 0"},
      {"tuning: [1", "t.yaml: line 1"},
  };
  for (const auto& [yaml, expected] : bad) {
    EXPECT_FALSE(ParseRobotTuningConfig(yaml, "t.yaml", &error)) << yaml;
    EXPECT_EQ(error.rfind(expected, 0), 0u) << yaml << "\n  got: " << error;
  }
}

}  // namespace
}  // namespace frode::tuning
