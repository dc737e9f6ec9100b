// `frode solve` without --out stores only the points it reports (t_0 and t_N, or the last
// computed step of a failed run) and, on grids above 2^21 values, folds error_max during
// the solve (cli/grid_error.h, StoreOnlyReportedPoints, issue 21): everything it prints is
// what the run that stores every point (--out) prints, error_max to the last bit, and the
// library's plan holds no trajectory.
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

const std::string kHeatProblem =
    "--problem heat --nx 200 --alpha 0.5 --scheme pi2-implicit --h 2^-8 --jacobian sparse";
const std::string kHeat = kHeatProblem + " --history fft";

// The JSON without its timings, which are the only fields two runs may differ in.
nlohmann::json WithoutTimes(const std::string& out) {
  nlohmann::json j = nlohmann::json::parse(out);
  for (const char* field : {"seconds", "seconds_history", "seconds_rhs"}) j["stats"].erase(field);
  return j;
}

// The fold of error_max during the solve, which frode solve uses without --out on grids
// above 2^21 values, forced on the small grids of these tests.
const std::string kFold = " --error-max-fold-from 0";

// Runs `args` with --out (every point stored), without it (a small grid: every point
// stored, or only the last with --no-error-max) and without it with the fold forced (only
// the last point stored), and expects the same exit code and JSON from all three.
void ExpectSameWithAndWithoutOut(const std::string& args, int exit_code) {
  const auto dir = ScratchDir("solve-storage");
  const std::string csv = (dir / "out.csv").string();
  const auto stored = RunFrode("solve " + args + " --json --quiet --out " + csv);
  ASSERT_EQ(stored.exit_code, exit_code) << args << "\n" << stored.err;
  const nlohmann::json s = WithoutTimes(stored.out);
  for (const std::string& flags : {std::string(), kFold}) {
    const auto r = RunFrode("solve " + args + flags + " --json --quiet");
    ASSERT_EQ(r.exit_code, exit_code) << args << flags << "\n" << r.err;
    const nlohmann::json t = WithoutTimes(r.out);
    ASSERT_TRUE(t.contains("error_max")) << args;
    // error_max bit for bit (EXPECT_EQ on doubles is exact), then every other field.
    EXPECT_EQ(t["error_max"].get<double>(), s["error_max"].get<double>()) << args << flags;
    EXPECT_EQ(t, s) << args << flags;
    // A failure names the same number of kept points; only --out's file differs.
    EXPECT_EQ(r.err, std::regex_replace(stored.err, std::regex(" in " + csv), "")) << args << flags;
  }
}

TEST(SolveCliStorage, HeatPrintsTheSameWithoutOut) {
  ExpectSameWithAndWithoutOut(kHeat, 0);
  ExpectSameWithAndWithoutOut(kHeat + " --output-every 3 --error-max-thread off", 0);
  // A graded mesh (fft needs a uniform one).
  ExpectSameWithAndWithoutOut(kHeatProblem + " --history direct --grading 2 --output-every 2", 0);
}

// An oscillating E_1.7 (zeros of E, the certified fallbacks that make an evaluator's
// history matter, problem_catalog.h) over 12 288 steps: three pieces of the grid (4096
// points each for one component), two with --output-every 3, folded during the solve.
TEST(SolveCliStorage, ScalarOverSeveralPiecesIsTheSameWithoutOut) {
  const std::string relaxation =
      "--problem relaxation --alpha 1.7 --lambda -20 --dy0 0.5 --scheme pi2-implicit "
      "--history fft --h 2^-12 --error-max-thread off";
  ExpectSameWithAndWithoutOut(relaxation + " --T 3", 0);
  ExpectSameWithAndWithoutOut(relaxation + " --T 3 --output-every 3", 0);
  // t_N off the stride of 7 (11 878 steps).
  ExpectSameWithAndWithoutOut(relaxation + " --T 2.9 --output-every 7", 0);
}

// A run that fails mid-way keeps and reports its last computed step and its error_max over
// the steps before, exit 1, the same without --out; a refused run (nothing computed) too.
TEST(SolveCliStorage, FailedAndRefusedRunsReportTheSameWithoutOut) {
  // ABM outside its stability region: unstable after a few steps (solve_cli_test.cc).
  const std::string unstable = "--alpha 0.6 --lambda -20 --h 0.1 --T 50";
  ExpectSameWithAndWithoutOut(unstable, 1);
  ExpectSameWithAndWithoutOut(unstable + " --output-every 3", 1);
  const auto r = RunFrode("solve " + unstable + " --json --quiet");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unstable");
  EXPECT_GT(j["failed_step"].get<int>(), 1);
  EXPECT_GT(j["error_max"].get<double>(), 0.0);
  EXPECT_NE(r.err.find(std::to_string(j["failed_step"].get<int>()) + " points kept"), std::string::npos)
      << r.err;
  const auto refused = RunFrode("solve " + kHeat + " --json --quiet --max-work 1e3");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(nlohmann::json::parse(refused.out)["status"], "work_limit_exceeded");
}

