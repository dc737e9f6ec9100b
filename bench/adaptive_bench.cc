// Work-precision of uniform, graded and adaptive meshes (docs/performance.md, "Adaptive
// step size and non-uniform meshes"). Each benchmark is one solve; the counters are the
// error at T, the largest error over the mesh points, the steps and the f calls, so a run
// with --benchmark_format=csv is the work-precision table of docs/performance.md.
//
//   build/bench/adaptive_bench --benchmark_filter='relaxation_0.5'
//
// The cost growth of adaptive solves with the soe and the direct history (docs/adaptive.md,
// "soe on the growing mesh"): the cost/ family, one forced relaxation solve per T, whose
// step count grows with T at a fixed tolerance (N ~ 10^3 .. 3 10^5, direct to 3 10^4):
//
//   build/bench/adaptive_bench --benchmark_filter='cost/' --benchmark_format=csv
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/history/grouped_history.h"
#include "frode/solvers/history/soe.h"
#include "frode/solvers/schemes/nonuniform_weights.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

struct Case {
  std::string name;
  CatalogProblem problem;
};

std::vector<Case> Cases() {
  return {{"relaxation_0.3", MakeRelaxation(0.3, -1.0, 1.0, 0.0, 10.0)},
          {"relaxation_0.5", MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0)},
          {"relaxation_0.8", MakeRelaxation(0.8, -1.0, 1.0, 0.0, 10.0)},
          {"stiff_1e4", MakeRelaxation(0.6, -1e4, 1.0, 0.0, 1.0)},
          {"diethelm_0.5", MakeDiethelm(0.5, 1.0)}};
}

void Report(benchmark::State& state, const CatalogProblem& problem, const Solution& s) {
  if (!s.IsUsable()) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  double error_max = 0.0;
  // The largest error over the first 200 points (the t^alpha layer) and ~400 of the others,
  // which the exact solution's cost allows.
  const std::size_t stride = std::max<std::size_t>(1, s.t.size() / 400);
  for (std::size_t n = 0; n < s.t.size(); n += n < 200 ? 1 : stride)
    error_max = std::max(error_max, (s.y.col(static_cast<Eigen::Index>(n)) - problem.exact(s.t[n]))
                                        .cwiseAbs().maxCoeff());
  const double error_final = (s.final_value() - problem.exact(problem.problem.T)).cwiseAbs().maxCoeff();
  state.counters["error_T"] = error_final;
  state.counters["error_max"] = std::max(error_max, error_final);
  state.counters["steps"] = static_cast<double>(s.t.size() - 1);
  state.counters["rejected"] = static_cast<double>(s.stats.rejected_steps);
  state.counters["f_calls"] = static_cast<double>(s.stats.rhs_evaluations);
  state.counters["seconds"] = s.stats.seconds_total;
}

// mesh: 0 uniform (fft history), r > 1 graded (soe), -1 adaptive with tol `size` (soe: up
// to ~2 10^5 steps at 1e-10, which direct would sum in N^2).
void RunCase(benchmark::State& state, const Case& c, double mesh, double size) {
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  if (mesh < 0.0) {
    options.adaptive = true;
    options.rtol = options.atol = size;
    options.history = HistoryType::kSoe;
    options.max_steps = 1000000;
  } else {
    options.num_steps = static_cast<std::size_t>(size);
    options.mesh_grading = mesh == 0.0 ? 1.0 : mesh;
    options.history = mesh == 0.0 ? HistoryType::kFft : HistoryType::kSoe;
  }
  Solution s;
  for (auto _ : state) s = Solve(c.problem.problem, options);
  Report(state, c.problem, s);
}

// N_exp of the hat kernel of order alpha on a growing mesh over [0, T] at kernel tolerance
// `tolerance`, as an adaptive soe solve builds it.
int GrowingModes(double alpha, double T, double tolerance) {
  Mesh mesh = Mesh::Growing(0.0, T, 10);
  HistorySetup setup;
  setup.capacity = 11;
  setup.mesh = &mesh;
  setup.parameters.soe_tolerance = tolerance;
  HistoryKernel kernel;
  const NonuniformProductWeights w(&mesh, alpha, NonuniformProductWeights::Rule::kHat);
  kernel.weight = [w](std::size_t n, std::size_t j) { return w.Weight(n, j); };
  kernel.form = {KernelForm::Basis::kHat, alpha - 1.0, 1.0 / std::tgamma(alpha), 0};
  setup.kernels = {kernel};
  std::string error;
  const auto history = CreateHistoryConvolution(HistoryType::kSoe, setup, &error);
  return history ? SoeHistoryModeCounts(*history)[0] : -1;
}

