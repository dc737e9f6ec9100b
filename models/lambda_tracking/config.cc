#include "frode/models/lambda_tracking/config.h"

#include <cmath>

#include "frode/models/adaptive_steps.h"
#include "frode/models/automobile/config.h"
#include "frode/models/config_checks.h"
#include "frode/models/yaml_config.h"
#include "frode/solvers/scheme.h"

namespace frode::lambda_tracking {
namespace {

using namespace frode::config_checks;
using Reader = YamlFieldReader;

void ReadConfig(Reader& r, const YAML::Node& root, LambdaTrackingConfig* c) {
  if (!r.Map(root, "", {"plant", "reference", "initial", "adaptation", "claims", "simulation"})) return;
  if (const YAML::Node n = root["plant"];
      n && r.Map(n, "plant", {"a1", "a2", "b", "q", "gamma", "disturbance", "disturbance_frequency"})) {
    PlantConfig& p = c->plant;
    ReadNumbers(r, n, "plant",
                {{"a1", &p.a1},
                 {"a2", &p.a2},
                 {"b", &p.b},
                 {"q", &p.q},
                 {"gamma", &p.gamma},
                 {"disturbance", &p.disturbance},
                 {"disturbance_frequency", &p.disturbance_frequency}});
  }
  if (const YAML::Node n = root["reference"]; n && r.Map(n, "reference", {"offset", "amplitude", "frequency"}))
    ReadNumbers(r, n, "reference",
                {{"offset", &c->reference.offset},
                 {"amplitude", &c->reference.amplitude},
                 {"frequency", &c->reference.frequency}});
  if (const YAML::Node n = root["initial"]; n && r.Map(n, "initial", {"y", "z", "k"}))
    ReadNumbers(r, n, "initial", {{"y", &c->initial.y}, {"z", &c->initial.z}, {"k", &c->initial.k}});
  if (const YAML::Node n = root["adaptation"]; n && r.Map(n, "adaptation", {"alpha", "lambda", "gain", "law"})) {
    ReadNumbers(r, n, "adaptation",
                {{"alpha", &c->adaptation.alpha}, {"lambda", &c->adaptation.lambda}, {"gain", &c->adaptation.gain}});
    ReadName(r, n, "adaptation", "law", AdaptationLawFromString, "ilchmann, quadratic", &c->adaptation.law);
  }
  if (const YAML::Node n = root["claims"]; n && r.Map(n, "claims", {"deadline", "growth_tolerance"}))
    ReadNumbers(r, n, "claims", {{"deadline", &c->claims.deadline}, {"growth_tolerance", &c->claims.growth_tolerance}});
  if (const YAML::Node n = root["simulation"]; n && r.Map(n, "simulation", {"h", "T", "scheme", "history", "adaptive", "rtol", "atol"})) {
    ReadNumbers(r, n, "simulation", {{"h", &c->simulation.h}, {"T", &c->simulation.T}});
    if (const auto s = r.String(n, "simulation", "scheme")) {
      if (const auto scheme = SchemeTypeFromString(*s))
        c->simulation.scheme = *scheme;
      else
        r.Fail("simulation.scheme", "unknown scheme '" + *s + "'");
    }
    ReadHistory(r, n, "simulation", "history", &c->simulation.history);
    adaptive_steps::Read(r, n, "simulation", &c->simulation);
  }
}

}  // namespace

const char* ToString(AdaptationLaw law) { return law == AdaptationLaw::kIlchmann ? "ilchmann" : "quadratic"; }
std::optional<AdaptationLaw> AdaptationLawFromString(std::string_view name) {
  if (name == "ilchmann") return AdaptationLaw::kIlchmann;
  if (name == "quadratic") return AdaptationLaw::kQuadratic;
  return std::nullopt;
}

double ReferenceConfig::Value(double t) const { return offset + amplitude * std::sin(frequency * t); }

double AdaptationConfig::Rate(double e) const {
  const double n = std::abs(e);
  if (n < lambda) return 0.0;
  return gain * (law == AdaptationLaw::kIlchmann ? (n - lambda) * n : n * n);
}

bool LambdaTrackingConfig::IsValid(std::string* error) const {
  const PlantConfig& p = plant;
  if (!Finite(p.a1, "plant.a1", error) || !Finite(p.a2, "plant.a2", error) ||
      !Check(p.b > 0.0 && std::isfinite(p.b), "plant.b",
             "the high-frequency gain must be a finite number > 0 (its sign is what the law assumes), got " + Num(p.b),
             error) ||
      !Check(p.q > 0.0 && std::isfinite(p.q), "plant.q",
             "must be a finite number > 0 (q <= 0 makes the plant non-minimum-phase), got " + Num(p.q), error) ||
      !Finite(p.gamma, "plant.gamma", error) || !Finite(p.disturbance, "plant.disturbance", error) ||
      !Finite(p.disturbance_frequency, "plant.disturbance_frequency", error))
    return false;
  if (!Finite(reference.offset, "reference.offset", error) ||
      !Finite(reference.amplitude, "reference.amplitude", error) ||
      !Finite(reference.frequency, "reference.frequency", error))
    return false;
  if (!Finite(initial.y, "initial.y", error) || !Finite(initial.z, "initial.z", error) ||
      !Check(initial.k >= 0.0 && std::isfinite(initial.k), "initial.k",
             "must be a finite number >= 0, got " + Num(initial.k), error))
    return false;
  if (!Check(adaptation.alpha > 0.0 && adaptation.alpha < 2.0, "adaptation.alpha",
             "must lie in (0, 2), got " + Num(adaptation.alpha), error) ||
      !Positive(adaptation.lambda, "adaptation.lambda", error) || !Positive(adaptation.gain, "adaptation.gain", error))
    return false;
  if (!Check(claims.deadline >= 0.0, "claims.deadline", "must be >= 0, got " + Num(claims.deadline), error) ||
      !Check(claims.growth_tolerance >= 0.0, "claims.growth_tolerance",
             "must be >= 0, got " + Num(claims.growth_tolerance), error))
    return false;
  const SimulationConfig& s = simulation;
  return StepCount(s.h, s.T, "simulation", error) &&
         Check(IsAvailable(s.scheme), "simulation.scheme",
               std::string("'") + ToString(s.scheme) + "' is not available in this build", error) &&
         HistoryAvailable(s.history, "simulation.history", error) &&
         adaptive_steps::IsValid(s, /*continuous=*/true, "simulation", error) &&
         Check(!s.adaptive || CreateScheme(s.scheme)->SupportsAdaptive(), "simulation.scheme",
               std::string("'") + ToString(s.scheme) +
                   "' has no adaptive step; with simulation.adaptive use abm, l1, pi1-explicit, pi1-implicit or "
                   "pi2-implicit",
               error);
}

std::optional<LambdaTrackingConfig> ParseLambdaTrackingConfig(const std::string& yaml_text, const std::string& source,
                                                              std::string* error) {
  return ParseYamlConfig<LambdaTrackingConfig>(yaml_text, source, ReadConfig, error);
}

std::optional<LambdaTrackingConfig> LoadLambdaTrackingConfig(const std::string& path, std::string* error) {
  const std::optional<std::string> text = automobile::ReadConfigFile(path, error);
  if (!text) return std::nullopt;
  return ParseLambdaTrackingConfig(*text, path, error);
}

}  // namespace frode::lambda_tracking
