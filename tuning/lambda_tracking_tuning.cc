#include "frode/tuning/lambda_tracking_tuning.h"

#include <algorithm>
#include <cmath>

#include "frode/models/automobile/config.h"
#include "frode/models/automobile/simulate.h"
#include "frode/models/fogpss/claims.h"
#include "frode/models/lambda_tracking/simulate.h"
#include "frode/models/yaml_config.h"
#include "frode/tuning/model_tuning_yaml.h"

namespace frode::tuning {
namespace {

using fogpss::FormatG;

}  // namespace

bool LambdaTrackingTuningOptions::IsValid(std::string* error) const {
  if (!(T > 0.0) || !(h > 0.0) || !(h < T)) return Refuse(error, "tuning.h: must lie in (0, T), T > 0");
  if (!(residual_start >= 0.0 && residual_start < T)) return Refuse(error, "tuning.residual_start: must lie in [0, T)");
  if (!(effort_weight >= 0.0)) return Refuse(error, "tuning.effort_weight: must be >= 0");
  if (!(log_gain_max > log_gain_min) || !std::isfinite(log_gain_min) || !std::isfinite(log_gain_max))
    return Refuse(error, "tuning.log_gain_max: must exceed log_gain_min (both finite)");
  if (!(k0_min >= 0.0 && k0_max > k0_min)) return Refuse(error, "tuning.k0_max: must exceed k0_min >= 0");
  if (b_factors.empty()) return Refuse(error, "tuning.b_factors: at least one scenario is needed");
  for (double f : b_factors)
    if (!(f > 0.0)) return Refuse(error, "tuning.b_factors: must be > 0 (the sign of b is known), got " + FormatG(f));
  return CeresFieldsAreValid(ceres, error);
}

std::optional<LambdaTrackingTuningProblem> LambdaTrackingTuningProblem::Create(
    const lambda_tracking::LambdaTrackingConfig& config, const LambdaTrackingTuningOptions& options,
    std::string* error) {
  std::string scratch;
  std::string& e = error ? *error : scratch;
  lambda_tracking::LambdaTrackingConfig run = config;
  run.simulation.T = options.T;
  run.simulation.h = options.h;
  // The residuals are one per sample of the uniform grid h (a config's adaptive mesh would
  // change their number between evaluations), as T and h come from the tuning options.
  run.simulation.adaptive = false;
  if (!options.IsValid(&e) || !run.IsValid(&e)) return std::nullopt;
  LambdaTrackingTuningProblem p;
  p.config_ = run;
  p.options_ = options;
  const std::size_t steps = automobile::NumSteps(options.h, options.T);
  p.h_ = options.T / static_cast<double>(steps);
  p.num_samples_ = steps + 1;
  p.first_sample_ = static_cast<std::size_t>(std::ceil(options.residual_start / p.h_ - 1e-9));
  p.residuals_per_scenario_ = (p.num_samples_ - p.first_sample_) + (options.effort_weight > 0.0 ? p.num_samples_ : 0);
  if (p.options_.ceres.grid.empty())
    for (double lg : {1.0, 2.0, 3.0})
      for (double k0 : {0.0, 5.0}) p.options_.ceres.grid.push_back({lg, k0});
  return p;
}

std::string LambdaTrackingTuningProblem::ScenarioLabel(std::size_t s) const {
  return "b = " + FormatG(options_.b_factors[s] * config_.plant.b);
}

lambda_tracking::LambdaTrackingConfig LambdaTrackingTuningProblem::ConfigAt(const Point& v) const {
  lambda_tracking::LambdaTrackingConfig c = config_;
  c.adaptation.gain = std::pow(10.0, v[0]);
  c.initial.k = v[1];
  return c;
}

Point LambdaTrackingTuningProblem::ConfigPoint() const {
  return {std::log10(config_.adaptation.gain), config_.initial.k};
}

bool LambdaTrackingTuningProblem::Residuals(const Point& v, std::size_t s, double* out, std::string* failure) const {
  lambda_tracking::LambdaTrackingConfig c = ConfigAt(v);
  c.plant.b *= options_.b_factors[s];
  const lambda_tracking::LambdaTrajectory tr = lambda_tracking::SimulateLambdaTracking(c);
  const std::size_t have = std::min(tr.size(), num_samples_);
  const double lambda = c.adaptation.lambda, root_h = std::sqrt(h_);
  auto capped = [](double x) { return std::isfinite(x) ? std::clamp(x, -kResidualCap, kResidualCap) : kResidualCap; };
  std::size_t k = 0;
  for (std::size_t n = first_sample_; n < num_samples_; ++n)
    out[k++] = n < have ? root_h * capped(std::max(std::abs(tr.e[n]) - lambda, 0.0)) : kResidualCap;
  if (options_.effort_weight > 0.0) {
    const double w = std::sqrt(options_.effort_weight) * root_h;
    for (std::size_t n = 0; n < num_samples_; ++n) out[k++] = n < have ? w * capped(tr.u[n]) : kResidualCap;
  }
  if (tr.ok()) return true;
  *failure = tr.message;
  return false;
}

std::vector<std::pair<std::string, double>> LambdaTrackingTuningProblem::GainsAt(const Point& v) const {
  return {{"gain", std::pow(10.0, v[0])}, {"k0", v[1]}, {"alpha", config_.adaptation.alpha}};
}

double LambdaTrackingTuningProblem::ConstraintMarginAt(const Point& v) const {
  return std::min(std::pow(10.0, v[0]), v[1] + 1e-300);
}

namespace {

void ReadTuning(YamlFieldReader& r, const YAML::Node& n, LambdaTrackingTuningOptions* o) {
  if (!r.Map(n, "tuning",
             {"T", "h", "residual_start", "effort_weight", "log_gain_min", "log_gain_max", "k0_min", "k0_max",
              "b_factors", "max_iterations", "grid_starts", "threads", "relative_step", "differentiation"}))
    return;
  ReadRunNumbers(r, n, o);
  ReadNumbers(r, n, "tuning", {{"log_gain_min", &o->log_gain_min},
                               {"log_gain_max", &o->log_gain_max},
                               {"k0_min", &o->k0_min},
                               {"k0_max", &o->k0_max}});
  r.NumberList(n, "tuning", "b_factors", &o->b_factors);
  ReadCeresFields(r, n, &o->ceres, &o->threads);
}

}  // namespace

std::optional<LambdaTrackingTuningConfig> ParseLambdaTrackingTuningConfig(const std::string& yaml_text,
                                                                          const std::string& source,
                                                                          std::string* error) {
  const auto c = ParseModelTuningConfig<lambda_tracking::LambdaTrackingConfig, LambdaTrackingTuningOptions>(
      yaml_text, source, lambda_tracking::ParseLambdaTrackingConfig, ReadTuning, error);
  if (!c) return std::nullopt;
  return LambdaTrackingTuningConfig{c->first, c->second};
}

std::optional<LambdaTrackingTuningConfig> LoadLambdaTrackingTuningConfig(const std::string& path, std::string* error) {
  return LoadModelTuningConfig<LambdaTrackingTuningConfig>(path, ParseLambdaTrackingTuningConfig, error);
}

}  // namespace frode::tuning
