// `frode solve --scheme l1 --adaptive` (docs/adaptive.md, "l1 on adaptive meshes" and
// "History of adaptive solves"): it runs, `auto` resolves to soe, orders above 1 are refused.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

TEST(AdaptiveL1Cli, SolveRunsWithSoeUnderAuto) {
  const auto r = RunFrode(
      "solve --problem relaxation --alpha 0.5 --lambda -1 --scheme l1 --T 10 "
      "--adaptive --rtol 1e-5 --atol 1e-5 --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["history"], "auto");
  EXPECT_EQ(j["history_used"], "soe");
  EXPECT_DOUBLE_EQ(j["t_final"].get<double>(), 10.0);
  EXPECT_EQ(j["stats"]["accepted_steps"], j["stats"]["steps"]);
  EXPECT_GT(j["stats"]["accepted_steps"].get<int>(), 100);
  EXPECT_LT(j["stats"]["accepted_steps"].get<int>(), 2000);
  EXPECT_LT(j["error_final"].get<double>(), 1e-3);
  EXPECT_NE(j["mesh"].get<std::string>().find("adaptive, rtol 1e-05"), std::string::npos);

  const auto text = RunFrode(
      "solve --problem relaxation --alpha 0.5 --scheme l1 --T 1 --adaptive --rtol 1e-4 --quiet");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("history auto (soe)"), std::string::npos) << text.out;
}

TEST(AdaptiveL1Cli, OrdersAboveOneAreRefused) {
  const auto r = RunFrode("solve --problem relaxation --alpha 1.5 --scheme l1 --T 1 --adaptive");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find("scheme 'l1' needs orders 0 < alpha <= 1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace frode::testing
