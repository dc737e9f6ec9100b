// `frode solve --problem-file` and `frode verify --problem-file` (issue 14), run as a user
// would: the file's defaults, the catalog's results from its file, self-convergence without
// an exact solution, cross-checks, and bad input with exit code 2 / run-time failures with 1.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

std::string Example(const std::string& name) {
  return std::string(FRODE_SOURCE_DIR) + "/examples/problems/" + name;
}

std::string WriteFile(const std::filesystem::path& dir, const std::string& name,
                      const std::string& text) {
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(ProblemFileCli, SolveTakesTheFileDefaultsAndMeasuresTheError) {
  const CommandResult r = RunFrode("solve --problem-file " + Example("bagley-torvik.yaml") +
                                   " --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scheme"], "pi2-implicit");  // defaults: {scheme: pi2-implicit, h: 2^-8}
  EXPECT_DOUBLE_EQ(j["h"].get<double>(), 1.0 / 256);
  EXPECT_EQ(j["problem"], "bagley-torvik");
  EXPECT_LT(j["error_final"].get<double>(), 1e-4);
  // A flag given on the command line wins over the file's default.
  const CommandResult h = RunFrode("solve --problem-file " + Example("bagley-torvik.yaml") +
                                   " --h 2^-5 --scheme pi1-implicit --json --quiet");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_EQ(nlohmann::json::parse(h.out)["scheme"], "pi1-implicit");
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(h.out)["h"].get<double>(), 1.0 / 32);
}

TEST(ProblemFileCli, SolveReproducesTheCatalogProblem) {
  const CommandResult file = RunFrode("solve --problem-file " + Example("polynomial.yaml") +
                                      " --param alpha=0.7 --scheme pi2-implicit --h 2^-6 --json --quiet");
  const CommandResult catalog =
      RunFrode("solve --problem polynomial --alpha 0.7 --scheme pi2-implicit --h 2^-6 --json --quiet");
  ASSERT_EQ(file.exit_code, 0) << file.err;
  ASSERT_EQ(catalog.exit_code, 0) << catalog.err;
  const auto a = nlohmann::json::parse(file.out), b = nlohmann::json::parse(catalog.out);
  EXPECT_NEAR(a["y_final"][0].get<double>(), b["y_final"][0].get<double>(), 1e-12);
  EXPECT_NEAR(a["error_final"].get<double>(), b["error_final"].get<double>(), 1e-12);
}

