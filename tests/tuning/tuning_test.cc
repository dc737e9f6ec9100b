// The gain tuner of tuning/: the reparametrisation holds Theorem 1 exactly and maps back,
// its stability ceiling agrees with the model's own root-finder for h*, the
// finite-difference Jacobian agrees with an independent estimate, tuning from the paper's
// gains lowers the objective with every simulated gain satisfying the theorem, a second
// start reaches the same objective, diverging runs give a large finite cost, and malformed
// tuning configs are refused naming the field. Runs are short (T = 4) to keep CI cheap;
// the default T = 50 tuning is measured by bench/tuning_timing.sh.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>

#include <gtest/gtest.h>

#include "frode/models/automobile/stability.h"
#include "frode/models/automobile/theorem1.h"
#include "frode/tuning/tune.h"
#include "frode/tuning/tuning_options.h"
#include "frode/tuning/tuning_problem.h"

namespace frode::tuning {
namespace {

using automobile::AutomobileConfig;

AutomobileConfig ShortConfig() {
  AutomobileConfig c;  // the paper's gains and bounds
  c.simulation.T = 4.0;
  c.simulation.h = 1e-3;
  return c;
}

TuningOptions ShortOptions() {
  TuningOptions o;
  o.residual_start = 0.5;
  o.grid.delta = {10.0, 25.0};
  o.grid.position = {0.5, 0.9};
  o.grid.alpha = {0.3, 0.6};
  o.max_iterations = 15;
  return o;
}

Gains PaperGains() { return {10.0, 12.0, 0.3}; }

TEST(GainParametrisation, MapsBackExactlyAndHoldsTheorem1EverywhereInTheBox) {
  const AutomobileConfig config = ShortConfig();
  const TuningOptions options;
  const GainParametrisation param(config, options.box, options.stability_fraction);
  EXPECT_DOUBLE_EQ(param.u_max(), 5.5);  // (b2 + a_max b1 + d_bar) / b_min, from the bounds

  // The paper's gains round-trip.
  const TuningVariables paper = param.ToVariables(PaperGains());
  const Gains back = param.ToGains(paper);
  EXPECT_NEAR(back.delta, 10.0, 1e-14);
  EXPECT_NEAR(back.beta_bar, 12.0, 1e-12);
  EXPECT_NEAR(back.alpha, 0.3, 1e-15);
  EXPECT_GT(paper.position, 0.0);
  EXPECT_LT(paper.position, 1.0);

  const VariableBox& b = options.box;
  for (double delta : {b.delta_min, 7.0, 19.5, b.delta_max})
    for (double position : {0.0, 1e-9, 0.37, 1.0})
      for (double alpha : {b.alpha_min, 0.45, b.alpha_max}) {
        const TuningVariables v{delta, position, alpha};
        const Gains g = param.ToGains(v);
        const TuningVariables w = param.ToVariables(g);
        EXPECT_NEAR(w.delta, v.delta, 1e-14 * v.delta);
        EXPECT_EQ(w.alpha, v.alpha);
        const double m = param.Margin(v);
        if (param.MarginCeiling(delta, alpha) > b.margin_min) {
          EXPECT_NEAR(w.position, v.position, 1e-12);
        } else {
          // No stable gain above the floor at this (delta, alpha): every p is the floor.
          EXPECT_EQ(m, b.margin_min);
        }
        // beta_bar delta eps0 - u_max = u_max m with m >= m_min: the theorem, with margin.
        EXPECT_GE(m, b.margin_min);
        EXPECT_NEAR(param.ConstraintMargin(g), param.u_max() * m, 1e-12 * param.u_max() * (1 + m));
        AutomobileConfig run = config;
        run.controller.delta = g.delta;
        run.controller.beta_bar = g.beta_bar;
        run.controller.alpha = g.alpha;
        EXPECT_TRUE(automobile::ComputeTheorem1(run).gain_condition)
            << "delta " << delta << " p " << position << " alpha " << alpha;
      }
}

TEST(GainParametrisation, StabilityCeilingPutsHAtTheFractionOfTheModelsWorstCaseLimit) {
  // p = 1 puts beta_bar on the ceiling; there h* at the worst box corner, found by the
  // model's own root-finder (stability.h), must be h / stability_fraction.
  const AutomobileConfig config = ShortConfig();
  TuningOptions options;
  const GainParametrisation param(config, options.box, options.stability_fraction);
  for (double delta : {5.0, 20.0, 40.0})
    for (double alpha : {0.3, 0.6}) {
      const double ceiling = param.MarginCeiling(delta, alpha);
      if (ceiling >= options.box.margin_max || ceiling <= options.box.margin_min) continue;
      const Gains g = param.ToGains({delta, 1.0, alpha});
      AutomobileConfig run = config;
      run.controller.delta = g.delta;
      run.controller.beta_bar = g.beta_bar;
      run.controller.alpha = g.alpha;
      run.measurement.order = 0.3;
      const double h_star = automobile::WorstCaseSampledStabilityLimit(run);
      EXPECT_NEAR(config.simulation.h / h_star, options.stability_fraction, 1e-6)
          << "delta " << delta << " alpha " << alpha;
    }
  // Without the ceiling, p spans [m_min, m_max].
  const GainParametrisation open(config, options.box, 0.0);
  EXPECT_DOUBLE_EQ(open.Margin({10.0, 0.0, 0.5}), options.box.margin_min);
  EXPECT_DOUBLE_EQ(open.Margin({10.0, 1.0, 0.5}), options.box.margin_max);
}

TEST(TuningProblem, JacobianAgreesWithAnIndependentFiniteDifferenceEstimate) {
  std::string error;
  TuningOptions options = ShortOptions();
  options.threads = 2;
  const auto problem = TuningProblem::Create(ShortConfig(), options, &error);
  ASSERT_TRUE(problem) << error;
  const TuningVariables v{14.0, 0.55, 0.42};
  std::vector<double> jacobian;
  int degenerate = -1;
  const Evaluation centre = problem->EvaluateWithJacobian(v, &jacobian, &degenerate);
  ASSERT_EQ(degenerate, 0);
  ASSERT_EQ(centre.diverged, 0);
  const std::size_t m = problem->num_residuals();
  ASSERT_EQ(jacobian.size(), m * kNumVariables);

  // The reference: Richardson-extrapolated central differences with steps 10 and 5 times
  // larger than the tuner's, written here from Evaluate alone.
  const double steps[kNumVariables] = {1e-2 * 38.0 * 1e-1, 1e-2 * 1e-1, 1e-2 * 0.8 * 1e-1};
  for (int k = 0; k < kNumVariables; ++k) {
    auto at = [&](double offset) {
      TuningVariables p = v;
      (k == 0 ? p.delta : k == 1 ? p.position : p.alpha) += offset;
      return problem->Evaluate(p).residuals;
    };
    const double s = steps[k];
    const auto p1 = at(s), m1 = at(-s), p2 = at(0.5 * s), m2 = at(-0.5 * s);
    double diff2 = 0.0, ref2 = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double d1 = (p1[i] - m1[i]) / (2 * s), d2 = (p2[i] - m2[i]) / s;
      const double reference = (4 * d2 - d1) / 3;
      diff2 += std::pow(jacobian[i * kNumVariables + k] - reference, 2);
      ref2 += reference * reference;
    }
    ASSERT_GT(ref2, 0.0) << "column " << k;
    EXPECT_LT(std::sqrt(diff2 / ref2), 1e-4) << "column " << k;
  }

