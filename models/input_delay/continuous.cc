// The continuous formulation of the input-delay loop (simulate.h, docs/input-delay.md):
// plant and controller states as one delay FDE, the applied input the law at the lagged
// state.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "frode/models/adaptive_steps.h"
#include "frode/models/input_delay/loop.h"
#include "frode/solvers/delay.h"
#include "frode/solvers/delay_lagged_states.h"
#include "frode/solvers/solve.h"

namespace frode::input_delay::internal {
namespace {

using Vector1 = Eigen::Matrix<double, 1, 1>;

// The law as a function of (s, Y(s)): Y = (x_1..x_n, controller states).
struct ClosedLoop {
  const InputDelayConfig& config;
  const fogpss::ContinuousController& controller;
  int n;

  // u(s) = U(s, Y); e, sigma, i_omega and e_tilde of the same evaluation when asked.
  double U(double s, const double* y, double* e = nullptr, double* sigma = nullptr, double* i_omega = nullptr,
           double* e_tilde = nullptr) const {
    const Vector1 sg(Composite(config, y, s, 0, e)), dsg(Composite(config, y, s, 1)), om(Omega(config, s));
    Vector1 u;
    Eigen::VectorXd io, et;
    controller.Control(sg, dsg, om, y + n, u, i_omega ? &io : nullptr, e_tilde ? &et : nullptr);
    if (sigma) *sigma = sg[0];
    if (i_omega) *i_omega = io[0];
    if (e_tilde) *e_tilde = et[0];
    return u[0];
  }
  // The input the plant receives at t: U at the lagged state, 0 before the first output
  // arrives (the controller starts at t = 0; the history of u is 0, as in the sampled loop).
  double Applied(double t, double tau, const double* lagged) const { return t - tau < 0.0 ? 0.0 : U(t - tau, lagged); }
  // f of the closed loop at (t, Y) with the applied input v.
  void Rhs(double t, const Eigen::VectorXd& y, double v, Eigen::VectorXd& f) const {
    PlantRhs(config.plant, n, y.data(), v, f.data());
    const Vector1 dsg(Composite(config, y.data(), t, 1)), om(Omega(config, t));
    controller.Rhs(dsg, om, y.data() + n, f.data() + n);
  }
};

Problem Base(const InputDelayConfig& run, const fogpss::ContinuousController& controller, Law law) {
  const int n = run.plant.order, d = n + controller.num_states();
  Problem base;
  base.name = std::string("input-delay loop, ") + ToString(law);
  base.T = run.simulation.T;
  base.alpha.resize(d);
  base.initial_conditions.assign(d, Eigen::VectorXd::Zero(1));
  for (int i = 0; i < d; ++i) base.alpha[i] = i < n ? 1.0 : controller.orders()[i - n];
  base.initial_conditions[0][0] = run.initial.y;
  return base;
}

SolverOptions Options(const InputDelayConfig& run, std::size_t num_steps, HistoryType history,
                      const SimulationProgress& progress, int n) {
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.history = history;
  options.num_steps = num_steps;
  options.nonlinear.jacobian = JacobianType::kFiniteDifference;
  adaptive_steps::Apply(run.simulation, &options);
  options.progress = adaptive_steps::Progress(run.simulation.adaptive, run.simulation.T, progress);
  // Stop a diverging loop where the sampled formulation does (|x| > kDivergenceBound).
  options.observer = [n](std::size_t, double, const Eigen::Ref<const Eigen::VectorXd>& y) {
    return y.head(n).cwiseAbs().maxCoeff() > kDivergenceBound ? ObserverAction::kStop : ObserverAction::kContinue;
  };
  return options;
}

// A diverging loop's implicit steps often fail before |x| reaches kDivergenceBound: with
// |u| ~ 1e5, Newton's absolute tolerance is below the roundoff of f. A failed solve whose
// state has grown kDivergingGrowth-fold over its start keeps the solver's status and says
// first what happened to the loop.
constexpr double kDivergingGrowth = 100.0;

void NameADivergingLoop(const InputDelayConfig& run, const Solution& solution, DelayTrajectory* tr) {
  if (tr->ok() || solution.t.empty()) return;
  const double size = solution.y.col(solution.y.cols() - 1).head(run.plant.order).cwiseAbs().maxCoeff();
  if (!(size > kDivergingGrowth * std::max(1.0, std::abs(run.initial.y)))) return;
  char msg[200];
  std::snprintf(msg, sizeof msg, "the loop diverged: |x| = %.3g at t = %.6g when the solve stopped (tau = %.6g): ",
                size, solution.t.back(), tr->tau);
  tr->message = msg + tr->message;
}

}  // namespace

void SimulateContinuous(const InputDelayConfig& run, std::size_t num_steps, const SimulationProgress& progress,
                        DelayTrajectory* tr) {
  std::string error;
  const auto controller = fogpss::ContinuousController::Create(
      {run.controller.Channel(tr->law)}, {run.actuator.saturation, run.actuator.level}, &error);
  if (!controller) {
    tr->status = SolverStatus::kInvalidInput;
    tr->message = error;
    return;
  }
  const int n = run.plant.order;
  const ClosedLoop loop{run, *controller, n};
  const double tau = tr->tau;
  const SolverOptions options = Options(run, num_steps, tr->history, progress, n);
  std::optional<DelayProblem> delayed;
  Solution solution;
  if (tau > 0.0) {
    delayed.emplace();
    delayed->base = Base(run, *controller, tr->law);
    delayed->lags = {tau};
    Eigen::VectorXd y0(delayed->dimension());
    for (int i = 0; i < y0.size(); ++i) y0[i] = delayed->base.initial_conditions[i][0];
    // Never read by the law (t - tau < 0 applies 0); the initial state keeps phi(t0) = y(t0).
    delayed->history = DelayProblem::ConstantHistory(y0);
    delayed->rhs = [&loop, tau](double t, const Eigen::VectorXd& y, const Eigen::MatrixXd& lagged, Eigen::VectorXd& f) {
      loop.Rhs(t, y, loop.Applied(t, tau, lagged.col(0).data()), f);
    };
    solution = Solve(*delayed, options);
  } else {
    Problem undelayed = Base(run, *controller, tr->law);
    undelayed.rhs = [&loop](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
      loop.Rhs(t, y, loop.U(t, y.data()), f);
    };
    solution = Solve(undelayed, options);
  }
  tr->history = adaptive_steps::RanHistory(tr->history, solution.history);
  tr->status = solution.status;
  tr->message = solution.message;
  if (tr->adaptive) {
    tr->accepted_steps = solution.stats.accepted_steps;
    tr->rejected_steps = solution.stats.rejected_steps;
  }
  // The applied input of each accepted point, from the lagged state interpolated exactly as
  // the solve did (the same LaggedStates, fed the accepted points in order).
  std::optional<LaggedStates> lagged_states;
  if (delayed) lagged_states.emplace(*delayed);
  Eigen::MatrixXd lagged(solution.y.rows(), 1);
  for (std::size_t k = 0; k < solution.t.size(); ++k) {
    const double t = solution.t[k];
    const Eigen::VectorXd y = solution.y.col(static_cast<Eigen::Index>(k));
    double e = 0.0, sigma = 0.0, i_omega = 0.0, e_tilde = 0.0;
    const double u = loop.U(t, y.data(), &e, &sigma, &i_omega, &e_tilde);
    double applied = u;
    if (lagged_states) {
      lagged_states->Evaluate(t, y, lagged);
      lagged_states->Accept(t, y);
      applied = loop.Applied(t, tau, lagged.col(0).data());
    }
    Record(tr, t, y[0], run.reference.Derivative(0, t), e, sigma, e_tilde, i_omega, u, applied);
    if (Diverged(y.data(), n, u, k, t, tau, tr)) return;
  }
  NameADivergingLoop(run, solution, tr);
}

}  // namespace frode::input_delay::internal
