// `frode verify` as a reviewer would run it: the JSON contract of issue 6, the files in
// --out, the expected-vs-observed flag, cross-checks, one-line errors and partial results
// kept when a solve fails.
#include <cctype>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

TEST(VerifyCli, JsonContract) {
  const auto r = RunFrode(
      "verify --problem relaxation --scheme abm,pi2-implicit --alpha 0.5,0.8 --kmin 5 --kmax 9 "
      "--json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 4u);
  for (const auto& run : j["runs"]) {
    ASSERT_TRUE(run.contains("scheme"));
    ASSERT_TRUE(run["alpha"].is_number());
    ASSERT_EQ(run["rows"].size(), 5u);
    for (int i = 0; i < 5; ++i) {
      const auto& row = run["rows"][i];
      EXPECT_DOUBLE_EQ(row["h"].get<double>(), std::ldexp(1.0, -(5 + i)));
      EXPECT_GT(row["error"].get<double>(), 0.0);
      EXPECT_EQ(row["status"], "success");
      if (i == 0) EXPECT_TRUE(row["order"].is_null());
      else EXPECT_TRUE(row["order"].is_number());
    }
    // Both schemes have order 1 + alpha on this singular solution.
    const double alpha = run["alpha"].get<double>();
    EXPECT_NEAR(run["expected_order"].get<double>(), 1.0 + alpha, 1e-12);
    EXPECT_NEAR(run["fitted_order"].get<double>(), 1.0 + alpha, 0.1) << run.dump();
    EXPECT_EQ(run["verdict"], "ok");
  }
  EXPECT_EQ(j["runs"][0]["scheme"], "abm");
  EXPECT_EQ(j["runs"][0]["alpha"], 0.5);
}

TEST(VerifyCli, TableFilesAndPlot) {
  const auto dir = ScratchDir("verify-out");
  const auto r = RunFrode("verify --problem polynomial --scheme pi1-implicit,flmm-bdf2 --alpha 0.5 "
                          "--kmin 4 --kmax 8 --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The terminal table: each row, the expected order beside the fitted one, the verdict.
  EXPECT_NE(r.out.find("expected order 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("expected order 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2^-8"), std::string::npos);
  EXPECT_NE(r.out.find("fitted order"), std::string::npos);
  EXPECT_EQ(r.out.find("MISMATCH"), std::string::npos) << r.out;
  // CSV: a header and one line per (run, h).
  const std::string csv = ReadFile(dir / "verify.csv");
  EXPECT_EQ(CountLines(csv), 1 + 2 * 5) << csv;
  EXPECT_EQ(csv.rfind("problem,scheme,history,alpha,k,h,", 0), 0u);
  const auto j = nlohmann::json::parse(ReadFile(dir / "verify.json"));
  EXPECT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(CountLines(ReadFile(dir / "runs" / "flmm-bdf2-direct-alpha0.5.csv")), 1 + 5);
  const std::string png = ReadFile(dir / "error-alpha0.5.png");
  ASSERT_GT(png.size(), 8u) << r.err;
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // The gnuplot script draws one line per scheme and a reference slope per expected order.
  const std::string gp = ReadFile(dir / "error-alpha0.5.png.gp");
  EXPECT_NE(gp.find("slope 1 (expected)"), std::string::npos) << gp;
  EXPECT_NE(gp.find("slope 2 (expected)"), std::string::npos) << gp;
  std::filesystem::remove_all(dir);
}

TEST(VerifyCli, FlagsAnObservedOrderThatDiffersFromTheExpectedOne) {
  // FLMMs at alpha = 0.3 on relaxation: the error at T changes sign near h = 2^-13.5, which
  // inflates the observed order over 2^-9..2^-12 to about 2.4 (docs/schemes.md).
  const std::string args =
      "verify --problem relaxation --scheme flmm-bdf2 --alpha 0.3 --kmin 9 --kmax 12 --quiet";
  const auto r = RunFrode(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("MISMATCH"), std::string::npos) << r.out;
  const auto strict = RunFrode(args + " --fail-on-mismatch");
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_NE(strict.err.find("flagged"), std::string::npos) << strict.err;
}

TEST(VerifyCli, FailedSolveKeepsTheRowsAndNamesStepAndTime) {
  // ABM is explicit: on D^0.6 y = -1e4 y it blows up at these h.
  const auto dir = ScratchDir("verify-fail");
  const auto r = RunFrode("verify --problem stiff --alpha 0.6 --scheme abm,pi2-implicit --kmin 6 "
                          "--kmax 8 --json --quiet --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("step "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(t = "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 2u);
  int failed = 0;
  for (const auto& row : j["runs"][0]["rows"]) failed += row["status"] != "success";
  EXPECT_GT(failed, 0);
  for (const auto& row : j["runs"][1]["rows"]) EXPECT_EQ(row["status"], "success");
  EXPECT_EQ(CountLines(ReadFile(dir / "verify.csv")), 1 + 2 * 3);
  std::filesystem::remove_all(dir);
}

TEST(VerifyCli, CrossCheckComparesSchemesHistoriesAndTheRationalRoute) {
  const auto r = RunFrode("verify --problem relaxation --alpha 0.6 --scheme pi2-implicit,flmm-bdf2 "
                          "--kmin 7 --kmax 9 --cross-check --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["cross_check"].size(), 1u);
  const auto& c = j["cross_check"][0];
  EXPECT_EQ(c["k"], 9);
  EXPECT_TRUE(c["all_agree"].get<bool>());
  int scheme_pairs = 0, history_pairs = 0;
  for (const auto& p : c["pairs"]) {
    (p["kind"] == "history" ? history_pairs : scheme_pairs)++;
    EXPECT_LE(p["difference_final"].get<double>(), p["bound"].get<double>() + 1e-300) << p.dump();
  }
  EXPECT_GT(scheme_pairs, 0);
  EXPECT_GT(history_pairs, 0);  // direct vs fft (and soe where built) for each scheme
  ASSERT_TRUE(c.contains("rational"));
  const auto& rational = c["rational"];
  EXPECT_EQ(rational["method"], "oustaloup");
  EXPECT_EQ(rational["status"], "success") << rational.dump();
  EXPECT_GT(rational["frequency_error"].get<double>(), 0.0);
  // The approximation's own error at T is far above the schemes' (h = 2^-9) but small.
  EXPECT_LT(rational["error_final"].get<double>(), 1e-2);
  EXPECT_TRUE(rational["largest_difference_final"].is_number());

  const auto text = RunFrode("verify --problem relaxation --alpha 0.6 --scheme pi2-implicit,flmm-bdf2 "
                             "--kmin 7 --kmax 9 --cross-check --quiet --rational none");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("largest difference between schemes at T"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("all agree"), std::string::npos);
  EXPECT_EQ(text.out.find("rational ("), std::string::npos);
}

struct BadInput {
  const char* args;
  const char* cause;  // a fragment the one-line message must contain
};

// Exit 2, one line on stderr containing `cause`, no abort.
void ExpectUsageError(const std::string& args, const char* cause) {
  const auto r = RunFrode(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(cause), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("terminate"), std::string::npos);
}

std::string BadInputName(const ::testing::TestParamInfo<BadInput>& info) {
  std::string name = std::to_string(info.index) + "_";
  for (const char* c = info.param.args; *c && name.size() < 60; ++c)
    name += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
  return name;
}

class VerifyCliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(VerifyCliBadInput, ExitsTwoWithOneLineNamingTheCause) {
  ExpectUsageError(std::string("verify --quiet --kmax 6 ") + GetParam().args, GetParam().cause);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, VerifyCliBadInput,
    ::testing::Values(BadInput{"--problem nosuch", "unknown problem 'nosuch'"},
                      BadInput{"--scheme rk4", "unknown scheme 'rk4'"},
                      BadInput{"--history fast", "unknown history strategy 'fast'"},
                      BadInput{"--alpha 2.5", "out of range"},
                      BadInput{"--alpha 0.5,x", "'x' is not a number"},
                      BadInput{"--kmin 8", "kmin = 8 is greater than kmax = 6"},
                      BadInput{"--kmin -1", "[0, 30]"},
                      BadInput{"--scheme l1 --alpha 1.5", "needs orders 0 < alpha <= 1"},
                      BadInput{"--problem bagley-torvik --scheme abm", "multi-term"},
                      BadInput{"--problem bagley-torvik --alpha 0.5", "fixed orders"},
                      BadInput{"--problem multi-order --alpha 0.5", "two orders"},
                      BadInput{"--cross-check --rational pade", "unknown method 'pade'"},
                      BadInput{"--cross-check --rational-band 1", "LOW,HIGH"},
                      BadInput{"--fit-rows 1", "--fit-rows: Value 1 not in range 2 to 1000"}),
    BadInputName);

// --adaptive: the tolerance study replaces the h study (docs/adaptive.md, "Tolerance
// study"). pi2-implicit on relaxation alpha = 0.5 and 0.8 over rtol 1e-4 .. 1e-6 (~0.1 s of
// solves; abm would take seconds: its estimate makes it expensive under tight tolerances).
TEST(VerifyCli, AdaptiveToleranceStudyWritesTableCsvJsonAndPlots) {
  const auto dir = ScratchDir("verify-adaptive");
  const auto r = RunFrode("verify --adaptive --problem relaxation --scheme pi2-implicit --alpha 0.5,0.8 "
                          "--rtol 1e-4,1e-5,1e-6 --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tolerance study"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("slope of log(error) against log(rtol)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.00e-06"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("fitted order"), std::string::npos) << r.out;  // not the h study
  const std::string csv = ReadFile(dir / "verify.csv");
  EXPECT_EQ(CountLines(csv), 1 + 2 * 3) << csv;
  EXPECT_EQ(csv.rfind("problem,scheme,history,alpha,rtol,atol,accepted_steps,rejected_steps,", 0), 0u);
  const auto j = nlohmann::json::parse(ReadFile(dir / "verify.json"));
  EXPECT_EQ(j["study"], "tolerance");
  EXPECT_EQ(j["atol"], "rtol");
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const auto& run : j["runs"]) {
    ASSERT_EQ(run["rows"].size(), 3u);
    double previous = INFINITY;
    for (const auto& row : run["rows"]) {
      EXPECT_EQ(row["status"], "success");
      EXPECT_EQ(row["atol"].get<double>(), row["rtol"].get<double>());
      EXPECT_GT(row["accepted_steps"].get<int>(), 0);
      EXPECT_TRUE(row["rejected_steps"].is_number_unsigned());
      const double e = row["error_max"].get<double>();
      EXPECT_LT(e, previous) << run["scheme"];
      EXPECT_NEAR(row["ratio"].get<double>(), e / row["rtol"].get<double>(), 1e-9 * e);
      previous = e;
    }
    EXPECT_GT(run["slope_max"].get<double>(), 0.55) << run.dump();
    EXPECT_LT(run["slope_max"].get<double>(), 1.1) << run.dump();
    EXPECT_EQ(run["verdict"], "ok") << run.dump();
    EXPECT_EQ(run["scheme"], "pi2-implicit");
  }
  EXPECT_EQ(j["runs"][0]["alpha"], 0.5);
  EXPECT_EQ(j["runs"][1]["alpha"], 0.8);
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / "pi2-implicit-direct-adaptive-alpha0.5.csv"));
  for (const char* png : {"tolerance-alpha0.5.png", "work-alpha0.5.png", "tolerance-alpha0.8.png"})
    EXPECT_EQ(ReadFile(dir / png).substr(1, 3), "PNG") << png;
  // The tolerance plot has the line error = rtol and the band edges.
  const std::string gp = ReadFile(dir / "tolerance-alpha0.5.png.gp");
  EXPECT_NE(gp.find("title 'error = rtol'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("10*x with lines"), std::string::npos) << gp;
  std::filesystem::remove_all(dir);
}

// --ratio-limit and --fail-on-mismatch: a band no run meets is flagged, exit 1, every row kept.
TEST(VerifyCli, AdaptiveFlagsARunOutsideTheRatioBand) {
  const auto r = RunFrode("verify --adaptive --scheme pi2-implicit --rtol 1e-5,1e-6 --atol 1e-12 "
                          "--ratio-limit 1.01 --fail-on-mismatch --json --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("1 run(s) flagged"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["runs"][0]["verdict"], "OUTSIDE");
  EXPECT_EQ(j["runs"][0]["rows"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["rows"][1]["atol"].get<double>(), 1e-12);
}

class VerifyCliAdaptiveBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(VerifyCliAdaptiveBadInput, ExitsTwoWithOneLineNamingTheCause) {
  ExpectUsageError(std::string("verify --quiet ") + GetParam().args, GetParam().cause);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, VerifyCliAdaptiveBadInput,
    ::testing::Values(
        BadInput{"--adaptive --scheme pi2-implicit --rtol 1e-4,0", "rtol[1] = 0 is outside [1e-14, 1)"},
        BadInput{"--adaptive --scheme pi2-implicit --rtol 1e-4,-1e-6", "rtol[1] = -1e-06"},
        BadInput{"--adaptive --scheme pi2-implicit --rtol 1e-4,x", "--rtol: "},
        BadInput{"--adaptive --scheme pi2-implicit --rtol 1e-4,1e-5 --atol 0", "atol[0] = 0"},
        BadInput{"--adaptive --scheme pi2-implicit --rtol 1e-4,1e-5,1e-6 --atol 1e-8,1e-9",
                 "atol has 2 values for 3"},
        BadInput{"--adaptive --scheme flmm-bdf2 --rtol 1e-4", "scheme 'flmm-bdf2' needs a uniform mesh"},
        BadInput{"--adaptive --scheme abm --history fft --rtol 1e-4", "'fft'"},
        BadInput{"--adaptive --kmax 6", "--kmax belongs to the h study"},
        BadInput{"--adaptive --cross-check", "--cross-check belongs to the h study"},
        BadInput{"--rtol 1e-4,1e-5", "--rtol applies to the tolerance study: add --adaptive"},
        BadInput{"--adaptive --ratio-limit 1", "--ratio-limit"},
        BadInput{"--adaptive --scheme pi2-implicit --problem-file " FRODE_SOURCE_DIR
                 "/examples/problems/brusselator.yaml", "has no exact solution"}),
    BadInputName);

}  // namespace
}  // namespace frode::testing
