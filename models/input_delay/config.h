#ifndef FRODE_MODELS_INPUT_DELAY_CONFIG_H_
#define FRODE_MODELS_INPUT_DELAY_CONFIG_H_

// Every parameter of the input-delay tracking loop of the paper's eq. (8) (docs/input-delay.md):
//
//   plant       x' = A x + B [f(x) + g(x) u(t - tau)],  y = x_1   (A, B a chain of n
//               integrators, n >= 2), f = a1 sin x_1 + a2 tanh x_n, g = g0 + g1 cos x_1
//               (g0 > |g1|: g bounded away from 0), u(t) = 0 for t < 0
//   reference   y_r = amplitude sin(frequency t)
//   error       e = y_r - y;  for n > 2 the law acts on the composite error
//               sigma = sum_{i<=n-2} C(n-2, i) p^{n-2-i} e^{(i)}   (all poles at -p), so
//               sigma'' carries u: the relative degree two of the robot arm; sigma = e at n = 2
//   measurement sigma~ = sigma - I^{alpha_m} omega,  omega = A_w cos(nu t)
//   law         u = Sat(gain (D^alpha sigma~ + delta sigma~)),  alpha = 1: PSS, < 1: FOGPSS
//
// Two formulations (simulation.formulation, simulate.h):
//   sampled     (default) a digital controller, zero-order hold: u_n is computed at t_n and
//               held; the plant receives u_{n-m} delayed by tau, a buffer of past held
//               inputs that needs no delay solver;
//   continuous  the law in continuous time: plant and controller states are one delay FDE
//               (solvers/delay.h) and the plant receives u(t - tau), the law evaluated at
//               the lagged state.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "frode/models/automobile/config.h"
#include "frode/models/fogpss/controller.h"
#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/operators/streaming_operators.h"

namespace frode::input_delay {

struct PlantConfig {
  int order = 2;  // n >= 2
  double a1 = 1.0, a2 = 0.5;
  double g0 = 1.0, g1 = 0.3;  // g0 > |g1|
  double FBound() const;      // |a1| + |a2|
  double GMin() const;        // g0 - |g1|
  bool operator==(const PlantConfig&) const = default;
};

struct ReferenceConfig {
  double amplitude = 0.5, frequency = 1.0;
  double Derivative(int k, double t) const;  // y_r^{(k)}(t)
  double DerivativeBound(int k) const;       // |amplitude| frequency^k
  bool operator==(const ReferenceConfig&) const = default;
};

struct InitialConfig {
  double y = 0.3;  // x_1(0); the other states start at 0
  bool operator==(const InitialConfig&) const = default;
};

struct MeasurementConfig {
  double amplitude = 0.01, frequency = 2.0;
  double c1 = 0.01, c2 = 0.01;  // |omega| <= c1, |I^{alpha_m} omega| <= c2
  bool operator==(const MeasurementConfig&) const = default;
};

enum class Law { kPss, kFogpss };
const char* ToString(Law law);
std::optional<Law> LawFromString(std::string_view name);

struct ControllerConfig {
  Law law = Law::kFogpss;
  double epsilon = 0.05;
  double composite_pole = 2.0;                       // p of sigma (n > 2), > 0
  double rho = 5.0, b = 20.0;                        // PSS
  double alpha = 0.8, delta = 5.0, beta_bar = 20.0;  // FOGPSS
  fogpss::Channel Channel(Law law) const;
  bool operator==(const ControllerConfig&) const = default;
};

struct ActuatorConfig {
  fogpss::Saturation saturation = fogpss::Saturation::kNone;
  double level = 10.0;
  bool operator==(const ActuatorConfig&) const = default;
};

struct DelayConfig {
  double tau = 0.02;  // s, >= 0
  bool operator==(const DelayConfig&) const = default;
};

// The tau sweep and the bisection for the largest tau keeping the claims.
struct SweepConfig {
  std::vector<double> taus = {0.0, 0.01, 0.02, 0.05, 0.1, 0.2};
  double tau_max = 0.5;     // the bisection's upper end, s
  double tolerance = 1e-3;  // s
  bool operator==(const SweepConfig&) const = default;
};

struct ClaimsConfig {
  double deadline = 5.0;  // s: |e| in the claimed region by then, and kept to T
  bool operator==(const ClaimsConfig&) const = default;
};

// "sampled" or "continuous", the automobile's and the robot's names.
using Formulation = automobile::Formulation;

struct SimulationConfig {
  Formulation formulation = Formulation::kSampled;
  double h = 1e-3, T = 10.0;
  std::optional<HistoryType> history;  // nullopt ("auto"); soe with adaptive
  // Error-controlled steps of the continuous formulation (docs/input-delay.md, "Adaptive
  // steps"): the delay FDE on the accepted mesh, the lagged states interpolated on it; h
  // is then not used. The sampled formulation refuses it (a digital controller's fixed
  // sample time h), and so does history fft (it needs a uniform mesh).
  bool adaptive = false;
  double rtol = 1e-6;  // [1e-14, 1)
  double atol = 1e-9;  // > 0
  bool operator==(const SimulationConfig&) const = default;
};

struct InputDelayConfig {
  PlantConfig plant;
  ReferenceConfig reference;
  InitialConfig initial;
  MeasurementConfig measurement;
  ControllerConfig controller;
  ActuatorConfig actuator;
  DelayConfig delay;
  SweepConfig sweep;
  ClaimsConfig claims;
  SimulationConfig simulation;
  HistoryType history() const;
  bool IsValid(std::string* error) const;
  bool operator==(const InputDelayConfig&) const = default;
};

std::optional<InputDelayConfig> ParseInputDelayConfig(const std::string& yaml_text, const std::string& source,
                                                      std::string* error);
std::optional<InputDelayConfig> LoadInputDelayConfig(const std::string& path, std::string* error);

}  // namespace frode::input_delay

#endif  // FRODE_MODELS_INPUT_DELAY_CONFIG_H_
