// frode simulate robot: the two-link manipulator of the paper's robot example under
// Novakovic's PSS law or the FOGPSS law, with the bounds report, the claims as verdicts,
// the other law beside it, CSV, plots and the payload robustness grid. docs/robot.md.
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
#include "frode/models/robot/config.h"
#include "frode/models/robot/metrics.h"
#include "frode/models/robot/robustness.h"
#include "frode/models/robot/simulate.h"
#include "frode/models/robot/theorem.h"

namespace frode::cli {
namespace {

using namespace frode::robot;
using fogpss::FormatE;
using fogpss::FormatG;

constexpr const char* kCommand = "simulate robot";

struct RobotArgs {
  std::string config_file;
  std::string law;
  std::string formulation;
  std::string h;
  std::string T;
  std::string out_dir = "out/robot";
  bool json = false;
  bool quiet = false;
  bool no_robustness = false;
  bool no_plots = false;
  bool no_compare = false;
  AdaptiveFlags adaptive;             // --adaptive --rtol --atol
  const CLI::App* command = nullptr;  // which of them were given
};

bool WriteTrajectory(const std::string& path, const RobotTrajectory& tr, std::string* error) {
  std::vector<CsvColumn> cols = {{"t", &tr.t}};
  for (int i = 0; i < kJoints; ++i) {
    const JointSeries& j = tr.joint[i];
    const std::string n = std::to_string(i + 1);
    for (const auto& [name, col] : std::vector<std::pair<std::string, const std::vector<double>*>>{
             {"q", &j.q}, {"q_d", &j.q_d}, {"e", &j.e}, {"de", &j.de}, {"e_tilde", &j.e_tilde},
             {"i_omega", &j.i_omega}, {"u", &j.u}}) {
      cols.push_back({name + n, col});
    }
  }
  for (const auto& [name, col] : std::vector<std::pair<std::string, const std::vector<double>*>>{
           {"x", &tr.x}, {"y", &tr.y}, {"x_d", &tr.x_d}, {"y_d", &tr.y_d}}) {
    cols.push_back({name, col});
  }
  return WriteCsvColumns(path, cols, error);
}

std::string Edge(double y, const std::string& colour, const std::string& title) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", y);
  return std::string(buf) + " with lines dashtype 2 lw 1.5 lc rgb '" + colour + "' " +
         (title.empty() ? "notitle" : "title '" + title + "'");
}

void RenderPlots(const std::string& dir, const std::string& csv, const RobotConfig& config,
                 const RobotTheorem& theorem, const std::string& label, OutputSet* outputs) {
  auto render = [outputs](const PlotSpec& spec) { RenderRecorded(spec, outputs); };
  const char* colours[kJoints] = {"#1f77b4", "#d62728"};
  const double eps = config.controller.epsilon;
  for (int i = 0; i < kJoints; ++i) {
    const std::string n = std::to_string(i + 1);
    PlotSpec spec;
    spec.output_png = dir + "/e" + n + ".png";
    spec.title = "Joint " + n + " tracking error e" + n + " = q_d" + n + " - q" + n + "  [" + label + "]";
    spec.x_label = "t (s)";
    spec.y_label = "e" + n + " (rad)";
    spec.series.push_back({csv, "t", "e" + n, "e" + n, "lines", "lw 2 lc rgb '" + std::string(colours[i]) + "'"});
    const double r = theorem.joint[i].radius;
    spec.function_series = {Edge(eps, "#2ca02c", "eps band +-" + FormatG(eps)), Edge(-eps, "#2ca02c", ""),
                            Edge(r, "#ff7f0e", "claimed region +-" + FormatG(r)), Edge(-r, "#ff7f0e", "")};
    spec.extra_commands = {"set yrange [" + FormatG(-3 * r) + ":" + FormatG(3 * r) + "]"};
    render(spec);
  }
  PlotSpec torque;
  torque.output_png = dir + "/torques.png";
  torque.title = "Joint torques  [" + label + "]";
  torque.x_label = "t (s)";
  torque.y_label = "u (N m)";
  for (int i = 0; i < kJoints; ++i) {
    const std::string n = std::to_string(i + 1);
    torque.series.push_back({csv, "t", "u" + n, "u" + n, "lines", "lw 2 lc rgb '" + std::string(colours[i]) + "'"});
    torque.function_series.push_back(Edge(theorem.joint[i].u_max, colours[i], "torque bound joint " + n + " = " + FormatG(theorem.joint[i].u_max)));
  }
  torque.extra_commands = {"set yrange [" + FormatG(-1.5 * theorem.joint[0].u_max) + ":" +
                           FormatG(1.5 * theorem.joint[0].u_max) + "]"};
  render(torque);
  PlotSpec path;
  path.output_png = dir + "/path.png";
  path.title = "End-effector path against the reference  [" + label + "]";
  path.x_label = "x (m)";
  path.y_label = "y (m)";
  path.series.push_back({csv, "x_d", "y_d", "reference", "lines", "lw 3 lc rgb '#999999'"});
  path.series.push_back({csv, "x", "y", "end effector", "lines", "lw 1.5 lc rgb '#1f77b4'"});
  path.extra_commands = {"set size ratio -1"};
  render(path);
}

// robustness.csv and, with plots, robustness.png, recorded in *outputs.
void WriteRobustness(const std::string& dir, const std::vector<RobustnessCase>& grid,
                     const RobotConfig& config, bool plots, OutputSet* outputs) {
  std::vector<double> index, payload, steady1, steady2, peak1, peak2, hold;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    index.push_back(static_cast<double>(i));
    payload.push_back(grid[i].payload);
    steady1.push_back(grid[i].metrics.joint[0].steady_error);
    steady2.push_back(grid[i].metrics.joint[1].steady_error);
    peak1.push_back(grid[i].metrics.joint[0].peak_torque_after_layer);
    peak2.push_back(grid[i].metrics.joint[1].peak_torque_after_layer);
    hold.push_back(grid[i].AllClaimsHold() ? 1.0 : 0.0);
  }
  std::string error;
  const std::string csv = dir + "/robustness.csv";
  const bool written = WriteCsvColumns(csv,
                                      {{"index", &index},
                                       {"payload", &payload},
                                       {"steady_error1", &steady1},
                                       {"steady_error2", &steady2},
                                       {"peak_torque_after_1s1", &peak1},
                                       {"peak_torque_after_1s2", &peak2},
                                       {"claims_hold", &hold}},
                                      &error);
  if (!RecordOutput(csv, written, error, outputs)) return;
  if (!plots) return;
  PlotSpec spec;
  spec.output_png = dir + "/robustness.png";
  spec.title = std::string("Steady error max |e| on [T/2, T] over the payload box (") +
               ToString(config.controller.law) + ")";
  spec.x_label = "payload (kg)";
  spec.y_label = "rad";
  spec.series = {{csv, "payload", "steady_error1", "joint 1", "linespoints", "pt 7"},
                 {csv, "payload", "steady_error2", "joint 2", "linespoints", "pt 5"}};
  spec.lines = {{config.controller.epsilon, "eps"}};
  RenderRecorded(spec, outputs);
}

