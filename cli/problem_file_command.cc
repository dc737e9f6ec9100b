#include "frode/cli/problem_file_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>

#include "frode/cli/cli_modules.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"

namespace frode::cli {
namespace {

std::string Text(double v, const char* format = "%.17g") {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

bool Given(CLI::App* sub, const char* flag) {
  const CLI::Option* option = sub->get_option_no_throw(flag);
  return option && option->count() > 0;
}

// "--param a=2" -> ("a", 2); false with the cause.
bool ParseParam(const std::string& text, std::pair<std::string, double>* out, std::string* error) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    *error = "--param: expected NAME=VALUE, got '" + text + "'";
    return false;
  }
  const auto value = ParseNumber(text.substr(eq + 1));
  if (!value || !std::isfinite(*value)) {
    *error = "--param " + text.substr(0, eq) + ": '" + text.substr(eq + 1) + "' is not a finite number";
    return false;
  }
  *out = {text.substr(0, eq), *value};
  return true;
}

}  // namespace

void AddProblemFileOptions(CLI::App* sub, ProblemFileArgs* args) {
  sub->add_option("--problem-file", args->path,
                  "A problem file (YAML of expressions, docs/problem-files.md) instead of "
                  "--problem; its defaults apply to the flags not given")
      ->check(NonEmpty());
  sub->add_option("--param", args->params,
                  "--problem-file: override one of its parameters, NAME=VALUE (repeatable)")
      ->check(NonEmpty());
}

int PrepareProblemFile(const std::string& command, CLI::App* sub, ProblemFileArgs* args,
                       const ProblemFileFlags& flags) {
  if (!args->given()) {
    if (!args->params.empty()) return Fail(command, "--param needs --problem-file", kExitUsage);
    return 0;
  }
  if (Given(sub, "--problem"))
    return Fail(command, "--problem and --problem-file exclude each other", kExitUsage);
  // The catalog's own parameters: a file sets its values with --param.
  for (const char* flag : {"--alpha", "--lambda", "--nx", "--y0", "--dy0"})
    if (Given(sub, flag))
      return Fail(command, std::string(flag) + " sets a catalog problem's parameter; with "
                           "--problem-file use --param NAME=VALUE",
                  kExitUsage);
  ProblemFileOptions options;
  std::string error;
  for (const std::string& p : args->params) {
    std::pair<std::string, double> param;
    if (!ParseParam(p, &param, &error)) return Fail(command, error, kExitUsage);
    options.parameters.push_back(param);
  }
  if (flags.T && Given(sub, "--T")) options.T = *flags.T;
  auto file = LoadProblemFileThroughModule(args->path, options, &error);
  if (!file) return Fail(command, error, kExitUsage);
  if (file->has_delay() && !flags.accepts_delay)
    return Fail(command, args->path + ": the file has lagged states (a delay equation); frode " +
                             command + " does not take delay problems yet, frode solve does",
                kExitUsage);
  for (const std::string& w : file->warnings) Warn(command, args->path + ": " + w);
  if (flags.problem) *flags.problem = file->name;
  if (flags.T) *flags.T = file->problem.T;
  if (flags.scheme && !Given(sub, "--scheme") && file->defaults.scheme)
    *flags.scheme = ToString(*file->defaults.scheme);
  if (flags.history && !Given(sub, "--history") && file->defaults.history)
    *flags.history = ToString(*file->defaults.history);
  if (flags.h && !Given(sub, "--h") && file->defaults.step_size)
    *flags.h = Text(*file->defaults.step_size);
  args->loaded = std::make_shared<const ProblemFile>(std::move(*file));
  return 0;
}

std::vector<double> ProblemFileOrders(const ProblemFile& file) {
  std::vector<double> orders;
  for (Eigen::Index i = 0; i < file.problem.alpha.size(); ++i)
    if (std::find(orders.begin(), orders.end(), file.problem.alpha[i]) == orders.end())
      orders.push_back(file.problem.alpha[i]);
  return orders;
}

std::vector<std::string> ProblemFileNotes(const ProblemFile& file) {
  std::vector<std::string> notes;
  notes.push_back(file.has_exact()
                      ? "errors against the exact solution given in " + file.source
                      : "no exact solution (exact: none): error(T) and max error are the "
                        "self-convergence differences |y_h - y_h/2|, one extra solve at the "
                        "finest h/2, orders by Richardson from h, h/2, h/4");
  std::string regularity = std::string("regularity ") + ToString(file.regularity);
  if (file.y_exponent) {
    regularity += " from the declared exponents y ~ t^" + Text(*file.y_exponent, "%g");
    if (file.f_exponent) regularity += ", f ~ t^" + Text(*file.f_exponent, "%g");
  } else if (!file.regularity_declared) {
    regularity += " (not declared in the file: the conservative default; declare "
                  "regularity: to get the order a smoother solution allows)";
  }
  notes.push_back(regularity + ": it sets the expected order");
  return notes;
}

void AddProblemFileJson(const ProblemFile& file, nlohmann::json* j) {
  (*j)["problem_file"] = file.source;
  (*j)["reference"] = file.has_exact() ? "exact" : "self-convergence";
  (*j)["self_convergence"] = !file.has_exact();
  (*j)["regularity_declared"] = file.regularity_declared;
  if (file.y_exponent) (*j)["y_exponent"] = *file.y_exponent;
  if (file.f_exponent) (*j)["f_exponent"] = *file.f_exponent;
  (*j)["state_names"] = file.state_names;
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [name, value] : file.parameters) parameters[name] = value;
  (*j)["parameters"] = parameters;
}

std::string NameStatesInMessage(const ProblemFile& file, const std::string& message) {
  std::smatch match;
  static const std::regex entry(R"(f\[(\d+)\])");
  if (!std::regex_search(message, match, entry)) return message;
  const std::size_t i = std::stoul(match[1].str());
  if (i >= file.state_names.size()) return message;
  return message + "; f[" + match[1].str() + "] is the rhs of state '" + file.state_names[i] +
         "': " + file.rhs_expressions[i];
}

}  // namespace frode::cli
