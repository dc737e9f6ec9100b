// The lambda-tracker's tuning problem (tuning/lambda_tracking_tuning.h): the box is the
// theory's admissible set, the config's gains round-trip, bad options are refused, and a
// short run lowers the objective.
#include "frode/tuning/lambda_tracking_tuning.h"

#include <gtest/gtest.h>

#include <cmath>

namespace frode::tuning {
namespace {

TEST(LambdaTrackingTuning, TheBoxIsAdmissibleAndTheConfigRoundTrips) {
  std::string error;
  const auto p = LambdaTrackingTuningProblem::Create(lambda_tracking::LambdaTrackingConfig{}, {}, &error);
  ASSERT_TRUE(p.has_value()) << error;
  for (double lg : {p->Lower(0), p->Upper(0)})
    for (double k0 : {p->Lower(1), p->Upper(1)}) {
      const auto c = p->ConfigAt({lg, k0});
      EXPECT_GT(c.adaptation.gain, 0.0);
      EXPECT_TRUE(c.IsValid(&error)) << error;
      EXPECT_GT(p->ConstraintMarginAt({lg, k0}), 0.0);
    }
  EXPECT_NEAR(p->ConfigAt(p->ConfigPoint()).adaptation.gain, 1000.0, 1e-9);
  LambdaTrackingTuningOptions bad;
  bad.b_factors = {1.0, -1.0};
  EXPECT_FALSE(LambdaTrackingTuningProblem::Create(lambda_tracking::LambdaTrackingConfig{}, bad, &error).has_value());
  EXPECT_NE(error.find("tuning.b_factors: must be > 0"), std::string::npos) << error;
}

TEST(LambdaTrackingTuning, AnAdaptiveConfigIsTunedOnTheUniformGrid) {
  // The residuals are one per uniform sample, so the tuning runs on its own h (as it takes
  // its own T): a config's simulation.adaptive does not reach the runs.
  lambda_tracking::LambdaTrackingConfig c;
  c.simulation.adaptive = true;
  std::string error;
  const auto p = LambdaTrackingTuningProblem::Create(c, {}, &error);
  ASSERT_TRUE(p.has_value()) << error;
  EXPECT_FALSE(p->ConfigAt(p->ConfigPoint()).simulation.adaptive);
}

TEST(LambdaTrackingTuning, ShortRunLowersTheObjective) {
  LambdaTrackingTuningOptions o;
  o.T = 5.0;
  o.ceres.max_iterations = 2;
  o.ceres.grid_starts = 0;
  std::string error;
  const auto p = LambdaTrackingTuningProblem::Create(lambda_tracking::LambdaTrackingConfig{}, o, &error);
  ASSERT_TRUE(p.has_value()) << error;
  const ModelTuningResult r = TuneModel(*p, p->ConfigPoint(), p->options().ceres);
  EXPECT_LT(r.objective_final, r.objective_initial);
  EXPECT_EQ(r.diverged_at_tuned, 0);
}

}  // namespace
}  // namespace frode::tuning
