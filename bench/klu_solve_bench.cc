// One linear solve with the Newton matrix of issue 21's large implicit systems: klu_solve
// against frode's extracted copy of the same factors (solvers/nonlinear/klu_factors.h),
// plus the per-factorization cost of the copy beside klu_refactor's. Reported in
// docs/performance.md ("Large implicit systems: the linear solve").
//
//   build/bench/klu_solve_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only

#include <cmath>
#include <vector>

#include <Eigen/SparseCore>
#include <benchmark/benchmark.h>
#include <klu.h>

#include "frode/solvers/nonlinear/klu_factors.h"

namespace {

// M = I - mu Laplacian_h on the unit interval (nx points, Dirichlet) or square (nx^2):
// heat's Newton matrix for pi2-implicit at h = 2^-12, alpha = 0.5 (mu = h^alpha /
// Gamma(alpha + 2)), and the reaction-diffusion example's for L1 at h = 0.01, alpha = 0.7
// (mu = h^alpha Gamma(2 - alpha)), without the -3 mu u^2 of its cubic term.
Eigen::SparseMatrix<double> NewtonMatrix(int nx, int dims) {
  const double mu = dims == 1 ? std::pow(0x1p-12, 0.5) / std::tgamma(2.5)
                              : std::pow(0.01, 0.7) * std::tgamma(1.3);
  const double c = mu * (nx + 1.0) * (nx + 1.0);
  const int n = dims == 1 ? nx : nx * nx;
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < n; ++k) {
    const int i = k % nx, j = k / nx;
    entries.emplace_back(k, k, 1.0 + 2.0 * dims * c);
    if (i > 0) entries.emplace_back(k, k - 1, -c);
    if (i + 1 < nx) entries.emplace_back(k, k + 1, -c);
    if (dims == 2 && j > 0) entries.emplace_back(k, k - nx, -c);
    if (dims == 2 && j + 1 < nx) entries.emplace_back(k, k + nx, -c);
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());
  m.makeCompressed();
  return m;
}

// KLU as modified_newton.cc sets it up (defaults, AMD ordering), factored once.
struct Factored {
  explicit Factored(const benchmark::State& state)
      : m(NewtonMatrix(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)))) {
    klu_defaults(&common);
    common.ordering = 0;
    symbolic = klu_analyze(n(), m.outerIndexPtr(), m.innerIndexPtr(), &common);
    numeric = klu_factor(m.outerIndexPtr(), m.innerIndexPtr(), m.valuePtr(), symbolic, &common);
  }
  ~Factored() {
    klu_free_numeric(&numeric, &common);
    klu_free_symbolic(&symbolic, &common);
  }
  int n() const { return static_cast<int>(m.cols()); }
  void Label(benchmark::State& state) const {
    state.SetLabel((state.range(1) == 1 ? "heat tridiagonal d=" : "2D 5-point d=") +
                   std::to_string(n()) + ", " + std::to_string(numeric->lnz + numeric->unz) +
                   " factor entries, " + std::to_string(symbolic->nblocks) + " blocks");
  }
  Eigen::SparseMatrix<double> m;
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
};

void BM_KluSolve(benchmark::State& state) {
  Factored f(state);
  std::vector<double> b(f.n(), 1.0);
  for (auto _ : state) {
    klu_solve(f.symbolic, f.numeric, f.n(), 1, b.data(), &f.common);
    benchmark::DoNotOptimize(b.data());
  }
  f.Label(state);
}

void BM_KluFactorsSolve(benchmark::State& state) {
  Factored f(state);
  frode::KluFactors factors;
  if (!factors.Extract(f.symbolic, f.numeric, &f.common)) state.SkipWithError("extract failed");
  std::vector<double> b(f.n(), 1.0);
  for (auto _ : state) {
    factors.Solve(b.data());
    benchmark::DoNotOptimize(b.data());
  }
  f.Label(state);
}

// What a refresh of the Newton matrix costs with the copy (refactor + extract) and without.
void BM_KluRefactor(benchmark::State& state) {
  Factored f(state);
  for (auto _ : state)
    klu_refactor(f.m.outerIndexPtr(), f.m.innerIndexPtr(), f.m.valuePtr(), f.symbolic,
                 f.numeric, &f.common);
  f.Label(state);
}

void BM_KluRefactorAndExtract(benchmark::State& state) {
  Factored f(state);
  frode::KluFactors factors;
  for (auto _ : state) {
    klu_refactor(f.m.outerIndexPtr(), f.m.innerIndexPtr(), f.m.valuePtr(), f.symbolic,
                 f.numeric, &f.common);
    factors.Extract(f.symbolic, f.numeric, &f.common);
  }
  f.Label(state);
}

// {nx, dimensions}: heat nx = 10^4, and the 2D example's 100 x 100.
#define FRODE_KLU_CASES ->Args({10000, 1})->Args({100, 2})->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_KluSolve) FRODE_KLU_CASES;
BENCHMARK(BM_KluFactorsSolve) FRODE_KLU_CASES;
BENCHMARK(BM_KluRefactor) FRODE_KLU_CASES;
BENCHMARK(BM_KluRefactorAndExtract) FRODE_KLU_CASES;

}  // namespace
