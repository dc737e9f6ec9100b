// The l1 scheme with adaptive steps (docs/adaptive.md, "l1 on adaptive meshes"): its local
// error estimate against the true error of one step, the error of whole solves against
// the tolerance, the mesh it builds, rejected tries that leave no trace, soe against
// direct, the orders it refuses; and what `history = auto` resolves to in adaptive solves.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "frode/solvers/adaptive/local_error.h"
#include "frode/solvers/solve.h"
#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

SolverOptions AdaptiveL1(double tol, HistoryType history = HistoryType::kDirect) {
  SolverOptions options;
  options.scheme = SchemeType::kL1;
  options.adaptive = true;
  options.rtol = options.atol = tol;
  options.history = history;
  return options;
}

// The scheme on the given mesh, fixed: where nothing is ever rejected.
Solution Replay(const Problem& problem, SchemeType scheme, const std::vector<double>& mesh,
                HistoryType history = HistoryType::kDirect) {
  SolverOptions fixed;
  fixed.scheme = scheme;
  fixed.history = history;
  fixed.mesh = mesh;
  return Solve(problem, fixed);
}

double MaxError(const CatalogProblem& problem, const Solution& s) {
  double error = 0.0;
  for (std::size_t n = 0; n < s.t.size(); ++n)
    error = std::max(error, (s.y.col(static_cast<Eigen::Index>(n)) - problem.exact(s.t[n]))
                                .cwiseAbs()
                                .maxCoeff());
  return error;
}

// L1's weight d_{n,j} written out from its definition (schemes/l1.h), independently of the
// scheme's code: [(t_n - t_{j-1})^{1-a} - (t_n - t_j)^{1-a}] / (tau_j Gamma(2-a)).
double L1Weight(const std::vector<double>& t, std::size_t n, std::size_t j, double a) {
  const double tau = t[j] - t[j - 1];
  if (a == 1.0) return j == n ? 1.0 / tau : 0.0;
  return (std::pow(t[n] - t[j - 1], 1.0 - a) - std::pow(t[n] - t[j], 1.0 - a)) /
         (tau * std::tgamma(2.0 - a));
}

// The estimate against the true local error of step n: L1's y_n for D^a y = -y from the
// exact y_0 .. y_{n-1}, minus the exact y(t_n). On graded meshes (what an adaptive solve
// builds in the t^a layer) and a geometric one (steps doubling, the controller's largest
// growth): at n = 1 the estimate is L1's exact first-step error for y0 + c t^a, so within a
// few percent; at n = 2, 3 the divided difference over the singular first interval
// overestimates (the safe side); from n = 10 on it is within 2x: on the graded meshes the
// older intervals' interpolation errors, which the newest-interval term leaves out, make
// up the rest, on the doubling steps y'' varies across the interval (an overestimate).
// The estimate sees the computed y_n, as in a solve.
TEST(AdaptiveL1, LocalErrorEstimateMatchesTheTrueErrorOfOneStep) {
  std::vector<std::vector<double>> meshes;
  for (double r : {2.0, 3.0}) {
    std::vector<double> t(201);
    for (std::size_t n = 0; n <= 200; ++n) t[n] = 10.0 * std::pow(n / 200.0, r);
    meshes.push_back(t);
  }
  std::vector<double> geometric = {0.0};
  for (int n = 0; n <= 20; ++n) geometric.push_back(1e-9 * std::ldexp(1.0, n));  // to 1e-3
  meshes.push_back(geometric);
  for (double a : {0.3, 0.5, 0.8}) {
    const CatalogProblem problem = MakeRelaxation(a, -1.0, 1.0, 0.0, 10.0);
    L1LocalErrorEstimator estimator;
    estimator.Initialize(Eigen::VectorXd::Constant(1, a), -problem.exact(0.0));
    for (const std::vector<double>& t : meshes) {
      const Mesh mesh = Mesh::FromPoints(t);
      Eigen::MatrixXd values(1, static_cast<Eigen::Index>(t.size()));
      for (std::size_t n = 0; n < t.size(); ++n) values(0, static_cast<Eigen::Index>(n)) = problem.exact(t[n])[0];
      for (std::size_t n = 1; n < t.size(); ++n) {
        double history = 0.0;
        for (std::size_t j = 1; j < n; ++j)
          history += L1Weight(t, n, j, a) * (values(0, j) - values(0, j - 1));
        const double d = L1Weight(t, n, n, a);
        Eigen::VectorXd y_n(1), estimate(1);
        y_n[0] = (d * values(0, n - 1) - history) / (d + 1.0);  // d (y - y_{n-1}) + H = -y
        estimator.Estimate(mesh, n, values, y_n, estimate);
        const double ratio = estimate[0] / (y_n[0] - values(0, n));
        const std::string where = "alpha " + std::to_string(a) + ", n = " + std::to_string(n) +
                                  ", t = " + std::to_string(t[n]);
        if (n == 1) {
          EXPECT_GT(ratio, 0.95) << where;
          EXPECT_LT(ratio, 1.2) << where;
        } else if (n < 10) {
          EXPECT_GT(ratio, 0.5) << where;
          EXPECT_LT(ratio, 12.0) << where;
        } else {
          EXPECT_GT(ratio, 0.6) << where;
          EXPECT_LT(ratio, 2.0) << where;
        }
      }
    }
  }
}

