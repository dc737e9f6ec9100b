#include "frode/solvers/adaptive/adaptive_stepper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace frode {
namespace {

// The smallest order: the component whose layer t^alpha is the sharpest.
double SmallestOrder(const Problem& problem) { return problem.alpha.minCoeff(); }

}  // namespace

bool AdaptiveSupported(const Problem& problem, const SolverOptions& options, const Scheme& scheme,
                       std::string* why) {
  std::ostringstream msg;
  const std::size_t d = static_cast<std::size_t>(problem.dimension());
  if (!scheme.SupportsAdaptive())
    msg << "scheme '" << ToString(scheme.type())
        << "' has no adaptive step; use pi2-implicit, pi1-implicit, pi1-explicit, abm or l1";
  else if (problem.is_multi_term())
    msg << "adaptive solves of multi-term equations are not supported; give a step size";
  else if (options.history != HistoryType::kDirect && options.history != HistoryType::kSoe)
    msg << "adaptive solves run with history 'direct', 'soe' or 'auto', not '"
        << ToString(options.history) << "': it needs a uniform mesh (docs/adaptive.md)";
  else if (!options.component_rtol.empty() && options.component_rtol.size() != d)
    msg << "SolverOptions::component_rtol has " << options.component_rtol.size()
        << " entries for a problem with " << d << " components";
  else if (!options.component_atol.empty() && options.component_atol.size() != d)
    msg << "SolverOptions::component_atol has " << options.component_atol.size()
        << " entries for a problem with " << d << " components";
  if (msg.str().empty()) return true;
  if (why) *why = msg.str();
  return false;
}

AdaptiveStepper::AdaptiveStepper(const Problem& problem, const SolverOptions& options,
                                 Scheme& scheme, Mesh* mesh, SolverStats* stats)
    : problem_(problem),
      options_(options),
      scheme_(scheme),
      mesh_(mesh),
      stats_(stats),
      controller_(options, problem.dimension(), scheme.ErrorEstimateOrder(SmallestOrder(problem))),
      estimate_(problem.dimension()) {
  const double span = problem.T - problem.t0;
  h_min_ = options.min_step;
  h_max_ = options.max_step > 0.0 ? options.max_step : 0.1 * span;
}

// The automatic first step, Hairer, Norsett and Wanner's starting-step heuristic (Solving
// ODEs I, Sec. II.4) in the variable s = h^a / Gamma(a + 1) in which y - y0 ~ s f0 is
// linear near t0 (a the smallest order): s0 = 0.01 |y0|_w / |f0|_w, an explicit trial
// y1 = y0 + s0 f0 gives the change d2 = |f(t0 + h0, y1) - f0|_w / s0, and
// s = min(100 s0, (0.01 / max(|f0|_w, d2))^{a/k}) with k the estimate's power of h.
// The controller corrects a poor guess within a few steps (growth <= 2 per step).
StepOutcome AdaptiveStepper::Start(RhsEvaluator& rhs, const Eigen::Ref<const Eigen::VectorXd>& y0_ref) {
  const double span = problem_.T - problem_.t0;
  double h = options_.initial_step;
  if (h == 0.0) {
    const double a = SmallestOrder(problem_);
    const double gamma = std::tgamma(a + 1.0);
    const Eigen::VectorXd y0 = y0_ref;
    Eigen::VectorXd f0, f1;
    if (!rhs.Evaluate(problem_.t0, y0, f0))
      return NonFiniteRhsOutcome(problem_.t0, y0, f0, "first-step choice");
    double d0 = 0.0, d1 = 0.0;
    for (Eigen::Index i = 0; i < y0.size(); ++i) {
      const double w = controller_.Weight(static_cast<int>(i), y0[i]);
      d0 = std::max(d0, std::abs(y0[i]) / w);
      d1 = std::max(d1, std::abs(f0[i]) / w);
    }
    const double s0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    const double h0 = std::min(std::pow(s0 * gamma, 1.0 / a), span);
    const Eigen::VectorXd y1 = y0 + s0 * f0;
    double d2 = 0.0;
    if (rhs.Evaluate(problem_.t0 + h0, y1, f1)) {
      for (Eigen::Index i = 0; i < y0.size(); ++i)
        d2 = std::max(d2, std::abs(f1[i] - f0[i]) / controller_.Weight(static_cast<int>(i), y0[i]) / s0);
    }
    const double k = scheme_.ErrorEstimateOrder(a);
    const double scale = std::max(d1, d2);
    const double s1 = scale <= 1e-15 ? std::max(1e-6, 1e-3 * s0) : std::pow(0.01 / scale, a / k);
    h = std::pow(std::min(100.0 * s0, s1) * gamma, 1.0 / a);
  }
  PlacePoint(1, std::clamp(h, std::max(h_min_, std::numeric_limits<double>::min()), h_max_), false);
  return {};
}

