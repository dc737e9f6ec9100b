// Work-precision of the automobile's continuous loop (issue 19; docs/automobile.md,
// "Adaptive steps", and docs/performance.md): the error in x_e, the largest over the run's
// samples and the one at T, against the steps taken, for uniform steps h and for adaptive
// steps at rtol, each against one reference run.
//
//   build/bench/automobile_work_precision [--T 50] [--reference-h 1e-5] [--tightest-rtol 1e-8]
//                                         [--atol-factor 1e-3] [--atol A] [--history soe|direct]
//                                         [--no-uniform 1] [--csv FILE]
//
// The reference is the uniform solve at --reference-h (fft history); its own error is
// estimated by the same solve at twice the step (printed). A uniform run at a multiple of
// the reference step is compared sample by sample; an adaptive run's samples, which fall
// between the reference's, against the reference's cubic (4-point Lagrange) interpolant,
// whose error (h_ref^4 |x_e''''| / 24 ~ 1e-12 in the layer at 1e-5) is far below the
// errors measured. Every run is the default configuration (sampled parts aside) with
// formulation continuous; adaptive runs take atol = rtol * --atol-factor (1e-3) and, when
// --atol A is given, the same rtol sweep again with the fixed atol A (rows "adaptive-atol":
// an error at T below what atol = 1e-3 rtol asks for needs a smaller atol), all with
// history --history (soe, the models' default with adaptive). Seconds are CPU seconds of the process (std::clock), the figure to read on a
// shared machine.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "frode/models/automobile/config.h"
#include "frode/models/automobile/simulate.h"

