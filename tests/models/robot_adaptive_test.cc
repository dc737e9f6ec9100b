// The robot's continuous formulation with adaptive steps (config.simulation.adaptive): it
// agrees with a fine uniform run to within its tolerance in far fewer steps, and the
// sampled formulation refuses it naming the field.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "frode/models/robot/metrics.h"
#include "frode/models/robot/simulate.h"

namespace frode::robot {
namespace {

// max |e_i(run) - e_i(reference)| over the run's samples, the uniform reference
// interpolated linearly (its step is small enough for that: see the bound below).
double MaxError(const RobotTrajectory& run, const RobotTrajectory& ref) {
  double worst = 0.0;
  for (std::size_t n = 0; n < run.size(); ++n) {
    const double s = run.t[n] / ref.h;
    const std::size_t k = std::min(static_cast<std::size_t>(s), ref.size() - 2);
    const double w = s - static_cast<double>(k);
    for (int i = 0; i < kJoints; ++i) {
      const std::vector<double>& e = ref.joint[i].e;
      worst = std::max(worst, std::abs(run.joint[i].e[n] - ((1.0 - w) * e[k] + w * e[k + 1])));
    }
  }
  return worst;
}

TEST(RobotAdaptive, AgreesWithAFineUniformRunWithinTheTolerance) {
  RobotConfig c;
  c.simulation.T = 1.0;
  c.simulation.history = HistoryType::kFft;
  const RobotTrajectory ref = SimulateRobot(c, Law::kFogpss, Formulation::kContinuous, 6.25e-5, 1.0);
  ASSERT_TRUE(ref.ok()) << ref.message;
  c.simulation.history.reset();
  c.simulation.adaptive = true;
  c.simulation.rtol = 1e-5;
  c.simulation.atol = 1e-5;
  const RobotTrajectory tr = SimulateRobot(c, Law::kFogpss, Formulation::kContinuous, 1e-3, 1.0);
  ASSERT_TRUE(tr.ok()) << tr.message;
  EXPECT_TRUE(tr.adaptive);
  EXPECT_EQ(tr.h, 0.0);
  EXPECT_EQ(tr.history, HistoryType::kSoe);  // auto with adaptive
  EXPECT_EQ(tr.accepted_steps + 1, tr.size());
  EXPECT_DOUBLE_EQ(tr.t.back(), 1.0);
  // |e(0)| = 0.5 rad at most; 10 rtol of it allows the global accumulation of the local
  // errors, not a controller that ignores the tolerance. The reference's own error and its
  // interpolation (h^2 |e''| / 8 ~ 5e-10 |e''|) are far below.
  EXPECT_LT(MaxError(tr, ref), 10.0 * c.simulation.rtol * 0.5);
  // h = 1e-3 takes 1000 steps. The robot has no sharp layer like the automobile's (its
  // error starts at 0.3 rad and decays at ~10/s). The controller bounds the global error
  // (docs/adaptive.md, "Error control") without counting that damping, so it now takes
  // more steps than the uniform mesh here:
  // 2,310 step attempts at rtol = atol = 1e-5 (746 + 4 at atol 1e-8 with the former
  // per-step control), asserted below 3,000.
  EXPECT_LT(tr.accepted_steps + tr.rejected_steps, 3000u)
      << tr.accepted_steps << " accepted, " << tr.rejected_steps << " rejected";
  // The metrics on the non-uniform mesh, against the uniform run's.
  const RobotTheorem theorem = ComputeRobotTheorem(c, Law::kFogpss);
  const RobotMetrics ma = ComputeMetrics(tr, c, theorem), mu = ComputeMetrics(ref, c, theorem);
  for (int i = 0; i < kJoints; ++i) {
    // A window maximum over coarser samples: measured 1.3e-4 below the uniform one's.
    EXPECT_NEAR(ma.joint[i].steady_error, mu.joint[i].steady_error, 5e-4);
    EXPECT_NEAR(ma.joint[i].peak_torque, mu.joint[i].peak_torque, 1e-3 * mu.joint[i].peak_torque);
    EXPECT_NEAR(ma.joint[i].rms_torque, mu.joint[i].rms_torque, 2e-2 * mu.joint[i].rms_torque);
  }
}

TEST(RobotAdaptive, TheSampledFormulationRefusesAdaptiveNamingTheField) {
  RobotConfig c;
  c.simulation.adaptive = true;
  const RobotTrajectory tr = SimulateRobot(c, Law::kPss, Formulation::kSampled, 1e-3, 1.0);
  EXPECT_EQ(tr.status, SolverStatus::kInvalidInput);
  EXPECT_NE(tr.message.find("simulation.adaptive: the sampled formulation is a digital controller"),
            std::string::npos)
      << tr.message;
  c.simulation.atol = 0.0;
  EXPECT_NE(SimulateRobot(c, Law::kPss, Formulation::kContinuous, 1e-3, 1.0).message.find("simulation.atol"),
            std::string::npos);
}

}  // namespace
}  // namespace frode::robot
