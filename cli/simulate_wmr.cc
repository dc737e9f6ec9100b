// frode simulate wmr: the nonholonomic wheeled mobile robot of the paper's eq. (9)
// tracking a reference robot under the FOGPSS law on two channels (docs/wmr.md): bounds
// report, claims as verdicts, the same gains on every reference path, CSV, plots, JSON.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "frode/cli/adaptive_flags.h"
#include "frode/cli/atomic_file.h"
#include "frode/cli/command.h"
#include "frode/cli/common.h"
#include "frode/cli/model_output.h"
#include "frode/cli/model_registry.h"
#include "frode/cli/output_set.h"
#include "frode/cli/plot.h"
#include "frode/cli/progress.h"
#include "frode/models/wmr/metrics.h"

namespace frode::cli {
namespace {

using namespace frode::wmr;
using fogpss::FormatE;
using fogpss::FormatG;

constexpr const char* kCommand = "simulate wmr";

struct WmrArgs : ModelRunArgs {
  std::string path;
  std::string h, T, alpha;
  bool no_paths = false;
  AdaptiveFlags adaptive;             // --adaptive: refused with the reason (config.h)
  const CLI::App* command = nullptr;  // which of them were given
};

bool WriteTrajectory(const std::string& file, const WmrTrajectory& tr, std::string* error) {
  return WriteCsvColumns(file,
                         {{"t", &tr.t},
                          {"x", &tr.x},
                          {"y", &tr.y},
                          {"theta", &tr.theta},
                          {"x_r", &tr.x_r},
                          {"y_r", &tr.y_r},
                          {"theta_r", &tr.theta_r},
                          {"e1", &tr.e1},
                          {"e2", &tr.e2},
                          {"e3", &tr.e3},
                          {"sigma", &tr.sigma},
                          {"position_error", &tr.position_error},
                          {"v", &tr.v},
                          {"w", &tr.w},
                          {"v_r", &tr.v_r},
                          {"w_r", &tr.w_r},
                          {"u_v", &tr.u_v},
                          {"u_w", &tr.u_w},
                          {"e_tilde_v", &tr.e_tilde_v},
                          {"e_tilde_w", &tr.e_tilde_w},
                          {"i_omega_v", &tr.i_omega_v},
                          {"i_omega_w", &tr.i_omega_w}},
                         error);
}

std::string Level(double y, const std::string& colour, const std::string& title) {
  return FormatG(y) + " with lines dashtype 2 lw 1.5 lc rgb '" + colour + "' " +
         (title.empty() ? "notitle" : "title '" + title + "'");
}

void RenderPlots(const std::string& dir, const std::string& csv, const WmrConfig& c, const std::string& label,
                 OutputSet* outputs) {
  auto render = [outputs](const PlotSpec& spec) { RenderRecorded(spec, outputs); };
  PlotSpec xy;
  xy.output_png = dir + "/path.png";
  xy.title = "Robot against the reference robot  [" + label + "]";
  xy.x_label = "x (m)";
  xy.y_label = "y (m)";
  xy.series = {{csv, "x_r", "y_r", "reference", "lines", "lw 3 lc rgb '#999999'"},
               {csv, "x", "y", "robot", "lines", "lw 1.5 lc rgb '#1f77b4'"}};
  xy.extra_commands = {"set size ratio -1"};
  render(xy);
  PlotSpec err;
  err.output_png = dir + "/errors.png";
  err.title = "Tracking errors  [" + label + "]";
  err.x_label = "t (s)";
  err.y_label = "m, rad";
  err.series = {{csv, "t", "position_error", "|p_r - p| (m)", "lines", "lw 2 lc rgb '#1f77b4'"},
                {csv, "t", "e3", "e3 = th_r - th (rad)", "lines", "lw 1.5 lc rgb '#d62728'"}};
  err.function_series = {Level(c.claims.position_band, "#1f77b4", "position band " + FormatG(c.claims.position_band)),
                         Level(c.claims.heading_band, "#d62728", "heading band +-" + FormatG(c.claims.heading_band)),
                         Level(-c.claims.heading_band, "#d62728", "")};
  err.extra_commands = {"set yrange [" + FormatG(-4 * c.claims.heading_band) + ":" +
                        FormatG(4 * std::max(c.claims.position_band, c.claims.heading_band)) + "]"};
  render(err);
  PlotSpec in;
  in.output_png = dir + "/inputs.png";
  in.title = "Inputs v, w against the reference's and the limits  [" + label + "]";
  in.x_label = "t (s)";
  in.y_label = "m/s, rad/s";
  in.series = {{csv, "t", "v", "v", "lines", "lw 2 lc rgb '#1f77b4'"},
               {csv, "t", "w", "w", "lines", "lw 2 lc rgb '#d62728'"},
               {csv, "t", "v_r", "v_r", "lines", "dashtype 3 lc rgb '#1f77b4'"},
               {csv, "t", "w_r", "w_r", "lines", "dashtype 3 lc rgb '#d62728'"}};
  in.function_series = {Level(c.actuator.v_max, "#1f77b4", "v_max"), Level(-c.actuator.v_max, "#1f77b4", ""),
                        Level(c.actuator.w_max, "#d62728", "w_max"), Level(-c.actuator.w_max, "#d62728", "")};
  render(in);
}

nlohmann::json MetricsJson(const WmrMetrics& m) {
  return {{"position_entry_time", JsonNumber(m.position_entry_time)},
          {"heading_entry_time", JsonNumber(m.heading_entry_time)},
          {"steady_position_error", JsonNumber(m.steady_position_error)},
          {"rms_position_error", JsonNumber(m.rms_position_error)},
          {"steady_heading_error", JsonNumber(m.steady_heading_error)},
          {"peak_v", JsonNumber(m.peak_v)},
          {"peak_w", JsonNumber(m.peak_w)},
          {"rms_u_v", JsonNumber(m.rms_u_v)},
          {"rms_u_w", JsonNumber(m.rms_u_w)},
          {"final_time", m.final_time}};
}

nlohmann::json BoundsJson(const WmrBounds& b) {
  nlohmann::json channels = nlohmann::json::array();
  for (int i = 0; i < kChannels; ++i)
    channels.push_back({{"u_max", b.channel[i].u_max},
                        {"gain_threshold", b.channel[i].threshold},
                        {"radius", b.channel[i].radius},
                        {"beta_hat", b.channel[i].beta_hat},
                        {"gain_condition", b.channel[i].gain_condition},
                        {"sampling_gain", b.sampling_gain[i]}});
  return {{"channels", channels},
          {"reference_v_max", b.reference.v_max},
          {"reference_w_max", b.reference.w_max},
          {"v_bound", JsonNumber(b.v_bound)},
          {"w_bound", JsonNumber(b.w_bound)},
          {"gain_condition", b.gain_condition},
          {"warnings", b.warnings}};
}

bool ApplyArgs(const WmrArgs& a, WmrConfig* config, std::string* error) {
  if (!a.path.empty()) {
    const auto p = PathTypeFromString(a.path);
    if (!p) return *error = "--path: unknown path '" + a.path + "' (known: " + PathTypeNames() + ")", false;
    config->reference.path = *p;
  }
  ApplyAdaptiveFlags(a.adaptive, *a.command, &config->simulation);
  return ApplyNumberOverrides({{a.h, "--h", &config->simulation.h},
                               {a.T, "--T", &config->simulation.T},
                               {a.alpha, "--alpha", &config->controller.alpha}},
                              error);
}

void PrintText(const WmrConfig& c, const std::string& source, const WmrTrajectory& tr, const WmrBounds& b,
               const WmrMetrics& m, const std::vector<fogpss::ClaimVerdict>& claims, const std::vector<PathCase>& paths) {
  std::printf("Nonholonomic wheeled robot (Chen & Chen eq. (9)), FOGPSS alpha = %s on (e1, sigma)\n",
              FormatG(c.controller.alpha).c_str());
  std::printf("config        %s\n", source.c_str());
  std::printf("reference     %s\n", ToString(c.reference.path));
  std::printf("run           sampled, h = %s, T = %s, %zu samples, history %s, %.3f s: %s\n", FormatG(tr.h).c_str(),
              FormatG(c.simulation.T).c_str(), tr.size(), frode::ToString(tr.history), tr.seconds, ToString(tr.status));
  std::printf("\nBounds\n");
  std::istringstream lines(b.Report());
  for (std::string line; std::getline(lines, line);) std::printf("  %s\n", line.c_str());
  std::printf(
      "\nMetrics\n  position entry %s s, steady |p_r - p| %s m, heading entry %s s, steady |e3| %s rad\n"
      "  peak |v| %s, peak |w| %s, rms u_v %s, rms u_w %s\n",
      FormatG(m.position_entry_time).c_str(), FormatE(m.steady_position_error).c_str(),
      FormatG(m.heading_entry_time).c_str(), FormatE(m.steady_heading_error).c_str(), FormatE(m.peak_v).c_str(),
      FormatE(m.peak_w).c_str(), FormatE(m.rms_u_v).c_str(), FormatE(m.rms_u_w).c_str());
  std::printf("\nVerdicts\n");
  for (const fogpss::ClaimVerdict& v : claims) std::printf("  %s\n", v.Line().c_str());
  if (!paths.empty()) {
    std::printf("\nThe same gains on every path\n");
    for (const PathCase& p : paths)
      std::printf("  %-8s position entry %9s s  steady |p_r - p| %s  peak |v| %s  peak |w| %s  %s\n", ToString(p.path),
                  FormatG(p.metrics.position_entry_time).c_str(), FormatE(p.metrics.steady_position_error).c_str(),
                  FormatE(p.metrics.peak_v).c_str(), FormatE(p.metrics.peak_w).c_str(),
                  p.status != SolverStatus::kSuccess ? ToString(p.status)
                  : p.AllClaimsHold()                ? "all hold"
                                                     : "SOME FAIL");
  }
}

void WritePaths(const std::string& dir, const std::vector<PathCase>& paths, OutputSet* outputs, nlohmann::json* j) {
  std::vector<double> index, entry, steady, peak_v, peak_w, hold;
  nlohmann::json rows = nlohmann::json::array();
  bool all = true;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const PathCase& p = paths[i];
    index.push_back(static_cast<double>(i));
    entry.push_back(p.metrics.position_entry_time);
    steady.push_back(p.metrics.steady_position_error);
    peak_v.push_back(p.metrics.peak_v);
    peak_w.push_back(p.metrics.peak_w);
    hold.push_back(p.AllClaimsHold() ? 1.0 : 0.0);
    nlohmann::json row = MetricsJson(p.metrics);
    row["path"] = ToString(p.path);
    row["status"] = ToString(p.status);
    row["claims"] = ClaimsJson(p.claims);
    row["claims_hold"] = p.AllClaimsHold();
    all = all && p.AllClaimsHold();
    rows.push_back(row);
  }
  (*j)["paths"] = rows;
  (*j)["paths_all_claims_hold"] = all;
  std::string error;
  const std::string csv = dir + "/paths.csv";
  const bool written = WriteCsvColumns(csv,
                                      {{"index (0 circle, 1 figure8, 2 line)", &index},
                                       {"position_entry_time", &entry},
                                       {"steady_position_error", &steady},
                                       {"peak_v", &peak_v},
                                       {"peak_w", &peak_w},
                                       {"claims_hold", &hold}},
                                      &error);
  RecordOutput(csv, written, error, outputs);
}

int RunSimulateWmr(const WmrArgs& a) {
  std::string error, source;
  int code = kExitSuccess;
  const std::optional<WmrConfig> prepared = PrepareModelConfig<WmrConfig>(
      kCommand, a, LoadWmrConfig, [&a](WmrConfig* c, std::string* e) { return ApplyArgs(a, c, e); }, &source, &code);
  if (!prepared) return code;
  const WmrConfig& config = *prepared;

  const WmrBounds bounds = ComputeWmrBounds(config);
  for (int i = 0; i < kChannels; ++i)
    if (!bounds.channel[i].gain_condition)
      Warn(kCommand,
           std::string(i == 0 ? "longitudinal" : "heading") +
               " channel: beta_bar does not exceed u_max / (delta eps) = " + FormatG(bounds.channel[i].threshold));
  for (const std::string& w : bounds.warnings) Warn(kCommand, "premise: " + w);

  ProgressReporter progress("frode simulate wmr", a.quiet || a.json);
  const WmrTrajectory tr = SimulateWmr(config, [&](std::size_t n, std::size_t total) {
    progress.Update(n, total, "t = " + FormatG(static_cast<double>(n) * config.simulation.h));
  });
  progress.Finish();
  if (tr.t.empty())
    return Fail(kCommand, tr.message, tr.status == SolverStatus::kInvalidInput ? kExitUsage : kExitFailure);
  const WmrMetrics metrics = ComputeMetrics(tr, config);
  const std::vector<fogpss::ClaimVerdict> claims = EvaluateClaims(tr, config, bounds);

  OutputSet outputs(a.out_dir);
  const std::string csv = a.out_dir + "/trajectory.csv";
  const bool csv_written = RecordOutput(csv, WriteTrajectory(csv, tr, &error), error, &outputs);
  if (!a.no_plots && csv_written)
    RenderPlots(a.out_dir, csv, config,
                std::string(ToString(config.reference.path)) + ", alpha = " + FormatG(config.controller.alpha) +
                    ", h = " + FormatG(tr.h),
                &outputs);

  nlohmann::json j;
  j["model"] = "wmr";
  j["path"] = ToString(config.reference.path);
  j["alpha"] = config.controller.alpha;
  j["bounds"] = BoundsJson(bounds);
  j.update(VerdictsJson(MetricsJson(metrics), claims));
  std::vector<PathCase> paths;
  if (!a.no_paths) {
    ProgressReporter p2("paths", a.quiet || a.json);
    paths = RunPathCases(config);
    p2.Finish();
    WritePaths(a.out_dir, paths, &outputs, &j);
  }
  j["history"] = frode::ToString(tr.history);
  return FinishModelRun(
      kCommand, a, tr, config.simulation.T, source,
      [&] { PrintText(config, source, tr, bounds, metrics, claims, paths); }, csv_written, csv, &outputs, &j);
}

CommandAction SetupSimulateWmr(CLI::App& sim) {
  auto args = std::make_shared<WmrArgs>();
  CLI::App* cmd = sim.add_subcommand(
      "wmr",
      "Nonholonomic wheeled robot (eq. (9)) tracking a reference robot under the FOGPSS law: bounds, "
      "claims as verdicts, every reference path, CSV, PNG plots");
  args->out_dir = "out/wmr";
  AddModelRunOptions(cmd, "YAML config (models/wmr/default.yaml documents every field; absent keys keep the defaults)",
                     args.get());
  cmd->add_option("--path", args->path, "Reference path: circle, figure8 or line (default from the config: circle)");
  cmd->add_option("--alpha", args->alpha, "FOGPSS order in (0, 1) (default 0.5)");
  cmd->add_option("--h", args->h, "Sampling period in s (default 1e-3)");
  cmd->add_option("--T", args->T, "Final time in s (default 20)");
  cmd->add_flag("--no-paths", args->no_paths, "Do not run the same gains on the other paths");
  AddAdaptiveFlags(cmd, &args->adaptive);
  args->command = cmd;
  return [args] { return RunSimulateWmr(*args); };
}

}  // namespace

FRODE_REGISTER_MODEL(simulate, wmr, 30,
                     "nonholonomic wheeled robot tracking a reference robot, FOGPSS velocity channels",
                     SetupSimulateWmr);

}  // namespace frode::cli