nlohmann::json MetricsJson(const RobotMetrics& m) {
  nlohmann::json joints = nlohmann::json::array();
  for (const JointMetrics& j : m.joint)
    joints.push_back({{"band_entry_time", JsonNumber(j.band_entry_time)},
                      {"region_entry_time", JsonNumber(j.region_entry_time)},
                      {"steady_error", JsonNumber(j.steady_error)},
                      {"peak_torque", JsonNumber(j.peak_torque)},
                      {"peak_torque_after_1s", JsonNumber(j.peak_torque_after_layer)},
                      {"rms_torque", JsonNumber(j.rms_torque)},
                      {"max_abs_i_omega", JsonNumber(j.max_abs_i_omega)}});
  return {{"joints", joints}, {"max_tip_error", JsonNumber(m.max_tip_error)}};
}

nlohmann::json TheoremJson(const RobotTheorem& q) {
  nlohmann::json joints = nlohmann::json::array();
  for (int i = 0; i < kJoints; ++i)
    joints.push_back({{"u_max", q.joint[i].u_max},
                      {"u_max_along_reference", q.u_max_reference[i]},
                      {"gain_threshold", q.joint[i].threshold},
                      {"radius", q.joint[i].radius},
                      {"beta_hat", q.joint[i].beta_hat},
                      {"gain_condition", q.joint[i].gain_condition},
                      {"derivative_bound", q.derivative_bound[i]}});
  return {{"joints", joints}, {"satisfied", q.satisfied}, {"gain_condition", q.gain_condition},
          {"violations", q.assumption_violations}};
}