// A problem file whose f is NaN past t = 0.5, with an "exact" solution whose distance to
// y peaks at t ~ 0.39, on 2^14 steps: it fails at step 8193 with the points 0..8192 kept,
// after both pieces of 4096 points before the last were folded during the solve (with
// t_N = 1 evaluated first, which a point-by-point exact solution does not mind; problem
// files' are not thread-safe, so this is the serial path).
TEST(SolveCliStorage, FailureAfterFoldedPiecesReportsTheSameWithoutOut) {
  const auto dir = ScratchDir("solve-storage-file");
  const std::string file = (dir / "edge.yaml").string();
  std::ofstream(file) << "states:\n  - {name: q, order: 0.5, initial: 1, rhs: \"-q*sqrt(0.5 - t)\", "
                         "exact: \"1 + t*sin(20*t)\"}\ntime: {T: 1}\ndefaults: {h: 2^-14, history: fft}\n";
  ExpectSameWithAndWithoutOut("--problem-file " + file, 1);
  ExpectSameWithAndWithoutOut("--problem-file " + file + " --output-every 5", 1);
  const auto j = nlohmann::json::parse(RunFrode("solve --problem-file " + file + " --json --quiet").out);
  EXPECT_EQ(j["failed_step"], 8193);
  EXPECT_GT(j["error_max"].get<double>(), 10 * j["error_final"].get<double>());  // not the last point's
}

// The bytes the library's plan needs, in MiB, from its refusal at --memory-limit 1:
// "about 1.51 MiB (...)" or "about 870 KiB (...)".
double PlannedMiB(const std::string& args) {
  const auto r = RunFrode("solve " + args + " --quiet --memory-limit 1");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  std::smatch m;
  EXPECT_TRUE(std::regex_search(r.err, m, std::regex("about ([0-9.]+) (KiB|MiB)"))) << r.err;
  if (m.empty()) return 0.0;
  const double value = std::strtod(m[1].str().c_str(), nullptr);
  return m[2].str() == "KiB" ? value / 1024.0 : value;
}

// Without --out and with the fold (or no grid error) the solve is planned without y:
// 257 x 200 doubles (0.39 MiB) less, all but the 5 columns kept (t_0, t_N and the
// scratch), and it runs under a memory limit that refuses the run storing every point. A
// small grid's error by default keeps y and its pass after the solve.
TEST(SolveCliStorage, WithoutOutTheTrajectoryIsNotStored) {
  const auto dir = ScratchDir("solve-storage-memory");
  const std::string out = " --out " + (dir / "out.csv").string();
  const double stored = PlannedMiB(kHeat + out);
  const double y_mib = 257.0 * 200.0 * 8.0 / (1 << 20);
  const double kept_mib = 5.0 * 200.0 * 8.0 / (1 << 20);
  EXPECT_NEAR(stored - PlannedMiB(kHeat + kFold), y_mib - kept_mib, 0.011) << stored;
  EXPECT_NEAR(stored - PlannedMiB(kHeat + " --no-error-max"), y_mib - kept_mib, 0.011) << stored;
  EXPECT_EQ(PlannedMiB(kHeat), stored);
  const std::string limit = " --memory-limit " + std::to_string((stored - y_mib / 2) * (1 << 20));
  const auto fits = RunFrode("solve " + kHeat + kFold + limit + " --json --quiet");
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
  const auto refused = RunFrode("solve " + kHeat + limit + out + " --json --quiet");
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(nlohmann::json::parse(refused.out)["status"], "insufficient_memory");
  EXPECT_EQ(RunFrode("solve " + kHeat + limit + " --quiet --no-error-max").exit_code, 0);
}

// By default the fold starts above 2^21 values: heat with nx = 600 and 2^12 steps (4097 x
// 600 = 2.46e6 values) is planned without y (18.7 MiB), nx = 500 (2.05e6) with it.
TEST(SolveCliStorage, LargeGridsAreFoldedByDefault) {
  const auto dir = ScratchDir("solve-storage-large");
  const std::string out = " --out " + (dir / "out.csv").string();
  const std::string heat = "--problem heat --alpha 0.5 --scheme pi2-implicit --history fft --h 2^-12 "
                           "--jacobian sparse --nx ";
  EXPECT_NEAR(PlannedMiB(heat + "600" + out) - PlannedMiB(heat + "600"), 4092.0 * 600 * 8 / (1 << 20), 0.11);
  EXPECT_EQ(PlannedMiB(heat + "500" + out), PlannedMiB(heat + "500"));
}

// The text output prints the same lines without --out (its timings and "wrote" aside).
TEST(SolveCliStorage, TextOutputIsTheSameWithoutOut) {
  const auto dir = ScratchDir("solve-storage-text");
  const auto stored = RunFrode("solve " + kHeat + " --quiet --out " + (dir / "out.csv").string());
  const auto streamed = RunFrode("solve " + kHeat + kFold + " --quiet");
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  ASSERT_EQ(streamed.exit_code, 0) << streamed.err;
  const std::regex varying("(stats|wrote) .*\n");
  EXPECT_EQ(std::regex_replace(streamed.out, varying, ""), std::regex_replace(stored.out, varying, ""));
  EXPECT_NE(streamed.out.find("max over grid"), std::string::npos) << streamed.out;
}

}  // namespace
}  // namespace frode::testing
