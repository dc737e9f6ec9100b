#include "frode/cli/adaptive_flags.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "frode/cli/common.h"

namespace frode::cli {

void AddAdaptiveFlags(CLI::App* sub, AdaptiveFlags* flags) {
  sub->add_flag("--adaptive", flags->adaptive,
                "Error-controlled step size (schemes pi1-explicit, pi1-implicit, pi2-implicit, abm, "
                "l1; history direct, soe or auto = soe): the fixed-step options (--h, --grading) "
                "are not used");
  sub->add_option("--rtol", flags->rtol, "--adaptive: relative tolerance in [1e-14, 1)")
      ->check(FiniteIn(1e-14, 1.0, false, true))->capture_default_str();
  sub->add_option("--atol", flags->atol, "--adaptive: absolute tolerance > 0")
      ->check(FiniteIn(0.0, 1e300, true))->capture_default_str();
}

void ApplyAdaptiveFlags(const AdaptiveFlags& flags, SolverOptions* options) {
  if (!flags.adaptive) return;
  options->adaptive = true;
  options->rtol = flags.rtol;
  options->atol = flags.atol;
  options->step_size = 0.0;
  options->num_steps = 0;
  options->mesh_grading = 1.0;
}

std::string AdaptiveSummary(const SolverOptions& options, const Solution& solution) {
  return AdaptiveSummary(options.rtol, options.atol, solution.t, solution.stats.accepted_steps,
                         solution.stats.rejected_steps);
}

std::string AdaptiveSummary(double rtol, double atol, const std::vector<double>& t,
                            std::size_t accepted, std::size_t rejected) {
  double smallest = INFINITY, largest = 0.0;
  for (std::size_t n = 1; n < t.size(); ++n) {
    smallest = std::min(smallest, t[n] - t[n - 1]);
    largest = std::max(largest, t[n] - t[n - 1]);
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "adaptive, rtol %.3g, atol %.3g: %zu steps accepted (%zu rejected), h from %.3g to %.3g",
                rtol, atol, accepted, rejected, smallest, largest);
  return buf;
}

void AddStepsJson(bool adaptive, double rtol, double atol, const std::vector<double>& t, std::size_t accepted,
                  std::size_t rejected, nlohmann::json* summary) {
  nlohmann::json& j = *summary;
  j["adaptive"] = adaptive;
  j["accepted_steps"] = accepted;
  j["rejected_steps"] = rejected;
  if (!adaptive) return;
  j["rtol"] = rtol;
  j["atol"] = atol;
  j["mesh"] = AdaptiveSummary(rtol, atol, t, accepted, rejected);
}

}  // namespace frode::cli