// Each process lays out its address space anew (ASLR), and GiNaC's term order follows it:
// before the tape ordered terms by name, the Brusselator's y_final changed in its last
// bits between runs (2 of 8 runs at h = 2^-10 with history direct).
TEST(ProblemFileCli, SolveGivesTheSameBitsInEveryProcess) {
  std::set<std::string> finals;
  for (int run = 0; run < 6; ++run) {
    const CommandResult r = RunFrode("solve --problem-file " + Example("brusselator.yaml") +
                                     " --h 2^-7 --history direct --no-error-max --json --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    finals.insert(nlohmann::json::parse(r.out)["y_final"].dump());
  }
  EXPECT_EQ(finals.size(), 1u) << "y_final differs between processes";
}

TEST(ProblemFileCli, SolveWithoutAnExactSolutionSaysSo) {
  const CommandResult r = RunFrode("solve --problem-file " + Example("brusselator.yaml") +
                                   " --T 1 --h 2^-6 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("error     none: the problem file has no exact solution"), std::string::npos)
      << r.out;
}

TEST(ProblemFileCli, VerifyAgainstTheExactSolutionMatchesTheCatalogRows) {
  const std::string common = " --scheme pi2-implicit --kmin 3 --kmax 6 --json --quiet";
  const CommandResult file = RunFrode("verify --problem-file " + Example("diethelm.yaml") + common);
  const CommandResult catalog = RunFrode("verify --problem diethelm --alpha 0.5" + common);
  ASSERT_EQ(file.exit_code, 0) << file.err;
  ASSERT_EQ(catalog.exit_code, 0) << catalog.err;
  const auto a = nlohmann::json::parse(file.out), b = nlohmann::json::parse(catalog.out);
  EXPECT_EQ(a["reference"], "exact");
  EXPECT_EQ(a["regularity"], b["regularity"]);  // from the declared exponents
  EXPECT_EQ(a["runs"][0]["expected_order"], b["runs"][0]["expected_order"]);
  ASSERT_EQ(a["runs"][0]["rows"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const double ea = a["runs"][0]["rows"][i]["error_final"], eb = b["runs"][0]["rows"][i]["error_final"];
    EXPECT_NEAR(ea, eb, 1e-12 * std::max(1.0, eb)) << "row " << i;
  }
}

TEST(ProblemFileCli, VerifyWithoutAnExactSolutionUsesSelfConvergence) {
  const auto dir = ScratchDir("problem-file-verify");
  const CommandResult r = RunFrode("verify --problem-file " + Example("brusselator.yaml") +
                                   " --T 1 --kmin 4 --kmax 7 --quiet --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("self-convergence differences"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(ReadFile(dir / "verify.json"));
  EXPECT_EQ(j["reference"], "self-convergence");
  EXPECT_TRUE(j["self_convergence"].get<bool>());
  EXPECT_EQ(j["state_names"], nlohmann::json({"x", "y"}));
  const auto& rows = j["runs"][0]["rows"];
  ASSERT_EQ(rows.size(), 4u);
  // pi2-implicit: order 1 + min alpha = 1.7 for the (undeclared, so singular) solution,
  // observed from h, h/2, h/4.
  EXPECT_DOUBLE_EQ(j["runs"][0]["expected_order"].get<double>(), 1.7);
  EXPECT_NEAR(rows[3]["order"].get<double>(), 1.7, 0.15);
  EXPECT_TRUE(std::filesystem::exists(dir / "verify.csv"));
}

TEST(ProblemFileCli, CrossCheckRunsOnAProblemFile) {
  const CommandResult r = RunFrode("verify --problem-file " + Example("relaxation.yaml") +
                                   " --cross-check --scheme abm,pi2-implicit --kmin 4 --kmax 6 "
                                   "--rational none --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("cross_check"));
  EXPECT_GE(j["cross_check"][0]["entries"].size(), 2u);
}

TEST(ProblemFileCli, BadInputExitsTwoNamingFileKeyAndColumn) {
  const auto dir = ScratchDir("problem-file-bad");
  const std::string bad = WriteFile(dir, "bad.yaml",
                                    "states:\n  - {name: y, order: 0.5, initial: 1, rhs: \"y + * 2\"}\n"
                                    "time: {T: 1}\n");
  const CommandResult r = RunFrode("solve --problem-file " + bad + " --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml: line 2: states[0].rhs, column 5: syntax error"), std::string::npos) << r.err;
  const CommandResult param = RunFrode("solve --problem-file " + Example("relaxation.yaml") + " --param q=1");
  EXPECT_EQ(param.exit_code, 2);
  EXPECT_NE(param.err.find("no such parameter (declared: alpha, lambda, y0)"), std::string::npos) << param.err;
  const CommandResult alpha = RunFrode("verify --problem-file " + Example("relaxation.yaml") + " --alpha 0.3");
  EXPECT_EQ(alpha.exit_code, 2);
  EXPECT_NE(alpha.err.find("use --param NAME=VALUE"), std::string::npos) << alpha.err;
  const CommandResult missing = RunFrode("solve --problem-file " + (dir / "none.yaml").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.yaml: cannot be read"), std::string::npos) << missing.err;
}

TEST(ProblemFileCli, RunTimeDivisionByZeroExitsOneNamingTheStateAndKeepsThePoints) {
  const auto dir = ScratchDir("problem-file-zero");
  const std::string file = WriteFile(
      dir, "zero.yaml",
      "states:\n  - {name: q, order: 0.5, initial: 1, rhs: \"q/(t - 0.5)\"}\ntime: {T: 1}\n"
      "defaults: {h: 2^-3, history: direct}\n");
  const std::string csv = (dir / "out.csv").string();
  const CommandResult r = RunFrode("solve --problem-file " + file + " --quiet --out " + csv);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("t = 0.5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("f[0] is the rhs of state 'q': q/(t - 0.5)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 points kept"), std::string::npos) << r.err;
  EXPECT_EQ(CountLines(ReadFile(csv)), 5);  // header + t_0 .. t_3
}


// A file with lagged states (docs/problem-files.md, "Delay equations") is solved by
// `frode solve` through solvers/delay.h with any scheme and history; `frode verify` refuses
// it with exit code 2 rather than solving a different problem.
TEST(ProblemFileCli, SolveTakesADelayFileAndVerifyRefusesIt) {
  for (const char* flags : {"", " --scheme abm --history soe --h 2^-7", " --scheme l1 --T 0.5"}) {
    const std::string file = std::string(flags).find("l1") == std::string::npos
                                 ? Example("delay-manufactured.yaml")
                                 : Example("hutchinson.yaml");
    const CommandResult r = RunFrode("solve --problem-file " + file + flags + " --json --quiet");
    ASSERT_EQ(r.exit_code, 0) << flags << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "success") << flags;
    // Measured: 2.4e-5 with the file's pi2-implicit at h = 2^-8, 6.3e-4 with abm at 2^-7.
    if (file.find("manufactured") != std::string::npos) {
      EXPECT_LT(j["error_final"].get<double>(), 2e-3) << flags;
    }
  }
  const CommandResult v = RunFrode("verify --problem-file " + Example("hutchinson.yaml") + " --quiet");
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_NE(v.err.find("the file has lagged states (a delay equation); frode verify does not "
                       "take delay problems yet, frode solve does"),
            std::string::npos)
      << v.err;
  const auto dir = ScratchDir("problem-file-delay");
  const std::string bad = WriteFile(
      dir, "bad.yaml", "states:\n  - {name: q, order: 0.5, initial: 1, rhs: \"-q(t - q)\"}\ntime: {T: 1}\n");
  const CommandResult b = RunFrode("solve --problem-file " + bad + " --quiet");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("line 2: states[0].rhs, column 2: q(t - q): the lag depends on the state q"),
            std::string::npos)
      << b.err;
}

}  // namespace
}  // namespace frode::testing
