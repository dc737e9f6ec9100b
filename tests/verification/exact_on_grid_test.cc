// CatalogProblem::exact_on_grid against exact, bit for bit, for every catalog problem: on
// the calling thread in pieces, and on two threads at once (the grid error of `frode solve`
// evaluates it on a second thread while the solve runs, issue 21).
#include <cstdint>
#include <cstring>
#include <algorithm>
#include <future>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "frode/verification/problem_catalog.h"

namespace frode {
namespace {

struct GridCase {
  std::string name;
  ProblemParameters parameters;
};

std::vector<GridCase> Cases() {
  ProblemParameters relaxation;
  relaxation.alpha = {0.5};
  ProblemParameters oscillating;  // alpha > 1 with y'(0): two Mittag-Leffler functions
  oscillating.alpha = {1.7};
  oscillating.lambda = -20.0;
  oscillating.dy0 = 0.5;
  oscillating.T = 3.0;
  ProblemParameters stiff;
  stiff.alpha = {0.6};
  ProblemParameters heat;
  heat.alpha = {0.8};
  heat.nx = 7;
  ProblemParameters one;
  one.alpha = {0.7};
  ProblemParameters two;
  two.alpha = {0.6, 1.3};
  return {{"relaxation", relaxation}, {"relaxation", oscillating}, {"stiff", stiff},
          {"heat", heat},             {"linear-system", one},      {"polynomial", one},
          {"diethelm", one},          {"bagley-torvik", one},      {"multi-order", two}};
}

// t_n = T n / N, as a uniform mesh has them.
std::vector<double> Grid(double T, int n) {
  std::vector<double> t;
  for (int i = 0; i <= n; ++i) t.push_back(T * i / n);
  return t;
}

bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The grid function in pieces of `piece` columns.
Eigen::MatrixXd OnGrid(const CatalogProblem& c, const std::vector<double>& t, std::size_t piece) {
  Eigen::MatrixXd values(c.problem.dimension(), static_cast<Eigen::Index>(t.size()));
  const ExactOnGrid grid = MakeExactOnGrid(c);
  for (std::size_t begin = 0; begin < t.size(); begin += piece) {
    const std::size_t count = std::min(piece, t.size() - begin);
    grid(t.data() + begin, count,
         values.middleCols(static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(count)));
  }
  return values;
}

TEST(ExactOnGrid, EveryCatalogProblemGivesTheBitsOfExact) {
  for (const GridCase& k : Cases()) {
    std::string error;
    const auto c = MakeCatalogProblem(k.name, k.parameters, &error);
    ASSERT_TRUE(c) << error;
    ASSERT_TRUE(c->exact_on_grid) << k.name;  // thread-safe: the CLI may thread it
    const std::vector<double> t = Grid(c->problem.T, k.name == "linear-system" ? 200 : 2000);
    // `exact` on a new thread: its Mittag-Leffler evaluators (a thread_local cache) are
    // fresh, as the grid function's are; see problem_catalog.h for why that matters.
    const Eigen::MatrixXd expected = std::async(std::launch::async, [&] {
      Eigen::MatrixXd values(c->problem.dimension(), static_cast<Eigen::Index>(t.size()));
      for (std::size_t n = 0; n < t.size(); ++n)
        values.col(static_cast<Eigen::Index>(n)) = c->exact(t[n]);
      return values;
    }).get();
    EXPECT_TRUE(SameBits(OnGrid(*c, t, 333), expected)) << k.name;
    EXPECT_TRUE(SameBits(OnGrid(*c, t, t.size()), expected)) << k.name;
  }
}

// A problem file's exact solution (no exact_on_grid) is evaluated point by point.
TEST(ExactOnGrid, WithoutAGridFunctionExactIsCalledPointByPoint) {
  CatalogProblem c = MakeRelaxation(0.5, -1.0, 1.0, 0.0, 1.0);
  c.exact_on_grid = nullptr;
  int calls = 0;
  const auto exact = c.exact;
  c.exact = [&calls, exact](double t) {
    ++calls;
    return exact(t);
  };
  const std::vector<double> t = Grid(1.0, 10);
  const Eigen::MatrixXd values = OnGrid(c, t, 4);
  EXPECT_EQ(calls, 11);
  EXPECT_EQ(values(0, 10), exact(1.0)(0));
}

// Two threads walking the same grid at once, beside `exact` on this one: each gets the
// serial bits (the catalog's exact solutions share no mutable state; in the TSan stage).
TEST(ThreadSafety, ExactOnGridOnTwoThreadsGivesTheSerialBits) {
  for (const GridCase& k : Cases()) {
    std::string error;
    const auto c = MakeCatalogProblem(k.name, k.parameters, &error);
    ASSERT_TRUE(c) << error;
    const std::vector<double> t = Grid(c->problem.T, k.name == "linear-system" ? 100 : 1000);
    const Eigen::MatrixXd serial = OnGrid(*c, t, 256);
    auto first = std::async(std::launch::async, [&] { return OnGrid(*c, t, 256); });
    auto second = std::async(std::launch::async, [&] { return OnGrid(*c, t, 97); });
    for (std::size_t n = 0; n < t.size(); n += 7) c->exact(t[n]);  // beside them, on this thread
    EXPECT_TRUE(SameBits(first.get(), serial)) << k.name;
    EXPECT_TRUE(SameBits(second.get(), serial)) << k.name;
  }
}

}  // namespace
}  // namespace frode
