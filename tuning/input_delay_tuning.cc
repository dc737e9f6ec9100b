#include "frode/tuning/input_delay_tuning.h"

#include <algorithm>
#include <cmath>

#include "frode/models/automobile/config.h"
#include "frode/models/automobile/simulate.h"
#include "frode/models/fogpss/claims.h"
#include "frode/models/input_delay/metrics.h"
#include "frode/models/yaml_config.h"
#include "frode/tuning/model_tuning_yaml.h"

namespace frode::tuning {
namespace {

using fogpss::FormatG;
using input_delay::Law;

}  // namespace

bool InputDelayTuningOptions::IsValid(std::string* error) const {
  if (!(T > 0.0) || !(h > 0.0) || !(h < T)) return Refuse(error, "tuning.h: must lie in (0, T), T > 0");
  if (!(residual_start >= 0.0 && residual_start < T)) return Refuse(error, "tuning.residual_start: must lie in [0, T)");
  if (!(effort_weight >= 0.0)) return Refuse(error, "tuning.effort_weight: must be >= 0");
  if (!(delta_min > 0.0 && delta_max > delta_min)) return Refuse(error, "tuning.delta_max: must exceed delta_min > 0");
  if (!(margin_min > 0.0 && margin_max > margin_min))
    return Refuse(error, "tuning.margin_max: must exceed margin_min > 0 (the gain condition is strict)");
  if (!(alpha_min > 0.0 && alpha_max > alpha_min && alpha_max < 1.0))
    return Refuse(error, "tuning.alpha_max: must lie in (alpha_min, 1), alpha_min > 0");
  if (tau_factors.empty()) return Refuse(error, "tuning.tau_factors: at least one scenario is needed");
  for (double f : tau_factors)
    if (!(f >= 0.0)) return Refuse(error, "tuning.tau_factors: must be >= 0, got " + FormatG(f));
  return CeresFieldsAreValid(ceres, error);
}

std::optional<InputDelayTuningProblem> InputDelayTuningProblem::Create(const input_delay::InputDelayConfig& config,
                                                                       const InputDelayTuningOptions& options,
                                                                       std::string* error) {
  std::string scratch;
  std::string& e = error ? *error : scratch;
  input_delay::InputDelayConfig run = config;
  run.simulation.T = options.T;
  run.simulation.h = options.h;
  // The residuals are one per sample of the uniform grid h (a config's adaptive mesh would
  // change their number between evaluations), as T and h come from the tuning options.
  run.simulation.adaptive = false;
  if (!options.IsValid(&e) || !run.IsValid(&e)) return std::nullopt;
  InputDelayTuningProblem p;
  p.config_ = run;
  p.options_ = options;
  p.u_max_ = input_delay::ComputeDelayTheorem(run, run.controller.law).u_max;
  const std::size_t steps = automobile::NumSteps(options.h, options.T);
  p.h_ = options.T / static_cast<double>(steps);
  p.num_samples_ = steps + 1;
  p.first_sample_ = static_cast<std::size_t>(std::ceil(options.residual_start / p.h_ - 1e-9));
  p.residuals_per_scenario_ = (p.num_samples_ - p.first_sample_) + (options.effort_weight > 0.0 ? p.num_samples_ : 0);
  if (p.options_.ceres.grid.empty())
    for (double alpha : p.pss() ? std::vector<double>{0.0} : std::vector<double>{0.6, 0.9})
      for (double delta : {2.0, 8.0})
        for (double m : {0.3, 1.5}) {
          Point v = {delta, m};
          if (!p.pss()) v.push_back(alpha);
          p.options_.ceres.grid.push_back(v);
        }
  return p;
}

std::string InputDelayTuningProblem::VariableName(int k) const {
  static const char* const kNames[] = {"delta", "m", "alpha"};
  return k == 0 && pss() ? "rho" : kNames[k];
}
double InputDelayTuningProblem::Lower(int k) const {
  return k == 0 ? options_.delta_min : k == 1 ? options_.margin_min : options_.alpha_min;
}
double InputDelayTuningProblem::Upper(int k) const {
  return k == 0 ? options_.delta_max : k == 1 ? options_.margin_max : options_.alpha_max;
}
std::string InputDelayTuningProblem::ScenarioLabel(std::size_t s) const {
  return "tau = " + FormatG(options_.tau_factors[s] * config_.delay.tau);
}

input_delay::InputDelayConfig InputDelayTuningProblem::ConfigAt(const Point& v) const {
  input_delay::InputDelayConfig c = config_;
  const double gain = u_max_ / (v[0] * c.controller.epsilon) * (1.0 + v[1]);
  if (pss()) {
    c.controller.rho = v[0];
    c.controller.b = gain;
  } else {
    c.controller.delta = v[0];
    c.controller.beta_bar = gain;
    c.controller.alpha = v[2];
  }
  return c;
}

Point InputDelayTuningProblem::ConfigPoint() const {
  const input_delay::ControllerConfig& k = config_.controller;
  const fogpss::Channel ch = k.Channel(k.law);
  Point v = {ch.delta, ch.gain * ch.delta * k.epsilon / u_max_ - 1.0};
  if (!pss()) v.push_back(k.alpha);
  return v;
}

bool InputDelayTuningProblem::Residuals(const Point& v, std::size_t s, double* out, std::string* failure) const {
  const input_delay::InputDelayConfig c = ConfigAt(v);
  const input_delay::DelayTrajectory tr =
      input_delay::SimulateDelay(c, c.controller.law, options_.tau_factors[s] * c.delay.tau);
  const std::size_t have = std::min(tr.size(), num_samples_);
  const double root_h = std::sqrt(h_);
  auto sample = [&](const std::vector<double>& f, std::size_t n) {
    if (n >= have || !std::isfinite(f[n])) return kResidualCap;
    return std::clamp(f[n], -kResidualCap, kResidualCap);
  };
  std::size_t k = 0;
  for (std::size_t n = first_sample_; n < num_samples_; ++n) out[k++] = root_h * sample(tr.e, n);
  if (options_.effort_weight > 0.0) {
    const double w = std::sqrt(options_.effort_weight) * root_h;
    for (std::size_t n = 0; n < num_samples_; ++n) out[k++] = w * sample(tr.u, n);
  }
  if (tr.ok()) return true;
  *failure = tr.message;
  return false;
}

std::vector<std::pair<std::string, double>> InputDelayTuningProblem::GainsAt(const Point& v) const {
  const input_delay::InputDelayConfig c = ConfigAt(v);
  const fogpss::Channel ch = c.controller.Channel(c.controller.law);
  std::vector<std::pair<std::string, double>> g = {{pss() ? "rho" : "delta", ch.delta},
                                                   {pss() ? "b" : "beta_bar", ch.gain}};
  if (!pss()) g.push_back({"alpha", ch.alpha});
  return g;
}

double InputDelayTuningProblem::ConstraintMarginAt(const Point& v) const {
  const input_delay::InputDelayConfig c = ConfigAt(v);
  const fogpss::Channel ch = c.controller.Channel(c.controller.law);
  return ch.gain * ch.delta * c.controller.epsilon - u_max_;
}

namespace {

void ReadTuning(YamlFieldReader& r, const YAML::Node& n, InputDelayTuningOptions* o) {
  if (!r.Map(n, "tuning",
             {"T", "h", "residual_start", "effort_weight", "delta_min", "delta_max", "margin_min", "margin_max",
              "alpha_min", "alpha_max", "tau_factors", "max_iterations", "grid_starts", "threads", "relative_step",
              "differentiation"}))
    return;
  ReadRunNumbers(r, n, o);
  ReadNumbers(r, n, "tuning", {{"delta_min", &o->delta_min},
                               {"delta_max", &o->delta_max},
                               {"margin_min", &o->margin_min},
                               {"margin_max", &o->margin_max},
                               {"alpha_min", &o->alpha_min},
                               {"alpha_max", &o->alpha_max}});
  r.NumberList(n, "tuning", "tau_factors", &o->tau_factors);
  ReadCeresFields(r, n, &o->ceres, &o->threads);
}

}  // namespace

std::optional<InputDelayTuningConfig> ParseInputDelayTuningConfig(const std::string& yaml_text,
                                                                  const std::string& source, std::string* error) {
  const auto c = ParseModelTuningConfig<input_delay::InputDelayConfig, InputDelayTuningOptions>(
      yaml_text, source, input_delay::ParseInputDelayConfig, ReadTuning, error);
  if (!c) return std::nullopt;
  return InputDelayTuningConfig{c->first, c->second};
}

std::optional<InputDelayTuningConfig> LoadInputDelayTuningConfig(const std::string& path, std::string* error) {
  return LoadModelTuningConfig<InputDelayTuningConfig>(path, ParseInputDelayTuningConfig, error);
}

}  // namespace frode::tuning
