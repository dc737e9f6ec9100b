#include "frode/cli/cli_modules.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

// Set by cli/CMakeLists.txt: the path from the executable's directory to the modules, the
// command modules as "FILE:COMMAND,COMMAND;FILE:..." and the problem-files module's file.
// All empty in a build that links every command into the executable (static libraries).
#ifndef FRODE_CLI_MODULE_DIR_RELATIVE
#define FRODE_CLI_MODULE_DIR_RELATIVE ""
#endif
#ifndef FRODE_CLI_COMMAND_MODULES
#define FRODE_CLI_COMMAND_MODULES ""
#endif
#ifndef FRODE_CLI_PROBLEM_FILES_MODULE
#define FRODE_CLI_PROBLEM_FILES_MODULE ""
#endif

namespace frode::cli {
namespace {

struct CommandModule {
  std::string file;
  std::vector<std::string> commands;
};

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

std::vector<CommandModule> CommandModules() {
  std::vector<CommandModule> modules;
  for (const std::string& entry : Split(FRODE_CLI_COMMAND_MODULES, ';')) {
    const std::size_t colon = entry.find(':');
    modules.push_back({entry.substr(0, colon), Split(entry.substr(colon + 1), ',')});
  }
  return modules;
}

// dlopen with RTLD_GLOBAL: Open MPI's own plugins, which a module's MPI loads, look up
// libmpi's symbols in the global scope. RTLD_NOW: a module that does not fit the
// executable fails here, with the missing symbol named, not later in the middle of a run.
bool LoadModule(const std::string& file, const std::string& needed_for, std::string* error) {
  const std::string directory = ModuleDirectory();
  const std::string path = (std::filesystem::path(directory) / file).string();
  std::error_code ec;
  if (directory.empty() || !std::filesystem::exists(path, ec)) {
    *error = needed_for + " needs the module " + path + ", which does not exist (set " +
             "FRODE_CLI_MODULE_DIR to the directory that holds " + file +
             ", or reinstall frode)";
    return false;
  }
  if (!dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL)) {
    const char* reason = dlerror();
    *error = needed_for + " needs the module " + path + ", which could not be loaded: " +
             (reason ? reason : "unknown reason");
    return false;
  }
  return true;
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

ProblemFileLoader& RegisteredLoader() {
  static ProblemFileLoader loader = nullptr;
  return loader;
}

}  // namespace

std::string ModuleDirectory() {
  if (const char* dir = std::getenv("FRODE_CLI_MODULE_DIR")) return dir;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return (exe.parent_path() / FRODE_CLI_MODULE_DIR_RELATIVE).lexically_normal().string();
}

bool LoadModulesForCommandLine(int argc, char** argv, const std::vector<std::string>& registered,
                               std::string* error) {
  const std::string word = argc > 1 ? argv[1] : "";
  if (word == "--version" || Contains(registered, word)) return true;
  const std::vector<CommandModule> modules = CommandModules();
  const bool named = std::any_of(modules.begin(), modules.end(), [&](const CommandModule& m) {
    return Contains(m.commands, word);
  });
  for (const CommandModule& module : modules) {
    // Linked in (the Python module) or loaded already: nothing to do.
    if (std::any_of(module.commands.begin(), module.commands.end(),
                    [&](const std::string& c) { return Contains(registered, c); }))
      continue;
    if (named && !Contains(module.commands, word)) continue;
    const std::string needed_for = named ? "'frode " + word + "'" : "listing every command of frode";
    if (!LoadModule(module.file, needed_for, error)) return false;
  }
  return true;
}

bool RegisterProblemFileLoader(ProblemFileLoader loader) {
  RegisteredLoader() = loader;
  return true;
}

std::optional<ProblemFile> LoadProblemFileThroughModule(const std::string& path,
                                                        const ProblemFileOptions& options,
                                                        std::string* error) {
  if (!RegisteredLoader()) {
    const std::string file = FRODE_CLI_PROBLEM_FILES_MODULE;
    if (file.empty()) {
      *error = "this frode was built without problem files (FRODE_WITH_PROBLEM_FILES=OFF)";
      return std::nullopt;
    }
    if (!LoadModule(file, "--problem-file", error)) return std::nullopt;
    if (!RegisteredLoader()) {
      *error = "--problem-file: the module " + file + " registered no problem-file loader";
      return std::nullopt;
    }
  }
  return RegisteredLoader()(path, options, error);
}

}  // namespace frode::cli
