#ifndef FRODE_CLI_MODEL_OUTPUT_INL_H_
#define FRODE_CLI_MODEL_OUTPUT_INL_H_

// The template of model_output.h.

#include <cstdio>
#include <iostream>

#include "frode/cli/atomic_file.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"
#include "frode/solvers/status.h"

namespace frode::cli {

template <typename Config>
std::optional<Config> PrepareModelConfig(
    const std::string& command, const ModelRunArgs& args,
    const std::function<std::optional<Config>(const std::string&, std::string*)>& load,
    const std::function<bool(Config*, std::string*)>& apply, std::string* source, int* exit_code) {
  *exit_code = kExitUsage;
  std::string error;
  Config config;
  if (!args.config_file.empty()) {
    std::optional<Config> loaded = load(args.config_file, &error);
    if (!loaded) return Fail(command, error, kExitUsage), std::nullopt;
    config = *loaded;
  }
  if (!apply(&config, &error)) return Fail(command, error, kExitUsage), std::nullopt;
  *source = args.config_file.empty() ? "default configuration" : args.config_file;
  if (!config.IsValid(&error))
    return Fail(command, *source + " with the command-line options: " + error, kExitUsage), std::nullopt;
  if (!CheckOutputDirectory(args.out_dir, &error)) return Fail(command, "--out: " + error, kExitUsage), std::nullopt;
  *exit_code = kExitSuccess;
  return config;
}

template <typename Trajectory>
int FinishModelRun(const std::string& command, const ModelRunArgs& args, const Trajectory& tr, double T,
                   const std::string& source, const std::function<void()>& print_text, bool csv_written,
                   const std::string& csv, OutputSet* outputs, nlohmann::json* summary) {
  nlohmann::json& j = *summary;
  j["status"] = ToString(tr.status);
  if (!tr.message.empty()) j["message"] = tr.message;
  if (!j.contains("mesh")) j["h"] = tr.h;  // an adaptive run has "mesh" instead (AddStepsJson)
  j["T"] = T;
  j["steps"] = tr.size() - 1;
  j["seconds"] = tr.seconds;
  j["config"] = source;
  outputs->WriteSummary(summary);
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_text();
    std::printf("\n");
    outputs->PrintWritten();
  }
  return ModelRunExitCode(command, *outputs, args.json, tr.ok(), tr.message, tr.size(), csv_written, csv);
}

}  // namespace frode::cli

#endif  // FRODE_CLI_MODEL_OUTPUT_INL_H_
