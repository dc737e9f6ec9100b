#ifndef FRODE_MODELS_LAMBDA_TRACKING_CONFIG_H_
#define FRODE_MODELS_LAMBDA_TRACKING_CONFIG_H_

// Every parameter of the lambda-tracking loop of the paper's eq. (14) (docs/lambda-tracking.md):
//
//   plant       y' = a1 y + a2 z + gamma sin y + b u + d(t),  d = d0 sin(nu_d t)
//               z' = -q z + y
//   reference   y_r(t) = offset + amplitude sin(frequency t)
//   law         u = -k(t) e(t),  e = y - y_r
//   adaptation  D^alpha k = f(e, lambda) if |e| >= lambda, else 0      (Caputo, (14))
//               f = g (|e| - lambda) |e|   ("ilchmann", Ilchmann & Ryan's lambda-tracker)
//               f = g |e|^2               ("quadratic", Allgower et al.'s k' = |y|^2)
//               with an adaptation gain g > 0
//
// The plant is the class lambda-tracking is proven for with alpha = 1: relative degree one
// (u enters y'), high-frequency gain b of known sign (b > 0) and unknown size, minimum
// phase (the zero dynamics z' = -q z, q > 0, are exponentially stable), a globally
// Lipschitz nonlinearity and a bounded disturbance, y_r bounded with bounded derivative.
// The controller uses none of a1, a2, b, q, gamma, d.
//
// The defaults are documented choices; they equal models/lambda_tracking/default.yaml.

#include <optional>
#include <string>
#include <string_view>

#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/scheme_type.h"

namespace frode::lambda_tracking {

struct PlantConfig {
  double a1 = 1.0;  // > 0: unstable without control
  double a2 = 1.0;
  double b = 2.0;                      // high-frequency gain, > 0 (its sign is what the law knows)
  double q = 2.0;                      // > 0: minimum phase
  double gamma = 0.5;                  // sin y nonlinearity
  double disturbance = 0.2;            // d0
  double disturbance_frequency = 3.0;  // nu_d, rad/s
  bool operator==(const PlantConfig&) const = default;
};

struct ReferenceConfig {
  double offset = 0.0, amplitude = 1.0, frequency = 1.0;
  double Value(double t) const;
  bool operator==(const ReferenceConfig&) const = default;
};

struct InitialConfig {
  double y = 1.0, z = 0.0, k = 0.0;  // k(0) >= 0; k'(0) = 0 when alpha > 1
  bool operator==(const InitialConfig&) const = default;
};

enum class AdaptationLaw {
  kIlchmann,   // "ilchmann": f = (|e| - lambda) |e|, continuous at the switch
  kQuadratic,  // "quadratic": f = |e|^2, jumps by lambda^2 at the switch
};
const char* ToString(AdaptationLaw law);
std::optional<AdaptationLaw> AdaptationLawFromString(std::string_view name);

struct AdaptationConfig {
  double alpha = 0.8;    // Caputo order of k, in (0, 2); 1 is the integer-order tracker
  double lambda = 0.1;   // the band radius, > 0
  double gain = 1000.0;  // g, > 0
  AdaptationLaw law = AdaptationLaw::kIlchmann;
  // f(e, lambda) of (14), 0 inside the band.
  double Rate(double e) const;
  bool operator==(const AdaptationConfig&) const = default;
};

// "enters the band and stays": by `deadline` and to T (an entry just before T would say
// little). "k stays bounded" on a finite run: max k over [T/2, T] <= (1 + growth_tolerance)
// max k over [0, T/2].
struct ClaimsConfig {
  double deadline = 10.0;  // s
  double growth_tolerance = 0.01;
  bool operator==(const ClaimsConfig&) const = default;
};

struct SimulationConfig {
  double h = 1e-3;
  double T = 20.0;
  SchemeType scheme = SchemeType::kAbm;
  // nullopt ("auto"): the solver's choice on the uniform mesh, soe with adaptive.
  std::optional<HistoryType> history;
  // Error-controlled steps (docs/lambda-tracking.md, docs/adaptive.md): each step accepted
  // when its local error estimate is within atol + rtol |y| in y, z and k; h is then not
  // used. The scheme must have an adaptive step (abm, pi1-explicit, pi1-implicit,
  // pi2-implicit), the history soe, direct or auto (fft needs a uniform mesh).
  bool adaptive = false;
  double rtol = 1e-6;  // [1e-14, 1)
  double atol = 1e-9;  // > 0
  bool operator==(const SimulationConfig&) const = default;
};

struct LambdaTrackingConfig {
  PlantConfig plant;
  ReferenceConfig reference;
  InitialConfig initial;
  AdaptationConfig adaptation;
  ClaimsConfig claims;
  SimulationConfig simulation;
  bool IsValid(std::string* error) const;
  bool operator==(const LambdaTrackingConfig&) const = default;
};

std::optional<LambdaTrackingConfig> ParseLambdaTrackingConfig(const std::string& yaml_text, const std::string& source,
                                                              std::string* error);
std::optional<LambdaTrackingConfig> LoadLambdaTrackingConfig(const std::string& path, std::string* error);

}  // namespace frode::lambda_tracking

#endif  // FRODE_MODELS_LAMBDA_TRACKING_CONFIG_H_
