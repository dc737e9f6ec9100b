#include "frode/tuning/tuning_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "frode/models/automobile/robustness.h"
#include "frode/models/automobile/stability.h"
#include "frode/models/automobile/theorem1.h"

namespace frode::tuning {

using automobile::AutomobileConfig;
using automobile::AutomobileTrajectory;

GainParametrisation::GainParametrisation(const AutomobileConfig& config, const VariableBox& box,
                                         double stability_fraction)
    : u_max_(automobile::ComputeTheorem1(config).u_max),
      epsilon0_(config.controller.epsilon0),
      margin_min_(box.margin_min),
      margin_max_(box.margin_max),
      stability_fraction_(stability_fraction),
      h_(config.simulation.T / static_cast<double>(automobile::NumSteps(config.simulation.h,
                                                                         config.simulation.T))) {
  for (const automobile::PlantPoint& p : automobile::BoxPoints(config.bounds))
    if (p.label != "centre") corners_.push_back({p.a_p, p.b_p});
}

double GainParametrisation::StabilityCeiling(double delta, double alpha) const {
  if (!(stability_fraction_ > 0.0)) return std::numeric_limits<double>::infinity();
  // At h' = h / fraction the limit's condition reads
  // b beta_bar (1 - e^{-a h'}) / a (delta + 2 B(-1)) < 1 + e^{-a h'}.
  const double hp = h_ / stability_fraction_;
  const double two_b = 2.0 * std::pow(hp, -alpha) / std::tgamma(2.0 - alpha) *
                       automobile::AlternatingL1WeightSum(alpha);
  double ceiling = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : corners_) {
    const double decay = std::exp(-a * hp);
    const double zoh = a > 0.0 ? (1.0 - decay) / a : hp;
    ceiling = std::min(ceiling, (1.0 + decay) / (b * zoh * (delta + two_b)));
  }
  return ceiling;
}

double GainParametrisation::MarginCeiling(double delta, double alpha) const {
  const double stable = StabilityCeiling(delta, alpha) * delta * epsilon0_ / u_max_ - 1.0;
  return std::max(margin_min_, std::min(margin_max_, stable));
}

double GainParametrisation::Margin(const TuningVariables& v) const {
  return margin_min_ + v.position * (MarginCeiling(v.delta, v.alpha) - margin_min_);
}

Gains GainParametrisation::ToGains(const TuningVariables& v) const {
  return {v.delta, (u_max_ / (v.delta * epsilon0_)) * (1.0 + Margin(v)), v.alpha};
}

TuningVariables GainParametrisation::ToVariables(const Gains& g) const {
  const double m = g.beta_bar * g.delta * epsilon0_ / u_max_ - 1.0;
  const double width = MarginCeiling(g.delta, g.alpha) - margin_min_;
  return {g.delta, width > 0.0 ? (m - margin_min_) / width : 0.0, g.alpha};
}

double GainParametrisation::ConstraintMargin(const Gains& g) const {
  return g.beta_bar * g.delta * epsilon0_ - u_max_;
}

TuningProblem::TuningProblem(const AutomobileConfig& config, const TuningOptions& options)
    : config_(config),
      options_(options),
      parametrisation_(config, options.box, options.stability_fraction),
      simulations_(std::make_shared<std::atomic<std::size_t>>(0)) {}

std::optional<TuningProblem> TuningProblem::Create(const AutomobileConfig& config,
                                                   const TuningOptions& options,
                                                   std::string* error) {
  std::string scratch;
  std::string& e = error ? *error : scratch;
  if (!config.IsValid(&e)) return std::nullopt;
  if (!options.IsValid(&e)) return std::nullopt;
  const automobile::Formulation formulation = config.simulation.formulation;
  if (!automobile::IsAvailable(formulation, &e)) return std::nullopt;
  if (!(options.residual_start < config.simulation.T)) {
    e = "tuning.residual_start: must be below simulation.T = " +
        std::to_string(config.simulation.T) + ", got " + std::to_string(options.residual_start);
    return std::nullopt;
  }

  TuningProblem p(config, options);
  p.h_ = config.simulation.h;
  p.T_ = config.simulation.T;
  const std::size_t steps = automobile::NumSteps(p.h_, p.T_);
  const double h_used = p.T_ / static_cast<double>(steps);
  p.num_samples_ = steps + 1;
  p.first_sample_ = static_cast<std::size_t>(std::ceil(options.residual_start / h_used - 1e-9));
  p.window_samples_ = p.num_samples_ - p.first_sample_;
  p.residuals_per_scenario_ = p.window_samples_ * (options.effort_weight > 0.0 ? 2 : 1) +
                              (options.actuator_limit ? p.num_samples_ : 0);
  p.measurement_order_ = config.measurement_order();

  const std::vector<automobile::PlantPoint> points = automobile::BoxPoints(config.bounds);
  for (const ScenarioSpec& spec : options.scenarios) {
    const auto it = std::find_if(points.begin(), points.end(),
                                 [&](const automobile::PlantPoint& q) { return q.label == spec.plant; });
    if (it == points.end()) {
      e = "tuning.scenarios: unknown box point '" + spec.plant + "'";
      return std::nullopt;
    }
    Scenario s;
    s.label = spec.plant + " " + automobile::ToString(spec.reference.type) +
              (spec.measurement_sign > 0 ? " +" : " -");
    s.a_p = it->a_p;
    s.b_p = it->b_p;
    s.reference = spec.reference;
    s.measurement_amplitude = spec.measurement_sign * config.measurement.amplitude;
    p.scenarios_.push_back(s);
  }
  return p;
}

