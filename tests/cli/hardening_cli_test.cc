// Issue 20, the hostile user: every wrong success found there is an error or an honest
// status here. Bad numeric flags name the flag, unusable config paths and outputs are
// errors, YAML that yaml-cpp lets through is refused, echoed input is escaped, a near-miss
// subcommand is named, an out-of-memory names what was being allocated.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frode/tests/cli/run_frode.h"

namespace frode::testing {
namespace {

namespace fs = std::filesystem;

fs::path WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// ---- frode ml ------------------------------------------------------------------------

TEST(HardeningMl, EveryValueThatIsNotCertifiedFiniteIsFlagged) {
  // E_{1/2}(1e300) printed -5.6e-301 with exit 0; alpha 1e10 at z = 2 printed -nan with
  // exit 0; E_{1000,1}(2) printed 0 with status ok.
  const auto r = RunFrode("ml --status", "0.5 1 1 1e300 0\n1e10 1 1 2 0\n1000 1 1 2 0\n0.5 1 1 1e300 1e300\n");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.out, "inf 0 overflow\n1 0 ok\n1 0 ok\nnan nan inaccurate\n");
  EXPECT_NE(r.err.find("line 1: overflow:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 4: inaccurate:"), std::string::npos) << r.err;
  EXPECT_EQ(CountLines(r.err), 2) << r.err;