void AdaptiveStepper::PlacePoint(std::size_t n, double h, bool append) {
  const double start = mesh_->t(n - 1);
  const double t = start + 1.1 * h >= problem_.T ? problem_.T : start + h;
  if (append)
    mesh_->AppendPoint(t);
  else
    mesh_->MoveLastPoint(t);
}

StepOutcome AdaptiveStepper::TooSmall(std::size_t n, double h, const std::string& why) const {
  std::ostringstream msg;
  msg.precision(6);
  msg << "step " << n << " (t = " << mesh_->t(n - 1) << ", h = " << h << "): " << why;
  return {SolverStatus::kStepSizeTooSmall, msg.str()};
}

StepOutcome AdaptiveStepper::Step(std::size_t n, Eigen::MatrixXd& values, Result* result) {
  auto y_n = values.col(static_cast<Eigen::Index>(n));
  for (;;) {
    const StepOutcome tried = scheme_.TryStep(n, y_n, estimate_);
    double ratio = 0.0;
    if (tried.status == SolverStatus::kNonlinearSolverFailed) {
      ratio = 0.25;  // as CVODE after a convergence failure
    } else if (!tried.ok()) {
      return tried;
    } else {
      const double err = controller_.ErrorNorm(
          estimate_, values.col(static_cast<Eigen::Index>(n - 1)), y_n);
      if (err <= 1.0 && y_n.allFinite()) {
        ++stats_->accepted_steps;
        scheme_.AcceptStep(n);
        result->last = mesh_->t(n) >= problem_.T;
        if (result->last) return {};
        const double h = std::min(h_max_, mesh_->step(n) * controller_.AcceptedRatio(err));
        if (n >= options_.max_steps) {
          result->limit_reached = true;
          result->limit = TooSmall(n + 1, h, "reached SolverOptions::max_steps = " +
                                                 std::to_string(options_.max_steps) + " before T");
          return {};
        }
        PlacePoint(n + 1, std::max(h, h_min_), true);
        return {};
      }
      ratio = controller_.RejectedRatio(err);
    }
    ++stats_->rejected_steps;
    const double h = mesh_->step(n) * ratio;
    // Below the floor, or below what t_{n-1} + h can resolve (8 ulps of t_{n-1}; near
    // t0 = 0 the layer t^alpha may need steps of 1e-15 and less, which are representable).
    const double start = mesh_->t(n - 1);
    const double floor = std::max(h_min_, 8.0 * std::numeric_limits<double>::epsilon() * std::abs(start));
    if (!(h >= floor) || !(start + h > start)) {
      std::ostringstream why;
      why << "the error test needs a step below the floor " << floor
          << " (SolverOptions::min_step = " << h_min_ << ", or 8 ulps of t)"
          << (tried.ok() ? "" : " (" + tried.message + ")");
      return TooSmall(n, h, why.str());
    }
    PlacePoint(n, h, false);
  }
}

}  // namespace frode
