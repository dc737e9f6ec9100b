#include "frode/models/input_delay/simulate.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "frode/models/adaptive_steps.h"
#include "frode/models/automobile/simulate.h"
#include "frode/models/input_delay/loop.h"

namespace frode::input_delay {
namespace internal {

double Composite(const InputDelayConfig& c, const double* x, double t, int k, double* e) {
  const int r = c.plant.order - 2;
  double sigma = 0.0, binom = 1.0;
  for (int i = 0; i <= r; ++i) {
    const double ei = c.reference.Derivative(i + k, t) - x[i + k];
    if (i == 0 && e) *e = ei;
    sigma += binom * std::pow(c.controller.composite_pole, r - i) * ei;
    binom = binom * (r - i) / (i + 1);
  }
  return sigma;
}

double Omega(const InputDelayConfig& c, double t) {
  return c.measurement.amplitude * std::cos(c.measurement.frequency * t);
}

void Record(DelayTrajectory* tr, double t, double y, double y_r, double e, double sigma, double e_tilde,
            double i_omega, double u, double u_applied) {
  for (const auto& [series, value] : std::initializer_list<std::pair<std::vector<double>*, double>>{
           {&tr->t, t},
           {&tr->y, y},
           {&tr->y_r, y_r},
           {&tr->e, e},
           {&tr->sigma, sigma},
           {&tr->e_tilde, e_tilde},
           {&tr->i_omega, i_omega},
           {&tr->u, u},
           {&tr->u_applied, u_applied}})
    series->push_back(value);
}

bool Diverged(const double* x, int n, double u, std::size_t step, double t, double tau, DelayTrajectory* tr) {
  double size = 0.0;
  for (int i = 0; i < n; ++i) size = std::max(size, std::abs(x[i]));
  if (std::isfinite(u) && size <= kDivergenceBound) return false;
  char msg[200];
  std::snprintf(msg, sizeof msg, "the loop diverged at step %zu (t = %.6g): |x| = %.3g (tau = %.6g)", step, t, size,
                tau);
  tr->status = SolverStatus::kNonFiniteSolution;
  tr->message = msg;
  return true;
}

}  // namespace internal

namespace {

constexpr double kPlantSubstep = 1e-3;

// x after `length` with the input v held: RK4 in substeps of at most kPlantSubstep.
void Advance(const PlantConfig& p, double v, double length, std::vector<double>* x) {
  if (length <= 0.0) return;
  const int m = std::max(1, static_cast<int>(std::ceil(length / kPlantSubstep - 1e-9)));
  const double k = length / m;
  const std::size_t n = x->size();
  std::vector<double> k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (int s = 0; s < m; ++s) {
    PlantRhs(p, *x, v, &k1);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = (*x)[i] + 0.5 * k * k1[i];
    PlantRhs(p, tmp, v, &k2);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = (*x)[i] + 0.5 * k * k2[i];
    PlantRhs(p, tmp, v, &k3);
    for (std::size_t i = 0; i < n; ++i) tmp[i] = (*x)[i] + k * k3[i];
    PlantRhs(p, tmp, v, &k4);
    for (std::size_t i = 0; i < n; ++i) (*x)[i] += k / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

void SimulateSampled(const InputDelayConfig& run, std::size_t num_steps, const SimulationProgress& progress,
                     DelayTrajectory* tr) {
  const double T = run.simulation.T, h = tr->h, tau = tr->tau;
  fogpss::SampledControllerOptions o;
  o.channels = {run.controller.Channel(tr->law)};
  o.actuator = {run.actuator.saturation, run.actuator.level};
  o.step = h;
  o.capacity = num_steps + 1;
  o.history = tr->history;
  std::string error;
  auto controller = fogpss::SampledController::Create(o, &error);
  if (!controller) {
    tr->status = IsAvailable(tr->history) ? SolverStatus::kInvalidInput : SolverStatus::kUnavailable;
    tr->message = error;
    return;
  }
  // tau = m h + r; r within rounding of 0 or h counts as 0.
  const auto m = static_cast<long>(std::floor(tau / h + 1e-9));
  double r = tau - static_cast<double>(m) * h;
  if (r < 1e-9 * h) r = 0.0;
  std::vector<double> x(run.plant.order, 0.0), held;
  x[0] = run.initial.y;
  held.reserve(num_steps + 1);
  const auto input = [&held](long k) { return k >= 0 && k < static_cast<long>(held.size()) ? held[k] : 0.0; };
  tr->status = SolverStatus::kSuccess;
  for (std::size_t n = 0; n <= num_steps; ++n) {
    const double t = n == num_steps ? T : static_cast<double>(n) * h;
    double e = 0.0, i_omega = 0.0, e_tilde = 0.0;
    const double sigma = internal::Composite(run, x.data(), t, 0, &e);
    const double u = controller->Step(sigma, internal::Omega(run, t), &i_omega, &e_tilde);
    held.push_back(u);
    const long now = static_cast<long>(n);
    const double applied = r > 0.0 ? input(now - m - 1) : input(now - m);
    internal::Record(tr, t, x[0], run.reference.Derivative(0, t), e, sigma, e_tilde, i_omega, u, applied);
    if (internal::Diverged(x.data(), run.plant.order, u, n, t, tau, tr)) break;
    if (n < num_steps) {
      Advance(run.plant, input(now - m - 1), r, &x);
      Advance(run.plant, input(now - m), h - r, &x);
    }
    if (progress && (n % 4096 == 0 || n == num_steps)) progress(n, num_steps);
  }
}

}  // namespace

void PlantRhs(const PlantConfig& p, const std::vector<double>& x, double v, std::vector<double>* dx) {
  PlantRhs(p, static_cast<int>(x.size()), x.data(), v, dx->data());
}

void PlantRhs(const PlantConfig& p, int n, const double* x, double v, double* dx) {
  for (int i = 0; i + 1 < n; ++i) dx[i] = x[i + 1];
  dx[n - 1] = p.a1 * std::sin(x[0]) + p.a2 * std::tanh(x[n - 1]) + (p.g0 + p.g1 * std::cos(x[0])) * v;
}

DelayTrajectory SimulateDelay(const InputDelayConfig& config, Law law, double tau, const SimulationProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  InputDelayConfig run = config;
  run.controller.law = law;
  run.delay.tau = tau;
  DelayTrajectory tr;
  tr.law = law;
  tr.tau = tau;
  tr.formulation = run.simulation.formulation;
  std::string error;
  if (!run.IsValid(&error)) {
    tr.status = SolverStatus::kInvalidInput;
    tr.message = error;
    return tr;
  }
  tr.adaptive = run.simulation.adaptive;
  tr.history = adaptive_steps::RequestedHistory(run.simulation, run.history());
  const std::size_t num_steps = automobile::NumSteps(run.simulation.h, run.simulation.T);
  tr.h = tr.adaptive ? 0.0 : run.simulation.T / static_cast<double>(num_steps);
  if (tr.formulation == Formulation::kContinuous) internal::SimulateContinuous(run, num_steps, progress, &tr);
  else SimulateSampled(run, num_steps, progress, &tr);
  if (!tr.adaptive) tr.accepted_steps = tr.t.empty() ? 0 : tr.t.size() - 1;
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tr;
}

DelayTrajectory SimulateDelay(const InputDelayConfig& config, const SimulationProgress& progress) {
  return SimulateDelay(config, config.controller.law, config.delay.tau, progress);
}

}  // namespace frode::input_delay
