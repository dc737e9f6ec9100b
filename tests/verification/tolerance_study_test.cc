// The tolerance study of adaptive solves (verification/tolerance_study.h): measured on
// relaxation, its slope and ratio rules on rows with known errors, and its input checks.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "frode/verification/problem_catalog.h"
#include "frode/verification/tolerance_study.h"

namespace frode {
namespace {

const CatalogProblem& Relaxation() {
  static const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  return problem;
}

// pi2-implicit on D^0.5 y = -y, T = 1, rtol = atol = 1e-4 .. 1e-7 (~0.1 s). Measured
// (docs/adaptive.md, "Tolerance study"): error_max / rtol 0.67, 1.6, 3.3, 5.9, local
// slopes 0.62, 0.69, 0.74 and a fitted slope of 0.69 of log(error_max) against
// log(rtol). The controller bounds the error per step (docs/adaptive.md), so N ~ tol^(-1/k)
// steps of error ~tol each predict a global slope of 1 - 1/k = 0.6 with k = a + 2 = 2.5;
// the band [0.55, 1.1] holds that prediction, the measurement and ideal proportionality,
// and excludes a controller that ignores the tolerance (slope 0) or overshoots it (> 1).
TEST(ToleranceStudy, RelaxationErrorsFollowTheTolerance) {
  ToleranceStudyOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.rtol = {1e-4, 1e-5, 1e-6, 1e-7};
  std::string why;
  ASSERT_TRUE(ValidateToleranceStudyOptions(Relaxation(), options, &why)) << why;
  ASSERT_TRUE(AdaptiveAccepted(Relaxation(), options, &why)) << why;
  int calls = 0;
  const ToleranceStudy study =
      RunToleranceStudy(Relaxation(), options, [&](const ToleranceRow&, int index, int total) {
        EXPECT_EQ(index, calls++);
        EXPECT_EQ(total, 4);
      });
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(study.scheme, "pi2-implicit");
  EXPECT_EQ(study.history, "direct");
  ASSERT_EQ(study.rows.size(), 4u);
  EXPECT_TRUE(study.all_succeeded);
  for (std::size_t i = 0; i < study.rows.size(); ++i) {
    const ToleranceRow& row = study.rows[i];
    EXPECT_EQ(row.status, SolverStatus::kSuccess) << row.message;
    EXPECT_EQ(row.atol, row.rtol);  // atol empty: atol = rtol
    EXPECT_LE(row.error_final, row.error_max);
    EXPECT_NEAR(row.ratio, row.error_max / row.rtol, 1e-12 * row.ratio);
    EXPECT_TRUE(row.within) << row.ratio;
    EXPECT_GT(row.h_max, row.h_min);
    if (i == 0) continue;
    const ToleranceRow& coarse = study.rows[i - 1];
    EXPECT_LT(row.error_max, coarse.error_max / 2) << "rtol " << row.rtol;
    EXPECT_LT(row.error_final, coarse.error_final / 2) << "rtol " << row.rtol;
    EXPECT_GT(row.accepted_steps, coarse.accepted_steps);
    EXPECT_GT(row.slope, 0.5);
    EXPECT_LT(row.slope, 1.1);
  }
  EXPECT_GT(study.slope_max, 0.55);
  EXPECT_LT(study.slope_max, 1.1);
  EXPECT_GT(study.slope_final, 0.55);
  EXPECT_LT(study.slope_final, 1.1);
  EXPECT_EQ(study.verdict, ToleranceVerdict::kWithin);
  EXPECT_GE(study.ratio_min, 0.1);
  EXPECT_LE(study.ratio_max, 10.0);
}

// Rows with error_max = c rtol^p: the fitted slope is p, the ratio band decides.
ToleranceStudy SyntheticStudy(double c, double p) {
  ToleranceStudy study;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    ToleranceRow row;
    row.rtol = row.atol = tol;
    row.error_max = c * std::pow(tol, p);
    row.error_final = 0.5 * row.error_max;
    row.ratio = row.error_max / tol;
    study.rows.push_back(row);
  }
  return study;
}

TEST(ToleranceStudy, SlopeAndRatioRules) {
  ToleranceStudyOptions options;
  ToleranceStudy proportional = SyntheticStudy(3.0, 1.0);
  FitTolerances(Relaxation(), options, &proportional);
  EXPECT_NEAR(proportional.slope_max, 1.0, 1e-12);
  EXPECT_NEAR(proportional.slope_final, 1.0, 1e-12);
  EXPECT_NEAR(proportional.rows[1].slope, 1.0, 1e-12);
  EXPECT_EQ(proportional.rows[0].slope, 0.0);
  EXPECT_NEAR(proportional.ratio_max, 3.0, 1e-12);
  EXPECT_EQ(proportional.verdict, ToleranceVerdict::kWithin);

  // error = rtol^0.75: the ratio grows to 1e-8^-0.25 = 100 at the tightest tolerance.
  ToleranceStudy lagging = SyntheticStudy(1.0, 0.75);
  FitTolerances(Relaxation(), options, &lagging);
  EXPECT_NEAR(lagging.slope_max, 0.75, 1e-12);
  EXPECT_TRUE(lagging.rows[0].within);
  EXPECT_FALSE(lagging.rows[2].within);
  EXPECT_EQ(lagging.verdict, ToleranceVerdict::kOutside);
  EXPECT_NEAR(lagging.ratio_max, 100.0, 1e-9);
  options.ratio_limit = 200.0;
  FitTolerances(Relaxation(), options, &lagging);
  EXPECT_EQ(lagging.verdict, ToleranceVerdict::kWithin);

  // Far below the tolerance is outside too: a controller that wastes steps.
  ToleranceStudy wasteful = SyntheticStudy(0.01, 1.0);
  FitTolerances(Relaxation(), ToleranceStudyOptions(), &wasteful);
  EXPECT_EQ(wasteful.verdict, ToleranceVerdict::kOutside);

  // A failed row leaves its neighbours' local slopes undefined, the rest is fitted.
  ToleranceStudy failed = SyntheticStudy(3.0, 1.0);
  failed.rows[1].status = SolverStatus::kStepSizeTooSmall;
  failed.rows[1].error_max = failed.rows[1].error_final = failed.rows[1].ratio =
      std::numeric_limits<double>::quiet_NaN();
  FitTolerances(Relaxation(), ToleranceStudyOptions(), &failed);
  EXPECT_FALSE(failed.all_succeeded);
  EXPECT_EQ(failed.rows[2].slope, 0.0);
  EXPECT_NEAR(failed.slope_max, 1.0, 1e-12);
  EXPECT_EQ(failed.verdict, ToleranceVerdict::kWithin);
  for (ToleranceRow& row : failed.rows) row.status = SolverStatus::kNonFiniteSolution;
  FitTolerances(Relaxation(), ToleranceStudyOptions(), &failed);
  EXPECT_EQ(failed.verdict, ToleranceVerdict::kNoRows);
  EXPECT_TRUE(std::isnan(failed.slope_max));
}

TEST(ToleranceStudy, BadInputNamesTheField) {
  std::string error;
  ToleranceStudyOptions options;
  options.rtol = {1e-4, 0.0};
  EXPECT_FALSE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
  EXPECT_NE(error.find("rtol[1] = 0"), std::string::npos) << error;
  options.rtol = {1e-4, -1e-6};
  EXPECT_FALSE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
  EXPECT_NE(error.find("rtol[1] = -1e-06"), std::string::npos) << error;
  options.rtol = {};
  EXPECT_FALSE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  options.rtol = {1e-4, 1e-5, 1e-6};
  options.atol = {1e-8, 1e-9};
  EXPECT_FALSE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
  EXPECT_NE(error.find("atol has 2 values for 3"), std::string::npos) << error;
  options.atol = {-1.0};
  EXPECT_FALSE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
  EXPECT_NE(error.find("atol[0] = -1"), std::string::npos) << error;
  options.atol = {};
  options.ratio_limit = 1.0;
  EXPECT_FALSE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
  EXPECT_NE(error.find("ratio_limit"), std::string::npos) << error;
  options.ratio_limit = 10.0;
  CatalogProblem no_exact = Relaxation();
  no_exact.exact = nullptr;
  EXPECT_FALSE(ValidateToleranceStudyOptions(no_exact, options, &error));
  EXPECT_NE(error.find("no exact solution"), std::string::npos) << error;
  EXPECT_TRUE(ValidateToleranceStudyOptions(Relaxation(), options, &error));
}

// The flmm-* schemes have no adaptive step: the refusal names the scheme.
TEST(ToleranceStudy, SchemeWithoutAdaptiveStepsIsRefusedByName) {
  for (SchemeType type : {SchemeType::kFlmmBdf2}) {
    ToleranceStudyOptions options;
    options.scheme = type;
    std::string why;
    EXPECT_FALSE(AdaptiveAccepted(Relaxation(), options, &why));
    EXPECT_NE(why.find(std::string("'") + ToString(type) + "'"), std::string::npos) << why;
    EXPECT_NE(why.find("adaptive"), std::string::npos) << why;
  }
  ToleranceStudyOptions fft;
  fft.history = HistoryType::kFft;
  std::string why;
  EXPECT_FALSE(AdaptiveAccepted(Relaxation(), fft, &why));
  EXPECT_NE(why.find("fft"), std::string::npos) << why;
}

}  // namespace
}  // namespace frode