// At a = 1 L1 is backward Euler, and the estimate its local error tau^2 y''/2 (with y'' from
// the divided difference): within a few percent of the true one on y' = -y.
TEST(AdaptiveL1, LocalErrorEstimateIsBackwardEulersAtOrderOne) {
  std::vector<double> t = {0.0};
  for (int n = 1; n <= 50; ++n) t.push_back(t.back() + 0.01 * (1.0 + 0.5 * std::sin(n)));
  const Mesh mesh = Mesh::FromPoints(t);
  Eigen::MatrixXd values(1, static_cast<Eigen::Index>(t.size()));
  for (std::size_t n = 0; n < t.size(); ++n) values(0, n) = std::exp(-t[n]);
  L1LocalErrorEstimator estimator;
  estimator.Initialize(Eigen::VectorXd::Ones(1), -Eigen::VectorXd::Ones(1));
  for (std::size_t n = 1; n < t.size(); ++n) {
    Eigen::VectorXd y_n(1), estimate(1);
    y_n[0] = values(0, n - 1) / (1.0 + t[n] - t[n - 1]);
    estimator.Estimate(mesh, n, values, y_n, estimate);
    EXPECT_NEAR(estimate[0] / (y_n[0] - values(0, n)), 1.0, 0.03) << "n = " << n;
  }
}

// Whole solves on relaxation, T = 10: the largest error over the accepted points follows
// the tolerance, within a band around rtol, and falls by more than 2x per decade of rtol.
// The band is wider at alpha = 0.8: the per-step control lets the error drift by ~2x per
// decade at alpha = 0.5 and ~2.7x at 0.8, where L1 is closer to backward Euler, whose
// per-step errors add up undamped (docs/adaptive.md, "l1 on adaptive meshes").
TEST(AdaptiveL1, ErrorFollowsTheTolerance) {
  for (double a : {0.3, 0.5, 0.8}) {
    const CatalogProblem problem = MakeRelaxation(a, -1.0, 1.0, 0.0, 10.0);
    double previous = INFINITY;
    for (double tol : {1e-3, 1e-4, 1e-5, 1e-6}) {
      const Solution s = Solve(problem.problem, AdaptiveL1(tol));
      ASSERT_TRUE(s.IsUsable()) << s.message;
      EXPECT_EQ(s.t.back(), 10.0);
      EXPECT_EQ(s.stats.accepted_steps, s.t.size() - 1);
      const double error = MaxError(problem, s);
      const std::string where = "alpha " + std::to_string(a) + ", tol " + std::to_string(tol);
      EXPECT_LT(error, previous / 2.0) << where;
      EXPECT_GT(error, 0.1 * tol) << where;
      EXPECT_LT(error, (a < 0.7 ? 30.0 : 300.0) * tol) << where;
      previous = error;
    }
  }
}