  // The other differentiation methods agree with central to their accuracy.
  for (auto [method, tolerance] : {std::pair{Differentiation::kRidders, 1e-5},
                                   std::pair{Differentiation::kForward, 1e-2}}) {
    TuningOptions o = options;
    o.differentiation = method;
    const auto other = TuningProblem::Create(ShortConfig(), o, &error);
    std::vector<double> j2;
    other->EvaluateWithJacobian(v, &j2);
    double diff2 = 0.0, ref2 = 0.0;
    for (std::size_t i = 0; i < j2.size(); ++i) {
      diff2 += std::pow(j2[i] - jacobian[i], 2);
      ref2 += jacobian[i] * jacobian[i];
    }
    EXPECT_LT(std::sqrt(diff2 / ref2), tolerance) << ToString(method);
  }
}

TEST(TuningProblem, AnAdaptiveConfigIsTunedOnTheUniformGrid) {
  // The residuals are one per uniform sample h: an adaptive mesh would leave samples
  // unfilled (counted as diverged) and change their number between evaluations.
  AutomobileConfig c = ShortConfig();
  c.simulation.formulation = automobile::Formulation::kContinuous;  // the one with adaptive steps
  c.simulation.adaptive = true;
  TuningOptions options = ShortOptions();
  options.measurement_order_follows_alpha = true;  // the continuous loop's condition
  std::string error;
  const auto problem = TuningProblem::Create(c, options, &error);
  ASSERT_TRUE(problem) << error;
  const Gains gains = problem->parametrisation().ToGains({14.0, 0.55, 0.42});
  EXPECT_FALSE(problem->RunConfig(gains, 0).simulation.adaptive);
  const automobile::AutomobileTrajectory tr = problem->Simulate(gains, 0);
  ASSERT_TRUE(tr.ok()) << tr.message;
  EXPECT_FALSE(tr.adaptive);
  EXPECT_EQ(tr.size(), automobile::NumSteps(problem->h(), problem->T()) + 1);
}

TEST(TuningProblem, StencilsStayInsideTheBoxAtItsEdges) {
  std::string error;
  const auto made = TuningProblem::Create(ShortConfig(), ShortOptions(), &error);
  ASSERT_TRUE(made) << error;
  TuningProblem problem = *made;
  std::mutex mutex;
  bool all_inside = true;
  const GainParametrisation& param = problem.parametrisation();
  problem.SetSimulationObserver([&](const Gains& g) {
    std::lock_guard<std::mutex> lock(mutex);
    const TuningVariables v = param.ToVariables(g);
    const VariableBox& b = problem.options().box;
    const double tol = 1e-9;
    all_inside = all_inside && v.delta >= b.delta_min - tol && v.delta <= b.delta_max + tol &&
                 v.position >= -tol && v.position <= 1 + tol && v.alpha >= b.alpha_min - tol &&
                 v.alpha <= b.alpha_max + tol;
  });
  const VariableBox& b = problem.options().box;
  std::vector<double> jacobian;
  problem.EvaluateWithJacobian({b.delta_max, 1.0, b.alpha_min}, &jacobian);
  problem.EvaluateWithJacobian({b.delta_min, 0.0, 0.5}, &jacobian);
  EXPECT_TRUE(all_inside);
  EXPECT_GT(problem.simulations(), 0u);
}

TEST(TuneAutomobile, BeatsThePapersGainsWithTheoremOneAtEverySimulatedGain) {
  const AutomobileConfig config = ShortConfig();
  TuningOptions options = ShortOptions();
  options.grid_starts = 1;
  std::mutex mutex;
  std::size_t simulated = 0, violating = 0, iterates = 0, bad_iterates = 0;
  TuningCallbacks callbacks;
  callbacks.on_simulation = [&](const Gains& g) {
    std::lock_guard<std::mutex> lock(mutex);
    AutomobileConfig run = config;
    run.controller.delta = g.delta;
    run.controller.beta_bar = g.beta_bar;
    run.controller.alpha = g.alpha;
    ++simulated;
    if (!automobile::ComputeTheorem1(run).gain_condition) ++violating;
  };
  callbacks.on_iteration = [&](const TuningIteration& it) {
    ++iterates;
    if (!(it.constraint_margin > 0.0)) ++bad_iterates;
  };
  const TuningResult r = TuneAutomobile(config, options, callbacks);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(simulated, 100u);
  EXPECT_EQ(violating, 0u);
  EXPECT_GT(iterates, 2u);
  EXPECT_EQ(bad_iterates, 0u);

  // The paper's gains are the first start; tuning lowers their objective strictly.
  ASSERT_GE(r.starts.size(), 2u);
  EXPECT_EQ(r.starts[0].origin, "config gains");
  EXPECT_NEAR(r.starts[0].objective_initial, r.objective_initial, 1e-12 * r.objective_initial);
  EXPECT_LT(r.starts[0].objective_final, r.objective_initial);
  EXPECT_LT(r.objective_final, 0.9 * r.objective_initial);
  EXPECT_GT(r.constraint_margin, 0.0);
  EXPECT_GE(r.constraint_margin, r.u_max * options.box.margin_min * (1 - 1e-12));
  EXPECT_EQ(r.diverged_at_tuned, 0);
  EXPECT_TRUE(r.starts[r.winning_start].usable);
  EXPECT_FALSE(r.termination.empty());
  EXPECT_NE(r.full_report.find("Termination:"), std::string::npos);
  // objective_final is the winner's Ceres cost, re-simulated.
  EXPECT_NEAR(r.objective_final, r.starts[r.winning_start].objective_final, 1e-9 * r.objective_final);

  // A second start (the best grid point) reaches the same objective within 1%.
  const double a = r.starts[0].objective_final, b = r.starts[1].objective_final;
  EXPECT_LT(std::abs(a - b), 0.01 * std::min(a, b)) << "start 1 " << a << ", start 2 " << b;
}

TEST(TuneAutomobile, TheSecondStartIsTheBestGridPointBySumOrByWorstScenario) {
  for (bool by_worst : {false, true}) {
    TuningOptions options = ShortOptions();
    options.grid.delta = {10.0, 25.0, 40.0};
    options.grid.alpha = {0.2, 0.5, 0.8};
    options.max_iterations = 0;
    options.grid_rank_by_worst = by_worst;
    const TuningResult r = TuneAutomobile(ShortConfig(), options);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_EQ(r.grid.size(), 18u);
    ASSERT_EQ(r.starts.size(), 2u);
    auto key = [&](const GridPoint& g) { return by_worst ? g.worst_scenario : g.objective; };
    const auto best = std::min_element(r.grid.begin(), r.grid.end(),
                                       [&](const GridPoint& a, const GridPoint& b) { return key(a) < key(b); });
    EXPECT_EQ(r.starts[1].origin, "grid #" + std::to_string(best - r.grid.begin())) << by_worst;
    EXPECT_EQ(r.starts[1].initial.alpha, best->variables.alpha);
    EXPECT_EQ(r.starts[1].initial.delta, best->variables.delta);
  }
}

TEST(TuneAutomobile, DivergingRunsGiveALargeFiniteCostAndTuningStillEnds) {
  // Without the stability ceiling and with h beyond the worst corner's h* for large gains,
  // some simulations diverge: their samples count as the cap and nothing crashes.
  AutomobileConfig config = ShortConfig();
  config.simulation.h = 4e-3;
  TuningOptions options = ShortOptions();
  options.stability_fraction = 0.0;
  options.grid.delta = {10.0, 40.0};
  options.grid.position = {0.1, 1.0};
  options.grid.alpha = {0.3};
  options.max_iterations = 4;
  std::string error;
  const auto problem = TuningProblem::Create(config, options, &error);
  ASSERT_TRUE(problem) << error;
  const Evaluation e = problem->Evaluate({40.0, 1.0, 0.9}, false);
  EXPECT_GT(e.diverged, 0);
  EXPECT_TRUE(std::isfinite(e.cost));
  EXPECT_GT(e.cost, 1e4);
  EXPECT_FALSE(e.first_failure.empty());

  const TuningResult r = TuneAutomobile(config, options);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(std::isfinite(r.objective_final));
  EXPECT_LE(r.objective_final, r.objective_initial * (1 + 1e-12));
  EXPECT_TRUE(std::any_of(r.grid.begin(), r.grid.end(), [](const GridPoint& g) { return g.diverged > 0; }));
}

TEST(TuningOptions, DefaultScenariosCoverTheBoxTheReferencesAndBothSigns) {
  const std::vector<ScenarioSpec> s = DefaultScenarios();
  ASSERT_EQ(s.size(), 8u);
  std::set<std::string> plants;
  std::set<int> references, signs;
  for (const ScenarioSpec& x : s) {
    plants.insert(x.plant);
    references.insert(static_cast<int>(x.reference.type));
    signs.insert(x.measurement_sign > 0 ? 1 : -1);
  }
  EXPECT_EQ(plants.size(), 5u);
  EXPECT_EQ(references.size(), 4u);
  EXPECT_EQ(signs.size(), 2u);
  EXPECT_TRUE(TuningOptions().IsValid(nullptr));
}

TEST(TuningConfig, ParsesTheTuningSectionNextToTheAutomobileConfig) {
  std::string error;
  const auto c = ParseTuningConfig(R"(
controller: {delta: 12}
simulation: {T: 5}
tuning:
  residual_start: 0.5
  stability_fraction: 0.5
  effort_weight: 0.01
  actuator_limit: 50
  differentiation: ridders
  grid_rank: worst
  grid: {delta: [8, 16], position: [0.5], alpha: [0.3]}
  scenarios:
    - {plant: a+b-, reference: sine, sign: -1}
    - {plant: centre, reference: {type: constant, value: 0.25}}
)", "t.yaml", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->automobile.controller.delta, 12.0);
  EXPECT_EQ(c->automobile.simulation.T, 5.0);
  EXPECT_EQ(c->tuning.residual_start, 0.5);
  EXPECT_EQ(c->tuning.stability_fraction, 0.5);
  EXPECT_EQ(c->tuning.effort_weight, 0.01);
  ASSERT_TRUE(c->tuning.actuator_limit);
  EXPECT_EQ(*c->tuning.actuator_limit, 50.0);
  EXPECT_EQ(c->tuning.differentiation, Differentiation::kRidders);
  EXPECT_TRUE(c->tuning.grid_rank_by_worst);
  EXPECT_EQ(c->tuning.grid.delta, (std::vector<double>{8, 16}));
  ASSERT_EQ(c->tuning.scenarios.size(), 2u);
  EXPECT_EQ(c->tuning.scenarios[0].plant, "a+b-");
  EXPECT_EQ(c->tuning.scenarios[0].measurement_sign, -1.0);
  EXPECT_EQ(c->tuning.scenarios[1].reference.type, automobile::ReferenceType::kConstant);
  EXPECT_EQ(c->tuning.scenarios[1].reference.offset, 0.25);

  const auto plain = ParseTuningConfig("plant: {a_p: 0.7}\n", "p.yaml", &error);
  ASSERT_TRUE(plain) << error;
  EXPECT_EQ(plain->tuning, TuningOptions());
}

TEST(TuningConfig, TheDocumentedDefaultFileIsTheCompiledDefault) {
  std::string error;
  const auto c = LoadTuningConfig(std::string(FRODE_SOURCE_DIR) + "/tuning/default_tuning.yaml", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->tuning, TuningOptions());
  EXPECT_EQ(c->automobile, automobile::AutomobileConfig());
}

TEST(TuningConfig, MalformedInputIsRefusedNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"tuning: {differentiation: newton}", "t.yaml: tuning.differentiation: unknown method 'newton'"},
      {"tuning: {box: {margin_min: 0}}", "t.yaml: tuning.box.margin_min: must be > 0"},
      {"tuning: {box: {alpha_max: 1.2}}", "t.yaml: tuning.box.alpha_max: must lie in (alpha_min, 1)"},
      {"tuning: {gain: 3}", "t.yaml: tuning.gain: unknown key"},
      {"tuning: {grid_rank: median}", "t.yaml: tuning.grid_rank: unknown ranking 'median' (known: sum, worst)"},
      {"tuning: {grid: {delta: [1, 100]}}", "t.yaml: tuning.grid.delta[0]: must lie in the box"},
      {"tuning: {scenarios: [{plant: a-b-}, {plant: corner}]}", "t.yaml: tuning.scenarios[1].plant: unknown box point 'corner'"},
      {"tuning: {scenarios: [{reference: {type: square}}]}", "t.yaml: tuning.scenarios[0].reference.type: unknown reference type 'square'"},
      {"tuning: {scenarios: [{sign: 2}]}", "t.yaml: tuning.scenarios[0].sign: must be 1 or -1"},
      {"tuning: {max_iterations: 2.5}", "t.yaml: tuning.max_iterations: expected a whole number"},
      {"tuning: {residual_start: abc}", "t.yaml: tuning.residual_start: expected a number, got 'abc'"},
      {"tuning: {stability_fraction: 1.5}", "t.yaml: tuning.stability_fraction: must lie in [0, 1]"},
      {"controller: {alpha: 1.3}\ntuning: {}", "t.yaml: controller.alpha: must lie in (0, 1)"},
      {"tuning: [1, 2", "t.yaml: line "},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(ParseTuningConfig(text, "t.yaml", &error)) << text;
    EXPECT_EQ(error.rfind(expected, 0), 0u) << text << "\n  got: " << error;
  }
  // A residual window that starts after T is refused when the problem is built.
  TuningOptions o;
  o.residual_start = 10.0;
  std::string error;
  EXPECT_FALSE(TuningProblem::Create(ShortConfig(), o, &error));
  EXPECT_NE(error.find("tuning.residual_start"), std::string::npos) << error;
  const TuningResult r = TuneAutomobile(ShortConfig(), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("tuning.residual_start"), std::string::npos);
}

}  // namespace
}  // namespace frode::tuning
