// KluFactors (klu_factors.h) against klu_solve on the same factorization: random sparse
// matrices in several BTF blocks with singletons, a pattern that only row permutations make
// factorable, every scale mode, a refactorization, and the overflow fallback.
#include "frode/solvers/nonlinear/klu_factors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <gtest/gtest.h>
#include <klu.h>

namespace frode {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// One KLU factorization of a compressed matrix, freed at the end.
class Klu {
 public:
  Klu(Eigen::SparseMatrix<double>& a, int scale) : a_(a) {
    klu_defaults(&common_);
    common_.scale = scale;
    symbolic_ = klu_analyze(n(), a.outerIndexPtr(), a.innerIndexPtr(), &common_);
    if (symbolic_) numeric_ = klu_factor(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(),
                                         symbolic_, &common_);
  }
  ~Klu() {
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
  }
  Klu(const Klu&) = delete;
  Klu& operator=(const Klu&) = delete;

  bool ok() const { return numeric_ != nullptr; }
  int n() const { return static_cast<int>(a_.cols()); }
  bool Refactor() {
    return klu_refactor(a_.outerIndexPtr(), a_.innerIndexPtr(), a_.valuePtr(), symbolic_,
                        numeric_, &common_) == 1;
  }
  bool Extract(KluFactors& factors) { return factors.Extract(symbolic_, numeric_, &common_); }
  Eigen::VectorXd KluSolve(Eigen::VectorXd b) {
    EXPECT_EQ(klu_solve(symbolic_, numeric_, n(), 1, b.data(), &common_), 1);
    return b;
  }
  // KLU's estimate of the 1-norm condition number.
  double Condest() {
    EXPECT_EQ(klu_condest(a_.outerIndexPtr(), a_.valuePtr(), symbolic_, numeric_, &common_), 1);
    return common_.condest;
  }
  int blocks() const { return symbolic_->nblocks; }
  const Eigen::SparseMatrix<double>& matrix() const { return a_; }
  int off_diagonal_pivots() const { return common_.noffdiag; }

 private:
  Eigen::SparseMatrix<double>& a_;
  klu_common common_;
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
};

// The n x n CSC matrix of the entries (duplicates summed).
Eigen::SparseMatrix<double> Compressed(int n, const std::vector<Eigen::Triplet<double>>& entries) {
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  return a;
}

// A block upper triangular matrix (block sizes `sizes`, each block irreducible: a cycle
// through its rows plus random entries; random entries above the blocks), then its rows
// scaled by 10^U(-6,6) and rows and columns shuffled, so that KLU's BTF has to find the
// blocks again and its row scaling matters.
Eigen::SparseMatrix<double> BlockMatrix(const std::vector<int>& sizes, std::mt19937& rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0), unit(0.0, 1.0), decade(-6.0, 6.0);
  std::vector<int> first{0};
  for (int s : sizes) first.push_back(first.back() + s);
  const int n = first.back();
  std::vector<int> row_of(n), column_of(n);
  std::iota(row_of.begin(), row_of.end(), 0);
  std::iota(column_of.begin(), column_of.end(), 0);
  std::shuffle(row_of.begin(), row_of.end(), rng);
  std::shuffle(column_of.begin(), column_of.end(), rng);
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    for (int i = first[b]; i < first[b + 1]; ++i) {
      const double row_scale = std::pow(10.0, decade(rng));
      auto add = [&](int j, double v) {
        entries.emplace_back(row_of[i], column_of[j], row_scale * v);
      };
      add(i, 2.0 + value(rng));
      if (sizes[b] > 1) add(i + 1 < first[b + 1] ? i + 1 : first[b], value(rng));
      for (int j = first[b]; j < n; ++j)
        if (j != i && unit(rng) < (j < first[b + 1] ? 0.3 : 0.03)) add(j, value(rng));
    }
  }
  return Compressed(n, entries);
}

// cond_1 of a with its rows scaled to max |a_ij| = 1: the sensitivity of the solution to
// a componentwise relative backward error in a's rows, unlike cond_1(a) itself, which the
// random row scales of BlockMatrix blow up to ~1e13.
double RowEquilibratedCondest(const Eigen::SparseMatrix<double>& a) {
  Eigen::VectorXd row_max = Eigen::VectorXd::Zero(a.rows());
  for (int j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
      row_max[it.row()] = std::max(row_max[it.row()], std::abs(it.value()));
  Eigen::SparseMatrix<double> equilibrated = row_max.cwiseInverse().asDiagonal() * a;
  equilibrated.makeCompressed();
  Klu klu(equilibrated, 0);
  EXPECT_TRUE(klu.ok());
  return klu.Condest();
}

// KluFactors' solution of a x = b for several b against klu_solve's, to 16 eps x the
// row-equilibrated cond_1(a) in the 1-norm (the two differ by one rounding per division:
// a backward error of a few eps in each row).
void ExpectSameSolves(Klu& klu, KluFactors& factors, std::mt19937& rng) {
  ASSERT_TRUE(klu.Extract(factors));
  ASSERT_EQ(factors.size(), klu.n());
  EXPECT_EQ(factors.num_blocks(), klu.blocks());
  const double bound = 16.0 * kEps * RowEquilibratedCondest(klu.matrix());
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd b(klu.n());
    for (double& bi : b) bi = value(rng);
    const Eigen::VectorXd expected = klu.KluSolve(b);
    Eigen::VectorXd x = b;
    factors.Solve(x.data());
    EXPECT_LE((x - expected).lpNorm<1>(), bound * expected.lpNorm<1>()) << "trial " << trial;
  }
}

