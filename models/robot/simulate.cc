#include "frode/models/robot/simulate.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "frode/models/adaptive_steps.h"
#include "frode/solvers/solve.h"

namespace frode::robot {
namespace {

// The arm's RK4 substeps with u held are at most this long.
constexpr double kPlantSubstep = 1e-3;
// |q| or |q'| above this: the loop has left any physical motion (an unstable sampled loop
// grows geometrically and gets here quickly).
constexpr double kDivergenceBound = 1e4;

struct State {
  Vector2 q, dq;
};

// The run's fixed parts: the arm at the run's payload, the reference and omega.
struct Loop {
  const RobotConfig& config;
  Arm arm;
  Vector2 Reference(double t) const {
    return Vector2(config.reference[0].Value(t), config.reference[1].Value(t));
  }
  Vector2 ReferenceRate(double t) const {
    return Vector2(config.reference[0].Derivative(t), config.reference[1].Derivative(t));
  }
  Eigen::Vector2d Omega(double t) const {
    return Eigen::Vector2d(config.measurement.Omega(0, t), config.measurement.Omega(1, t));
  }
  // One sample of the trajectory.
  void Record(double t, const State& s, const Eigen::VectorXd& i_omega,
              const Eigen::VectorXd& e_tilde, const Eigen::VectorXd& u,
              RobotTrajectory& tr) const {
    const Vector2 qd = Reference(t), dqd = ReferenceRate(t);
    tr.t.push_back(t);
    for (int i = 0; i < kJoints; ++i) {
      JointSeries& j = tr.joint[i];
      j.q.push_back(s.q[i]);
      j.q_d.push_back(qd[i]);
      j.e.push_back(qd[i] - s.q[i]);
      j.de.push_back(dqd[i] - s.dq[i]);
      j.e_tilde.push_back(e_tilde[i]);
      j.i_omega.push_back(i_omega[i]);
      j.u.push_back(u[i]);
    }
    const Vector2 p = arm.EndEffector(s.q), pd = arm.EndEffector(qd);
    tr.x.push_back(p[0]);
    tr.y.push_back(p[1]);
    tr.x_d.push_back(pd[0]);
    tr.y_d.push_back(pd[1]);
  }
};

// State at t + h with u held: classical RK4 in substeps of at most kPlantSubstep.
State Advance(const Arm& arm, const State& s, double h, const Vector2& u) {
  const int m = std::max(1, static_cast<int>(std::ceil(h / kPlantSubstep - 1e-9)));
  const double k = h / m;
  State x = s;
  for (int i = 0; i < m; ++i) {
    const Vector2 k1q = x.dq, k1v = arm.Acceleration(x.q, x.dq, u);
    const Vector2 k2q = x.dq + 0.5 * k * k1v, k2v = arm.Acceleration(x.q + 0.5 * k * k1q, k2q, u);
    const Vector2 k3q = x.dq + 0.5 * k * k2v, k3v = arm.Acceleration(x.q + 0.5 * k * k2q, k3q, u);
    const Vector2 k4q = x.dq + k * k3v, k4v = arm.Acceleration(x.q + k * k3q, k4q, u);
    x.q += k / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    x.dq += k / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  return x;
}

void Reserve(RobotTrajectory& tr, std::size_t n) {
  tr.t.reserve(n);
  for (JointSeries& j : tr.joint)
    for (std::vector<double>* v : {&j.q, &j.q_d, &j.e, &j.de, &j.e_tilde, &j.i_omega, &j.u})
      v->reserve(n);
  for (std::vector<double>* v : {&tr.x, &tr.y, &tr.x_d, &tr.y_d}) v->reserve(n);
}

fogpss::Actuator ActuatorOf(const RobotConfig& c) {
  return {c.actuator.saturation, c.actuator.level};
}

void SimulateSampled(const Loop& loop, std::size_t num_steps, double T,
                     const SimulationProgress& progress, RobotTrajectory& tr) {
  const RobotConfig& config = loop.config;
  fogpss::SampledControllerOptions options;
  options.channels = Channels(config, tr.law);
  options.actuator = ActuatorOf(config);
  options.step = tr.h;
  options.capacity = num_steps + 1;
  options.history = tr.history;
  options.rule = config.measurement.rule;
  std::string error;
  auto controller = fogpss::SampledController::Create(options, &error);
  if (!controller) {
    tr.status = IsAvailable(tr.history) ? SolverStatus::kInvalidInput : SolverStatus::kUnavailable;
    tr.message = error;
    return;
  }
  Reserve(tr, num_steps + 1);
  State s{Vector2(config.initial.q[0], config.initial.q[1]),
          Vector2(config.initial.dq[0], config.initial.dq[1])};
  fogpss::ControllerSample sample;
  tr.status = SolverStatus::kSuccess;
  for (std::size_t n = 0; n <= num_steps; ++n) {
    const double t = n == num_steps ? T : static_cast<double>(n) * tr.h;
    controller->Step(loop.Reference(t) - s.q, loop.Omega(t), &sample);
    loop.Record(t, s, sample.i_omega, sample.e_tilde, sample.u, tr);
    if (!sample.u.allFinite() || !(s.q.cwiseAbs().maxCoeff() <= kDivergenceBound) ||
        !(s.dq.cwiseAbs().maxCoeff() <= kDivergenceBound)) {
      char msg[200];
      std::snprintf(msg, sizeof msg,
                    "the sampled loop diverged at step %zu (t = %.6g): |q| = %.3g, |q'| = %.3g "
                    "(h = %.6g may exceed the loop's stability limit)",
                    n, t, s.q.cwiseAbs().maxCoeff(), s.dq.cwiseAbs().maxCoeff(), tr.h);
      tr.status = SolverStatus::kNonFiniteSolution;
      tr.message = msg;
      return;
    }
    if (n < num_steps) s = Advance(loop.arm, s, tr.h, Vector2(sample.u[0], sample.u[1]));
    if (progress && (n % 4096 == 0 || n == num_steps)) progress(n, num_steps);
  }
}

void SimulateContinuous(const Loop& loop, std::size_t num_steps, double T,
                        const SimulationProgress& progress, RobotTrajectory& tr) {
  const RobotConfig& config = loop.config;
  std::string error;
  const auto controller =
      fogpss::ContinuousController::Create(Channels(config, tr.law), ActuatorOf(config), &error);
  if (!controller) {
    tr.status = SolverStatus::kInvalidInput;
    tr.message = error;
    return;
  }
  // y = (q1, q2, q1', q2', controller states).
  const int d = 2 * kJoints + controller->num_states();
  Problem problem;
  problem.name = std::string("robot manipulator, ") + ToString(tr.law);
  problem.T = T;
  problem.alpha.resize(d);
  problem.initial_conditions.resize(d);
  for (int i = 0; i < d; ++i) {
    problem.alpha[i] = i < 2 * kJoints ? 1.0 : controller->orders()[i - 2 * kJoints];
    problem.initial_conditions[i] = Eigen::VectorXd::Zero(1);
  }
  for (int i = 0; i < kJoints; ++i) {
    problem.initial_conditions[i][0] = config.initial.q[i];
    problem.initial_conditions[kJoints + i][0] = config.initial.dq[i];
  }
  const auto control = [&loop, &controller](double t, const Eigen::VectorXd& y, Vector2* u,
                                            Eigen::VectorXd* i_omega, Eigen::VectorXd* e_tilde) {
    const Vector2 q = y.head<2>(), dq = y.segment<2>(2);
    const Vector2 e = loop.Reference(t) - q, de = loop.ReferenceRate(t) - dq;
    controller->Control(e, de, loop.Omega(t), y.data() + 2 * kJoints, *u, i_omega, e_tilde);
    return de;
  };
  problem.rhs = [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
    Vector2 u;
    const Vector2 de = control(t, y, &u, nullptr, nullptr);
    f.head<2>() = y.segment<2>(2);
    f.segment<2>(2) = loop.arm.Acceleration(y.head<2>(), y.segment<2>(2), u);
    controller->Rhs(de, loop.Omega(t), y.data() + 2 * kJoints, f.data() + 2 * kJoints);
  };
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.history = tr.history;
  options.num_steps = num_steps;
  options.nonlinear.jacobian = JacobianType::kFiniteDifference;
  adaptive_steps::Apply(config.simulation, &options);
  options.progress = adaptive_steps::Progress(tr.adaptive, T, progress);
  const Solution solution = Solve(problem, options);
  tr.history = adaptive_steps::RanHistory(tr.history, solution.history);
  tr.status = solution.status;
  tr.message = solution.message;
  tr.accepted_steps = solution.stats.accepted_steps;
  tr.rejected_steps = solution.stats.rejected_steps;
  Reserve(tr, solution.t.size());
  Eigen::VectorXd i_omega, e_tilde;
  for (std::size_t n = 0; n < solution.t.size(); ++n) {
    const double t = solution.t[n];
    const Eigen::VectorXd y = solution.y.col(static_cast<Eigen::Index>(n));
    Vector2 u;
    control(t, y, &u, &i_omega, &e_tilde);
    loop.Record(t, State{y.head<2>(), y.segment<2>(2)}, i_omega, e_tilde, u, tr);
  }
}

}  // namespace

std::vector<fogpss::Channel> Channels(const RobotConfig& config, Law law) {
  std::vector<fogpss::Channel> channels(kJoints);
  const ControllerConfig& k = config.controller;
  for (int i = 0; i < kJoints; ++i) {
    fogpss::Channel& c = channels[i];
    if (law == Law::kPss) {
      c.alpha = 1.0;
      c.delta = k.pss.rho[i];
      c.gain = k.pss.b[i];
    } else {
      c.alpha = k.fogpss.alpha;
      c.delta = k.fogpss.delta[i];
      c.gain = k.fogpss.beta_bar[i];
    }
  }
  return channels;
}

std::size_t NumSteps(double h, double T) {
  Problem grid;
  grid.T = T;
  SolverOptions step;
  step.step_size = h;
  return frode::NumSteps(grid, step);
}

RobotTrajectory SimulateRobot(const RobotConfig& config, Law law, Formulation formulation,
                              double h, double T, const SimulationProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  RobotConfig run = config;
  run.controller.law = law;
  run.simulation.formulation = formulation;
  run.simulation.h = h;
  run.simulation.T = T;
  RobotTrajectory tr;
  tr.law = law;
  tr.formulation = formulation;
  tr.payload = config.payload.mass;
  std::string error;
  if (!run.IsValid(&error)) {
    tr.status = SolverStatus::kInvalidInput;
    tr.message = error;
    return tr;
  }
  tr.adaptive = run.simulation.adaptive;
  tr.history = adaptive_steps::RequestedHistory(run.simulation, run.history());
  const std::size_t num_steps = NumSteps(h, T);
  tr.h = tr.adaptive ? 0.0 : T / static_cast<double>(num_steps);
  const Loop loop{run, Arm(run.arm, run.payload.mass)};
  if (formulation == Formulation::kSampled) SimulateSampled(loop, num_steps, T, progress, tr);
  else SimulateContinuous(loop, num_steps, T, progress, tr);
  if (!tr.adaptive) tr.accepted_steps = tr.t.empty() ? 0 : tr.t.size() - 1;
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return tr;
}

RobotTrajectory SimulateRobot(const RobotConfig& config, const SimulationProgress& progress) {
  return SimulateRobot(config, config.controller.law, config.simulation.formulation,
                       config.simulation.h, config.simulation.T, progress);
}

}  // namespace frode::robot