// The summary.json of one run (the automobile's conventions: NaN is null).
nlohmann::json SummaryJson(const RobotConfig& config, const std::string& source,
                           const RobotTrajectory& tr, const RobotTheorem& theorem,
                           const RobotMetrics& metrics, const std::vector<fogpss::ClaimVerdict>& claims,
                           const RobotTrajectory* other, const RobotMetrics* other_metrics,
                           const std::vector<fogpss::ClaimVerdict>& other_claims,
                           const std::vector<RobustnessCase>& grid, bool robustness) {
  const Law law = tr.law;
  nlohmann::json j;
  j["model"] = "robot";
  j["law"] = ToString(law);
  j["theorem"] = TheoremJson(theorem);
  j["theorem_satisfied"] = theorem.satisfied;
  j["metrics"] = MetricsJson(metrics);
  j["claims"] = ClaimsJson(claims);
  j["all_claims_hold"] = std::all_of(claims.begin(), claims.end(), [](const auto& c) { return c.holds; });
  if (other) {
    j["comparison"] = {{"law", ToString(other->law)},
                       {"status", ToString(other->status)},
                       {"metrics", MetricsJson(*other_metrics)},
                       {"claims", ClaimsJson(other_claims)}};
  }
  j["formulation"] = ToString(tr.formulation);
  j["status"] = ToString(tr.status);
  if (!tr.message.empty()) j["message"] = tr.message;
  if (!tr.adaptive) j["h"] = tr.h;  // an adaptive run has "mesh" instead, as frode solve
  j["T"] = config.simulation.T;
  j["steps"] = tr.size() == 0 ? 0 : tr.size() - 1;
  AddStepsJson(tr, config.simulation, &j);
  j["history"] = frode::ToString(tr.history);
  j["seconds"] = tr.seconds;
  j["payload"] = config.payload.mass;
  j["config"] = source;
  if (robustness) {
    nlohmann::json rows = nlohmann::json::array();
    bool all = true;
    for (const RobustnessCase& c : grid) {
      nlohmann::json row = MetricsJson(c.metrics);
      row["payload"] = c.payload;
      row["status"] = ToString(c.status);
      row["claims_hold"] = c.AllClaimsHold();
      all = all && c.AllClaimsHold();
      rows.push_back(row);
    }
    j["robustness"] = rows;
    j["robustness_all_claims_hold"] = all;
  }
  return j;
}

// Applies the command-line overrides; false with the message on a bad value.
bool ApplyArgs(const RobotArgs& a, RobotConfig* config, std::string* error) {
  if (!a.law.empty()) {
    const auto law = LawFromString(a.law);
    if (!law) return *error = "--law: unknown law '" + a.law + "' (known: pss, fogpss)", false;
    config->controller.law = *law;
  }
  if (!a.formulation.empty()) {
    const auto f = FormulationFromString(a.formulation);
    if (!f) return *error = "--formulation: unknown formulation '" + a.formulation + "' (known: sampled, continuous)", false;
    config->simulation.formulation = *f;
  }
  for (const auto& [text, name, target] : {std::tuple{a.h, "--h", &config->simulation.h},
                                           std::tuple{a.T, "--T", &config->simulation.T}}) {
    if (text.empty()) continue;
    const auto v = ParseNumber(text);
    if (!v || !(*v > 0.0) || !std::isfinite(*v))
      return *error = std::string(name) + ": must be a number > 0, got '" + text + "'", false;
    *target = *v;
  }
  ApplyAdaptiveFlags(a.adaptive, *a.command, &config->simulation);
  return true;
}

