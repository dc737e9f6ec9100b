#ifndef FRODE_CLI_ADAPTIVE_FLAGS_H_
#define FRODE_CLI_ADAPTIVE_FLAGS_H_

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "frode/models/fogpss/claims.h"
#include "frode/solvers/options.h"
#include "frode/solvers/solution.h"

namespace frode::cli {

// --adaptive --rtol R --atol A (docs/adaptive.md), shared by the subcommands that solve.
struct AdaptiveFlags {
  bool adaptive = false;
  double rtol = 1e-6;
  double atol = 1e-9;
};

void AddAdaptiveFlags(CLI::App* sub, AdaptiveFlags* flags);
// With --adaptive: sets the tolerances and clears the fixed-step fields (--h, --grading
// are then not used; the summary says so).
void ApplyAdaptiveFlags(const AdaptiveFlags& flags, SolverOptions* options);
// "adaptive, rtol R, atol A: N steps accepted (R rejected), h from H1 to H2".
std::string AdaptiveSummary(const SolverOptions& options, const Solution& solution);
// The same for a model's run on the mesh t.
std::string AdaptiveSummary(double rtol, double atol, const std::vector<double>& t,
                            std::size_t accepted, std::size_t rejected);

// A model run's steps in its JSON summary: "adaptive", "accepted_steps", "rejected_steps"
// and, for an adaptive run, "rtol", "atol" and "mesh" (the AdaptiveSummary line), which
// replaces "h" (FinishModelRun writes h only without mesh), as `frode solve` does.
void AddStepsJson(bool adaptive, double rtol, double atol, const std::vector<double>& t, std::size_t accepted,
                  std::size_t rejected, nlohmann::json* summary);
// The same from a model's trajectory (fields adaptive, t, accepted_steps, rejected_steps)
// and its config's simulation section (rtol, atol).
template <typename Trajectory, typename Simulation>
void AddStepsJson(const Trajectory& tr, const Simulation& s, nlohmann::json* summary) {
  AddStepsJson(tr.adaptive, s.rtol, s.atol, tr.t, tr.accepted_steps, tr.rejected_steps, summary);
}
// "h = 0.001" for a uniform run (the trajectory's h), the AdaptiveSummary line for an
// adaptive one: the text summary's steps.
template <typename Trajectory, typename Simulation>
std::string StepsLabel(const Trajectory& tr, const Simulation& s) {
  if (!tr.adaptive) return "h = " + fogpss::FormatG(tr.h);
  return AdaptiveSummary(s.rtol, s.atol, tr.t, tr.accepted_steps, tr.rejected_steps);
}

// A model command's flags into its config's simulation section (fields adaptive, rtol,
// atol; models/adaptive_steps.h): --adaptive sets adaptive, --rtol and --atol replace the
// config's values only when given on the command line.
template <typename Simulation>
void ApplyAdaptiveFlags(const AdaptiveFlags& flags, const CLI::App& sub, Simulation* s) {
  if (flags.adaptive) s->adaptive = true;
  if (sub.get_option("--rtol")->count() > 0) s->rtol = flags.rtol;
  if (sub.get_option("--atol")->count() > 0) s->atol = flags.atol;
}

}  // namespace frode::cli

#endif  // FRODE_CLI_ADAPTIVE_FLAGS_H_
