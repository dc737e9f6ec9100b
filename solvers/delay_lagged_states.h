#ifndef FRODE_SOLVERS_DELAY_LAGGED_STATES_H_
#define FRODE_SOLVERS_DELAY_LAGGED_STATES_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "frode/solvers/delay.h"

namespace frode {

// The lagged states y(t - tau_j) of one delay solve (internal; docs/delay.md).
//
// It keeps the accepted mesh points (t_m, y_m) that a future lagged time can reach and,
// beyond the last accepted point, the provisional points: the latest value f was called
// with at each later time. These are the unknowns a step is solving for (y_n of an
// implicit step, the ABM predictor, the FLMM starting block's y_1..y_s), so a lag shorter
// than the step makes the lagged value a function of the current iterate, which Newton
// then solves consistently. A call at time t discards the provisional points at t and
// beyond (an older iterate's), so the points always come from one iterate in time order.
//
// Lagged values at s = t - tau_j >= t0 are Lagrange interpolants through the
// kDelayInterpolationPoints points nearest to s (s in the middle interval where possible),
// all at or after t0; before t0 they are phi(s). The points may lie on any mesh (the
// weights are computed from their times), so adaptive solves use them as they are.
//
// single_step: every call past the last accepted point belongs to the one step being
// computed (adaptive solves: each try evaluates f at its own t_n only), so a call discards
// every provisional point, also those before t: the first-step heuristic's trial point and
// a rejected try's, which are not iterates of the step now solved.
class LaggedStates {
 public:
  // problem must be valid and outlive this object.
  explicit LaggedStates(const DelayProblem& problem, bool single_step = false);

  // lagged (d x k) = y(t - tau_j) for f or a Jacobian called at (t, y); records (t, y) as
  // the provisional point at t when t lies past the last accepted point. Throws a
  // CallbackError when phi throws, resizes its vector or returns a non-finite value.
  void Evaluate(double t, const Eigen::VectorXd& y, Eigen::MatrixXd& lagged);

  // The solve accepted y at t (the observer's call); points no future lag can reach are
  // dropped, so the storage is about max tau / h + kDelayInterpolationPoints points.
  void Accept(double t, const Eigen::Ref<const Eigen::VectorXd>& y);

  // Points held (accepted and provisional), for the memory test.
  std::size_t num_points() const { return times_.size() - first_; }

 private:
  void History(double s, Eigen::Ref<Eigen::VectorXd> out);
  void Interpolate(double s, Eigen::Ref<Eigen::VectorXd> out) const;
  // Drops provisional points at times >= t (> t when inclusive is false).
  void DropProvisionalFrom(double t, bool inclusive);
  void PushPoint(double t, const Eigen::Ref<const Eigen::VectorXd>& y);
  double last_accepted_time() const { return times_[accepted_end_ - 1]; }

  const DelayProblem& problem_;
  const bool single_step_;
  const int d_;
  const double t0_;
  const double max_lag_;
  // Points [first_, size): accepted [first_, accepted_end_), provisional after; values_
  // holds d entries per point, point m at values_[m * d].
  std::vector<double> times_;
  std::vector<double> values_;
  std::size_t first_ = 0;
  std::size_t accepted_end_ = 0;
  Eigen::VectorXd phi_;
  std::vector<double> saved_times_;   // provisional points kept across Accept
  std::vector<double> saved_values_;
};

}  // namespace frode

#endif  // FRODE_SOLVERS_DELAY_LAGGED_STATES_H_
