// Cost of the multiprecision series fallback (verification/mittag_leffler_multiprecision.h):
// a first evaluation at a new parameter set (coefficients computed: with the Gamma
// recurrence for alpha = 3/4, one mpfr_gamma each for alpha = 1.9) against a repeated one
// (coefficients cached, only the summation). Measured, never asserted.
#include <complex>

#include <benchmark/benchmark.h>

#include "verification/mittag_leffler_multiprecision.h"

namespace {

using frode::internal::MultiprecisionSeries;
using frode::internal::MultiprecisionSeriesResult;

struct Case {
  double alpha, beta, gamma;
  std::complex<double> z;
};

// Range(0) selects the case: 0 is alpha = 0.75, beta = 1, gamma = 0.5, z = 50 exp(i pi/4)
// (growth sector, ~140 bits cancel); 1 is alpha = 1.9, beta = 2, gamma = 1, z = -1000.
Case Pick(int index) {
  if (index == 0) return {0.75, 1.0, 0.5, {35.35533905932738, 35.35533905932738}};
  return {1.9, 2.0, 1.0, {-1000.0, 0.0}};
}

void Report(benchmark::State& state, const MultiprecisionSeriesResult& r) {
  state.counters["bits"] = r.precision_bits;
  state.counters["terms"] = r.terms;
  state.counters["passes"] = r.passes;
  if (!r.ok) state.SkipWithError(r.message.c_str());
}

void BM_MultiprecisionFirstEvaluation(benchmark::State& state) {
  const Case c = Pick(static_cast<int>(state.range(0)));
  MultiprecisionSeriesResult r;
  for (auto _ : state) {
    MultiprecisionSeries series(c.alpha, c.beta, c.gamma);
    r = series.Evaluate(c.z);
    benchmark::DoNotOptimize(r.value);
  }
  Report(state, r);
}
BENCHMARK(BM_MultiprecisionFirstEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_MultiprecisionCachedEvaluation(benchmark::State& state) {
  const Case c = Pick(static_cast<int>(state.range(0)));
  MultiprecisionSeries series(c.alpha, c.beta, c.gamma);
  MultiprecisionSeriesResult r = series.Evaluate(c.z);
  for (auto _ : state) {
    r = series.Evaluate(c.z);
    benchmark::DoNotOptimize(r.value);
  }
  Report(state, r);
}
BENCHMARK(BM_MultiprecisionCachedEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
