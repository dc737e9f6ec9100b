// The `frode` command. Each subcommand lives in its own file (solve.cc, ml.cc, ...) and
// registers itself with FRODE_REGISTER_COMMAND. main() is in frode_main.cc, so that the
// commands can also run in-process (the Python bindings, python/src/cli_binding.cc).
#include <algorithm>
#include <exception>
#include <new>
#include <string>
#include <iostream>
#include <vector>

#include "frode/cli/cli_modules.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"

namespace frode::cli {
namespace {

struct Registered {
  std::string name;
  int order;
  CommandSetup setup;
};

std::vector<Registered>& Registry() {
  static std::vector<Registered> registry;
  return registry;
}

// Levenshtein distance, for "did you mean".
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// When the first word after a command that needs a subcommand names none of them, the
// message CLI11 gives ("A subcommand is required") is replaced by one naming the word and
// the nearest subcommand: "unknown subcommand 'solv' (did you mean 'solve'?)".
std::string UnknownSubcommand(const CLI::App& app, int argc, char** argv) {
  const CLI::App* level = &app;
  std::string path = "frode";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";
    const auto subs = level->get_subcommands([](const CLI::App*) { return true; });
    if (subs.empty()) return "";
    const CLI::App* next = nullptr;
    for (const CLI::App* s : subs)
      if (s->get_name() == word) next = s;
    if (next) {
      level = next;
      path += " " + word;
      continue;
    }
    std::string best, known;
    std::size_t best_distance = word.size();
    for (const CLI::App* s : subs) {
      known += (known.empty() ? "" : ", ") + s->get_name();
      const std::size_t dist = EditDistance(word, s->get_name());
      const bool prefix = s->get_name().rfind(word, 0) == 0;
      if (prefix || dist < best_distance) best = s->get_name(), best_distance = prefix ? 0 : dist;
    }
    std::string message = "unknown subcommand '" + word + "' of " + path;
    if (!best.empty() && best_distance <= std::max<std::size_t>(2, word.size() / 3))
      message += " (did you mean '" + best + "'?)";
    return message + "; known: " + known;
  }
  return "";
}

}  // namespace

bool RegisterCommand(const char* name, int order, CommandSetup setup) {
  Registry().push_back({name, order, std::move(setup)});
  return true;
}

int RunMain(int argc, char** argv) {
  CLI::App app{
      "frode: stiff and implicit fractional-order ODEs and fractional-order control.\n"
      "Caputo derivatives, Mittag-Leffler exact solutions, FOGPSS control loops."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("frode ") + FRODE_VERSION);

  // The commands in modules register themselves when their module is loaded.
  std::vector<std::string> registered;
  for (const Registered& r : Registry()) registered.push_back(r.name);
  if (std::string error; !LoadModulesForCommandLine(argc, argv, registered, &error)) {
    std::cerr << "frode: error: " << EscapeForTerminal(error) << "\n";
    return kExitUsage;
  }
  std::sort(Registry().begin(), Registry().end(),
            [](const Registered& a, const Registered& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, CommandAction>> actions;
  for (const Registered& r : Registry()) {
    const std::size_t before = app.get_subcommands({}).size();
    CommandAction action = r.setup(app);
    const auto subs = app.get_subcommands({});
    if (subs.size() > before) actions.emplace_back(subs.back(), std::move(action));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0 with CLI11's own output; a usage error is one line.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::string message = e.what();
    if (const std::string unknown = UnknownSubcommand(app, argc, argv); !unknown.empty())
      message = unknown;
    std::cerr << "frode: error: " << EscapeForTerminal(message) << " (see frode --help)\n";
    return kExitUsage;
  }
  for (auto& [sub, action] : actions) {
    if (sub->parsed()) {
      const std::string name = sub->get_name();
      try {
        return action();
      } catch (const std::bad_alloc&) {
        const std::string& what = ScopedActivity::Current();
        return Fail(name, "out of memory" + (what.empty() ? std::string() : " while " + what) +
                              "; files written before it are complete, nothing else was written",
                    kExitFailure);
      } catch (const std::exception& e) {
        return Fail(name, e.what(), kExitFailure);
      }
    }
  }
  return kExitUsage;
}

}  // namespace frode::cli