// Singletons between larger blocks, in every scale mode of KLU (-1: none, no checks; 0:
// none; 1: row sums; 2: row maxima, klu_defaults' choice).
TEST(KluFactorsTest, MatchesKluSolveOnBlocksAndSingletonsInEveryScaleMode) {
  const std::vector<int> sizes{1, 7, 1, 1, 25, 3, 1, 40, 2, 1};
  klu_common defaults;
  klu_defaults(&defaults);
  EXPECT_EQ(defaults.scale, 2);
  EXPECT_EQ(defaults.btf, 1);
  for (int scale : {-1, 0, 1, 2}) {
    std::mt19937 rng(21 + scale);
    Eigen::SparseMatrix<double> a = BlockMatrix(sizes, rng);
    Klu klu(a, scale);
    ASSERT_TRUE(klu.ok()) << "scale " << scale;
    EXPECT_EQ(klu.blocks(), static_cast<int>(sizes.size())) << "scale " << scale;
    KluFactors factors;
    ExpectSameSolves(klu, factors, rng);
  }
}

// Every diagonal entry structurally zero and the largest entry of each column off the
// diagonal: only BTF's row permutation makes a zero-free diagonal, and partial pivoting
// picks off-diagonal pivots.
TEST(KluFactorsTest, MatchesKluSolveWhenThePivotsArePermuted) {
  std::mt19937 rng(7);
  const int n = 60;
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < n; ++j) {
    entries.emplace_back((j + 1) % n, j, 1e-3 * value(rng));      // the transversal
    entries.emplace_back((j + 7) % n, j, 3.0 + value(rng));       // a larger pivot
    entries.emplace_back((j + 2 * j % 5 + 11) % n, j, value(rng));  // clutter
  }
  Eigen::SparseMatrix<double> a = Compressed(n, entries);
  for (int j = 0; j < n; ++j) ASSERT_EQ(a.coeff(j, j), 0.0);
  Klu klu(a, 2);
  ASSERT_TRUE(klu.ok());
  EXPECT_GT(klu.off_diagonal_pivots(), 0);
  KluFactors factors;
  ExpectSameSolves(klu, factors, rng);
}

// A tridiagonal matrix with uneven rows (heat's Newton matrix is one): its factors are
// nothing but the first sub- and superdiagonals the solve carries from column to column.
TEST(KluFactorsTest, MatchesKluSolveOnATridiagonalMatrix) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const int n = 500;
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    const double row_scale = 1.0 + 100.0 * (i % 7);
    entries.emplace_back(i, i, row_scale * (2.5 + value(rng)));
    if (i > 0) entries.emplace_back(i, i - 1, row_scale * value(rng));
    if (i + 1 < n) entries.emplace_back(i, i + 1, row_scale * value(rng));
  }
  Eigen::SparseMatrix<double> a = Compressed(n, entries);
  Klu klu(a, 2);
  ASSERT_TRUE(klu.ok());
  EXPECT_EQ(klu.blocks(), 1);  // irreducible
  KluFactors factors;
  ExpectSameSolves(klu, factors, rng);
}

// New values on the same pattern (klu_refactor, the Newton loop's common case): the copy
// taken after it solves with the new values, reusing its storage.
TEST(KluFactorsTest, ReextractsAfterRefactor) {
  std::mt19937 rng(3);
  Eigen::SparseMatrix<double> a = BlockMatrix({1, 12, 1, 30}, rng);
  Klu klu(a, 2);
  ASSERT_TRUE(klu.ok());
  KluFactors factors;
  ExpectSameSolves(klu, factors, rng);
  const std::size_t bytes = factors.Bytes();
  for (int k = 0; k < a.nonZeros(); ++k) a.valuePtr()[k] *= 1.0 + 0.1 * std::sin(k);
  ASSERT_TRUE(klu.Refactor());
  ExpectSameSolves(klu, factors, rng);
  EXPECT_EQ(factors.Bytes(), bytes);
}

// A pivot (or a row scale factor) below 1 / DBL_MAX has no finite reciprocal: Extract
// refuses, where klu_solve still divides finitely.
TEST(KluFactorsTest, RefusesFactorsWhoseReciprocalsOverflow) {
  for (int scale : {0, 2}) {
    Eigen::SparseMatrix<double> a(2, 2);
    a.insert(0, 0) = 1e-310;  // subnormal: 1 / 1e-310 overflows
    a.insert(1, 1) = 1.0;
    a.makeCompressed();
    Klu klu(a, scale);
    ASSERT_TRUE(klu.ok());
    KluFactors factors;
    EXPECT_FALSE(klu.Extract(factors)) << "scale " << scale;
    const Eigen::VectorXd x = klu.KluSolve(Eigen::Vector2d(1e-300, 1.0));
    EXPECT_NEAR(x[0], 1e10, 1.0) << "scale " << scale;  // 1e-310 carries ~36 bits
  }
}

}  // namespace
}  // namespace frode
