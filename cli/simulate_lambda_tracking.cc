// frode simulate lambda-tracking: the adaptive high-gain lambda-tracker u = -k e with the
// fractional adaptation law (14) of Chen & Chen, D^alpha k = f(e, lambda) outside the band,
// on a relative-degree-one minimum-phase plant, with the integer-order adaptation (alpha =
// 1) beside it: claims as verdicts, CSV, plots, JSON. docs/lambda-tracking.md.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "frode/cli/adaptive_flags.h"
#include "frode/cli/atomic_file.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"
#include "frode/cli/model_output.h"
#include "frode/cli/model_registry.h"
#include "frode/cli/output_set.h"
#include "frode/cli/plot.h"
#include "frode/cli/progress.h"
#include "frode/models/lambda_tracking/metrics.h"

namespace frode::cli {
namespace {

using namespace frode::lambda_tracking;
using fogpss::FormatE;
using fogpss::FormatG;

constexpr const char* kCommand = "simulate lambda-tracking";

struct LambdaArgs : ModelRunArgs {
  std::string alpha, h, T, law;
  bool no_compare = false;
  AdaptiveFlags adaptive;             // --adaptive --rtol --atol
  const CLI::App* command = nullptr;  // which of them were given
};

bool WriteTrajectory(const std::string& file, const LambdaTrajectory& tr, std::string* error) {
  return WriteCsvColumns(file,
                         {{"t", &tr.t},
                          {"y", &tr.y},
                          {"y_r", &tr.y_r},
                          {"z", &tr.z},
                          {"e", &tr.e},
                          {"k", &tr.k},
                          {"u", &tr.u},
                          {"rate", &tr.rate}},
                         error);
}

nlohmann::json MetricsJson(const LambdaMetrics& m) {
  return {{"entry_time", JsonNumber(m.entry_time)},
          {"first_entry", JsonNumber(m.first_entry)},
          {"final_gain", JsonNumber(m.final_gain)},
          {"max_gain", JsonNumber(m.max_gain)},
          {"steady_error", JsonNumber(m.steady_error)},
          {"peak_u", JsonNumber(m.peak_u)},
          {"rms_u", JsonNumber(m.rms_u)},
          {"time_outside_after_first_entry", JsonNumber(m.time_outside_after_first_entry)},
          {"switches", m.switches},
          {"final_time", m.final_time}};
}

void RenderPlots(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& runs, double lambda,
                 OutputSet* outputs) {
  const char* colours[] = {"#1f77b4", "#d62728"};
  for (const auto& [column, what, unit] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"e", "Tracking error e = y - y_r", "e"}, {"k", "Adaptive gain k", "k"}, {"u", "Input u = -k e", "u"}}) {
    PlotSpec spec;
    spec.output_png = dir + "/" + column + ".png";
    spec.title = what + " (lambda = " + FormatG(lambda) + ")";
    spec.x_label = "t (s)";
    spec.y_label = unit;
    for (std::size_t i = 0; i < runs.size(); ++i)
      spec.series.push_back({runs[i].first, "t", column, runs[i].second, "lines",
                             "lw " + std::string(i == 0 ? "2" : "1.5") + " lc rgb '" + colours[i] + "'"});
    if (column == "e") {
      spec.lines = {{lambda, "+lambda"}, {-lambda, "-lambda"}};
      spec.extra_commands = {"set yrange [" + FormatG(-5 * lambda) + ":" + FormatG(5 * lambda) + "]"};
    }
    RenderRecorded(spec, outputs);
  }
}

bool ApplyArgs(const LambdaArgs& a, LambdaTrackingConfig* c, std::string* error) {
  if (!a.law.empty()) {
    const auto law = AdaptationLawFromString(a.law);
    if (!law) return *error = "--law: unknown law '" + a.law + "' (known: ilchmann, quadratic)", false;
    c->adaptation.law = *law;
  }
  ApplyAdaptiveFlags(a.adaptive, *a.command, &c->simulation);
  return ApplyNumberOverrides(
      {{a.h, "--h", &c->simulation.h}, {a.T, "--T", &c->simulation.T}, {a.alpha, "--alpha", &c->adaptation.alpha}},
      error);
}

void PrintRun(const char* label, const LambdaTrajectory& tr, const LambdaTrackingConfig& c, const LambdaMetrics& m,
              const std::vector<fogpss::ClaimVerdict>& claims) {
  std::printf("\nalpha = %s (%s): %zu samples, %s, history %s, %.3f s, %s\n", FormatG(tr.alpha).c_str(), label,
              tr.size(), StepsLabel(tr, c.simulation).c_str(), frode::ToString(tr.history), tr.seconds,
              ToString(tr.status));
  std::printf(
      "  entry for good %s s (first %s s), %zu switches, final gain %s (max %s), steady |e| %s, "
      "peak |u| %s, rms u %s\n",
      FormatG(m.entry_time).c_str(), FormatG(m.first_entry).c_str(), m.switches, FormatG(m.final_gain).c_str(),
      FormatG(m.max_gain).c_str(), FormatE(m.steady_error).c_str(), FormatE(m.peak_u).c_str(),
      FormatE(m.rms_u).c_str());
  for (const fogpss::ClaimVerdict& v : claims) std::printf("  %s\n", v.Line().c_str());
}

