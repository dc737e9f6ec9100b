#include "frode/tuning/robot_tuning.h"

#include <algorithm>
#include <cmath>

#include "frode/models/automobile/config.h"
#include "frode/models/fogpss/claims.h"
#include "frode/models/yaml_config.h"
#include "frode/models/robot/simulate.h"
#include "frode/models/robot/theorem.h"
#include "frode/tuning/model_tuning_yaml.h"

namespace frode::tuning {

using robot::kJoints;
using robot::Law;

namespace {

// Variables: delta_1, delta_2, m_1, m_2 [, alpha].
constexpr int kDelta = 0, kMargin = 2, kAlpha = 4;

}  // namespace

bool RobotTuningOptions::IsValid(std::string* error) const {
  if (!(T > 0.0)) return Refuse(error, "tuning.T: must be > 0, got " + fogpss::FormatG(T));
  if (!(residual_start >= 0.0 && residual_start < T))
    return Refuse(error, "tuning.residual_start: must lie in [0, T), got " + fogpss::FormatG(residual_start));
  if (!(effort_weight >= 0.0)) return Refuse(error, "tuning.effort_weight: must be >= 0");
  if (!(delta_min > 0.0 && delta_max > delta_min))
    return Refuse(error, "tuning.delta_max: must exceed delta_min > 0");
  if (!(margin_min > 0.0 && margin_max > margin_min))
    return Refuse(error, "tuning.margin_max: must exceed margin_min > 0 (the gain condition is strict)");
  if (law == Law::kFogpss && !(alpha_min > 0.0 && alpha_max > alpha_min && alpha_max < 1.0))
    return Refuse(error, "tuning.alpha_max: must lie in (alpha_min, 1), alpha_min > 0");
  for (double p : payloads)
    if (!(p >= 0.0)) return Refuse(error, "tuning.payloads: must be >= 0, got " + fogpss::FormatG(p));
  return CeresFieldsAreValid(ceres, error);
}

std::optional<RobotTuningProblem> RobotTuningProblem::Create(const robot::RobotConfig& config,
                                                             const RobotTuningOptions& options,
                                                             std::string* error) {
  std::string scratch;
  std::string& e = error ? *error : scratch;
  robot::RobotConfig run = config;
  run.controller.law = options.law;
  run.simulation.T = options.T;
  // The residuals are one per sample of the uniform grid h (a config's adaptive mesh would
  // change their number between evaluations), as T comes from the tuning options.
  run.simulation.adaptive = false;
  if (!run.IsValid(&e) || !options.IsValid(&e)) return std::nullopt;
  RobotTuningProblem p;
  p.config_ = run;
  p.options_ = options;
  const robot::RobotTheorem theorem = robot::ComputeRobotTheorem(run, options.law);
  p.u_max_ = theorem.u_max;
  p.payloads_ = options.payloads;
  if (p.payloads_.empty())
    p.payloads_ = {run.payload.min, 0.5 * (run.payload.min + run.payload.max), run.payload.max};
  const std::size_t steps = robot::NumSteps(run.simulation.h, options.T);
  p.h_ = options.T / static_cast<double>(steps);
  p.num_samples_ = steps + 1;
  p.first_sample_ = static_cast<std::size_t>(std::ceil(options.residual_start / p.h_ - 1e-9));
  p.residuals_per_scenario_ = kJoints * (p.num_samples_ - p.first_sample_) +
                              (options.effort_weight > 0.0 ? kJoints * p.num_samples_ : 0);
  if (p.options_.ceres.grid.empty()) {
    for (double alpha : options.law == Law::kFogpss ? std::vector<double>{0.7, 0.9} : std::vector<double>{0.0})
      for (double delta : {4.0, 10.0})
        for (double margin : {0.3, 1.5}) {
          Point v = {delta, delta, margin, margin};
          if (options.law == Law::kFogpss) v.push_back(alpha);
          p.options_.ceres.grid.push_back(v);
        }
  }
  return p;
}

int RobotTuningProblem::num_variables() const { return options_.law == Law::kFogpss ? 5 : 4; }

std::string RobotTuningProblem::VariableName(int k) const {
  static const char* const kPss[] = {"rho1", "rho2", "m1", "m2"};
  static const char* const kFogpss[] = {"delta1", "delta2", "m1", "m2", "alpha"};
  return options_.law == Law::kPss ? kPss[k] : kFogpss[k];
}

double RobotTuningProblem::Lower(int k) const {
  return k < kMargin ? options_.delta_min : k < kAlpha ? options_.margin_min : options_.alpha_min;
}
double RobotTuningProblem::Upper(int k) const {
  return k < kMargin ? options_.delta_max : k < kAlpha ? options_.margin_max : options_.alpha_max;
}

std::string RobotTuningProblem::ScenarioLabel(std::size_t s) const {
  return "payload " + fogpss::FormatG(payloads_[s]) + " kg";
}

robot::RobotConfig RobotTuningProblem::ConfigAt(const Point& v) const {
  robot::RobotConfig c = config_;
  const double eps = c.controller.epsilon;
  for (int i = 0; i < kJoints; ++i) {
    const double delta = v[kDelta + i];
    const double gain = u_max_[i] / (delta * eps) * (1.0 + v[kMargin + i]);
    if (options_.law == Law::kPss) {
      c.controller.pss.rho[i] = delta;
      c.controller.pss.b[i] = gain;
    } else {
      c.controller.fogpss.delta[i] = delta;
      c.controller.fogpss.beta_bar[i] = gain;
    }
  }
  if (options_.law == Law::kFogpss) c.controller.fogpss.alpha = v[kAlpha];
  return c;
}

Point RobotTuningProblem::ConfigPoint() const {
  const robot::ControllerConfig& k = config_.controller;
  const bool pss = options_.law == Law::kPss;
  Point v(num_variables());
  for (int i = 0; i < kJoints; ++i) {
    const double delta = pss ? k.pss.rho[i] : k.fogpss.delta[i];
    const double gain = pss ? k.pss.b[i] : k.fogpss.beta_bar[i];
    v[kDelta + i] = delta;
    v[kMargin + i] = gain * delta * k.epsilon / u_max_[i] - 1.0;
  }
  if (!pss) v[kAlpha] = k.fogpss.alpha;
  return v;
}

bool RobotTuningProblem::Residuals(const Point& v, std::size_t s, double* out,
                                   std::string* failure) const {
  robot::RobotConfig c = ConfigAt(v);
  c.payload.mass = payloads_[s];
  const robot::RobotTrajectory tr = robot::SimulateRobot(c);
  const std::size_t have = std::min(tr.size(), num_samples_);
  auto sample = [&](const std::vector<double>& f, std::size_t n) {
    if (n >= have || !std::isfinite(f[n])) return kResidualCap;
    return std::clamp(f[n], -kResidualCap, kResidualCap);
  };
  const double root_h = std::sqrt(h_);
  std::size_t k = 0;
  for (int i = 0; i < kJoints; ++i)
    for (std::size_t n = first_sample_; n < num_samples_; ++n) out[k++] = root_h * sample(tr.joint[i].e, n);
  if (options_.effort_weight > 0.0) {
    const double w = std::sqrt(options_.effort_weight) * root_h;
    for (int i = 0; i < kJoints; ++i)
      for (std::size_t n = 0; n < num_samples_; ++n) out[k++] = w * sample(tr.joint[i].u, n);
  }
  if (tr.ok()) return true;
  *failure = tr.message;
  return false;
}

std::vector<std::pair<std::string, double>> RobotTuningProblem::GainsAt(const Point& v) const {
  const robot::RobotConfig c = ConfigAt(v);
  const bool pss = options_.law == Law::kPss;
  std::vector<std::pair<std::string, double>> g;
  for (int i = 0; i < kJoints; ++i) {
    const std::string n = std::to_string(i + 1);
    const std::string delta_name = pss ? "rho" : "delta", gain_name = pss ? "b" : "beta_bar";
    g.emplace_back(delta_name + n, pss ? c.controller.pss.rho[i] : c.controller.fogpss.delta[i]);
    g.emplace_back(gain_name + n, pss ? c.controller.pss.b[i] : c.controller.fogpss.beta_bar[i]);
  }
  if (!pss) g.push_back({"alpha", c.controller.fogpss.alpha});
  return g;
}

double RobotTuningProblem::ConstraintMarginAt(const Point& v) const {
  const robot::RobotConfig c = ConfigAt(v);
  const robot::RobotTheorem q = robot::ComputeRobotTheorem(c, options_.law);
  double margin = fogpss::kInf;
  for (int i = 0; i < kJoints; ++i) {
    const std::vector<fogpss::Channel> ch = robot::Channels(c, options_.law);
    margin = std::min(margin, ch[i].gain * ch[i].delta * c.controller.epsilon - q.u_max[i]);
  }
  return margin;
}

namespace {

void ReadTuning(YamlFieldReader& r, const YAML::Node& n, RobotTuningOptions* o) {
  if (!r.Map(n, "tuning", {"law", "payloads", "T", "residual_start", "effort_weight", "delta_min",
                           "delta_max", "margin_min", "margin_max", "alpha_min", "alpha_max",
                           "max_iterations", "grid_starts", "differentiation", "relative_step",
                           "threads"}))
    return;
  if (const auto law = r.String(n, "tuning", "law")) {
    const auto parsed = robot::LawFromString(*law);
    if (!parsed) r.Fail("tuning.law", "unknown law '" + *law + "' (known: pss, fogpss)");
    else o->law = *parsed;
  }
  r.NumberList(n, "tuning", "payloads", &o->payloads);
  ReadNumbers(r, n, "tuning",
              {{"T", &o->T}, {"residual_start", &o->residual_start}, {"effort_weight", &o->effort_weight},
               {"delta_min", &o->delta_min}, {"delta_max", &o->delta_max}, {"margin_min", &o->margin_min},
               {"margin_max", &o->margin_max}, {"alpha_min", &o->alpha_min}, {"alpha_max", &o->alpha_max}});
  ReadCeresFields(r, n, &o->ceres, &o->threads);
}

}  // namespace

std::optional<RobotTuningConfig> ParseRobotTuningConfig(const std::string& yaml_text,
                                                        const std::string& source,
                                                        std::string* error) {
  std::string scratch;
  std::string& e = error ? *error : scratch;
  YAML::Node tuning_node;
  std::string robot_text;
  if (!SplitYamlSection(yaml_text, source, "tuning", &tuning_node, &robot_text, &e)) return std::nullopt;
  const auto robot = robot::ParseRobotConfig(robot_text, source, &e);
  if (!robot) return std::nullopt;
  RobotTuningConfig config{*robot, {}};
  config.tuning.law = robot->controller.law;
  const auto read = [](YamlFieldReader& r, const YAML::Node& n, RobotTuningOptions* o) { ReadTuning(r, n, o); };
  if (!ReadYamlSection(tuning_node, source, "tuning", read, &config.tuning, &e)) return std::nullopt;
  return config;
}

std::optional<RobotTuningConfig> LoadRobotTuningConfig(const std::string& path, std::string* error) {
  return LoadModelTuningConfig<RobotTuningConfig>(path, ParseRobotTuningConfig, error);
}

std::optional<ModelTuningResult> TuneRobot(const robot::RobotConfig& config,
                                           const RobotTuningOptions& options,
                                           const ModelTuningCallbacks& callbacks,
                                           std::string* error) {
  const auto problem = RobotTuningProblem::Create(config, options, error);
  if (!problem) return std::nullopt;
  return TuneModel(*problem, problem->ConfigPoint(), problem->options().ceres, callbacks);
}

}  // namespace frode::tuning