void PrintText(const RobotConfig& c, const std::string& source, const RobotTrajectory& tr,
               const RobotTheorem& theorem, const RobotMetrics& m,
               const std::vector<fogpss::ClaimVerdict>& claims, const RobotTrajectory* other,
               const RobotMetrics* other_metrics, const std::vector<RobustnessCase>& grid,
               bool robustness, const std::vector<std::string>& written) {
  std::printf("Two-link manipulator, %s law (Chen & Chen, after Novakovic)\n", ToString(tr.law));
  std::printf("config        %s\n", source.c_str());
  std::printf("payload       %s kg (box [%s, %s])\n", FormatG(c.payload.mass).c_str(),
              FormatG(c.payload.min).c_str(), FormatG(c.payload.max).c_str());
  for (int i = 0; i < kJoints; ++i)
    std::printf("reference %d   q_d%d = %s\n", i + 1, i + 1, c.reference[i].Describe().c_str());
  std::printf("run           %s, %s, T = %s, %zu samples, history %s, %.3f s: %s\n",
              ToString(tr.formulation), StepsLabel(tr, c.simulation).c_str(), FormatG(c.simulation.T).c_str(), tr.size(),
              frode::ToString(tr.history), tr.seconds, ToString(tr.status));
  std::printf("\nBounds\n");
  std::istringstream lines(theorem.Report());
  for (std::string line; std::getline(lines, line);) std::printf("  %s\n", line.c_str());
  auto row = [](const char* what, const RobotMetrics& r) {
    for (int i = 0; i < kJoints; ++i) {
      const JointMetrics& j = r.joint[i];
      std::printf("  %-7s joint %d  band entry %9s s  steady |e| %s  peak |u| %s (after 1 s %s)\n", what,
                  i + 1, FormatG(j.band_entry_time).c_str(), FormatE(j.steady_error).c_str(),
                  FormatE(j.peak_torque).c_str(), FormatE(j.peak_torque_after_layer).c_str());
    }
  };
  std::printf("\nMetrics\n");
  row(ToString(tr.law), m);
  if (other && other_metrics) row(ToString(other->law), *other_metrics);
  std::printf("\nVerdicts\n");
  for (const fogpss::ClaimVerdict& v : claims) std::printf("  %s\n", v.Line().c_str());
  if (robustness) {
    std::printf("\nRobustness grid over the payload box: %zu cases\n", grid.size());
    for (const RobustnessCase& rc : grid)
      std::printf("  m_p = %-6s  steady |e| %s %s  peak |u| after 1 s %s %s  %s\n",
                  FormatG(rc.payload).c_str(), FormatE(rc.metrics.joint[0].steady_error).c_str(),
                  FormatE(rc.metrics.joint[1].steady_error).c_str(),
                  FormatE(rc.metrics.joint[0].peak_torque_after_layer).c_str(),
                  FormatE(rc.metrics.joint[1].peak_torque_after_layer).c_str(),
                  rc.status != SolverStatus::kSuccess ? ToString(rc.status)
                  : rc.AllClaimsHold()               ? "all hold"
                                                     : "SOME FAIL");
  }
  std::printf("\n");
  for (const std::string& w : written) std::printf("wrote         %s\n", w.c_str());
}