// D^0.5 y = -y + cos(t), y(0) = 1 on [0, T], pi2-implicit at rtol = atol = tol: after the
// t^alpha layer the forcing keeps the steps near a constant size, so N grows like T.
void RunCost(benchmark::State& state, HistoryType history, double T, double tol) {
  const double alpha = 0.5;
  const Problem problem = Problem::System(
      Eigen::VectorXd::Constant(1, alpha), Eigen::VectorXd::Ones(1),
      [](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) { f = -y; f[0] += std::cos(t); },
      0.0, T);
  SolverOptions options;
  options.scheme = SchemeType::kPi2Implicit;
  options.adaptive = true;
  options.rtol = options.atol = tol;
  options.max_steps = 1000000;
  options.history = history;
  Solution s;
  for (auto _ : state) s = Solve(problem, options);
  if (!s.IsUsable()) {
    state.SkipWithError(s.message.c_str());
    return;
  }
  state.counters["steps"] = static_cast<double>(s.t.size() - 1);
  state.counters["rejected"] = static_cast<double>(s.stats.rejected_steps);
  state.counters["seconds_history"] = s.stats.seconds_history;
  state.counters["y_T"] = s.final_value()[0];
  if (history == HistoryType::kSoe)
    state.counters["modes"] = GrowingModes(alpha, T, HistoryParametersOf(options).soe_tolerance);
}

int Register() {
  // ~440 steps per unit of T at tol 1e-8. Direct is O(N^2): up to T = 100 (4.4 10^4 steps).
  for (HistoryType history : {HistoryType::kSoe, HistoryType::kDirect})
    for (double T : {2.0, 7.0, 20.0, 70.0, 200.0, 700.0}) {
      if (history == HistoryType::kDirect && T > 100.0) continue;
      benchmark::RegisterBenchmark(("cost/" + std::string(ToString(history)) + "/T=" +
                                    std::to_string(static_cast<int>(T))).c_str(),
                                   RunCost, history, T, 1e-8)
          ->Iterations(1)->Unit(benchmark::kMillisecond);
    }
  for (const Case& c : Cases()) {
    for (int k = 6; k <= 18; k += 2)
      benchmark::RegisterBenchmark((c.name + "/uniform/N=2^" + std::to_string(k)).c_str(), RunCase, c,
                                   0.0, std::ldexp(1.0, k))->Iterations(1);
    for (double r : {1.5, 2.0, 3.0})
      for (int k = 6; k <= 14; k += 2)
        benchmark::RegisterBenchmark((c.name + "/graded_r=" + std::to_string(r).substr(0, 3) +
                                      "/N=2^" + std::to_string(k)).c_str(),
                                     RunCase, c, r, std::ldexp(1.0, k))->Iterations(1);
    for (int k = 3; k <= 10; ++k)
      benchmark::RegisterBenchmark((c.name + "/adaptive/tol=1e-" + std::to_string(k)).c_str(), RunCase,
                                   c, -1.0, std::pow(10.0, -k))->Iterations(1);
  }
  return 0;
}
const int kRegistered = Register();

// l1 on uniform (fft), graded (soe) and adaptive (soe) meshes, relaxation D^0.5 y = -y on
// [0, 10] (docs/adaptive.md, "l1 on adaptive meshes"); r = 3 is Stynes et al.'s optimal
// (2 - alpha)/alpha:
//
//   build/bench/adaptive_bench --benchmark_filter='^l1/' --benchmark_format=csv
//
void RunL1(benchmark::State& state, const CatalogProblem& problem, SolverOptions options) {
  options.scheme = SchemeType::kL1;
  Solution s;
  for (auto _ : state) s = Solve(problem.problem, options);
  Report(state, problem, s);
}

int RegisterL1() {
  static const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0);
  const std::string family = "l1/relaxation_0.5/";
  SolverOptions fixed;
  for (int k = 6; k <= 20; k += 2) {
    fixed.num_steps = std::size_t{1} << k;
    fixed.history = HistoryType::kFft;
    benchmark::RegisterBenchmark((family + "uniform/N=2^" + std::to_string(k)).c_str(), RunL1, problem,
                                 fixed)->Iterations(1);
  }
  for (double r : {2.0, 3.0})
    for (int k = 6; k <= 18; k += 2) {
      fixed.num_steps = std::size_t{1} << k;
      fixed.mesh_grading = r;
      fixed.history = HistoryType::kSoe;
      benchmark::RegisterBenchmark((family + "graded_r=" + std::to_string(r).substr(0, 3) + "/N=2^" +
                                    std::to_string(k)).c_str(),
                                   RunL1, problem, fixed)->Iterations(1);
    }
  SolverOptions adaptive;
  adaptive.adaptive = true;
  adaptive.max_steps = 1000000;
  adaptive.history = HistoryType::kSoe;
  for (int k = 3; k <= 11; ++k) {
    adaptive.rtol = adaptive.atol = std::pow(10.0, -k);
    benchmark::RegisterBenchmark((family + "adaptive/tol=1e-" + std::to_string(k)).c_str(), RunL1, problem,
                                 adaptive)->Iterations(1);
  }
  return 0;
}
const int kRegisteredL1 = RegisterL1();

}  // namespace
}  // namespace frode
