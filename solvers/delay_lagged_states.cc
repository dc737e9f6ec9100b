#include "frode/solvers/delay_lagged_states.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "frode/solvers/rhs_evaluator.h"

namespace frode {
namespace {

// The stencil puts s in its middle interval: kHalf points at or before s.
constexpr std::size_t kPoints = kDelayInterpolationPoints;
constexpr std::size_t kHalf = kPoints / 2;

}  // namespace

LaggedStates::LaggedStates(const DelayProblem& problem, bool single_step)
    : problem_(problem),
      single_step_(single_step),
      d_(problem.dimension()),
      t0_(problem.base.t0),
      max_lag_(problem.max_lag()),
      phi_(problem.dimension()) {
  Eigen::VectorXd y0(d_);
  for (int i = 0; i < d_; ++i) y0[i] = problem.base.initial_conditions[i][0];
  PushPoint(t0_, y0);
  accepted_end_ = 1;
}

void LaggedStates::PushPoint(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  times_.push_back(t);
  values_.insert(values_.end(), y.data(), y.data() + d_);
}

void LaggedStates::DropProvisionalFrom(double t, bool inclusive) {
  while (times_.size() > accepted_end_ &&
         (times_.back() > t || (inclusive && times_.back() == t))) {
    times_.pop_back();
    values_.resize(values_.size() - static_cast<std::size_t>(d_));
  }
}

void LaggedStates::Evaluate(double t, const Eigen::VectorXd& y, Eigen::MatrixXd& lagged) {
  const int k = static_cast<int>(problem_.lags.size());
  if (lagged.rows() != d_ || lagged.cols() != k) lagged.resize(d_, k);
  if (t > last_accepted_time()) {
    DropProvisionalFrom(single_step_ ? -std::numeric_limits<double>::infinity() : t, /*inclusive=*/true);
    PushPoint(t, y);
  }
  for (int j = 0; j < k; ++j) {
    const double s = t - problem_.lags[static_cast<std::size_t>(j)];
    if (s < t0_) {
      History(s, lagged.col(j));
    } else {
      Interpolate(s, lagged.col(j));
    }
  }
}

void LaggedStates::Accept(double t, const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (t <= last_accepted_time()) return;  // y(t0), seen again by the observer at n = 0
  // The provisional points past t (an FLMM starting block's later steps) stay provisional.
  saved_times_.clear();
  saved_values_.clear();
  for (std::size_t m = accepted_end_; m < times_.size(); ++m) {
    if (times_[m] <= t) continue;
    saved_times_.push_back(times_[m]);
    const double* v = &values_[m * static_cast<std::size_t>(d_)];
    saved_values_.insert(saved_values_.end(), v, v + d_);
  }
  DropProvisionalFrom(-std::numeric_limits<double>::infinity(), /*inclusive=*/true);
  PushPoint(t, y);
  accepted_end_ = times_.size();
  for (std::size_t m = 0; m < saved_times_.size(); ++m)
    PushPoint(saved_times_[m],
              Eigen::Map<const Eigen::VectorXd>(&saved_values_[m * static_cast<std::size_t>(d_)], d_));

  // Every later call is at a time >= t, so its lagged times are >= t - max tau: keep kHalf
  // points at or before that, for the stencil of the earliest of them.
  const double earliest = t - max_lag_;
  while (first_ + kHalf < accepted_end_ && times_[first_ + kHalf] <= earliest) ++first_;
  if (first_ >= 1024 && 2 * first_ >= times_.size()) {
    times_.erase(times_.begin(), times_.begin() + static_cast<std::ptrdiff_t>(first_));
    values_.erase(values_.begin(),
                  values_.begin() + static_cast<std::ptrdiff_t>(first_ * static_cast<std::size_t>(d_)));
    accepted_end_ -= first_;
    first_ = 0;
  }
}

void LaggedStates::History(double s, Eigen::Ref<Eigen::VectorXd> out) {
  const char* name = "the history function phi";
  if (phi_.size() != d_) phi_.resize(d_);
  GuardCallback(name, s, [&] { problem_.history(s, phi_); });
  if (phi_.size() != d_)
    throw CallbackError(name, s, "it resized y to " + std::to_string(phi_.size()) +
                                     " entries; the problem has " + std::to_string(d_));
  for (int i = 0; i < d_; ++i)
    if (!std::isfinite(phi_[i]))
      throw CallbackError(name, s, "it returned a non-finite value in component " +
                                       std::to_string(i));
  out = phi_;
}

void LaggedStates::Interpolate(double s, Eigen::Ref<Eigen::VectorXd> out) const {
  const auto begin = times_.begin() + static_cast<std::ptrdiff_t>(first_);
  const std::size_t size = times_.size();
  // k: the last point at or before s.
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(begin, times_.end(), s) - times_.begin());
  if (k == first_ || s > times_.back())
    throw std::logic_error("lagged time " + std::to_string(s) + " outside the points kept [" +
                           std::to_string(times_[first_]) + ", " + std::to_string(times_.back()) +
                           "]");
  const std::size_t points = std::min(kPoints, size - first_);
  const std::size_t below = k - 1;  // index of the last point <= s
  std::size_t start = below >= first_ + (kHalf - 1) ? below - (kHalf - 1) : first_;
  start = std::min(start, size - points);
  out.setZero();
  for (std::size_t m = start; m < start + points; ++m) {
    double weight = 1.0;
    for (std::size_t l = start; l < start + points; ++l)
      if (l != m) weight *= (s - times_[l]) / (times_[m] - times_[l]);
    out += weight * Eigen::Map<const Eigen::VectorXd>(&values_[m * static_cast<std::size_t>(d_)], d_);
  }
}

}  // namespace frode
