#include "frode/models/input_delay/config.h"

#include <cmath>
#include <numbers>

#include "frode/models/adaptive_steps.h"
#include "frode/models/automobile/config.h"
#include "frode/models/config_checks.h"
#include "frode/models/yaml_config.h"

namespace frode::input_delay {
namespace {

using namespace frode::config_checks;
using Reader = YamlFieldReader;

void ReadConfig(Reader& r, const YAML::Node& root, InputDelayConfig* c) {
  if (!r.Map(root, "",
             {"plant", "reference", "initial", "measurement", "controller", "actuator", "delay", "sweep", "claims",
              "simulation"}))
    return;
  if (const YAML::Node n = root["plant"]; n && r.Map(n, "plant", {"order", "a1", "a2", "g0", "g1"})) {
    r.Integer(n, "plant", "order", &c->plant.order);
    ReadNumbers(r, n, "plant",
                {{"a1", &c->plant.a1}, {"a2", &c->plant.a2}, {"g0", &c->plant.g0}, {"g1", &c->plant.g1}});
  }
  if (const YAML::Node n = root["reference"]; n && r.Map(n, "reference", {"amplitude", "frequency"}))
    ReadNumbers(r, n, "reference", {{"amplitude", &c->reference.amplitude}, {"frequency", &c->reference.frequency}});
  if (const YAML::Node n = root["initial"]; n && r.Map(n, "initial", {"y"})) r.Number(n, "initial", "y", &c->initial.y);
  if (const YAML::Node n = root["measurement"]; n && r.Map(n, "measurement", {"amplitude", "frequency", "c1", "c2"}))
    ReadNumbers(r, n, "measurement",
                {{"amplitude", &c->measurement.amplitude},
                 {"frequency", &c->measurement.frequency},
                 {"c1", &c->measurement.c1},
                 {"c2", &c->measurement.c2}});
  if (const YAML::Node n = root["controller"];
      n && r.Map(n, "controller", {"law", "epsilon", "composite_pole", "rho", "b", "alpha", "delta", "beta_bar"})) {
    ControllerConfig& k = c->controller;
    ReadName(r, n, "controller", "law", LawFromString, "pss, fogpss", &k.law);
    ReadNumbers(r, n, "controller",
                {{"epsilon", &k.epsilon},
                 {"composite_pole", &k.composite_pole},
                 {"rho", &k.rho},
                 {"b", &k.b},
                 {"alpha", &k.alpha},
                 {"delta", &k.delta},
                 {"beta_bar", &k.beta_bar}});
  }
  if (const YAML::Node n = root["actuator"]; n && r.Map(n, "actuator", {"saturation", "level"})) {
    ReadName(r, n, "actuator", "saturation", fogpss::SaturationFromString, fogpss::SaturationNames(),
             &c->actuator.saturation);
    r.Number(n, "actuator", "level", &c->actuator.level);
  }
  if (const YAML::Node n = root["delay"]; n && r.Map(n, "delay", {"tau"})) r.Number(n, "delay", "tau", &c->delay.tau);
  if (const YAML::Node n = root["sweep"]; n && r.Map(n, "sweep", {"taus", "tau_max", "tolerance"})) {
    r.NumberList(n, "sweep", "taus", &c->sweep.taus);
    ReadNumbers(r, n, "sweep", {{"tau_max", &c->sweep.tau_max}, {"tolerance", &c->sweep.tolerance}});
  }
  if (const YAML::Node n = root["claims"]; n && r.Map(n, "claims", {"deadline"}))
    r.Number(n, "claims", "deadline", &c->claims.deadline);
  if (const YAML::Node n = root["simulation"]; n && r.Map(n, "simulation", {"formulation", "h", "T", "history", "adaptive", "rtol", "atol"})) {
    ReadName(r, n, "simulation", "formulation", automobile::FormulationFromString, "sampled, continuous",
             &c->simulation.formulation);
    ReadNumbers(r, n, "simulation", {{"h", &c->simulation.h}, {"T", &c->simulation.T}});
    ReadHistory(r, n, "simulation", "history", &c->simulation.history);
    adaptive_steps::Read(r, n, "simulation", &c->simulation);
  }
}

}  // namespace

double PlantConfig::FBound() const { return std::abs(a1) + std::abs(a2); }
double PlantConfig::GMin() const { return g0 - std::abs(g1); }

double ReferenceConfig::Derivative(int k, double t) const {
  return amplitude * std::pow(frequency, k) * std::sin(frequency * t + 0.5 * std::numbers::pi * k);
}
double ReferenceConfig::DerivativeBound(int k) const { return std::abs(amplitude) * std::pow(frequency, k); }

const char* ToString(Law law) { return law == Law::kPss ? "pss" : "fogpss"; }
std::optional<Law> LawFromString(std::string_view name) {
  if (name == "pss") return Law::kPss;
  if (name == "fogpss") return Law::kFogpss;
  return std::nullopt;
}

fogpss::Channel ControllerConfig::Channel(Law l) const {
  fogpss::Channel c;
  if (l == Law::kPss) {
    c.alpha = 1.0;
    c.delta = rho;
    c.gain = b;
  } else {
    c.alpha = alpha;
    c.delta = delta;
    c.gain = beta_bar;
  }
  return c;
}

HistoryType InputDelayConfig::history() const {
  if (simulation.history) return *simulation.history;
  return IsAvailable(HistoryType::kFft) ? HistoryType::kFft : HistoryType::kDirect;
}

bool InputDelayConfig::IsValid(std::string* error) const {
  const PlantConfig& p = plant;
  if (!Check(p.order >= 2 && p.order <= 8, "plant.order", "must lie in [2, 8], got " + std::to_string(p.order),
             error) ||
      !Finite(p.a1, "plant.a1", error) || !Finite(p.a2, "plant.a2", error) ||
      !Check(std::isfinite(p.g0) && std::isfinite(p.g1) && p.g0 > std::abs(p.g1), "plant.g0",
             "must exceed |g1| (g = g0 + g1 cos x1 bounded away from 0), got g0 = " + Num(p.g0) + ", g1 = " + Num(p.g1),
             error))
    return false;
  if (!Finite(reference.amplitude, "reference.amplitude", error) ||
      !NonNegative(reference.frequency, "reference.frequency", error) || !Finite(initial.y, "initial.y", error))
    return false;
  const MeasurementConfig& m = measurement;
  if (!Finite(m.amplitude, "measurement.amplitude", error) ||
      !NonNegative(m.frequency, "measurement.frequency", error) || !NonNegative(m.c1, "measurement.c1", error) ||
      !NonNegative(m.c2, "measurement.c2", error))
    return false;
  const ControllerConfig& k = controller;
  if (!Positive(k.epsilon, "controller.epsilon", error) ||
      !Positive(k.composite_pole, "controller.composite_pole", error) || !Positive(k.rho, "controller.rho", error) ||
      !Positive(k.b, "controller.b", error) ||
      !Check(k.alpha > 0.0 && k.alpha < 1.0, "controller.alpha",
             "must lie in (0, 1) (alpha = 1 is the pss law), got " + Num(k.alpha), error) ||
      !Positive(k.delta, "controller.delta", error) || !Positive(k.beta_bar, "controller.beta_bar", error))
    return false;
  if (!Positive(actuator.level, "actuator.level", error) || !NonNegative(delay.tau, "delay.tau", error)) return false;
  for (std::size_t i = 0; i < sweep.taus.size(); ++i)
    if (!NonNegative(sweep.taus[i], "sweep.taus[" + std::to_string(i) + "]", error)) return false;
  if (!Positive(sweep.tau_max, "sweep.tau_max", error) || !Positive(sweep.tolerance, "sweep.tolerance", error) ||
      !NonNegative(claims.deadline, "claims.deadline", error))
    return false;
  return StepCount(simulation.h, simulation.T, "simulation", error) &&
         HistoryAvailable(simulation.history, "simulation.history", error) &&
         adaptive_steps::IsValid(simulation, simulation.formulation == Formulation::kContinuous, "simulation", error);
}

std::optional<InputDelayConfig> ParseInputDelayConfig(const std::string& yaml_text, const std::string& source,
                                                      std::string* error) {
  return ParseYamlConfig<InputDelayConfig>(yaml_text, source, ReadConfig, error);
}

std::optional<InputDelayConfig> LoadInputDelayConfig(const std::string& path, std::string* error) {
  const std::optional<std::string> text = automobile::ReadConfigFile(path, error);
  if (!text) return std::nullopt;
  return ParseInputDelayConfig(*text, path, error);
}

}  // namespace frode::input_delay