bool TuningProblem::InBox(const TuningVariables& v) const { return tuning::InBox(*this, ToPoint(v)); }

TuningVariables TuningProblem::ClampToBox(const TuningVariables& v) const {
  return FromPoint(tuning::ClampToBox(*this, ToPoint(v)));
}

AutomobileConfig TuningProblem::RunConfig(const Gains& gains, std::size_t scenario) const {
  const Scenario& s = scenarios_[scenario];
  AutomobileConfig run = config_;
  run.plant.a_p = s.a_p;
  run.plant.b_p = s.b_p;
  run.reference = s.reference;
  run.measurement.amplitude = s.measurement_amplitude;
  if (!options_.measurement_order_follows_alpha) run.measurement.order = measurement_order_;
  run.controller.delta = gains.delta;
  run.controller.beta_bar = gains.beta_bar;
  run.controller.alpha = gains.alpha;
  // The fast history whenever this build has it (docs/tuning.md: the speed goal).
  if (!run.simulation.history) run.simulation.history = config_.history();
  // The residuals are one per sample of the uniform grid h (an adaptive mesh would change
  // their number between evaluations and leave samples unfilled).
  run.simulation.adaptive = false;
  return run;
}

AutomobileTrajectory TuningProblem::Simulate(const Gains& gains, std::size_t scenario) const {
  if (observer_) {
    static std::mutex observer_mutex;
    std::lock_guard<std::mutex> lock(observer_mutex);
    observer_(gains);
  }
  ++*simulations_;
  return automobile::SimulateAutomobile(RunConfig(gains, scenario), config_.simulation.formulation,
                                        h_, T_);
}

void TuningProblem::FillResiduals(const AutomobileTrajectory& tr, double* out) const {
  const double cap = kResidualCap;
  const std::size_t have = std::min(tr.size(), num_samples_);
  auto capped = [cap](double v) { return std::isfinite(v) ? std::clamp(v, -cap, cap) : cap; };
  // Samples a diverged run did not reach count as |x_e| = cap.
  auto sample = [&](const std::vector<double>& field, std::size_t n) {
    return n < have ? capped(field[n]) : cap;
  };
  const double root_h = std::sqrt(tr.h > 0.0 ? tr.h : h_);
  std::size_t k = 0;
  for (std::size_t n = first_sample_; n < num_samples_; ++n) out[k++] = root_h * sample(tr.x_e, n);
  if (options_.effort_weight > 0.0) {
    const double w = std::sqrt(options_.effort_weight) * root_h;
    for (std::size_t n = first_sample_; n < num_samples_; ++n) out[k++] = w * sample(tr.u, n);
  }
  if (options_.actuator_limit) {
    const double w = std::sqrt(options_.limit_weight) * root_h;
    const double limit = *options_.actuator_limit;
    for (std::size_t n = 0; n < num_samples_; ++n)
      out[k++] = w * std::max(std::abs(sample(tr.u, n)) - limit, 0.0);
  }
}

std::string TuningProblem::VariableName(int k) const {
  static const char* const kNames[kNumVariables] = {"delta", "p", "alpha"};
  return kNames[k];
}

double TuningProblem::Lower(int k) const {
  const VariableBox& b = options_.box;
  return k == 0 ? b.delta_min : k == 1 ? 0.0 : b.alpha_min;
}

double TuningProblem::Upper(int k) const {
  const VariableBox& b = options_.box;
  return k == 0 ? b.delta_max : k == 1 ? 1.0 : b.alpha_max;
}

bool TuningProblem::Residuals(const Point& v, std::size_t s, double* out,
                              std::string* failure) const {
  const AutomobileTrajectory tr = Simulate(parametrisation_.ToGains(FromPoint(v)), s);
  FillResiduals(tr, out);
  if (tr.ok()) return true;
  *failure = tr.message;
  return false;
}

std::vector<std::pair<std::string, double>> TuningProblem::GainsAt(const Point& v) const {
  const Gains g = parametrisation_.ToGains(FromPoint(v));
  return {{"delta", g.delta}, {"beta_bar", g.beta_bar}, {"alpha", g.alpha}};
}

double TuningProblem::ConstraintMarginAt(const Point& v) const {
  return parametrisation_.ConstraintMargin(parametrisation_.ToGains(FromPoint(v)));
}

std::vector<Evaluation> TuningProblem::EvaluateMany(const std::vector<TuningVariables>& points,
                                                    bool keep_residuals) const {
  std::vector<Point> p;
  for (const TuningVariables& v : points) p.push_back(ToPoint(v));
  return tuning::EvaluateMany(*this, p, keep_residuals);
}

Evaluation TuningProblem::Evaluate(const TuningVariables& v, bool keep_residuals) const {
  return std::move(EvaluateMany({v}, keep_residuals).front());
}

Evaluation TuningProblem::EvaluateWithJacobian(const TuningVariables& v,
                                               std::vector<double>* jacobian,
                                               int* degenerate_columns,
                                               const Evaluation* known_centre) const {
  return tuning::EvaluateWithJacobian(*this, ToPoint(v), options_.differentiation,
                                      options_.relative_step, jacobian, degenerate_columns,
                                      known_centre);
}

}  // namespace frode::tuning