TEST(AdaptiveL1, RefinesNearT0AndCoarsensAfter) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0);
  const Solution s = Solve(problem.problem, AdaptiveL1(1e-6));
  ASSERT_TRUE(s.IsUsable()) << s.message;
  const double first = s.t[1] - s.t[0];
  double largest = 0.0, largest_before_1e3 = 0.0;
  for (std::size_t n = 1; n < s.t.size(); ++n) {
    largest = std::max(largest, s.t[n] - s.t[n - 1]);
    if (s.t[n] <= 1e-3) largest_before_1e3 = std::max(largest_before_1e3, s.t[n] - s.t[n - 1]);
  }
  EXPECT_LT(first, 1e-8);                       // the t^alpha layer is resolved
  EXPECT_LT(largest_before_1e3, 1e-3);          // no step jumps over it
  EXPECT_GT(largest, 1e6 * first);              // and the steps grow after it
  EXPECT_GT(largest, 0.05);
  EXPECT_LT(s.t.size(), 3000u);
}

// D^0.6 y = -y^3 + a pulse at t = 2: the pulse makes the controller reject steps in mid
// solve (not only the first step's, where the history is still empty). Replaying the
// accepted mesh as a fixed mesh, where nothing is ever rejected, gives the same values to
// Newton's tolerance (KINSOL may keep a Jacobian formed during a rejected try).
TEST(AdaptiveL1, RejectedStepsLeaveTheHistoryAsIfNotTried) {
  auto make = [](double pulse) {
    return Problem::System(Eigen::VectorXd::Constant(1, 0.6), Eigen::VectorXd::Ones(1),
                           [pulse](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
                             f = -y.cwiseProduct(y).cwiseProduct(y);
                             f[0] += pulse * std::exp(-200.0 * (t - 2.0) * (t - 2.0));
                           },
                           0.0, 4.0);
  };
  for (HistoryType history : {HistoryType::kDirect, HistoryType::kSoe}) {
    const Solution quiet = Solve(make(0.0), AdaptiveL1(1e-5, history));
    const Solution adaptive = Solve(make(20.0), AdaptiveL1(1e-5, history));
    ASSERT_TRUE(quiet.IsUsable() && adaptive.IsUsable()) << adaptive.message;
    // The same first steps (the pulse is e^{-800} there): the extra rejections are later.
    ASSERT_GE(adaptive.stats.rejected_steps, quiet.stats.rejected_steps + 3)
        << "the test needs rejections after the first step";
    const Solution replay = Replay(make(20.0), SchemeType::kL1, adaptive.t);
    ASSERT_TRUE(replay.IsUsable()) << replay.message;
    ASSERT_EQ(replay.y.cols(), adaptive.y.cols());
    EXPECT_LE((replay.y - adaptive.y).cwiseAbs().maxCoeff(), 1e-9) << ToString(history);
  }
}

// max_n |y_soe - y_direct| / max |y_direct| of adaptive soe against direct on the same
// steps: adaptive direct when it took them, else direct replayed on soe's mesh.
double SoeAgainstDirect(const Problem& problem, double tol) {
  const Solution soe = Solve(problem, AdaptiveL1(tol, HistoryType::kSoe));
  EXPECT_TRUE(soe.IsUsable()) << soe.message;
  EXPECT_EQ(soe.history, HistoryType::kSoe);
  Solution direct = Solve(problem, AdaptiveL1(tol, HistoryType::kDirect));
  EXPECT_TRUE(direct.IsUsable()) << direct.message;
  if (direct.t != soe.t) direct = Replay(problem, SchemeType::kL1, soe.t);
  if (!soe.IsUsable() || !direct.IsUsable() || direct.y.cols() != soe.y.cols()) return INFINITY;
  return (soe.y - direct.y).cwiseAbs().maxCoeff() / direct.y.cwiseAbs().maxCoeff();
}

