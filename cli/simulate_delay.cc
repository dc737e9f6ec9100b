// frode simulate delay: the chain of integrators with an input time delay of the paper's
// eq. (8) under the FOGPSS or the PSS law acting through the delay (sampled-data, or the
// continuous law as a delay FDE with --formulation continuous): claims
// as verdicts, the other law beside it, the tau sweep and the largest tau keeping the
// claims by bisection, CSV, plots, JSON. docs/input-delay.md.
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
#include "frode/models/input_delay/metrics.h"

namespace frode::cli {
namespace {

using namespace frode::input_delay;
using fogpss::FormatE;
using fogpss::FormatG;

constexpr const char* kCommand = "simulate delay";

struct DelayArgs : ModelRunArgs {
  std::string law, formulation, tau, h, T;
  bool no_compare = false, no_sweep = false;
  AdaptiveFlags adaptive;             // --adaptive --rtol --atol
  const CLI::App* command = nullptr;  // which of them were given
};

bool WriteTrajectory(const std::string& file, const DelayTrajectory& tr, std::string* error) {
  return WriteCsvColumns(file,
                         {{"t", &tr.t},
                          {"y", &tr.y},
                          {"y_r", &tr.y_r},
                          {"e", &tr.e},
                          {"sigma", &tr.sigma},
                          {"e_tilde", &tr.e_tilde},
                          {"i_omega", &tr.i_omega},
                          {"u", &tr.u},
                          {"u_applied", &tr.u_applied}},
                         error);
}

nlohmann::json MetricsJson(const DelayMetrics& m) {
  return {{"region_entry_time", JsonNumber(m.region_entry_time)},
          {"steady_error", JsonNumber(m.steady_error)},
          {"rms_error", JsonNumber(m.rms_error)},
          {"peak_u", JsonNumber(m.peak_u)},
          {"peak_u_after_1s", JsonNumber(m.peak_u_after_layer)},
          {"rms_u", JsonNumber(m.rms_u)}};
}

nlohmann::json MarginJson(const DelayMargin& m) {
  return {{"law", ToString(m.law)},
          {"holds_at_zero", m.holds_at_zero},
          {"holds_at_tau_max", m.holds_at_max},
          {"largest_tau", JsonNumber(m.largest_tau)},
          {"first_failing_tau", JsonNumber(m.first_failing)},
          {"simulations", m.simulations}};
}

void RenderPlots(const std::string& dir, const std::string& csv, const fogpss::ChannelTheorem& q,
                 const std::string& label, OutputSet* outputs) {
  auto render = [outputs](const PlotSpec& spec) { RenderRecorded(spec, outputs); };
  PlotSpec e;
  e.output_png = dir + "/e.png";
  e.title = "Tracking error e = y_r - y  [" + label + "]";
  e.x_label = "t (s)";
  e.y_label = "e";
  e.series = {{csv, "t", "e", "e", "lines", "lw 2 lc rgb '#1f77b4'"}};
  e.lines = {{q.radius, "claimed region"}, {-q.radius, ""}};
  e.extra_commands = {"set yrange [" + FormatG(-4 * q.radius) + ":" + FormatG(4 * q.radius) + "]"};
  render(e);
  PlotSpec u;
  u.output_png = dir + "/u.png";
  u.title = "Input: computed u(t) and applied u(t - tau)  [" + label + "]";
  u.x_label = "t (s)";
  u.y_label = "u";
  u.series = {{csv, "t", "u", "u", "lines", "lw 2 lc rgb '#1f77b4'"},
              {csv, "t", "u_applied", "u(t - tau)", "lines", "lw 1.5 lc rgb '#d62728'"}};
  u.lines = {{q.u_max, "u_max"}, {-q.u_max, ""}};
  u.extra_commands = {"set yrange [" + FormatG(-3 * q.u_max) + ":" + FormatG(3 * q.u_max) + "]"};
  render(u);
}

void WriteSweep(const std::string& dir, const std::vector<SweepRow>& rows, bool plots, OutputSet* outputs) {
  std::vector<double> tau, pss_steady, fo_steady, pss_hold, fo_hold;
  for (const SweepRow& r : rows) {
    if (r.law == Law::kPss) {
      tau.push_back(r.tau);
      pss_steady.push_back(r.metrics.steady_error);
      pss_hold.push_back(r.claims_hold ? 1.0 : 0.0);
    } else {
      fo_steady.push_back(r.metrics.steady_error);
      fo_hold.push_back(r.claims_hold ? 1.0 : 0.0);
    }
  }
  std::string error;
  const std::string csv = dir + "/sweep.csv";
  const bool written = WriteCsvColumns(csv,
                                      {{"tau", &tau},
                                       {"steady_error_pss", &pss_steady},
                                       {"steady_error_fogpss", &fo_steady},
                                       {"claims_hold_pss", &pss_hold},
                                       {"claims_hold_fogpss", &fo_hold}},
                                      &error);
  if (!RecordOutput(csv, written, error, outputs)) return;
  if (!plots) return;
  PlotSpec spec;
  spec.output_png = dir + "/sweep.png";
  spec.title = "Steady error max |e| on [T/2, T] over the input delay";
  spec.x_label = "tau (s)";
  spec.y_label = "max |e|";
  spec.log_y = true;
  spec.series = {{csv, "tau", "steady_error_pss", "PSS", "linespoints", "pt 7"},
                 {csv, "tau", "steady_error_fogpss", "FOGPSS", "linespoints", "pt 5"}};
  RenderRecorded(spec, outputs);
}

bool ApplyArgs(const DelayArgs& a, InputDelayConfig* c, std::string* error) {
  if (!a.law.empty()) {
    const auto law = LawFromString(a.law);
    if (!law) return *error = "--law: unknown law '" + a.law + "' (known: pss, fogpss)", false;
    c->controller.law = *law;
  }
  if (!a.formulation.empty()) {
    const auto f = automobile::FormulationFromString(a.formulation);
    if (!f)
      return *error = "--formulation: unknown formulation '" + a.formulation + "' (known: sampled, continuous)", false;
    c->simulation.formulation = *f;
  }
  ApplyAdaptiveFlags(a.adaptive, *a.command, &c->simulation);
  return ApplyNumberOverrides(
      {{a.tau, "--tau", &c->delay.tau, true}, {a.h, "--h", &c->simulation.h}, {a.T, "--T", &c->simulation.T}}, error);
}

void PrintRun(const DelayTrajectory& tr, const InputDelayConfig& c, const DelayMetrics& m,
              const std::vector<fogpss::ClaimVerdict>& claims) {
  std::printf("\n%s at tau = %s: %zu samples, %s, %.3f s, %s\n", ToString(tr.law), FormatG(tr.tau).c_str(), tr.size(),
              StepsLabel(tr, c.simulation).c_str(), tr.seconds, ToString(tr.status));
  std::printf("  region entry %s s, steady |e| %s, rms e %s, peak |u| %s (after 1 s %s)\n",
              FormatG(m.region_entry_time).c_str(), FormatE(m.steady_error).c_str(), FormatE(m.rms_error).c_str(),
              FormatE(m.peak_u).c_str(), FormatE(m.peak_u_after_layer).c_str());
  for (const fogpss::ClaimVerdict& v : claims) std::printf("  %s\n", v.Line().c_str());
}

int RunSimulateDelay(const DelayArgs& a) {
  std::string error, source;
  int code = kExitSuccess;
  const std::optional<InputDelayConfig> prepared = PrepareModelConfig<InputDelayConfig>(
      kCommand, a, LoadInputDelayConfig, [&a](InputDelayConfig* c, std::string* e) { return ApplyArgs(a, c, e); },
      &source, &code);
  if (!prepared) return code;
  const InputDelayConfig& config = *prepared;

  const Law law = config.controller.law, other_law = law == Law::kPss ? Law::kFogpss : Law::kPss;
  const fogpss::ChannelTheorem q = ComputeDelayTheorem(config, law);
  if (!q.gain_condition) Warn(kCommand, "the gain does not exceed u_max / (delta eps) = " + FormatG(q.threshold));
  ProgressReporter progress("frode simulate delay", a.quiet || a.json);
  const DelayTrajectory tr =
      SimulateDelay(config, [&](std::size_t n, std::size_t total) { progress.Update(n, total, ""); });
  progress.Finish();
  if (tr.t.empty())
    return Fail(kCommand, tr.message, tr.status == SolverStatus::kInvalidInput ? kExitUsage : kExitFailure);
  const DelayMetrics metrics = ComputeMetrics(tr, config, q);
  const auto claims = EvaluateClaims(tr, config, q);

  OutputSet outputs(a.out_dir);
  const std::string csv = a.out_dir + "/trajectory.csv";
  const bool csv_written = RecordOutput(csv, WriteTrajectory(csv, tr, &error), error, &outputs);
  if (!a.no_plots && csv_written)
    RenderPlots(a.out_dir, csv, q,
                std::string(ToString(law)) + ", tau = " + FormatG(tr.tau) + ", " +
                    (tr.adaptive ? "adaptive rtol = " + FormatG(config.simulation.rtol) : "h = " + FormatG(tr.h)),
                &outputs);

  nlohmann::json j;
  j["model"] = "delay";
  j["law"] = ToString(law);
  j["tau"] = tr.tau;
  j["theorem"] = {{"u_max", q.u_max},
                  {"gain_threshold", q.threshold},
                  {"radius", q.radius},
                  {"beta_hat", q.beta_hat},
                  {"gain_condition", q.gain_condition}};
  j.update(VerdictsJson(MetricsJson(metrics), claims));
  std::unique_ptr<DelayTrajectory> other;
  DelayMetrics other_metrics;
  std::vector<fogpss::ClaimVerdict> other_claims;
  if (!a.no_compare) {
    other = std::make_unique<DelayTrajectory>(SimulateDelay(config, other_law, config.delay.tau));
    const fogpss::ChannelTheorem oq = ComputeDelayTheorem(config, other_law);
    other_metrics = ComputeMetrics(*other, config, oq);
    other_claims = EvaluateClaims(*other, config, oq);
    j["comparison"] = VerdictsJson(MetricsJson(other_metrics), other_claims);
    j["comparison"]["law"] = ToString(other_law);
    j["comparison"]["status"] = ToString(other->status);
    AddStepsJson(*other, config.simulation, &j["comparison"]);
  }
  std::vector<DelayMargin> margins;
  if (!a.no_sweep) {
    ProgressReporter p2("tau sweep and bisection", a.quiet || a.json);
    const std::vector<SweepRow> rows = RunSweep(config);
    WriteSweep(a.out_dir, rows, !a.no_plots, &outputs);
    nlohmann::json sweep = nlohmann::json::array();
    for (const SweepRow& r : rows) {
      nlohmann::json row = MetricsJson(r.metrics);
      row["tau"] = r.tau;
      row["law"] = ToString(r.law);
      row["status"] = ToString(r.status);
      row["claims_hold"] = r.claims_hold;
      sweep.push_back(row);
    }
    j["sweep"] = sweep;
    for (Law l : {Law::kPss, Law::kFogpss}) margins.push_back(FindLargestDelay(config, l));
    p2.Finish();
    j["largest_tau"] = {MarginJson(margins[0]), MarginJson(margins[1])};
  }
  j["formulation"] = automobile::ToString(tr.formulation);
  j["history"] = frode::ToString(tr.history);
  AddStepsJson(tr, config.simulation, &j);
  const auto print_text = [&] {
    std::printf("Chain of %d integrators with input delay (Chen & Chen (8)), %s, T = %s, history %s\n",
                config.plant.order,
                tr.formulation == Formulation::kSampled ? "sampled-data" : "continuous (delay FDE, pi2-implicit)",
                FormatG(config.simulation.T).c_str(), frode::ToString(tr.history));
    std::printf("config        %s\n", source.c_str());
    std::printf("bounds        u_max %s, gain threshold %s (%s), region %s, beta_hat %s\n", FormatG(q.u_max).c_str(),
                FormatG(q.threshold).c_str(), q.gain_condition ? "met" : "NOT met", FormatG(q.radius).c_str(),
                FormatG(q.beta_hat).c_str());
    PrintRun(tr, config, metrics, claims);
    if (other) PrintRun(*other, config, other_metrics, other_claims);
    for (const DelayMargin& m : margins)
      std::printf("\nlargest tau keeping every claim, %s: %s\n", ToString(m.law),
                  !m.holds_at_zero ? "none (the claims fail at tau = 0)"
                  : m.holds_at_max ? (">= tau_max = " + FormatG(config.sweep.tau_max)).c_str()
                                   : (FormatG(m.largest_tau) + " s (fails at " + FormatG(m.first_failing) + "; " +
                                      std::to_string(m.simulations) + " runs)")
                                         .c_str());
  };
  return FinishModelRun(kCommand, a, tr, config.simulation.T, source, print_text, csv_written, csv, &outputs, &j);
}

CommandAction SetupSimulateDelay(CLI::App& sim) {
  auto args = std::make_shared<DelayArgs>();
  CLI::App* cmd = sim.add_subcommand(
      "delay",
      "Chain of integrators with input time delay (eq. (8)) under the FOGPSS or PSS law through the delay: "
      "claims, the other law, the tau sweep, the largest tau by bisection, CSV, PNG plots");
  args->out_dir = "out/delay";
  AddModelRunOptions(cmd, "YAML config (models/input_delay/default.yaml documents every field)", args.get());
  cmd->add_option("--law", args->law, "fogpss or pss (default from the config: fogpss)");
  cmd->add_option("--formulation", args->formulation,
                  "sampled (digital controller, ZOH; default) or continuous (delay FDE, pi2-implicit)");
  cmd->add_option("--tau", args->tau, "Input delay in s (default 0.02)");
  cmd->add_option("--h", args->h, "Sampling period (sampled) or step (continuous) in s (default 1e-3)");
  cmd->add_option("--T", args->T, "Final time in s (default 10)");
  cmd->add_flag("--no-compare", args->no_compare, "Do not run the other law beside this one");
  cmd->add_flag("--no-sweep", args->no_sweep, "Skip the tau sweep and the bisection");
  AddAdaptiveFlags(cmd, &args->adaptive);
  args->command = cmd;
  return [args] { return RunSimulateDelay(*args); };
}

}  // namespace

FRODE_REGISTER_MODEL(simulate, delay, 50,
                     "chain of integrators with input time delay, FOGPSS and PSS through the delay, largest tau",
                     SetupSimulateDelay);

}  // namespace frode::cli
