// `frode solve --output-every K`: only every K-th step and the last reach --out and --json,
// the error at T is unchanged and error_max is taken over the kept points.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

const std::string kHeat =
    "solve --quiet --problem heat --nx 50 --alpha 0.5 --scheme pi2-implicit --history fft "
    "--h 2^-8 --jacobian sparse --json";

TEST(SolveCliOutputEvery, KeepsEveryKthPointAndTheSameFinalValue) {
  const auto dir = ScratchDir("solve-output-every");
  const auto all = RunFrode(kHeat + " --out " + (dir / "all.csv").string());
  const auto some = RunFrode(kHeat + " --output-every 10 --out " + (dir / "some.csv").string());
  ASSERT_EQ(all.exit_code, 0) << all.err;
  ASSERT_EQ(some.exit_code, 0) << some.err;
  const auto ja = nlohmann::json::parse(all.out);
  const auto js = nlohmann::json::parse(some.out);
  EXPECT_EQ(ja["output_every"], 1);
  EXPECT_EQ(js["output_every"], 10);
  EXPECT_EQ(js["y_final"], ja["y_final"]);
  EXPECT_EQ(js["error_final"], ja["error_final"]);
  EXPECT_EQ(js["stats"]["steps"], 256);
  // Over a subset of the same points: never above the full grid's maximum.
  EXPECT_LE(js["error_max"].get<double>(), ja["error_max"].get<double>());
  EXPECT_GE(js["error_max"].get<double>(), js["error_final"].get<double>());
  // header + points 0, 10, ..., 250 and 256
  EXPECT_EQ(CountLines(ReadFile(dir / "some.csv")), 1 + 26 + 1);
  EXPECT_EQ(CountLines(ReadFile(dir / "all.csv")), 1 + 257);
}

TEST(SolveCliOutputEvery, ZeroIsRefusedNamingTheFlag) {
  const auto r = RunFrode(kHeat + " --output-every 0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--output-every"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace frode::testing