int RunSimulateRobot(const RobotArgs& a) {
  std::string error;
  RobotConfig config;
  if (!a.config_file.empty()) {
    auto loaded = LoadRobotConfig(a.config_file, &error);
    if (!loaded) return Fail(kCommand, error, kExitUsage);
    config = *loaded;
  }
  if (!ApplyArgs(a, &config, &error)) return Fail(kCommand, error, kExitUsage);
  const std::string source = a.config_file.empty() ? "default configuration" : a.config_file;
  if (!config.IsValid(&error)) return Fail(kCommand, source + " with the command-line options: " + error, kExitUsage);
  if (!CheckOutputDirectory(a.out_dir, &error)) return Fail(kCommand, "--out: " + error, kExitUsage);

  const Law law = config.controller.law;
  const RobotTheorem theorem = ComputeRobotTheorem(config, law);
  if (!theorem.gain_condition)
    for (int i = 0; i < kJoints; ++i)
      if (!theorem.joint[i].gain_condition)
        Warn(kCommand, "joint " + std::to_string(i + 1) + ": the gain does not exceed u_max / (delta eps) = " +
                           FormatG(theorem.joint[i].threshold));
  for (const std::string& v : theorem.assumption_violations) Warn(kCommand, "assumption violated: " + v);

  ProgressReporter progress("frode simulate robot", a.quiet || a.json);
  const RobotTrajectory tr = SimulateRobot(config, [&](std::size_t n, std::size_t total) {
    progress.Update(n, total, "t = " + FormatG(config.simulation.T * static_cast<double>(n) / static_cast<double>(total)));
  });
  progress.Finish();
  if (tr.t.empty()) return Fail(kCommand, tr.message, tr.status == SolverStatus::kInvalidInput ? kExitUsage : kExitFailure);
  const RobotMetrics metrics = ComputeMetrics(tr, config, theorem);
  const std::vector<fogpss::ClaimVerdict> claims = EvaluateClaims(tr, config, theorem);

  // The other law with the same plant, for the side-by-side.
  std::unique_ptr<RobotTrajectory> other;
  std::unique_ptr<RobotMetrics> other_metrics;
  std::vector<fogpss::ClaimVerdict> other_claims;
  if (!a.no_compare) {
    const Law other_law = law == Law::kPss ? Law::kFogpss : Law::kPss;
    ProgressReporter p2(std::string("frode simulate robot (") + ToString(other_law) + ")", a.quiet || a.json);
    other = std::make_unique<RobotTrajectory>(SimulateRobot(
        config, other_law, config.simulation.formulation, config.simulation.h, config.simulation.T,
        [&](std::size_t n, std::size_t total) { p2.Update(n, total, ""); }));
    p2.Finish();
    const RobotTheorem other_theorem = ComputeRobotTheorem(config, other_law);
    other_metrics = std::make_unique<RobotMetrics>(ComputeMetrics(*other, config, other_theorem));
    other_claims = EvaluateClaims(*other, config, other_theorem);
  }

  const std::string dir = a.out_dir;
  OutputSet outputs(dir);
  const std::string csv = dir + "/trajectory.csv";
  const bool csv_written = RecordOutput(csv, WriteTrajectory(csv, tr, &error), error, &outputs);
  if (!a.no_plots && csv_written) {
    const std::string label = std::string(ToString(law)) + ", " + ToString(tr.formulation) + ", " +
                              (tr.adaptive ? "adaptive rtol = " + FormatG(config.simulation.rtol) : "h = " + FormatG(tr.h));
    RenderPlots(dir, csv, config, theorem, label, &outputs);
  }

  std::vector<RobustnessCase> grid;
  if (!a.no_robustness) {
    ProgressReporter p3("robustness grid", a.quiet || a.json);
    RobustnessOptions ro;
    ro.progress = [&](std::size_t done, std::size_t total) { p3.Update(done, total, "cases"); };
    grid = RunRobustnessGrid(config, ro);
    p3.Finish();
    WriteRobustness(dir, grid, config, !a.no_plots, &outputs);
  }

  nlohmann::json j = SummaryJson(config, source, tr, theorem, metrics, claims, other.get(),
                                 other_metrics.get(), other_claims, grid, !a.no_robustness);
  outputs.WriteSummary(&j);

  if (a.json) std::cout << j.dump(2) << "\n";
  else PrintText(config, source, tr, theorem, metrics, claims, other.get(), other_metrics.get(), grid,
                 !a.no_robustness, outputs.written());
  return ModelRunExitCode(kCommand, outputs, a.json, tr.ok(), tr.message, tr.size(), csv_written, csv);
}

CommandAction SetupSimulateRobot(CLI::App& sim) {
  auto args = std::make_shared<RobotArgs>();
  CLI::App* robot = sim.add_subcommand(
      "robot",
      "Two-link planar manipulator under Novakovic's PSS law or the FOGPSS law: bounds report, "
      "claims as verdicts, the other law beside it, CSV, PNG plots, payload robustness grid");
  robot->add_option("--config", args->config_file,
                    "YAML config (models/robot/default.yaml documents every field; absent keys keep the defaults)");
  robot->add_option("--law", args->law, "pss (integer order) or fogpss (fractional); default from the config: pss");
  robot->add_option("--formulation", args->formulation, "sampled (digital controller, ZOH) or continuous (pi2-implicit)");
  robot->add_option("--h", args->h, "Sampling period / step in s (default 1e-3)");
  robot->add_option("--T", args->T, "Final time in s (default 10)");
  robot->add_option("--out", args->out_dir, "Output directory")->capture_default_str();
  robot->add_flag("--json", args->json, "Print the JSON summary on stdout (also written to DIR/summary.json)");
  robot->add_flag("--quiet", args->quiet, "No progress output");
  robot->add_flag("--no-robustness", args->no_robustness, "Skip the payload robustness grid");
  robot->add_flag("--no-plots", args->no_plots, "Skip the PNG plots");
  robot->add_flag("--no-compare", args->no_compare, "Do not run the other law beside this one");
  AddAdaptiveFlags(robot, &args->adaptive);
  args->command = robot;
  return [args] { return RunSimulateRobot(*args); };
}

}  // namespace

FRODE_REGISTER_MODEL(simulate, robot, 20,
                     "two-link planar manipulator, Novakovic's PSS and the FOGPSS law",
                     SetupSimulateRobot);

}  // namespace frode::cli
