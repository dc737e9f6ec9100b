// Adaptive solves with the soe history (docs/adaptive.md, "soe on the growing mesh"): the
// strategy on a growing mesh against direct, sum by sum; a Sum at a rejected trial point
// that leaves the strategy exactly as before; whole adaptive solves with soe against
// direct on relaxation, a stiff problem and a multi-order system; the kernel-tolerance rule.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/history/history_convolution.h"
#include "frode/solvers/history/soe.h"
#include "frode/solvers/schemes/nonuniform_weights.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

using Rule = NonuniformProductWeights::Rule;

// The kernels of ABM (left rectangle, hat) of order alpha on `mesh`, as the schemes build
// them (product_integration_history.cc).
std::vector<HistoryKernel> AbmKernels(const Mesh* mesh, double alpha) {
  std::vector<HistoryKernel> kernels(2);
  const Rule rules[2] = {Rule::kLeftRectangle, Rule::kHat};
  const KernelForm::Basis bases[2] = {KernelForm::Basis::kLeftInterval, KernelForm::Basis::kHat};
  for (int r = 0; r < 2; ++r) {
    const NonuniformProductWeights w(mesh, alpha, rules[r]);
    kernels[r].weight = [w](std::size_t n, std::size_t j) { return w.Weight(n, j); };
    kernels[r].form.basis = bases[r];
    kernels[r].form.exponent = alpha - 1.0;
    kernels[r].form.scale = 1.0 / std::tgamma(alpha);
  }
  return kernels;
}

// A step sequence with what an adaptive solve does to the history: steps from 1e-12
// growing by up to 2, a stretch of steps far below delta = 1e-6 (T - t0) in the middle
// (so entries stay in the exact local part while younger than delta and its ring must
// grow past its first 16 columns), and steps
// up to 0.02 (T = 10).
std::vector<double> Steps(std::size_t count, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.7, 2.0);
  std::vector<double> steps;
  double h = 1e-12;
  for (std::size_t n = 0; n < count; ++n) {
    h = std::min(0.02, h * u(rng));
    if (n >= count / 2 && n < count / 2 + 100) h = 1e-9;  // a sub-delta stretch
    steps.push_back(h);
  }
  return steps;
}

struct GrowingPair {
  Mesh mesh;
  std::unique_ptr<HistoryConvolution> history;
};

GrowingPair MakeGrowing(HistoryType type, double alpha, int d, std::size_t capacity) {
  GrowingPair pair;
  pair.mesh = Mesh::Growing(0.0, 10.0, capacity);
  HistorySetup setup;
  setup.dimension = d;
  setup.capacity = capacity + 1;
  setup.mesh = &pair.mesh;
  setup.kernels = AbmKernels(&pair.mesh, alpha);
  std::string error;
  pair.history = CreateHistoryConvolution(type, setup, &error);
  EXPECT_NE(pair.history, nullptr) << error;
  return pair;
}

