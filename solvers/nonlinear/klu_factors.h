#ifndef FRODE_SOLVERS_NONLINEAR_KLU_FACTORS_H_
#define FRODE_SOLVERS_NONLINEAR_KLU_FACTORS_H_

// Internal to frode_solvers (not installed): modified_newton.cc's linear solve.

#include <cstddef>
#include <vector>

#include <klu.h>

namespace frode {

// A copy of one KLU factorization, taken with klu_extract (KLU's documented interface to
// its factors) and laid out for repeated solves: the modified Newton loop factors rarely
// and solves at every correction, and klu_solve spends most of a solve of a banded matrix
// on its per-row divisions (by the row scale factor and by diag(U)) and on the
// store-to-load forwarding of x between neighbouring columns, both on the solve's
// dependency chain. Here the reciprocals are computed once per factorization, the
// triangular factors sit in plain compressed-column arrays, and the first sub- and
// superdiagonal are carried in registers (below).
//
// Solve() is klu_solve's algorithm (KLU/Source/klu_solve.c, one right-hand side):
//   x = P (R \ b)                    (R = diag(Rs), in pivot order: x_k = b[P_k] / Rs_k)
//   for each BTF block, last to first:
//     x_block = U_block \ (L_block \ x_block)     (L unit lower triangular)
//     x_earlier -= F(:, block) x_block            (F: the off-diagonal blocks, scaled)
//   b = Q x                          (b[Q_k] = x_k)
// with every division replaced by a multiplication by the precomputed reciprocal (U held
// as D^{-1} U), so the result differs from klu_solve's by rounding only: a few extra
// roundings per entry, i.e. the same backward error bound up to a few units of roundoff.
//
// The copy doubles the memory of the factors (KLU's own are kept: klu_refactor and the
// condition estimates need them); solve_estimates.cc counts both.
class KluFactors {
 public:
  // Copies the factors of `numeric`, just computed by klu_factor or klu_refactor for
  // `symbolic`. False (and nothing usable held) if klu_extract fails or a reciprocal of a
  // pivot or of a row scale factor overflows (|u_kk| or Rs_k below ~1/DBL_MAX): the caller
  // then solves with klu_solve, whose divisions stay finite there. Storage is reused
  // across calls of the same size.
  bool Extract(klu_symbolic* symbolic, klu_numeric* numeric, klu_common* common);

  // b <- A^{-1} b for the matrix A extracted last (b has size() entries). Requires a
  // successful Extract().
  void Solve(double* b);

  int size() const { return n_; }
  int num_blocks() const { return static_cast<int>(block_start_.size()) - 1; }
  // Heap bytes held (capacities).
  std::size_t Bytes() const;

 private:
  // n compressed columns.
  struct Columns {
    std::vector<int> start;  // column j is entries start[j] .. start[j+1]-1
    std::vector<int> row;
    std::vector<double> value;
    void Resize(int n, int entries);
    // x[i] -= m_ij xj over the entries of column j.
    void Subtract(int j, double xj, double* x) const {
      for (int q = start[j]; q < start[j + 1]; ++q) x[row[q]] -= value[q] * xj;
    }
    std::size_t Bytes() const;
  };

  // U <- D^{-1} U (D = diag(U)), so that UpperSolve's chain has no multiplication by
  // 1/u_jj: (D^{-1} U) x = D^{-1} y, with LowerSolve applying the D^{-1} as it stores y.
  void ScaleUpperRows();
  // x <- D^{-1} L^{-1} x on the block's rows k1 .. k2-1.
  void LowerSolve(int k1, int k2, double* x) const;
  // x <- (D^{-1} U)^{-1} x on the block's rows.
  void UpperSolve(int k1, int k2, double* x) const;
  void SubtractOffDiagonal(int k1, int k2, double* x) const;

  int n_ = 0;
  bool scaled_ = false;                // KLU scaled the rows (Common.scale > 0)
  std::vector<int> block_start_;       // R: block b is rows/columns R[b] .. R[b+1]-1
  std::vector<int> row_of_;            // P: pivot k is row P[k] of A
  std::vector<int> column_of_;         // Q: column k of the factors is column Q[k] of A
  std::vector<double> inv_row_scale_;  // 1 / Rs_k, in pivot order (as KLU stores Rs)
  // L below its first subdiagonal, and D^{-1} U above its first superdiagonal. The first
  // sub- and superdiagonal (l_{j+1,j} and u_{j-1,j} / u_{j-1,j-1}; 0 where absent) are kept
  // apart: the solves carry that term in a register from one column to the next instead
  // of through x in memory, which takes a store-to-load forwarding off the solve's
  // dependency chain (the whole of a tridiagonal factor, and a chain of the elimination
  // tree in general).
  Columns lower_;
  std::vector<double> lower_next_;
  Columns upper_;
  std::vector<double> upper_previous_;
  std::vector<double> inv_diag_;       // 1 / u_kk
  Columns off_;                        // F, rows in pivot order
  std::vector<double> work_;           // x
};

}  // namespace frode

#endif  // FRODE_SOLVERS_NONLINEAR_KLU_FACTORS_H_
