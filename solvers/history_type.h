#ifndef FRODE_SOLVERS_HISTORY_TYPE_H_
#define FRODE_SOLVERS_HISTORY_TYPE_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace frode {

// How a scheme's memory sum H_n = sum_{j<n} W(n, j) g_j is computed (docs/library.md,
// "History choice and the work estimate"). The strategies are registered one per line in
// history/history_list.def; kAuto is not a strategy but asks Solve() to choose one.
#define FRODE_HISTORY(enum_name, cli_name, factory, estimator) enum_name,
enum class HistoryType {
#include "frode/solvers/history/history_list.def"
  // "auto": direct below kAutoHistoryFftFromSteps steps (kAutoHistoryFftFromStepsLarge for
  // d >= kAutoHistoryLargeDimension), fft from there on, soe when the choice does not fit
  // in the memory limit or the work ceiling, and whatever the scheme and mesh accept (a
  // graded mesh: direct, or soe). Solution::history says which one ran. Adaptive solves
  // (whose step count is unknown before the first step): soe, unless max_steps is below
  // kAutoHistoryAdaptiveSoeFromMaxSteps (docs/adaptive.md, "History of adaptive solves").
  kAuto,
};
#undef FRODE_HISTORY

// The measured crossovers of `auto` (docs/library.md, "History choice and the work
// estimate"): ABM with fft beats direct from N = 256 for d = 1 and d = 10, but only
// between N = 512 and 1024 for d = 100 (direct's O(N d) sums stay in cache longer than
// fft's d transforms per block).
inline constexpr std::size_t kAutoHistoryFftFromSteps = 256;
inline constexpr std::size_t kAutoHistoryFftFromStepsLarge = 1024;
inline constexpr int kAutoHistoryLargeDimension = 64;
// Adaptive solves with `auto`: soe once SolverOptions::max_steps reaches this. Measured on
// relaxation alpha = 0.5 (docs/adaptive.md): soe overtakes direct between 150 and 250 steps
// (l1, pi2-implicit, abm); below, direct is faster by at most ~0.5 ms (soe's exponential-sum
// fit), above, soe wins by 4.5x at ~1,400 steps and 85x at ~21,500.
inline constexpr std::size_t kAutoHistoryAdaptiveSoeFromMaxSteps = 256;

const char* ToString(HistoryType type);
// "direct", "fft", "soe" and "auto".
std::optional<HistoryType> HistoryTypeFromString(std::string_view name);
// False for a registered name whose strategy is not built; true for kAuto.
bool IsAvailable(HistoryType type);
// The registered strategies' canonical names, registry order ("auto" is not among them).
std::vector<std::string> HistoryNames();

}  // namespace frode

#endif  // FRODE_SOLVERS_HISTORY_TYPE_H_
