#ifndef FRODE_MODELS_INPUT_DELAY_SIMULATE_H_
#define FRODE_MODELS_INPUT_DELAY_SIMULATE_H_

// One closed-loop run of the input-delay plant (config.h has the equations) under the PSS
// or the FOGPSS law, in the formulation config.simulation.formulation selects
// (docs/input-delay.md):
//
// sampled (default): at t_n = n h the digital controller measures x(t_n), forms sigma_n and
//   omega_n and computes u_n (fogpss::SampledController); the actuator holds each u_k over
//   [t_k, t_{k+1}) and the plant receives it tau later. With tau = m h + r (0 <= r < h) the
//   plant's input on [t_n, t_n + r) is u_{n-m-1} and on [t_n + r, t_{n+1}) it is u_{n-m} (0
//   before the first sample reaches it): the delay is a buffer of past held inputs, the
//   plant is integrated by RK4 in substeps of at most 1e-3 s on each piece. First order in h.
//
// continuous: the law in continuous time (fogpss::ContinuousController: z = I^{alpha_m}
//   omega and, for FOGPSS, w = D^alpha sigma as Caputo components), so Y = (x, z, w) solves
//   one delay FDE (solvers/delay.h, pi2-implicit, step h, lag tau)
//     x' = A x + B [f(x) + g(x) v(t)],   v(t) = U(t - tau, Y(t - tau)) for t >= tau, 0 before,
//   where U(s, Y) is the law evaluated at the state Y at time s: the applied input is the
//   controller's output computed from the lagged states (plant and controller), which the
//   delay solver interpolates (cubic). tau = 0 is the undelayed loop, an ordinary Problem.
//   u_applied is U at the lagged state the solver used for the accepted y_n.
//
// Thread-safe (no global state).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "frode/models/input_delay/config.h"
#include "frode/solvers/status.h"

namespace frode::input_delay {

struct DelayTrajectory {
  SolverStatus status = SolverStatus::kInternalError;
  std::string message;
  Law law = Law::kFogpss;
  Formulation formulation = Formulation::kSampled;
  double tau = 0.0, h = 0.0, seconds = 0.0;  // h: 0 for an adaptive run (t is its mesh)
  HistoryType history = HistoryType::kDirect;
  // config.simulation.adaptive (continuous formulation): the steps that passed the error
  // test and those retried smaller. A uniform run: N accepted, 0 rejected.
  bool adaptive = false;
  std::size_t accepted_steps = 0, rejected_steps = 0;
  std::vector<double> t, y, y_r, e, sigma, e_tilde, i_omega;
  std::vector<double> u;          // the controller's output u_n
  std::vector<double> u_applied;  // what the plant receives at t_n: u(t_n - tau)
  bool ok() const { return status == SolverStatus::kSuccess; }
  std::size_t size() const { return t.size(); }
};

using SimulationProgress = std::function<void(std::size_t step, std::size_t num_steps)>;

// The plant's right-hand side x' = A x + B [f(x) + g(x) v] for the applied input v.
void PlantRhs(const PlantConfig& plant, const std::vector<double>& x, double v, std::vector<double>* dx);
// The same on n entries at x, written to dx.
void PlantRhs(const PlantConfig& plant, int n, const double* x, double v, double* dx);

// Never throws: invalid input comes back as kInvalidInput naming the field; a diverged loop
// (|x| > 1e4 or u not finite) is kNonFiniteSolution naming step and t, its samples kept; a
// failed continuous solve keeps the solver's status and message, prefixed by "the loop
// diverged: |x| = ..." when the state had grown 100-fold (a diverging loop's Newton fails
// at the roundoff of its huge f before |x| reaches 1e4).
DelayTrajectory SimulateDelay(const InputDelayConfig& config, Law law, double tau,
                              const SimulationProgress& progress = {});
// With the config's law and tau.
DelayTrajectory SimulateDelay(const InputDelayConfig& config, const SimulationProgress& progress = {});

}  // namespace frode::input_delay

#endif  // FRODE_MODELS_INPUT_DELAY_SIMULATE_H_
