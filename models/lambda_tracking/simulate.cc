#include "frode/models/lambda_tracking/simulate.h"

#include <chrono>
#include <cmath>

#include "frode/models/adaptive_steps.h"
#include "frode/solvers/solve.h"

namespace frode::lambda_tracking {
namespace {

// The plant's right-hand side with u given.
void Plant(const PlantConfig& p, double t, double y, double z, double u, double* dy, double* dz) {
  *dy = p.a1 * y + p.a2 * z + p.gamma * std::sin(y) + p.b * u + p.disturbance * std::sin(p.disturbance_frequency * t);
  *dz = -p.q * z + y;
}

}  // namespace

LambdaTrajectory SimulateLambdaTracking(const LambdaTrackingConfig& config, double alpha, double h, double T,
                                        const SimulationProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  LambdaTrackingConfig run = config;
  run.adaptation.alpha = alpha;
  run.simulation.h = h;
  run.simulation.T = T;
  LambdaTrajectory tr;
  tr.alpha = alpha;
  std::string error;
  if (!run.IsValid(&error)) {
    tr.status = SolverStatus::kInvalidInput;
    tr.message = error;
    return tr;
  }
  Problem problem;
  problem.name = "lambda-tracking";
  problem.T = T;
  problem.alpha.resize(3);
  problem.alpha << 1.0, 1.0, alpha;
  Eigen::VectorXd k0 = Eigen::VectorXd::Zero(alpha > 1.0 ? 2 : 1);  // (k(0), k'(0) = 0)
  k0[0] = run.initial.k;
  problem.initial_conditions = {Eigen::VectorXd::Constant(1, run.initial.y),
                                Eigen::VectorXd::Constant(1, run.initial.z), k0};
  const AdaptationConfig adaptation = run.adaptation;
  const PlantConfig plant = run.plant;
  const ReferenceConfig reference = run.reference;
  problem.rhs = [=](double t, const Eigen::VectorXd& x, Eigen::VectorXd& f) {
    const double e = x[0] - reference.Value(t);
    Plant(plant, t, x[0], x[1], -x[2] * e, &f[0], &f[1]);
    f[2] = adaptation.Rate(e);
  };
  SolverOptions options;
  options.scheme = run.simulation.scheme;
  if (run.simulation.history) options.history = *run.simulation.history;
  options.step_size = h;
  options.nonlinear.jacobian = JacobianType::kFiniteDifference;
  adaptive_steps::Apply(run.simulation, &options);
  tr.adaptive = run.simulation.adaptive;
  options.progress = adaptive_steps::Progress(tr.adaptive, T, progress);
  const Solution solution = Solve(problem, options);
  tr.status = solution.status;
  tr.message = solution.message;
  tr.history = solution.history;
  tr.h = tr.adaptive ? 0.0 : solution.t.size() > 1 ? solution.t[1] - solution.t[0] : h;
  tr.accepted_steps = tr.adaptive || solution.t.empty() ? solution.stats.accepted_steps : solution.t.size() - 1;
  tr.rejected_steps = solution.stats.rejected_steps;
  for (std::size_t n = 0; n < solution.t.size(); ++n) {
    const double t = solution.t[n], y = solution.y(0, static_cast<Eigen::Index>(n));
    const double k = solution.y(2, static_cast<Eigen::Index>(n)), yr = reference.Value(t), e = y - yr;
    tr.t.push_back(t);
    tr.y.push_back(y);
    tr.y_r.push_back(yr);
    tr.z.push_back(solution.y(1, static_cast<Eigen::Index>(n)));
    tr.e.push_back(e);
    tr.k.push_back(k);
    tr.u.push_back(-k * e);
    tr.rate.push_back(adaptation.Rate(e));
    if (n > 0) {
      const double a = std::abs(tr.e[n - 1]) - adaptation.lambda, b = std::abs(e) - adaptation.lambda;
      if ((a < 0.0) != (b < 0.0)) tr.switch_times.push_back(tr.t[n - 1] + (t - tr.t[n - 1]) * a / (a - b));
    }
  }
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tr;
}

LambdaTrajectory SimulateLambdaTracking(const LambdaTrackingConfig& config, const SimulationProgress& progress) {
  return SimulateLambdaTracking(config, config.adaptation.alpha, config.simulation.h, config.simulation.T, progress);
}

}  // namespace frode::lambda_tracking
