#ifndef FRODE_MODELS_WMR_CONFIG_H_
#define FRODE_MODELS_WMR_CONFIG_H_

// Every parameter of the nonholonomic wheeled mobile robot's tracking loop (the paper's
// eq. (9); docs/wmr.md):
//
//   robot       x' = v cos th,   y' = v sin th,   th' = w          (unicycle kinematics)
//   reference   the same kinematics driven by (v_r(t), w_r(t)): a circle, a figure eight or
//               a straight line with a step in heading (reference.h)
//   error       in the robot frame (Kanayama):
//                 e1 =  cos th (x_r - x) + sin th (y_r - y)     (along the heading)
//                 e2 = -sin th (x_r - x) + cos th (y_r - y)     (across it)
//                 e3 = wrap(th_r - th)
//   channels    longitudinal  e1,                       v = v_r cos e3 + u_v
//               heading       sigma = e3 + atan(c e2),  w = w_r + u_w
//               so e1' = w e2 - u_v and sigma' = d_w - u_w with a bounded d_w: each channel
//               is the first-order plant of the paper's Theorem 1, and u_v, u_w are the
//               FOGPSS component's law u = Sat_L(beta_bar (D^alpha e~ + delta e~)),
//               e~ = e - I^alpha omega. On sigma = 0, e2' = -w e1 - v_r c e2 / sqrt(1 + c^2 e2^2)
//               (up to O(sigma)), so e2 decays while v_r > 0.
//
// The defaults are documented choices (the paper gives no numbers); they equal
// models/wmr/default.yaml (a test holds them to it).

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "frode/models/fogpss/controller.h"
#include "frode/models/fogpss/saturation.h"
#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/operators/streaming_operators.h"

namespace frode::wmr {

inline constexpr int kChannels = 2;  // 0: longitudinal (v), 1: heading (w)
using ChannelValues = std::array<double, kChannels>;

enum class PathType {
  kCircle,       // "circle": radius R at speed v_r, counter-clockwise
  kFigureEight,  // "figure8": x = A sin(W t), y = (A/2) sin(2 W t), W = 2 pi / period
  kLine,         // "line": a straight line at speed v_r, heading turned by `step` at step_time
};
const char* ToString(PathType path);
std::optional<PathType> PathTypeFromString(std::string_view name);
const char* PathTypeNames();  // "circle, figure8, line"

struct ReferenceConfig {
  PathType path = PathType::kCircle;
  double speed = 0.5;      // m/s: v_r of the circle and the line, > 0
  double radius = 1.0;     // m, circle, > 0
  double size = 1.5;       // m, figure eight's half-width A, > 0
  double period = 20.0;    // s, figure eight's period, > 0
  double heading = 0.0;    // rad, the line's initial heading
  double step_time = 5.0;  // s, when the line's heading steps, >= 0
  double step = 0.5;       // rad, the heading step, |step| < pi
  bool operator==(const ReferenceConfig&) const = default;
};

// The robot's initial pose relative to the reference's (world frame).
struct InitialConfig {
  double dx = -0.3, dy = 0.2, dtheta = 0.3;  // m, m, rad
  bool operator==(const InitialConfig&) const = default;
};

// omega_i(t) = A_i cos(nu_i t + phi_i) on channel i's error (Assumption 3), with the bounds
// |omega_i| <= c1_i, |I^{alpha_m} omega_i| <= c2_i the channel regions are stated with.
struct MeasurementConfig {
  ChannelValues amplitude = {0.01, 0.01};
  ChannelValues frequency = {2.0, 3.0};
  ChannelValues phase = {0.0, 0.0};
  ChannelValues c1 = {0.01, 0.01};
  ChannelValues c2 = {0.01, 0.01};
  IntegralRule rule = IntegralRule::kTrapezoid;
  double Omega(int channel, double t) const;
  bool operator==(const MeasurementConfig&) const = default;
};

// The FOGPSS law of both channels. Only alpha < 1: the sampled integer-order PSS law
// (alpha = 1, a backward difference for e~') is unstable on these relative-degree-one
// channels whenever b > 1, which its own gain condition forbids; for alpha < 1 the
// sampled loop is smooth while beta_bar h^{1-alpha} / Gamma(2 - alpha) < 1 (metrics.h,
// docs/wmr.md), which alpha = 0.5 meets at h = 1e-3.
struct ControllerConfig {
  double alpha = 0.5;  // in (0, 1)
  ChannelValues delta = {5.0, 5.0};
  ChannelValues beta_bar = {8.0, 12.0};
  double epsilon = 0.05;      // eps of the channel regions
  double lateral_gain = 1.0;  // c of sigma = e3 + atan(c e2), 1/m, > 0
  fogpss::Channel Channel(int i) const;
  bool operator==(const ControllerConfig&) const = default;
};

// Sat_L on the corrective inputs u_v, u_w (the paper's Sat_eps), and the robot's physical
// input limits |v| <= v_max, |w| <= w_max, which the run is judged against (not clipped:
// a design whose feedforward plus L exceeds them fails its claim).
struct ActuatorConfig {
  fogpss::Saturation saturation = fogpss::Saturation::kTanh;
  ChannelValues level = {1.5, 2.5};  // L_v (m/s), L_w (rad/s)
  double v_max = 2.5;                // m/s
  double w_max = 3.5;                // rad/s
  bool operator==(const ActuatorConfig&) const = default;
};

// The operating region the a-priori bounds assume (|e1| <= e1_max, |e2| <= e2_max); a run
// that leaves it is reported (claim "operating region").
struct BoundsConfig {
  double e1_max = 0.4, e2_max = 0.4;  // m
  bool operator==(const BoundsConfig&) const = default;
};

// What the run is judged by: the position error |p_r - p| and |e3| enter their bands by the
// deadline and stay there to T.
struct ClaimsConfig {
  double position_band = 0.1;  // m
  double heading_band = 0.1;   // rad
  double deadline = 10.0;      // s
  bool operator==(const ClaimsConfig&) const = default;
};

struct SimulationConfig {
  double h = 1e-3;
  double T = 20.0;
  std::optional<HistoryType> history;  // nullopt ("auto"): fft when built, else direct
  // The keys every model reads (models/adaptive_steps.h), so that `adaptive: true` is
  // refused with its reason rather than as an unknown key: the wmr loop exists only as a
  // digital controller sampled at h (simulate.h), which has no error-controlled step
  // (docs/wmr.md, "Adaptive steps"). rtol and atol are range-checked all the same.
  bool adaptive = false;
  double rtol = 1e-6, atol = 1e-9;
  bool operator==(const SimulationConfig&) const = default;
};

struct WmrConfig {
  ReferenceConfig reference;
  InitialConfig initial;
  MeasurementConfig measurement;
  ControllerConfig controller;
  ActuatorConfig actuator;
  BoundsConfig bounds;
  ClaimsConfig claims;
  SimulationConfig simulation;

  HistoryType history() const;
  // Ranges only; names the field path ("controller.fogpss.alpha: must lie in (0, 1), got 2").
  bool IsValid(std::string* error) const;
  bool operator==(const WmrConfig&) const = default;
};

// YAML text (full or partial) to a config; on error nullopt and "<source>: <field>: <what>".
std::optional<WmrConfig> ParseWmrConfig(const std::string& yaml_text, const std::string& source, std::string* error);
std::optional<WmrConfig> LoadWmrConfig(const std::string& path, std::string* error);

}  // namespace frode::wmr

#endif  // FRODE_MODELS_WMR_CONFIG_H_
