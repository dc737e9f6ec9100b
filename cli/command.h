#ifndef FRODE_CLI_COMMAND_H_
#define FRODE_CLI_COMMAND_H_

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace frode::cli {

// Exit codes shared by every subcommand.
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;      // the run started but did not succeed (status in output)
inline constexpr int kExitUsage = 2;        // bad arguments or input, rejected before running

// A subcommand adds itself to the app and returns the action run when it is selected.
using CommandAction = std::function<int()>;
using CommandSetup = std::function<CommandAction(CLI::App& app)>;

// Registers the subcommand `name`; `order` sorts `frode --help`. Used through
// FRODE_REGISTER_COMMAND from the subcommand's own file, so adding a subcommand touches no
// other file (a subcommand in a module is also named in cli/CMakeLists.txt, which is how
// the executable knows which module to load for it: cli/cli_modules.h).
bool RegisterCommand(const char* name, int order, CommandSetup setup);

int RunMain(int argc, char** argv);

}  // namespace frode::cli

#define FRODE_REGISTER_COMMAND(name, order, setup) \
  static const bool frode_command_registered_##name = ::frode::cli::RegisterCommand(#name, order, setup)

#endif  // FRODE_CLI_COMMAND_H_
