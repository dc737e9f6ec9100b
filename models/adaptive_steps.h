#ifndef FRODE_MODELS_ADAPTIVE_STEPS_H_
#define FRODE_MODELS_ADAPTIVE_STEPS_H_

// simulation.adaptive, simulation.rtol and simulation.atol: the error-controlled steps of
// a model's continuous formulation (docs/adaptive.md, "The models' continuous loops"),
// read, checked and handed to frode::Solve the same way for every model that has them (the
// automobile, the robot, lambda-tracking, the input-delay loop) and refused the same way
// by those that are only sampled (the wmr). `Simulation` is the model's SimulationConfig,
// with the fields adaptive, rtol, atol and history. Internal: only .cc files include it
// (it includes yaml-cpp).

#include <cstddef>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

#include "frode/models/yaml_field_reader.h"
#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/options.h"

namespace frode::adaptive_steps {

// The keys `adaptive` (true/false), `rtol` and `atol` of the mapping n at `path`.
template <typename Simulation>
void Read(YamlFieldReader& r, const YAML::Node& n, const std::string& path, Simulation* s) {
  r.Bool(n, path, "adaptive", &s->adaptive);
  r.Number(n, path, "rtol", &s->rtol);
  r.Number(n, path, "atol", &s->atol);
}

// rtol in [1e-14, 1) and atol > 0 always (as SolverOptions); with adaptive, the run must be
// the continuous formulation (a digital controller samples at its fixed period h) and the
// history direct, soe or auto (fft needs a uniform mesh). Writes "<path>.<field>: <what>"
// on failure. not_continuous, when given, replaces the refusal's reason for a model that
// has no continuous formulation at all (no formulation key to point to).
template <typename Simulation>
bool IsValid(const Simulation& s, bool continuous, const std::string& path, std::string* error,
             const std::string& not_continuous = "") {
  auto fail = [&](const char* field, const std::string& what) {
    if (error) *error = path + "." + field + ": " + what;
    return false;
  };
  auto shown = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (!(s.rtol >= 1e-14 && s.rtol < 1.0))
    return fail("rtol", "must lie in [1e-14, 1), got " + shown(s.rtol));
  if (!(s.atol > 0.0 && s.atol < 1e300))
    return fail("atol", "must be a finite number > 0, got " + shown(s.atol));
  if (!s.adaptive) return true;
  if (!continuous)
    return fail("adaptive", !not_continuous.empty()
                                ? not_continuous
                                : "the sampled formulation is a digital controller with the fixed "
                                  "sample time " + path + ".h; adaptive steps need formulation continuous");
  if (s.history && *s.history != HistoryType::kDirect && *s.history != HistoryType::kSoe)
    return fail("history", std::string("adaptive steps run with history soe, direct or auto, not '") +
                               ToString(*s.history) + "': the fft needs a uniform mesh");
  return true;
}

// The history a run asks frode::Solve for: with s.adaptive the config's soe or direct, or
// kAuto, which the solver resolves for adaptive meshes (ChooseHistory: soe, docs/adaptive.md
// "History of adaptive solves"), so that the choice is made in one place; without, the
// model's own choice for its uniform mesh.
template <typename Simulation>
HistoryType RequestedHistory(const Simulation& s, HistoryType uniform) {
  return s.adaptive ? s.history.value_or(HistoryType::kAuto) : uniform;
}

// The history a run reports: what the solver ran (Solution::history), or the request when
// the solve was refused before it chose.
inline HistoryType RanHistory(HistoryType requested, HistoryType solved) {
  return solved != HistoryType::kAuto ? solved : requested;
}

// With s.adaptive: the tolerances into *options and the fixed-step fields cleared (the
// history is the caller's RequestedHistory). Without: nothing changes.
template <typename Simulation>
void Apply(const Simulation& s, SolverOptions* options) {
  if (!s.adaptive) return;
  options->adaptive = true;
  options->rtol = s.rtol;
  options->atol = s.atol;
  options->step_size = 0.0;
  options->num_steps = 0;
}

// A model's progress callback (step, num_steps) as the solver's: an adaptive run does not
// know its number of steps ahead, so it reports thousandths of [0, T] instead.
inline ProgressCallback Progress(bool adaptive, double T,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  if (!progress) return {};
  return [progress, adaptive, T](std::size_t step, std::size_t total, double t) {
    if (adaptive) progress(static_cast<std::size_t>(1000.0 * t / T), 1000);
    else progress(step, total);
  };
}

}  // namespace frode::adaptive_steps

#endif  // FRODE_MODELS_ADAPTIVE_STEPS_H_
