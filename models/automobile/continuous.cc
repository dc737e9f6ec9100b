// The continuous-time formulation: form A of the reading notes. With eps = 1 / (beta_bar b_p)
// and the plant (10) substituted into the controller (12)-(13),
//
//   eps x_e' + D^alpha x_e + delta x_e = eps F(t, x_e) + D^alpha z + delta z,
//   F = x_d' + a_p x - d(x, t),   x = x_d - x_e,   z = I^{alpha_m} omega(t, x_e),
//   x_e(0) = x_d(0) - x(0),
//
// solved by frode::Solve with the implicit pi2 scheme (product trapezoid, Newton through
// KINSOL, analytic Jacobian). The measurement integral is a component of its own:
//   alpha_m = alpha:  D^alpha z = omega, so D^alpha z in the first equation is omega;
//   alpha_m > alpha:  D^{alpha_m - alpha} v = omega and D^alpha z = v (z = I^alpha v);
//   alpha_m < alpha:  D^alpha z would be a derivative of omega(t, x_e): not supported.
// The actuator saturation is not modelled here (the derivation needs u = beta_bar s~).
//
// Two ways to hand the first line to the solver:
//   uniform steps   as written, a multi-term equation (Problem::multi_term, orders {1,
//                   alpha}); u is recovered from the plant equation, u = (x' + a_p x - d)/b_p
//                   with x' = x_d' - x_e' by second-order differences of x_e, and u(0+) =
//                   beta_bar (delta x_e(0) - D^alpha z(0+)) exactly.
//   adaptive steps  as a multi-order system (adaptive solves take no multi-term equation),
//                   with q = D^alpha x_e a component of order 1 - alpha:
//                     x_e' = g,   D^{1-alpha} q = g,   q(0) = 0,
//                     g = F + (D^alpha z + delta z - delta x_e - q) / eps.
//                   Caputo: q = q(0) + I^{1-alpha} g = I^{1-alpha} x_e' = D^alpha x_e, so
//                   this is the first line again. u = beta_bar (q - D^alpha z + delta
//                   (x_e - z)) holds at every point of any mesh: no differences needed.
#include <chrono>
#include <cmath>
#include <string>

#include "frode/models/adaptive_steps.h"
#include "frode/models/automobile/loop.h"
#include "frode/solvers/solve.h"

namespace frode::automobile::internal {
namespace {

// The loop's equations in the error coordinates, shared by both ways of solving them.
struct ErrorDynamics {
  const AutomobileConfig& config;
  double eps, delta;
  bool separate;  // alpha_m > alpha: the v component carries D^alpha z

