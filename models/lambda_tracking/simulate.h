#ifndef FRODE_MODELS_LAMBDA_TRACKING_SIMULATE_H_
#define FRODE_MODELS_LAMBDA_TRACKING_SIMULATE_H_

// One run of the lambda-tracking loop (config.h has the equations), in continuous time:
// u = -k e is an explicit function of the state, so the closed loop is the multi-order
// Caputo system y = (y, z, k) of orders (1, 1, alpha), solved by frode::Solve with the
// config's scheme (abm by default).
//
// The switch. f(e, lambda) vanishes inside the band, so the right-hand side of k is
// piecewise: the Ilchmann rate (|e| - lambda)|e| is continuous across |e| = lambda (only its
// derivative jumps), the quadratic rate |e|^2 jumps by lambda^2. The steps are not aligned
// with the switches; what that costs is measured (docs/lambda-tracking.md, the tests): with
// the continuous rate the scheme keeps its order across a switch (abm at alpha = 0.8:
// observed 1.7, about 1 + alpha), with the jump the error depends on where the switch falls
// inside its step and is O(h) at best. Switch times are reported (located by linear
// interpolation of |e| - lambda between samples).
//
// Adaptive steps (config.simulation.adaptive; docs/lambda-tracking.md): the same system on
// error-controlled steps, the samples t the accepted mesh. The controller meets each
// switch by shrinking the step there (the rejections are counted), so no switch is
// stepped over with a jump the estimate did not see.
//
// Thread-safe (no global state).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "frode/models/lambda_tracking/config.h"
#include "frode/solvers/status.h"

namespace frode::lambda_tracking {

struct LambdaTrajectory {
  SolverStatus status = SolverStatus::kInternalError;
  std::string message;
  double alpha = 1.0;
  double h = 0.0;  // the uniform step; 0 for an adaptive run (t is its mesh)
  double seconds = 0.0;
  // The history the solve ran with (Solution::history) and, for an adaptive run, the steps
  // that passed the error test and those retried smaller (a uniform run: N and 0).
  HistoryType history = HistoryType::kDirect;
  bool adaptive = false;
  std::size_t accepted_steps = 0, rejected_steps = 0;
  std::vector<double> t, y, y_r, z, e, k, u, rate;  // rate = f(e, lambda) of (14)
  std::vector<double> switch_times;                 // where |e| crosses lambda
  bool ok() const { return status == SolverStatus::kSuccess; }
  std::size_t size() const { return t.size(); }
};

using SimulationProgress = std::function<void(std::size_t step, std::size_t num_steps)>;

// Never throws: invalid input comes back as kInvalidInput naming the field.
LambdaTrajectory SimulateLambdaTracking(const LambdaTrackingConfig& config, double alpha, double h, double T,
                                        const SimulationProgress& progress = {});
LambdaTrajectory SimulateLambdaTracking(const LambdaTrackingConfig& config, const SimulationProgress& progress = {});

}  // namespace frode::lambda_tracking

#endif  // FRODE_MODELS_LAMBDA_TRACKING_SIMULATE_H_
