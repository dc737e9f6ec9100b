#ifndef FRODE_MODELS_AUTOMOBILE_SIMULATE_H_
#define FRODE_MODELS_AUTOMOBILE_SIMULATE_H_

// One closed-loop run of the FOGPSS automobile tracking loop (config.h has the equations),
// in either of two independent formulations:
//
//  sampled     The digital controller. At t_n = n h it measures x_n, forms x_e,n, omega_n,
//              z_n = I^{alpha_m} omega (t_n) (streaming product trapezoid, or rectangle) and
//              x~_n = x_e,n - z_n, then D^alpha x~ (t_n) by the streaming L1 rule on
//              x~_0..x~_n, and u_n = Sat(beta_bar (D^alpha x~_n + delta x~_n)). u_n is held
//              over [t_n, t_{n+1}) (zero-order hold) while the plant, which is not stiff by
//              itself, is integrated by classical RK4 (substeps keep h_sub L <= 0.1, L the
//              Lipschitz constant a_p + A_d t of its right-hand side), an error ~1e-12: the
//              discretisation is the controller's alone. Explicit, so it is stable only for
//              h below the limit of stability.h (about 0.005-0.011 s for the paper's gains).
//  continuous  Form A of the reading notes, a multi-term Caputo system solved by
//              frode::Solve with the implicit pi2 scheme (continuous.cc). With
//              config.simulation.adaptive the steps are error-controlled (rtol, atol;
//              docs/adaptive.md), on the same equation written as a multi-order system
//              with q = D^alpha x_e as a component; the samples t are then the accepted
//              mesh, dense in the initial layer and coarse after it.
//
// Thread-safe: a run touches no global state, so runs may go on several threads at once
// (tuning, the robustness grid). Cost: O(N) memory; O(N^2) time with direct history and
// O(N log^2 N) with fft (N = T / h); an adaptive run (N accepted steps) O(N N_exp) with soe,
// its default, O(N^2) with direct.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "frode/models/automobile/config.h"
#include "frode/solvers/status.h"

namespace frode::automobile {

struct AutomobileTrajectory {
  // kSuccess, or why the run stopped (kInvalidInput / kUnavailable before any step,
  // kNonFiniteSolution when the loop diverged); the samples computed so far are kept.
  SolverStatus status = SolverStatus::kInternalError;
  std::string message;
  Formulation formulation = Formulation::kSampled;
  HistoryType history = HistoryType::kDirect;
  double h = 0.0;  // the step used, T / N; 0 for an adaptive run (t is its mesh)
  double seconds = 0.0;
  // An adaptive run (continuous formulation, config.simulation.adaptive): its steps passed
  // the error test (accepted) or were retried smaller (rejected). A uniform run's steps
  // are all accepted: accepted_steps = N, rejected_steps = 0.
  bool adaptive = false;
  std::size_t accepted_steps = 0;
  std::size_t rejected_steps = 0;

  // One entry per sample t_n, all the same length.
  std::vector<double> t;
  std::vector<double> x;              // plant state
  std::vector<double> x_d;            // reference
  std::vector<double> x_e;            // x_d - x
  std::vector<double> x_tilde;        // x_e - I^alpha omega, what the controller measures
  std::vector<double> i_alpha_omega;  // I^{alpha_m} omega
  std::vector<double> u;              // the control the plant receives (after saturation)

  bool ok() const { return status == SolverStatus::kSuccess; }
  std::size_t size() const { return t.size(); }
};

// Called every few thousand steps with (step, num_steps); an adaptive run, whose number of
// steps is not known ahead, reports (1000 t / T, 1000).
using SimulationProgress = std::function<void(std::size_t step, std::size_t num_steps)>;

// The number of steps for h on [0, T]: T / h rounded to the nearest integer when within
// 1e-9 of one, otherwise rounded up (the rule of frode::Solve); the step is then T / N.
std::size_t NumSteps(double h, double T);

// False (with the reason) when this build cannot run the formulation.
bool IsAvailable(Formulation formulation, std::string* why);

// Runs the loop with `formulation`, step h and final time T; the rest from config
// (config.simulation is ignored). Never throws: invalid input comes back as
// kInvalidInput with the field named in the message.
AutomobileTrajectory SimulateAutomobile(const AutomobileConfig& config, Formulation formulation,
                                        double h, double T,
                                        const SimulationProgress& progress = {});
// The same with config.simulation's formulation, h and T.
AutomobileTrajectory SimulateAutomobile(const AutomobileConfig& config,
                                        const SimulationProgress& progress = {});

}  // namespace frode::automobile

#endif  // FRODE_MODELS_AUTOMOBILE_SIMULATE_H_