  // eps F + D^alpha z + delta z - delta x_e: the first line's right side less D^alpha x_e.
  double Balance(double t, double x_e, double z, double dz) const {
    const ReferenceConfig& ref = config.reference;
    const double x = ref.Value(t) - x_e;
    return eps * (ref.Derivative(t) + config.plant.a_p * x - Disturbance(config, x, t)) + dz +
           delta * z - delta * x_e;
  }
  // d omega / d x_e and d Balance / d x_e (omega's part only when D^alpha z = omega).
  double OmegaSlope(double t, double x_e) const {
    return config.measurement.amplitude * t * std::sin(x_e * t);
  }
  double BalanceSlope(double t, double x_e) const {
    const double x = config.reference.Value(t) - x_e;
    // x = x_d - x_e: d/dx_e of eps (a_p x - d(x, t)) is eps (-a_p + d_x).
    const double d_x = config.plant.disturbance_amplitude * t * std::cos(x * t);
    return eps * (-config.plant.a_p + d_x) - delta + (separate ? 0.0 : OmegaSlope(t, x_e));
  }
};

// The components of the solved system: x_e first, then (adaptive) q, then z [and v].
struct Layout {
  bool multi_order;
  bool separate;
  int q() const { return 1; }
  int z() const { return multi_order ? 2 : 1; }
  int v() const { return z() + 1; }
  int size() const { return z() + (separate ? 2 : 1); }
};

Problem BuildProblem(const ErrorDynamics& e, const Layout& c, double T) {
  const AutomobileConfig& config = e.config;
  const double alpha = config.controller.alpha;
  Problem problem;
  problem.name = c.multi_order ? "FOGPSS automobile, form A (multi-order)" : "FOGPSS automobile, form A";
  problem.t0 = 0.0;
  problem.T = T;
  const int d = c.size();
  problem.alpha.resize(d);
  problem.alpha[0] = 1.0;
  if (c.multi_order) problem.alpha[c.q()] = 1.0 - alpha;
  problem.alpha[c.z()] = alpha;
  if (c.separate) problem.alpha[c.v()] = config.measurement_order() - alpha;
  problem.initial_conditions.resize(d);
  problem.initial_conditions[0] = Eigen::VectorXd::Constant(1, config.reference.Value(0.0) - config.plant.x0);
  for (int i = 1; i < d; ++i)  // q(0) = D^alpha x_e(0+) = 0, z(0) = v(0) = 0
    problem.initial_conditions[i] = Eigen::VectorXd::Zero(NumInitialValues(problem.alpha[i]));
  if (!c.multi_order) {
    problem.multi_term.resize(d);
    problem.multi_term[0] = {{1.0, alpha}, {e.eps, 1.0}};
    for (int i = 1; i < d; ++i) problem.multi_term[i] = {{problem.alpha[i]}, {1.0}};
  }

  problem.rhs = [=](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    const double omega = MeasurementError(e.config, y[0], t);
    const double dz = c.separate ? y[c.v()] : omega;  // D^alpha z
    const double balance = e.Balance(t, y[0], y[c.z()], dz);
    if (c.multi_order) {
      f[0] = f[c.q()] = (balance - y[c.q()]) / e.eps;
    } else {
      f[0] = balance;
    }
    f[c.z()] = dz;
    if (c.separate) f[c.v()] = omega;
  };
  problem.dense_jacobian = [=](double t, const Eigen::VectorXd& y, Eigen::MatrixXd& jac) {
    jac.setZero();
    // The row of Balance: d/dx_e, d/dz = delta, d/dv = 1.
    const double scale = c.multi_order ? 1.0 / e.eps : 1.0;
    for (int row = 0; row <= (c.multi_order ? c.q() : 0); ++row) {
      jac(row, 0) = scale * e.BalanceSlope(t, y[0]);
      jac(row, c.z()) = scale * e.delta;
      if (c.separate) jac(row, c.v()) = scale;
      if (c.multi_order) jac(row, c.q()) = -scale;
    }
    if (c.separate) {
      jac(c.z(), c.v()) = 1.0;
      jac(c.v(), 0) = e.OmegaSlope(t, y[0]);
    } else {
      jac(c.z(), 0) = e.OmegaSlope(t, y[0]);
    }
  };
  return problem;
}

// u from the plant equation with x_e' by second-order differences on the uniform mesh h.
void ControlFromDifferences(const ErrorDynamics& e, double h, AutomobileTrajectory& traj) {
  const AutomobileConfig& config = e.config;
  const std::vector<double>& x_e = traj.x_e;
  const std::size_t n_points = x_e.size();
  for (std::size_t n = 0; n < n_points; ++n) {
    const double t = traj.t[n];
    if (n == 0) {
      const double dz0 = e.separate ? 0.0 : MeasurementError(config, x_e[0], 0.0);
      traj.u.push_back(config.controller.beta_bar * (e.delta * traj.x_tilde[0] - dz0));
      continue;
    }
    double de = 0.0;
    if (n + 1 < n_points) de = (x_e[n + 1] - x_e[n - 1]) / (2.0 * h);
    else if (n >= 2) de = (3.0 * x_e[n] - 4.0 * x_e[n - 1] + x_e[n - 2]) / (2.0 * h);
    else de = (x_e[n] - x_e[n - 1]) / h;
    const double x = traj.x[n];
    const double dx = config.reference.Derivative(t) - de;
    traj.u.push_back((dx + config.plant.a_p * x - Disturbance(config, x, t)) / config.plant.b_p);
  }
}

bool Refuse(AutomobileTrajectory& traj, std::string message) {
  traj.status = SolverStatus::kInvalidInput;
  traj.message = std::move(message);
  return false;
}

// The formulation's own limits (the ranges are IsValid's).
bool Supported(const AutomobileConfig& config, AutomobileTrajectory& traj) {
  const double alpha = config.controller.alpha;
  const double alpha_m = config.measurement_order();
  if (config.actuator.saturation != Saturation::kNone)
    return Refuse(traj, "actuator.saturation: the continuous formulation has no actuator model (form A "
                        "needs u = beta_bar s~); use the sampled formulation");
  if (alpha_m < alpha)
    return Refuse(traj, "measurement.order: the continuous formulation needs measurement.order >= "
                        "controller.alpha (got " + std::to_string(alpha_m) + " < " +
                        std::to_string(alpha) + "); use the sampled formulation");
  return true;
}

}  // namespace

bool ContinuousAvailable(std::string* why) {
  if (!IsAvailable(SchemeType::kPi2Implicit)) {
    if (why)
      *why = "continuous formulation needs multi-term support in pi2-implicit, not available in "
             "this build (use --formulation sampled)";
    return false;
  }
  return true;
}

AutomobileTrajectory SimulateContinuous(const AutomobileConfig& config, std::size_t num_steps,
                                        double T, const SimulationProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  AutomobileTrajectory traj;
  traj.formulation = Formulation::kContinuous;
  const bool adaptive = config.simulation.adaptive;
  traj.adaptive = adaptive;
  traj.history = adaptive_steps::RequestedHistory(config.simulation, config.history());
  const double h = T / static_cast<double>(num_steps);
  traj.h = adaptive ? 0.0 : h;
  if (!Supported(config, traj)) return traj;

  // Within rounding of alpha counts as equal: no separate v component.
  const bool separate = config.measurement_order() - config.controller.alpha > 1e-12;
  const ErrorDynamics dynamics{config, 1.0 / (config.controller.beta_bar * config.plant.b_p),
                               config.controller.delta, separate};
  const Layout layout{adaptive, separate};
  const Problem problem = BuildProblem(dynamics, layout, T);

  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.history = traj.history;
  options.num_steps = num_steps;
  options.nonlinear.jacobian = JacobianType::kDense;
  adaptive_steps::Apply(config.simulation, &options);
  options.progress = adaptive_steps::Progress(adaptive, T, progress);

  const Solution solution = Solve(problem, options);
  traj.history = adaptive_steps::RanHistory(traj.history, solution.history);
  traj.status = solution.status;
  traj.message = solution.message;
  traj.accepted_steps = adaptive || solution.t.empty() ? solution.stats.accepted_steps : solution.t.size() - 1;
  traj.rejected_steps = solution.stats.rejected_steps;

  const std::size_t n_points = solution.t.size();
  Reserve(traj, n_points);
  for (std::size_t n = 0; n < n_points; ++n) {
    const auto y = solution.y.col(static_cast<Eigen::Index>(n));
    const double t = solution.t[n];
    const double x_e = y[0], z = y[layout.z()];
    traj.t.push_back(t);
    traj.x_d.push_back(config.reference.Value(t));
    traj.x.push_back(traj.x_d.back() - x_e);
    traj.x_e.push_back(x_e);
    traj.i_alpha_omega.push_back(z);
    traj.x_tilde.push_back(x_e - z);
    if (layout.multi_order) {
      const double dz = separate ? y[layout.v()] : MeasurementError(config, x_e, t);
      traj.u.push_back(config.controller.beta_bar * (y[layout.q()] - dz + dynamics.delta * (x_e - z)));
    }
  }
  if (!layout.multi_order) ControlFromDifferences(dynamics, h, traj);
  traj.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return traj;
}

}  // namespace frode::automobile::internal