TEST(AdaptiveL1, SoeEqualsDirectOnTheAdaptiveMesh) {
  for (double a : {0.3, 0.5, 0.8, 1.0}) {
    const CatalogProblem problem = MakeRelaxation(a, -1.0, 1.0, 0.0, 10.0);
    EXPECT_LE(SoeAgainstDirect(problem.problem, 1e-5), 1e-10) << "alpha " << a;
  }
  const CatalogProblem stiff = MakeRelaxation(0.6, -1e4, 1.0, 0.0, 1.0);
  EXPECT_LE(SoeAgainstDirect(stiff.problem, 1e-5), 1e-10) << "stiff";
}

// Three coupled components, orders 0.4, 1 and 0.7 (three order groups, one of them the
// ODE order, whose far weights vanish), nonlinear and forced: the multi-order case of
// fixed meshes.
TEST(AdaptiveL1, MultiOrderSystemSoeEqualsDirect) {
  const Problem p = Problem::System(Eigen::Vector3d(0.4, 1.0, 0.7), Eigen::Vector3d(0.0, 1.0, 2.0),
                                    [](double t, const Eigen::VectorXd& y, Eigen::VectorXd& f) {
                                      f = Eigen::Vector3d(y[1] - 2.0 * y[0], -y[1] * y[2],
                                                          std::sin(2.0 * t) - y[2] + y[0]);
                                    },
                                    0.0, 4.0);
  EXPECT_LE(SoeAgainstDirect(p, 1e-5), 1e-10);
}

TEST(AdaptiveL1, OrdersAboveOneAreRefusedByName) {
  const CatalogProblem problem = MakeRelaxation(1.5, -1.0, 1.0, 0.0, 1.0);
  const Solution s = Solve(problem.problem, AdaptiveL1(1e-6));
  EXPECT_EQ(s.status, SolverStatus::kInvalidInput);
  EXPECT_NE(s.message.find("scheme 'l1' needs orders 0 < alpha <= 1"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("component 0 has alpha = 1.5"), std::string::npos) << s.message;
  EXPECT_TRUE(s.t.empty());
}

// history = auto in an adaptive solve (docs/adaptive.md, "History of adaptive solves"):
// soe, for every adaptive scheme, and within 1e-10 of direct on the same mesh; direct when
// max_steps keeps the solve below soe's crossover. A fixed non-uniform mesh keeps its rule.
TEST(AdaptiveAutoHistory, ChoosesSoeAndAgreesWithDirect) {
  const CatalogProblem problem = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 10.0);
  for (SchemeType scheme : {SchemeType::kL1, SchemeType::kPi2Implicit, SchemeType::kAbm}) {
    SolverOptions options = AdaptiveL1(scheme == SchemeType::kAbm ? 1e-3 : 1e-4, HistoryType::kAuto);
    options.scheme = scheme;
    const Solution automatic = Solve(problem.problem, options);
    ASSERT_TRUE(automatic.IsUsable()) << automatic.message;
    EXPECT_EQ(automatic.history, HistoryType::kSoe) << ToString(scheme);
    const Solution direct = Replay(problem.problem, scheme, automatic.t);
    ASSERT_TRUE(direct.IsUsable()) << direct.message;
    EXPECT_LE((automatic.y - direct.y).cwiseAbs().maxCoeff(), 1e-10 * direct.y.cwiseAbs().maxCoeff())
        << ToString(scheme);

    options.max_steps = kAutoHistoryAdaptiveSoeFromMaxSteps - 1;
    options.rtol = options.atol = 1e-3;
    const Solution short_solve = Solve(problem.problem, options);
    ASSERT_TRUE(short_solve.IsUsable()) << short_solve.message;
    EXPECT_EQ(short_solve.history, HistoryType::kDirect) << ToString(scheme);

    EXPECT_EQ(Replay(problem.problem, scheme, automatic.t, HistoryType::kAuto).history,
              HistoryType::kDirect)
        << ToString(scheme);
  }
}

}  // namespace
}  // namespace frode
