#include "frode/models/wmr/config.h"

#include <cmath>
#include <numbers>

#include "frode/models/adaptive_steps.h"
#include "frode/models/automobile/config.h"
#include "frode/models/config_checks.h"
#include "frode/models/yaml_config.h"

namespace frode::wmr {
namespace {

using namespace frode::config_checks;
using Reader = YamlFieldReader;

// [v-channel value, w-channel value].
void Pair(Reader& r, const YAML::Node& map, const std::string& path, const char* key, ChannelValues* out) {
  std::vector<double> v;
  r.NumberList(map, path, key, &v);
  if (!r.ok() || !map[key]) return;
  if (v.size() != kChannels) {
    r.Fail(Reader::Join(path, key), "expected 2 values [longitudinal, heading], got " + std::to_string(v.size()));
    return;
  }
  (*out)[0] = v[0];
  (*out)[1] = v[1];
}

std::optional<IntegralRule> Rule(std::string_view s) { return IntegralRuleFromString(s); }

void ReadConfig(Reader& r, const YAML::Node& root, WmrConfig* c) {
  if (!r.Map(root, "",
             {"reference", "initial", "measurement", "controller", "actuator", "bounds", "claims", "simulation"}))
    return;
  if (const YAML::Node n = root["reference"];
      n && r.Map(n, "reference", {"path", "speed", "radius", "size", "period", "heading", "step_time", "step"})) {
    ReferenceConfig& p = c->reference;
    ReadName(r, n, "reference", "path", PathTypeFromString, PathTypeNames(), &p.path);
    ReadNumbers(r, n, "reference",
                {{"speed", &p.speed},
                 {"radius", &p.radius},
                 {"size", &p.size},
                 {"period", &p.period},
                 {"heading", &p.heading},
                 {"step_time", &p.step_time},
                 {"step", &p.step}});
  }
  if (const YAML::Node n = root["initial"]; n && r.Map(n, "initial", {"dx", "dy", "dtheta"}))
    ReadNumbers(r, n, "initial", {{"dx", &c->initial.dx}, {"dy", &c->initial.dy}, {"dtheta", &c->initial.dtheta}});
  if (const YAML::Node n = root["measurement"];
      n && r.Map(n, "measurement", {"amplitude", "frequency", "phase", "c1", "c2", "rule"})) {
    MeasurementConfig& m = c->measurement;
    Pair(r, n, "measurement", "amplitude", &m.amplitude);
    Pair(r, n, "measurement", "frequency", &m.frequency);
    Pair(r, n, "measurement", "phase", &m.phase);
    Pair(r, n, "measurement", "c1", &m.c1);
    Pair(r, n, "measurement", "c2", &m.c2);
    ReadName(r, n, "measurement", "rule", Rule, "rectangle, trapezoid", &m.rule);
  }
  if (const YAML::Node n = root["controller"];
      n && r.Map(n, "controller", {"alpha", "delta", "beta_bar", "epsilon", "lateral_gain"})) {
    ControllerConfig& k = c->controller;
    ReadNumbers(r, n, "controller", {{"alpha", &k.alpha}, {"epsilon", &k.epsilon}, {"lateral_gain", &k.lateral_gain}});
    Pair(r, n, "controller", "delta", &k.delta);
    Pair(r, n, "controller", "beta_bar", &k.beta_bar);
  }
  if (const YAML::Node n = root["actuator"]; n && r.Map(n, "actuator", {"saturation", "level", "v_max", "w_max"})) {
    ActuatorConfig& a = c->actuator;
    ReadName(r, n, "actuator", "saturation", fogpss::SaturationFromString, fogpss::SaturationNames(), &a.saturation);
    Pair(r, n, "actuator", "level", &a.level);
    ReadNumbers(r, n, "actuator", {{"v_max", &a.v_max}, {"w_max", &a.w_max}});
  }
  if (const YAML::Node n = root["bounds"]; n && r.Map(n, "bounds", {"e1_max", "e2_max"}))
    ReadNumbers(r, n, "bounds", {{"e1_max", &c->bounds.e1_max}, {"e2_max", &c->bounds.e2_max}});
  if (const YAML::Node n = root["claims"]; n && r.Map(n, "claims", {"position_band", "heading_band", "deadline"}))
    ReadNumbers(r, n, "claims",
                {{"position_band", &c->claims.position_band},
                 {"heading_band", &c->claims.heading_band},
                 {"deadline", &c->claims.deadline}});
  if (const YAML::Node n = root["simulation"]; n && r.Map(n, "simulation", {"h", "T", "history", "adaptive", "rtol", "atol"})) {
    ReadNumbers(r, n, "simulation", {{"h", &c->simulation.h}, {"T", &c->simulation.T}});
    ReadHistory(r, n, "simulation", "history", &c->simulation.history);
    adaptive_steps::Read(r, n, "simulation", &c->simulation);
  }
}

bool BothPositive(const ChannelValues& v, const std::string& path, std::string* error) {
  return Positive(v[0], path + "[0]", error) && Positive(v[1], path + "[1]", error);
}
bool BothNonNegative(const ChannelValues& v, const std::string& path, std::string* error) {
  return NonNegative(v[0], path + "[0]", error) && NonNegative(v[1], path + "[1]", error);
}

bool ReferenceIsValid(const ReferenceConfig& p, std::string* error) {
  return Positive(p.speed, "reference.speed", error) && Positive(p.radius, "reference.radius", error) &&
         Positive(p.size, "reference.size", error) && Positive(p.period, "reference.period", error) &&
         Finite(p.heading, "reference.heading", error) && NonNegative(p.step_time, "reference.step_time", error) &&
         Check(std::abs(p.step) < std::numbers::pi, "reference.step", "must lie in (-pi, pi), got " + Num(p.step),
               error);
}

}  // namespace

const char* ToString(PathType p) {
  switch (p) {
    case PathType::kCircle:
      return "circle";
    case PathType::kFigureEight:
      return "figure8";
    case PathType::kLine:
      return "line";
  }
  return "?";
}
std::optional<PathType> PathTypeFromString(std::string_view name) {
  for (PathType p : {PathType::kCircle, PathType::kFigureEight, PathType::kLine})
    if (name == ToString(p)) return p;
  return std::nullopt;
}
const char* PathTypeNames() { return "circle, figure8, line"; }

fogpss::Channel ControllerConfig::Channel(int i) const {
  fogpss::Channel c;
  c.alpha = alpha;
  c.delta = delta[i];
  c.gain = beta_bar[i];
  return c;
}

double MeasurementConfig::Omega(int i, double t) const { return amplitude[i] * std::cos(frequency[i] * t + phase[i]); }

HistoryType WmrConfig::history() const {
  if (simulation.history) return *simulation.history;
  return IsAvailable(HistoryType::kFft) ? HistoryType::kFft : HistoryType::kDirect;
}

bool WmrConfig::IsValid(std::string* error) const {
  if (!ReferenceIsValid(reference, error)) return false;
  if (!Finite(initial.dx, "initial.dx", error) || !Finite(initial.dy, "initial.dy", error) ||
      !Finite(initial.dtheta, "initial.dtheta", error))
    return false;
  const MeasurementConfig& m = measurement;
  for (int i = 0; i < kChannels; ++i)
    if (!Finite(m.amplitude[i], "measurement.amplitude[" + std::to_string(i) + "]", error) ||
        !Finite(m.phase[i], "measurement.phase[" + std::to_string(i) + "]", error))
      return false;
  if (!BothNonNegative(m.frequency, "measurement.frequency", error) ||
      !BothNonNegative(m.c1, "measurement.c1", error) || !BothNonNegative(m.c2, "measurement.c2", error))
    return false;
  const ControllerConfig& k = controller;
  if (!Positive(k.epsilon, "controller.epsilon", error) ||
      !Positive(k.lateral_gain, "controller.lateral_gain", error) ||
      !Check(k.alpha > 0.0 && k.alpha < 1.0, "controller.alpha",
             "must lie in (0, 1) (the sampled alpha = 1 law is unstable on these channels: docs/wmr.md), got " +
                 Num(k.alpha),
             error) ||
      !BothPositive(k.delta, "controller.delta", error) || !BothPositive(k.beta_bar, "controller.beta_bar", error))
    return false;
  if (!BothPositive(actuator.level, "actuator.level", error) || !Positive(actuator.v_max, "actuator.v_max", error) ||
      !Positive(actuator.w_max, "actuator.w_max", error))
    return false;
  if (!Positive(bounds.e1_max, "bounds.e1_max", error) || !Positive(bounds.e2_max, "bounds.e2_max", error))
    return false;
  if (!Positive(claims.position_band, "claims.position_band", error) ||
      !Positive(claims.heading_band, "claims.heading_band", error) ||
      !Check(claims.deadline >= 0.0, "claims.deadline", "must be >= 0, got " + Num(claims.deadline), error))
    return false;
  return StepCount(simulation.h, simulation.T, "simulation", error) &&
         HistoryAvailable(simulation.history, "simulation.history", error) &&
         adaptive_steps::IsValid(simulation, /*continuous=*/false, "simulation", error,
                                 "the wmr loop is only a digital controller with the fixed sample time "
                                 "simulation.h (no continuous formulation: docs/wmr.md, \"Adaptive steps\"); "
                                 "adaptive steps are not available for it");
}

std::optional<WmrConfig> ParseWmrConfig(const std::string& yaml_text, const std::string& source, std::string* error) {
  return ParseYamlConfig<WmrConfig>(yaml_text, source, ReadConfig, error);
}

std::optional<WmrConfig> LoadWmrConfig(const std::string& path, std::string* error) {
  const std::optional<std::string> text = automobile::ReadConfigFile(path, error);
  if (!text) return std::nullopt;
  return ParseWmrConfig(*text, path, error);
}

}  // namespace frode::wmr