// The strategy on a growing mesh, as an adaptive solve drives it: Sum at a trial point,
// move it (a rejection), Sum again, Append once accepted. Every Sum agrees with direct to
// the kernel tolerance (relative to sum_j |W| |g_j|); the strategy that saw the rejected
// trials gives the same sums, bit for bit, as one that never saw them.
TEST(GrowingSoe, RejectedTrialsLeaveNoTraceAndEverySumMatchesDirect) {
  for (double alpha : {0.3, 0.8, 1.5}) {
    const std::size_t steps = 400;
    const int d = 2;
    GrowingPair tried = MakeGrowing(HistoryType::kSoe, alpha, d, steps);
    GrowingPair clean = MakeGrowing(HistoryType::kSoe, alpha, d, steps);
    GrowingPair direct = MakeGrowing(HistoryType::kDirect, alpha, d, steps);
    GrowingPair scale = MakeGrowing(HistoryType::kDirect, alpha, d, steps);
    ASSERT_TRUE(tried.history && clean.history && direct.history && scale.history);
    std::mt19937 rng(7);
    const std::vector<double> h = Steps(steps, rng);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd g(d), a(d), b(d), c(d), s(d);
    double worst = 0.0;
    std::size_t bit_differences = 0;
    auto place = [](GrowingPair& p, std::size_t n, double t) {
      if (n == 1 || p.mesh.num_steps() == n) p.mesh.MoveLastPoint(t);
      else p.mesh.AppendPoint(t);
    };
    double t = 0.0;
    for (std::size_t n = 0; n < steps; ++n) {
      for (int i = 0; i < d; ++i) g[i] = u(rng) + std::sin(0.03 * static_cast<double>(n) + i);
      for (GrowingPair* p : {&tried, &clean, &direct}) p->history->Append(g);
      scale.history->Append(g.cwiseAbs());
      if (n + 1 == steps) break;
      // The trial point of step n + 1: twice the accepted step, then the accepted one.
      const double accepted = std::min(10.0, t + h[n]);
      place(tried, n + 1, std::min(10.0, t + 2.0 * h[n]));
      for (int k = 0; k < 2; ++k) tried.history->Sum(k, a);
      place(tried, n + 1, accepted);
      for (GrowingPair* p : {&clean, &direct, &scale}) place(*p, n + 1, accepted);
      t = accepted;
      for (int k = 0; k < 2; ++k) {
        tried.history->Sum(k, a);
        clean.history->Sum(k, b);
        direct.history->Sum(k, c);
        scale.history->Sum(k, s);
        if ((a - b).cwiseAbs().maxCoeff() != 0.0) ++bit_differences;
        for (int i = 0; i < d; ++i) worst = std::max(worst, std::abs(b[i] - c[i]) / s[i]);
      }
    }
    EXPECT_EQ(bit_differences, 0u) << "alpha " << alpha;
    EXPECT_LE(worst, 2e-12) << "alpha " << alpha;  // soe_tolerance = 1e-12
    EXPECT_GT(worst, 0.0) << "alpha " << alpha << ": the modes were never used";
    EXPECT_GT(SoeHistoryModeCounts(*clean.history)[0], 10);
  }
}

// A growing mesh's sums use its horizon: a Sum past the points placed so far is refused
// (an exception for the programming error, caught by Solve()).
TEST(GrowingSoe, SumWithoutTheEvaluationPointIsAnError) {
  GrowingPair p = MakeGrowing(HistoryType::kSoe, 0.5, 1, 10);
  ASSERT_TRUE(p.history);
  Eigen::VectorXd g = Eigen::VectorXd::Ones(1), out(1);
  p.history->Append(g);
  p.history->Sum(0, out);  // t_1 exists (the trial point)
  p.history->Append(g);
  EXPECT_THROW(p.history->Sum(0, out), std::logic_error);
}

TEST(GrowingSoe, KernelToleranceFollowsTheTolerance) {
  EXPECT_EQ(AdaptiveSoeTolerance(1e-12, 1e-6), 1e-12);
  EXPECT_DOUBLE_EQ(AdaptiveSoeTolerance(1e-12, 1e-10), 1e-13);
  EXPECT_EQ(AdaptiveSoeTolerance(1e-12, 1e-14), 1e-14);
  EXPECT_EQ(AdaptiveSoeTolerance(1e-8, 1e-4), 1e-8);
}

SolverOptions Adaptive(SchemeType scheme, HistoryType history, double tol) {
  SolverOptions options;
  options.scheme = scheme;
  options.history = history;
  options.adaptive = true;
  options.rtol = options.atol = tol;
  return options;
}

