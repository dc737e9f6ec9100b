#ifndef FRODE_CLI_CLI_MODULES_H_
#define FRODE_CLI_CLI_MODULES_H_

// The `frode` executable's modules (docs/architecture.md, "The frode command: a light core
// and loadable modules"). The executable links only what `frode solve`, `verify`, `ml` and
// `simulate` need; the commands and code with heavy dependencies are shared modules it
// loads (dlopen) when a command line needs them:
//   libfrode_cli_farm.so           `frode sweep` and `frode tune` (Ceres, Open MPI)
//   libfrode_cli_problem_files.so  the problem-file loader of `--problem-file` (GiNaC, CLN)
// A module registers its commands (FRODE_REGISTER_COMMAND) and its problem-file loader in
// its static initialisers, exactly as when the same objects are linked in: the Python
// module links every object and never loads a module.
//
// Modules are looked for in $FRODE_CLI_MODULE_DIR when set, else in the directory that
// is the executable's own directory followed by the path from the install tree's bin to
// lib/frode (so ../lib/frode: build/cli/frode finds build/lib/frode/, P/bin/frode finds
// P/lib/frode/). A module that is needed and cannot be loaded is a usage error (exit 2)
// whose message names the file and the loader's reason.

#include <optional>
#include <string>
#include <vector>

#include "frode/problems/problem_file.h"

namespace frode::cli {

// The directory the modules are loaded from (see above); empty when the executable's own
// path cannot be read (no /proc), in which case only $FRODE_CLI_MODULE_DIR works.
std::string ModuleDirectory();

// Loads the modules a command line needs before its commands are set up, given the names
// of the commands already registered (linked in or loaded): none for a registered command
// or --version, the module holding the command named, and every module not linked in for
// anything else (--help, no command, an unknown word: the listing and "did you mean" see
// every command). Returns false with *error naming the module file when one cannot be
// loaded.
bool LoadModulesForCommandLine(int argc, char** argv, const std::vector<std::string>& registered,
                               std::string* error);

// The problem-file loader (frode::LoadProblemFile), registered by the problem-files
// module's static initialiser.
using ProblemFileLoader = std::optional<ProblemFile> (*)(const std::string& path,
                                                         const ProblemFileOptions& options,
                                                         std::string* error);
bool RegisterProblemFileLoader(ProblemFileLoader loader);

// LoadProblemFile through the registered loader, loading the problem-files module first
// when none is registered. A module that cannot be loaded gives nullopt and an *error
// naming its file.
std::optional<ProblemFile> LoadProblemFileThroughModule(const std::string& path,
                                                        const ProblemFileOptions& options,
                                                        std::string* error);

}  // namespace frode::cli

#endif  // FRODE_CLI_CLI_MODULES_H_
