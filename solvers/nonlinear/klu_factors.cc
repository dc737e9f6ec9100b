// KLU's factors copied out for fast repeated solves (klu_factors.h).

#include "frode/solvers/nonlinear/klu_factors.h"

#include <algorithm>
#include <cmath>

namespace frode {
namespace {

// Removes the entries on the diagonal from n compressed columns, in place (entries keep
// their order; a column's kept entries only move left). *diagonal, if given, gets them.
void TakeDiagonal(int n, std::vector<int>& start, std::vector<int>& row,
                  std::vector<double>& value, std::vector<double>* diagonal) {
  int kept = 0;
  int begin = start[0];
  for (int j = 0; j < n; ++j) {
    const int end = start[j + 1];
    start[j] = kept;
    for (int q = begin; q < end; ++q) {
      if (row[q] == j) {
        if (diagonal) (*diagonal)[j] = value[q];
      } else {
        row[kept] = row[q];
        value[kept++] = value[q];
      }
    }
    begin = end;
  }
  start[n] = kept;
  row.resize(kept);
  value.resize(kept);
}

// v <- 1 / v; false if one of them is not finite (a pivot or scale below ~1/DBL_MAX).
bool Invert(std::vector<double>& v) {
  bool finite = true;
  for (double& x : v) {
    x = 1.0 / x;
    finite = finite && std::isfinite(x);
  }
  return finite;
}

// x[i] -= a_ij x_j over the entries of column j.
inline void SubtractColumn(const std::vector<int>& start, const std::vector<int>& row,
                           const std::vector<double>& value, int j, double xj, double* x) {
  for (int q = start[j]; q < start[j + 1]; ++q) x[row[q]] -= value[q] * xj;
}

template <typename T>
std::size_t CapacityBytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

bool KluFactors::Extract(klu_symbolic* symbolic, klu_numeric* numeric, klu_common* common) {
  n_ = 0;
  const int n = symbolic->n;
  block_start_.resize(symbolic->nblocks + 1);
  row_of_.resize(n);
  column_of_.resize(n);
  inv_row_scale_.resize(n);
  lower_start_.resize(n + 1);
  lower_row_.resize(numeric->lnz);
  lower_value_.resize(numeric->lnz);
  upper_start_.resize(n + 1);
  upper_row_.resize(numeric->unz);
  upper_value_.resize(numeric->unz);
  inv_diag_.resize(n);
  off_start_.resize(n + 1);
  // klu_extract skips F when one of its arrays is null: never pass an empty vector's data.
  off_row_.resize(numeric->nzoff + 1);
  off_value_.resize(numeric->nzoff + 1);
  work_.resize(n);
  if (klu_extract(numeric, symbolic, lower_start_.data(), lower_row_.data(),
                  lower_value_.data(), upper_start_.data(), upper_row_.data(),
                  upper_value_.data(), off_start_.data(), off_row_.data(), off_value_.data(),
                  row_of_.data(), column_of_.data(), inv_row_scale_.data(), block_start_.data(),
                  common) != 1)
    return false;
  TakeDiagonal(n, lower_start_, lower_row_, lower_value_, nullptr);  // unit: not needed
  TakeDiagonal(n, upper_start_, upper_row_, upper_value_, &inv_diag_);
  // Without scaling klu_extract reports Rs = 1, and the multiplications are skipped.
  scaled_ = common->scale > 0;
  if (!Invert(inv_diag_) || (scaled_ && !Invert(inv_row_scale_))) return false;
  n_ = n;
  return true;
}

void KluFactors::LowerSolve(int k1, int k2, double* x) const {
  for (int j = k1; j < k2; ++j) SubtractColumn(lower_start_, lower_row_, lower_value_, j, x[j], x);
}

void KluFactors::UpperSolve(int k1, int k2, double* x) const {
  for (int j = k2 - 1; j >= k1; --j) {
    x[j] *= inv_diag_[j];
    SubtractColumn(upper_start_, upper_row_, upper_value_, j, x[j], x);
  }
}

void KluFactors::SubtractOffDiagonal(int k1, int k2, double* x) const {
  for (int k = k1; k < k2; ++k) SubtractColumn(off_start_, off_row_, off_value_, k, x[k], x);
}

void KluFactors::Solve(double* b) {
  double* x = work_.data();
  if (scaled_) {
    for (int k = 0; k < n_; ++k) x[k] = b[row_of_[k]] * inv_row_scale_[k];
  } else {
    for (int k = 0; k < n_; ++k) x[k] = b[row_of_[k]];
  }
  for (int block = num_blocks() - 1; block >= 0; --block) {
    const int k1 = block_start_[block];
    const int k2 = block_start_[block + 1];
    if (k2 - k1 == 1) {
      x[k1] *= inv_diag_[k1];  // a singleton: L = 1, U = u_kk
    } else {
      LowerSolve(k1, k2, x);
      UpperSolve(k1, k2, x);
    }
    if (block > 0) SubtractOffDiagonal(k1, k2, x);
  }
  for (int k = 0; k < n_; ++k) b[column_of_[k]] = x[k];
}

std::size_t KluFactors::Bytes() const {
  return CapacityBytes(block_start_) + CapacityBytes(row_of_) + CapacityBytes(column_of_) +
         CapacityBytes(inv_row_scale_) + CapacityBytes(lower_start_) +
         CapacityBytes(lower_row_) + CapacityBytes(lower_value_) +
         CapacityBytes(upper_start_) + CapacityBytes(upper_row_) +
         CapacityBytes(upper_value_) + CapacityBytes(inv_diag_) + CapacityBytes(off_start_) +
         CapacityBytes(off_row_) + CapacityBytes(off_value_) + CapacityBytes(work_);
}

}  // namespace frode