int RunSimulateLambda(const LambdaArgs& a) {
  std::string error, source;
  int code = kExitSuccess;
  const std::optional<LambdaTrackingConfig> prepared = PrepareModelConfig<LambdaTrackingConfig>(
      kCommand, a, LoadLambdaTrackingConfig,
      [&a](LambdaTrackingConfig* c, std::string* e) { return ApplyArgs(a, c, e); }, &source, &code);
  if (!prepared) return code;
  const LambdaTrackingConfig& config = *prepared;

  ProgressReporter progress("frode simulate lambda-tracking", a.quiet || a.json);
  const LambdaTrajectory tr =
      SimulateLambdaTracking(config, [&](std::size_t n, std::size_t total) { progress.Update(n, total, ""); });
  progress.Finish();
  if (tr.t.empty())
    return Fail(kCommand, tr.message, tr.status == SolverStatus::kInvalidInput ? kExitUsage : kExitFailure);
  const LambdaMetrics metrics = ComputeMetrics(tr, config);
  const auto claims = EvaluateClaims(tr, config);
  std::unique_ptr<LambdaTrajectory> other;
  LambdaMetrics other_metrics;
  std::vector<fogpss::ClaimVerdict> other_claims;
  if (!a.no_compare && config.adaptation.alpha != 1.0) {
    other = std::make_unique<LambdaTrajectory>(
        SimulateLambdaTracking(config, 1.0, config.simulation.h, config.simulation.T));
    other_metrics = ComputeMetrics(*other, config);
    other_claims = EvaluateClaims(*other, config);
  }

  OutputSet outputs(a.out_dir);
  std::vector<std::pair<std::string, std::string>> plotted;
  const std::string csv = a.out_dir + "/trajectory.csv";
  const bool csv_written = RecordOutput(csv, WriteTrajectory(csv, tr, &error), error, &outputs);
  if (csv_written) plotted.push_back({csv, "alpha = " + FormatG(tr.alpha)});
  if (other) {
    const std::string csv1 = a.out_dir + "/trajectory_alpha1.csv";
    if (RecordOutput(csv1, WriteTrajectory(csv1, *other, &error), error, &outputs))
      plotted.push_back({csv1, "alpha = 1"});
  }
  if (!a.no_plots && !plotted.empty()) RenderPlots(a.out_dir, plotted, config.adaptation.lambda, &outputs);

  nlohmann::json j;
  j["model"] = "lambda-tracking";
  j["alpha"] = tr.alpha;
  j["lambda"] = config.adaptation.lambda;
  j["law"] = ToString(config.adaptation.law);
  j.update(VerdictsJson(MetricsJson(metrics), claims));
  j["switch_times"] = tr.switch_times;
  if (other) {
    j["comparison"] = VerdictsJson(MetricsJson(other_metrics), other_claims);
    j["comparison"]["alpha"] = 1.0;
    j["comparison"]["status"] = ToString(other->status);
    AddStepsJson(*other, config.simulation, &j["comparison"]);
  }
  j["scheme"] = frode::ToString(config.simulation.scheme);
  j["history"] = frode::ToString(tr.history);
  AddStepsJson(tr, config.simulation, &j);
  const auto print_text = [&] {
    std::printf("Adaptive lambda-tracking u = -k e, D^alpha k = f(e, lambda) outside the band (Chen & Chen (14))\n");
    std::printf("config        %s\n", source.c_str());
    std::printf("adaptation    %s rate, gain %s, lambda %s; scheme %s, T = %s\n", ToString(config.adaptation.law),
                FormatG(config.adaptation.gain).c_str(), FormatG(config.adaptation.lambda).c_str(),
                frode::ToString(config.simulation.scheme), FormatG(config.simulation.T).c_str());
    PrintRun("the configured order", tr, config, metrics, claims);
    if (other) PrintRun("integer-order adaptation", *other, config, other_metrics, other_claims);
  };
  return FinishModelRun(kCommand, a, tr, config.simulation.T, source, print_text, csv_written, csv, &outputs, &j);
}

CommandAction SetupSimulateLambda(CLI::App& sim) {
  auto args = std::make_shared<LambdaArgs>();
  CLI::App* cmd = sim.add_subcommand(
      "lambda-tracking",
      "Adaptive lambda-tracking u = -k e with the fractional adaptation law (14) on a relative-degree-one "
      "minimum-phase plant, alpha = 1 beside it: claims, CSV, PNG plots");
  args->out_dir = "out/lambda-tracking";
  AddModelRunOptions(cmd, "YAML config (models/lambda_tracking/default.yaml documents every field)", args.get());
  cmd->add_option("--alpha", args->alpha, "Caputo order of the adaptation in (0, 2) (default 0.8)");
  cmd->add_option("--law", args->law, "Adaptation rate: ilchmann or quadratic (default ilchmann)");
  cmd->add_option("--h", args->h, "Step in s (default 1e-3)");
  cmd->add_option("--T", args->T, "Final time in s (default 20)");
  cmd->add_flag("--no-compare", args->no_compare, "Do not run the integer-order adaptation beside it");
  AddAdaptiveFlags(cmd, &args->adaptive);
  args->command = cmd;
  return [args] { return RunSimulateLambda(*args); };
}

}  // namespace

// FRODE_REGISTER_MODEL pastes the name into an identifier, which a hyphen cannot be.
static const bool kLambdaTrackingRegistered = RegisterModelCommand(
    "simulate", ModelCommand{"lambda-tracking",
                             "adaptive lambda-tracking with the fractional adaptation law (14), alpha = 1 beside it",
                             40, SetupSimulateLambda});

}  // namespace frode::cli