  const auto human = RunFrode("ml --alpha 0.5 --z 1e300");
  EXPECT_EQ(human.exit_code, 1);
  EXPECT_NE(human.out.find("= inf"), std::string::npos) << human.out;
  EXPECT_NE(human.out.find("status overflow"), std::string::npos) << human.out;
  const auto large_alpha = RunFrode("ml --alpha 1000 --z 2");
  EXPECT_EQ(large_alpha.exit_code, 0) << large_alpha.err;
  EXPECT_NE(large_alpha.out.find("= 1\n"), std::string::npos) << large_alpha.out;
  EXPECT_EQ(large_alpha.out.find("nan"), std::string::npos) << large_alpha.out;
}

TEST(HardeningMl, ParametersOfTheOneValueFormNameTheirFlag) {
  for (const char* args : {"--alpha nan --z 1", "--alpha 0.5 --beta inf --z 1",
                           "--alpha 0.5 --gamma -1 --z 1"}) {
    const auto r = RunFrode(std::string("ml ") + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    const std::string flag = std::string(args).find("--beta") != std::string::npos    ? "--beta"
                             : std::string(args).find("--gamma") != std::string::npos ? "--gamma"
                                                                                    : "--alpha";
    EXPECT_NE(r.err.find(flag + ": must be a finite number"), std::string::npos) << r.err;
  }
  const auto z = RunFrode("ml --alpha 0.5 --z nan");
  EXPECT_EQ(z.exit_code, 2);
  EXPECT_NE(z.err.find("--z: expected RE or RE,IM (finite numbers)"), std::string::npos) << z.err;
}

// ---- Messages that echo input ----------------------------------------------------------

TEST(HardeningMessages, EchoedInputIsEscaped) {
  // ESC [ 2 J clears the screen; 0x9b is the 8-bit CSI; \x07 rings the bell.
  const auto r = RunFrode("ml", "1 1 \x1b[2J\x07\x9b 1 0\n");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  EXPECT_EQ(r.err.find('\x07'), std::string::npos);
  EXPECT_EQ(r.err.find('\x9b'), std::string::npos);
  EXPECT_NE(r.err.find("'\\e[2J\\x07\\x9b'"), std::string::npos) << r.err;

  // A config path and a YAML key with control characters; UTF-8 text passes unchanged.
  const auto dir = ScratchDir("escape");
  const auto config = WriteText(dir / "c\x1b]0;title\x07.yaml", "plant:\n  \xc3\xa9\x1b[31m: 1\n");
  const auto sim = RunFrode("simulate automobile --quiet --config '" + config.string() + "' --out " +
                            (dir / "out").string());
  EXPECT_EQ(sim.exit_code, 2);
  EXPECT_EQ(sim.err.find('\x1b'), std::string::npos) << sim.err;
  EXPECT_NE(sim.err.find("c\\e]0;title\\x07.yaml"), std::string::npos) << sim.err;
  EXPECT_NE(sim.err.find("plant.\xc3\xa9\\e[31m: unknown key"), std::string::npos) << sim.err;
}

TEST(HardeningMessages, NearMissSubcommandSuggestsTheRightOne) {
  const auto solv = RunFrode("solv --h 0.1");
  EXPECT_EQ(solv.exit_code, 2);
  EXPECT_NE(solv.err.find("unknown subcommand 'solv' of frode (did you mean 'solve'?)"),
            std::string::npos) << solv.err;
  const auto car = RunFrode("simulate automobil");
  EXPECT_EQ(car.exit_code, 2);
  EXPECT_NE(car.err.find("(did you mean 'automobile'?)"), std::string::npos) << car.err;
  const auto far = RunFrode("frobnicate");
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << far.err;
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

// ---- Numeric flags -------------------------------------------------------------------

struct BadFlag {
  const char* args;
  const char* message;  // must appear in the one-line error
};

class HardeningFlags : public ::testing::TestWithParam<BadFlag> {};

TEST_P(HardeningFlags, ExitTwoNamingTheFlagBeforeAnythingRuns) {
  const auto r = RunFrode(std::string(GetParam().args) + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, HardeningFlags,
    ::testing::Values(
        // --h 2 --T 1 silently ran h = 1.
        BadFlag{"solve --h 2 --T 1", "--h: must be a finite number in (0, 1], got 2"},
        BadFlag{"solve --h nan", "--h: must be a finite number"},
        BadFlag{"solve --h inf", "--h: must be a finite number"},
        // --lambda nan exited 1 without naming --lambda.
        BadFlag{"solve --lambda nan", "--lambda: must be a finite number, got nan"},
        BadFlag{"solve --lambda inf", "--lambda: must be a finite number, got inf"},
        // --memory-limit nan was a float-to-size_t cast (UB); inf, 1e30 fell back silently.
        BadFlag{"solve --memory-limit nan", "--memory-limit: must be a finite number in [1, 1.8e+19], got nan"},
        BadFlag{"solve --memory-limit inf", "--memory-limit: must be a finite number"},
        BadFlag{"solve --memory-limit 1e30", "--memory-limit: must be a finite number in [1, 1.8e+19], got 1e+30"},
        BadFlag{"solve --memory-limit 0.5", "--memory-limit: must be"},
        BadFlag{"solve --T nan", "--T: must be a finite number > 0"},
        BadFlag{"solve --T 1e400", "--T: "},
        BadFlag{"solve --dy0 nan --alpha 1.5", "--dy0: must be a finite number"},
        BadFlag{"solve --y0 1,nan --problem linear-system", "--y0[1]: must be a finite number"},
        BadFlag{"solve --alpha 0.5,inf --problem multi-order", "--alpha[1]: must be a finite number in (0, 2]"},
        BadFlag{"solve --grading 1e300 --scheme l1", "--grading: must be a finite number in [1, 100]"},
        BadFlag{"solve --corrector-iterations 0", "--corrector-iterations"},
        BadFlag{"solve --nx 0 --problem heat", "--nx"},
        BadFlag{"solve --soe-tolerance nan --history soe", "--soe-tolerance: must be"},
        BadFlag{"simulate automobile --h nan", "--h: must be a number > 0"},
        BadFlag{"simulate automobile --T inf", "--T: must be a number > 0"},
        BadFlag{"verify --T nan", "--T: must be a finite number > 0"},
        BadFlag{"verify --lambda inf", "--lambda: must be a finite number"},
        BadFlag{"verify --tolerance -1", "--tolerance: must be"}),
    [](const ::testing::TestParamInfo<BadFlag>& info) { return "case" + std::to_string(info.index); });

// A sanitizer's runtime reserves terabytes of address space for its shadow memory and
// cannot start under `ulimit -v`; the test binary is built with the same flags as frode.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizedBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitizedBuild = true;
#else
constexpr bool kSanitizedBuild = false;
#endif
#else
constexpr bool kSanitizedBuild = false;
#endif

TEST(HardeningMemory, OutOfMemoryNamesWhatWasBeingAllocated) {
  if (kSanitizedBuild) GTEST_SKIP() << "ulimit -v leaves no room for the sanitizer's shadow memory";
  // Under a 1 GiB address space: the heat problem's 2e9-point grid cannot be built (it
  // printed std::bad_alloc), and the fft history of 40000 components x 4097 points (its
  // inputs' ring and its future contributions, 2 x 656 MB; without --out the trajectory
  // is not stored), which the estimate is told fits (--memory-limit), cannot be held.
  const std::string limit = "ulimit -v 1048576; exec " + std::string(FRODE_BINARY);
  const auto build = RunShell(limit + " solve --quiet --problem heat --nx 2000000000");
  EXPECT_EQ(build.exit_code, 1);
  EXPECT_NE(build.err.find("out of memory while building problem 'heat' (--nx 2000000000)"),
            std::string::npos) << build.err;
  const auto solve = RunShell(limit + " solve --quiet --problem heat --nx 40000 --h 2^-12 --memory-limit 1e18");
  EXPECT_EQ(solve.exit_code, 1);
  EXPECT_EQ(solve.err.find("std::bad_alloc"), std::string::npos) << solve.err;
  const bool named =
      solve.err.find("out of memory while solving 'heat' (40000 components, 4096 steps") != std::string::npos ||
      solve.err.find("allocating the solution storage failed (4096 steps x 40000 components)") != std::string::npos ||
      solve.err.find("out of memory while allocating the scheme's history and weights (40000 "
                     "components, 4096 steps") != std::string::npos ||
      solve.err.find("out of memory while stepping (40000 components, 4096 steps") != std::string::npos;
  EXPECT_TRUE(named) << solve.err;
}

// ---- Config paths --------------------------------------------------------------------

TEST(HardeningConfig, ADirectoryIsNotAConfig) {
  // simulate exited 0 and tune ran the whole default tuning (17-48 s) with the defaults.
  const auto dir = ScratchDir("config-dir");
  for (const char* command : {"simulate automobile", "tune automobile"}) {
    const auto r = RunFrode(std::string(command) + " --quiet --config " + dir.string() + " --out " +
                            (dir / "out").string());
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find(dir.string() + ": cannot read the file: is a directory, not a config file"),
              std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    const auto empty = RunFrode(std::string(command) + " --quiet --config ''");
    EXPECT_EQ(empty.exit_code, 2) << command;
    EXPECT_NE(empty.err.find("--config: must not be empty"), std::string::npos) << empty.err;
  }
}

TEST(HardeningConfig, TuningSectionDuplicateKeysAndDocumentsAreErrors) {
  const auto dir = ScratchDir("tuning-yaml");
  const auto dup = WriteText(dir / "dup.yaml", "tuning:\n  max_iterations: 3\n  max_iterations: 4\n");
  const auto r = RunFrode("tune automobile --quiet --config " + dup.string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dup.string() +
                       ": line 3, column 3: duplicate key 'tuning.max_iterations' (first at line 2)"),
            std::string::npos) << r.err;
  const auto docs = WriteText(dir / "docs.yaml", "tuning: {max_iterations: 3}\n---\ntuning: {}\n");
  const auto d = RunFrode("tune automobile --quiet --config " + docs.string() + " --out " + (dir / "o").string());
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find("line 3, column 1: a second YAML document"), std::string::npos) << d.err;
  const auto deep = WriteText(dir / "deep.yaml", "tuning: " + std::string(700, '[') + std::string(700, ']') + "\n");
  const auto n = RunFrode("tune automobile --quiet --config " + deep.string() + " --out " + (dir / "o").string());
  EXPECT_EQ(n.exit_code, 2);
  EXPECT_NE(n.err.find("levels deep"), std::string::npos) << n.err;
}

// ---- Outputs that cannot be written ----------------------------------------------------

TEST(HardeningOutputs, UnwritableFileIsAnErrorAndTheSummaryStillPrinted) {
  // /dev/full: every write fails with ENOSPC; it was a warning with exit 0.
  const auto full = RunFrode("solve --quiet --json --out /dev/full");
  EXPECT_EQ(full.exit_code, 1);
  EXPECT_NE(full.err.find("error while writing '/dev/full': No space left on device; the summary is on stdout"),
            std::string::npos) << full.err;
  EXPECT_EQ(nlohmann::json::parse(full.out)["status"], "success");

  const auto dir = ScratchDir("outputs");
  WriteText(dir / "file", "x");
  for (const std::string& out : {(dir / "file" / "y.csv").string(), dir.string(), std::string("''")}) {
    const auto r = RunFrode("solve --quiet --out " + out);
    EXPECT_EQ(r.exit_code, 2) << out;
    EXPECT_NE(r.err.find("--out: "), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // --out '' used to write into /.
  EXPECT_NE(RunFrode("solve --quiet --out ''").err.find("--out: an empty file name"), std::string::npos);
}

TEST(HardeningOutputs, OutputDirectoryThatIsAFileOrEmptyIsRefusedBeforeRunning) {
  const auto dir = ScratchDir("outdir");
  WriteText(dir / "file", "x");
  for (const char* command : {"simulate automobile", "tune automobile", "verify"}) {
    for (const std::string& out : {(dir / "file").string(), std::string("''")}) {
      const auto r = RunFrode(std::string(command) + " --quiet --out " + out);
      EXPECT_EQ(r.exit_code, 2) << command << " --out " << out << ": " << r.err;
      EXPECT_NE(r.err.find("--out: "), std::string::npos) << r.err;
    }
  }
}

TEST(HardeningOutputs, AFileThatCannotBeWrittenMidRunFailsAndSaysWhereTheRestWent) {
  // trajectory.csv is a directory: every other file is written, the summary lists them, the
  // exit code is 1.
  const auto dir = ScratchDir("midrun");
  fs::create_directories(dir / "trajectory.csv");
  const auto r = RunFrode("simulate automobile --quiet --no-robustness --no-plots --T 1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write '" + (dir / "trajectory.csv").string() + "': it is a directory"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("listed in " + (dir / "summary.json").string()), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  EXPECT_EQ(j["outputs_failed"].size(), 1u);
  for (const auto& p : j["outputs"]) EXPECT_TRUE(fs::is_regular_file(p.get<std::string>())) << p;
}

TEST(HardeningOutputs, ARunRemovesWhatTheEarlierRunLeftAndListsIt) {
  const auto dir = ScratchDir("stale");
  const auto first = RunFrode("simulate automobile --quiet --no-plots --T 1 --out " + dir.string());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_TRUE(fs::exists(dir / "robustness.csv"));
  WriteText(dir / "notes.txt", "mine");  // not frode's: never touched
  const auto second = RunFrode("simulate automobile --quiet --no-plots --no-robustness --no-compare --T 1 --out " +
                               dir.string());
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_FALSE(fs::exists(dir / "robustness.csv"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  const auto j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  std::vector<std::string> stale = j["stale_removed"];
  EXPECT_NE(std::find(stale.begin(), stale.end(), (dir / "robustness.csv").string()), stale.end());
  std::vector<std::string> outputs = j["outputs"];
  EXPECT_EQ(outputs, (std::vector<std::string>{(dir / "trajectory.csv").string(),
                                               (dir / "summary.json").string()}));
  // Every file in the directory except the user's own is this run's.
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename() == "notes.txt") continue;
    EXPECT_NE(std::find(outputs.begin(), outputs.end(), entry.path().string()), outputs.end())
        << entry.path();
  }
}

}  // namespace
}  // namespace frode::testing