namespace {

using frode::automobile::AutomobileConfig;
using frode::automobile::AutomobileTrajectory;
using frode::automobile::Formulation;

struct Args {
  double T = 50.0;
  double reference_h = 1e-5;
  double atol_factor = 1e-3;
  double tightest_rtol = 1e-8;
  double atol = 0.0;  // > 0: a second adaptive sweep with this atol
  frode::HistoryType history = frode::HistoryType::kSoe;  // of the adaptive runs
  bool uniform = true;
  std::string csv;
};

// The trajectory; its `seconds` replaced by the CPU seconds of the run.
AutomobileTrajectory Run(double T, double h, bool adaptive, double rtol, double atol,
                         frode::HistoryType history = frode::HistoryType::kSoe) {
  AutomobileConfig c;
  c.simulation.adaptive = adaptive;
  c.simulation.rtol = rtol;
  c.simulation.atol = atol;
  c.simulation.history = adaptive ? history : frode::HistoryType::kFft;
  const std::clock_t start = std::clock();
  AutomobileTrajectory tr = frode::automobile::SimulateAutomobile(c, Formulation::kContinuous, h, T);
  tr.seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  if (!tr.ok()) {
    std::fprintf(stderr, "run failed (h %g, adaptive %d, rtol %g): %s\n", h, adaptive, rtol,
                 tr.message.c_str());
    std::exit(1);
  }
  return tr;
}

// x_e of the uniform reference at t by 4-point Lagrange interpolation.
double ReferenceAt(const AutomobileTrajectory& ref, double t) {
  const std::size_t n = ref.t.size();
  const double s = t / ref.h;
  std::size_t i = static_cast<std::size_t>(std::floor(s));
  i = std::clamp<std::size_t>(i, 1, n - 3);  // nodes i-1 .. i+2
  double value = 0.0;
  for (std::size_t j = i - 1; j <= i + 2; ++j) {
    double w = 1.0;
    for (std::size_t k = i - 1; k <= i + 2; ++k)
      if (k != j) w *= (t - ref.t[k]) / (ref.t[j] - ref.t[k]);
    value += w * ref.x_e[j];
  }
  return value;
}

struct Errors {
  double max = 0.0, final = 0.0;
};

Errors Compare(const AutomobileTrajectory& run, const AutomobileTrajectory& ref) {
  Errors e;
  const double stride_real = run.h / ref.h;
  const bool nested = run.h > 0.0 && std::abs(stride_real - std::round(stride_real)) < 1e-9 * stride_real;
  const std::size_t stride = nested ? static_cast<std::size_t>(std::round(stride_real)) : 0;
  for (std::size_t n = 0; n < run.t.size(); ++n) {
    const double r = nested ? ref.x_e[n * stride] : ReferenceAt(ref, run.t[n]);
    e.max = std::max(e.max, std::abs(run.x_e[n] - r));
  }
  e.final = std::abs(run.x_e.back() - ref.x_e.back());
  return e;
}

bool Parse(int argc, char** argv, Args* a) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--T") a->T = std::atof(argv[i + 1]);
    else if (key == "--reference-h") a->reference_h = std::atof(argv[i + 1]);
    else if (key == "--atol-factor") a->atol_factor = std::atof(argv[i + 1]);
    else if (key == "--tightest-rtol") a->tightest_rtol = std::atof(argv[i + 1]);
    else if (key == "--atol") a->atol = std::atof(argv[i + 1]);
    else if (key == "--no-uniform") a->uniform = std::atoi(argv[i + 1]) == 0;
    else if (key == "--history") {
      const auto h = frode::HistoryTypeFromString(argv[i + 1]);
      if (!h) return false;
      a->history = *h;
    }
    else if (key == "--csv") a->csv = argv[i + 1];
    else return false;
  }
  return argc % 2 == 1 && a->T > 0.0 && a->reference_h > 0.0 && a->atol_factor > 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!Parse(argc, argv, &a)) {
    std::fprintf(stderr,
                 "usage: %s [--T 50] [--reference-h 1e-5] [--atol-factor 1e-3] [--atol A] "
                 "[--tightest-rtol 1e-8] [--history soe|direct] [--no-uniform 1] [--csv FILE]\n",
                 argv[0]);
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each row as it is measured
  const AutomobileTrajectory ref = Run(a.T, a.reference_h, false, 1e-6, 1e-9);
  const AutomobileTrajectory ref2 = Run(a.T, 2.0 * a.reference_h, false, 1e-6, 1e-9);
  const Errors ref_error = Compare(ref2, ref);
  std::printf("# reference: uniform h = %g, %zu steps, %.1f CPU s; the same at 2h differs by %.2e (max) %.2e "
              "(at T); x_e(T) = %.3e\n",
              ref.h, ref.accepted_steps, ref.seconds, ref_error.max, ref_error.final, ref.x_e.back());
  std::printf("# adaptive runs: history %s, atol %g rtol (rows adaptive) and %g (rows adaptive-atol)\n",
              frode::ToString(a.history), a.atol_factor, a.atol);

  std::FILE* csv = a.csv.empty() ? nullptr : std::fopen(a.csv.c_str(), "w");
  if (!a.csv.empty() && !csv) {
    std::fprintf(stderr, "cannot write %s\n", a.csv.c_str());
    return 1;
  }
  if (csv) std::fprintf(csv, "mesh,parameter,steps,rejected,error_max,error_T,cpu_seconds,h_min,h_max\n");
  std::printf("%-13s %9s %8s %8s %11s %11s %8s %10s %10s\n", "mesh", "h / rtol", "steps", "rejected",
              "err max", "err at T", "cpu s", "h_min", "h_max");
  auto report = [&](const char* mesh, double parameter, const AutomobileTrajectory& tr) {
    const Errors e = Compare(tr, ref);
    double h_min = INFINITY, h_max = 0.0;
    for (std::size_t n = 1; n < tr.t.size(); ++n) {
      h_min = std::min(h_min, tr.t[n] - tr.t[n - 1]);
      h_max = std::max(h_max, tr.t[n] - tr.t[n - 1]);
    }
    std::printf("%-13s %9.0e %8zu %8zu %11.3e %11.3e %8.3f %10.3g %10.3g\n", mesh, parameter,
                tr.accepted_steps, tr.rejected_steps, e.max, e.final, tr.seconds, h_min, h_max);
    if (csv)
      std::fprintf(csv, "%s,%.17g,%zu,%zu,%.17g,%.17g,%.17g,%.17g,%.17g\n", mesh, parameter,
                   tr.accepted_steps, tr.rejected_steps, e.max, e.final, tr.seconds, h_min, h_max);
  };
  if (a.uniform)
    for (double h : {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4}) report("uniform", h, Run(a.T, h, false, 1e-6, 1e-9));
  for (const bool fixed_atol : {false, true}) {
    if (fixed_atol && !(a.atol > 0.0)) break;
    for (double rtol : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8})
      if (rtol >= a.tightest_rtol)
        report(fixed_atol ? "adaptive-atol" : "adaptive", rtol,
               Run(a.T, 1e-3, true, rtol, fixed_atol ? a.atol : a.atol_factor * rtol, a.history));
  }
  if (csv) std::fclose(csv);
  return 0;
}
