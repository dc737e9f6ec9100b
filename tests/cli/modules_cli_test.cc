// The frode executable is a light core that loads modules for sweep/tune and for the
// problem-file loader (cli/cli_modules.h): the listing is complete, the heavy commands run
// from the build tree, a missing module is a usage error naming its file, and the
// executable itself does not link Ceres, MPI or GiNaC.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_frode.h"

namespace frode::testing {
namespace {

const std::vector<std::string> kCommands = {"solve", "verify", "simulate", "ml", "sweep"};

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

// Every command is listed by `frode --help` with the description its own --help starts
// with (the same setup code writes both, whether its module was loaded or linked in).
TEST(ModulesCli, HelpListsEveryCommandWithItsDescription) {
  const CommandResult top = RunFrode("--help");
  ASSERT_EQ(top.exit_code, 0) << top.err;
  for (const std::string& command : kCommands) {
    const CommandResult own = RunFrode(command + " --help");
    ASSERT_EQ(own.exit_code, 0) << command << ": " << own.err;
    const std::string description = FirstLine(own.out);
    ASSERT_FALSE(description.empty()) << command;
    EXPECT_NE(top.out.find("  " + command + " "), std::string::npos) << top.out;
    EXPECT_NE(top.out.find(description), std::string::npos) << command << ": " << description;
  }
}

TEST(ModulesCli, HeavyCommandsRunFromTheBuildTree) {
  const CommandResult sweep = RunFrode("sweep --list");
  EXPECT_EQ(sweep.exit_code, 0) << sweep.err;
  // An unknown word still sees every command, those of the modules included.
  const CommandResult unknown = RunFrode("swep");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("did you mean 'sweep'"), std::string::npos) << unknown.err;
}

#if FRODE_CLI_HAS_MODULES
// With FRODE_CLI_MODULE_DIR pointing at an empty directory: the commands of the core run,
// those that need a module stop with exit code 2 and a message naming the file.
TEST(ModulesCli, MissingModuleIsAUsageErrorNamingTheFile) {
  const auto dir = ScratchDir("no-modules");
  const std::string env = "env FRODE_CLI_MODULE_DIR=" + dir.string() + " " + FRODE_BINARY;
  const CommandResult solve = RunShell(env + " solve --problem relaxation --h 2^-6 --quiet");
  EXPECT_EQ(solve.exit_code, 0) << solve.err;
  for (const std::string args : {"sweep --help", "--help"}) {
    const CommandResult r = RunShell(env + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find("frode: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((dir / "libfrode_cli_farm.so").string() + ", which does not exist"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "");
  }
  const CommandResult file = RunShell(env + " solve --problem-file " + FRODE_SOURCE_DIR +
                                      "/examples/problems/relaxation.yaml --quiet");
  EXPECT_EQ(file.exit_code, 2);
  EXPECT_NE(file.err.find("frode solve: error: --problem-file needs the module " +
                          (dir / "libfrode_cli_problem_files.so").string()),
            std::string::npos)
      << file.err;
  // A file that is not a module: the loader's reason is in the message.
  std::ofstream(dir / "libfrode_cli_farm.so") << "not an ELF file\n";
  const CommandResult corrupt = RunShell(env + " sweep --list");
  EXPECT_EQ(corrupt.exit_code, 2);
  EXPECT_NE(corrupt.err.find((dir / "libfrode_cli_farm.so").string() + ", which could not be loaded: "),
            std::string::npos)
      << corrupt.err;
  std::filesystem::remove_all(dir);
}

// Without the environment the modules are found relative to the executable: a copy of it
// elsewhere looks in its own ../lib/frode.
TEST(ModulesCli, ModulesAreFoundRelativeToTheExecutable) {
  const auto dir = ScratchDir("copied-frode");
  std::filesystem::create_directories(dir / "bin");
  std::filesystem::copy_file(FRODE_BINARY, dir / "bin" / "frode");
  const CommandResult r = RunShell("env -u FRODE_CLI_MODULE_DIR " + (dir / "bin" / "frode").string() +
                                   " sweep --help");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'frode sweep' needs the module " +
                       (dir / "lib" / "frode" / "libfrode_cli_farm.so").string()),
            std::string::npos)
      << r.err;
  std::filesystem::remove_all(dir);
}

// The executable's own dependencies (DT_NEEDED) and everything they pull in: no Ceres, no
// MPI, no GiNaC/CLN, and none of the frode libraries that bring them.
TEST(ModulesCli, TheExecutableLinksNoHeavyLibrary) {
  const CommandResult needed = RunShell(std::string("readelf -d ") + FRODE_BINARY);
  ASSERT_EQ(needed.exit_code, 0) << needed.err;
  ASSERT_NE(needed.out.find("(NEEDED)"), std::string::npos) << needed.out;
  ASSERT_NE(needed.out.find("libfrode_solvers"), std::string::npos) << needed.out;
  const CommandResult closure = RunShell(std::string("ldd ") + FRODE_BINARY);
  ASSERT_EQ(closure.exit_code, 0) << closure.err;
  for (const std::string heavy : {"libceres", "libmpi", "libopen-pal", "libginac", "libcln",
                                   "libfrode_problems", "libfrode_tuning", "libglog"}) {
    EXPECT_EQ(needed.out.find(heavy), std::string::npos) << heavy;
    EXPECT_EQ(closure.out.find(heavy), std::string::npos) << heavy << " in\n" << closure.out;
  }
}
#endif

}  // namespace
}  // namespace frode::testing