// max_n |y_soe - y_direct|_inf / max_n |y_direct|_inf of the adaptive solve with soe
// against direct on the same steps: the adaptive direct solve when it took the same steps
// (to 1e-13 of T), otherwise direct replayed on soe's steps (the controller's choices may
// differ at round-off level, and then the points are not comparable).
double SoeAgainstDirect(const Problem& problem, SchemeType scheme, double tol,
                        std::size_t* rejected) {
  const Solution soe = Solve(problem, Adaptive(scheme, HistoryType::kSoe, tol));
  EXPECT_TRUE(soe.IsUsable()) << soe.message;
  EXPECT_EQ(soe.history, HistoryType::kSoe);
  Solution direct = Solve(problem, Adaptive(scheme, HistoryType::kDirect, tol));
  EXPECT_TRUE(direct.IsUsable()) << direct.message;
  bool same = direct.t.size() == soe.t.size();
  for (std::size_t n = 0; same && n < soe.t.size(); ++n)
    same = std::abs(direct.t[n] - soe.t[n]) <= 1e-13 * (problem.T - problem.t0);
  if (!same) {
    SolverOptions replay;
    replay.scheme = scheme;
    replay.history = HistoryType::kDirect;
    replay.mesh = soe.t;
    direct = Solve(problem, replay);
    EXPECT_TRUE(direct.IsUsable()) << direct.message;
  }
  if (!soe.IsUsable() || !direct.IsUsable() || direct.y.cols() != soe.y.cols()) return INFINITY;
  *rejected = soe.stats.rejected_steps;
  return (soe.y - direct.y).cwiseAbs().maxCoeff() / direct.y.cwiseAbs().maxCoeff();
}

TEST(AdaptiveSoeSolve, AgreesWithDirectOnRelaxation) {
  for (double alpha : {0.3, 0.5, 0.8}) {
    const CatalogProblem problem = MakeRelaxation(alpha, -1.0, 1.0, 0.0, 10.0);
    for (SchemeType scheme : {SchemeType::kPi2Implicit, SchemeType::kAbm}) {
      std::size_t rejected = 0;
      const double tol = scheme == SchemeType::kAbm ? 1e-4 : 1e-6;
      EXPECT_LE(SoeAgainstDirect(problem.problem, scheme, tol, &rejected), 1e-10)
          << "alpha " << alpha << ", " << ToString(scheme);
    }
  }
}

// lambda = -1e4: the steps run from the layer's ~4e-11 to 0.1 within T = 1, through a
// stretch where they stay below delta (rtol 1e-4: ~1,000 steps, which direct sums in N^2).
TEST(AdaptiveSoeSolve, AgreesWithDirectOnAStiffProblem) {
  const CatalogProblem problem = MakeRelaxation(0.6, -1e4, 1.0, 0.0, 1.0);
  std::size_t rejected = 0;
  EXPECT_LE(SoeAgainstDirect(problem.problem, SchemeType::kPi2Implicit, 1e-4, &rejected), 1e-10);
}

// The rejected tries of a whole solve: ABM (explicit, so nothing but the history can carry
// a trace) with rejections, soe against direct replayed on the same steps.
TEST(AdaptiveSoeSolve, RejectedStepsLeaveTheSoeHistoryAsIfNotTried) {
  const CatalogProblem problem = MakeRelaxation(0.6, -3.0, 1.0, 0.0, 1.0);
  std::size_t rejected = 0;
  EXPECT_LE(SoeAgainstDirect(problem.problem, SchemeType::kAbm, 1e-5, &rejected), 1e-12);
  EXPECT_GT(rejected, 0u) << "the test needs rejections";
}

// Three components, two orders (two soe strategies, one per order group), coupled.
TEST(AdaptiveSoeSolve, AgreesWithDirectOnAMultiOrderSystem) {
  Eigen::VectorXd alpha(3);
  alpha << 0.4, 0.7, 0.4;
  Problem p = Problem::System(alpha, Eigen::Vector3d(1.0, 0.5, -0.5),
                              [](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
                                f.resize(3);
                                f[0] = -y[0] + 0.5 * y[1];
                                f[1] = -0.5 * y[0] - 2.0 * y[1] + std::cos(t);
                                f[2] = -y[2] + 0.1 * y[0] * y[1];
                              },
                              0.0, 5.0);
  std::size_t rejected = 0;
  EXPECT_LE(SoeAgainstDirect(p, SchemeType::kPi2Implicit, 1e-6, &rejected), 1e-10);
}

}  // namespace
}  // namespace frode
