// KLU's factors copied out for fast repeated solves (klu_factors.h).

#include "frode/solvers/nonlinear/klu_factors.h"

#include <cmath>

namespace frode {
namespace {

// Moves the entries in row j (the diagonal) and row j + step out of every column j of n
// compressed columns, in place (kept entries only move left, in their order), into
// (*diagonal)[j] and neighbour[j] (0 where absent). diagonal may be null (L's unit one).
void SplitColumns(int n, int step, std::vector<int>& start, std::vector<int>& row,
                  std::vector<double>& value, std::vector<double>* diagonal,
                  std::vector<double>& neighbour) {
  neighbour.assign(n, 0.0);
  int kept = 0;
  int begin = start[0];
  for (int j = 0; j < n; ++j) {
    const int end = start[j + 1];
    start[j] = kept;
    for (int q = begin; q < end; ++q) {
      if (row[q] == j) {
        if (diagonal) (*diagonal)[j] = value[q];
      } else if (row[q] == j + step) {
        neighbour[j] = value[q];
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

template <typename T>
std::size_t CapacityBytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

void KluFactors::Columns::Resize(int n, int entries) {
  start.resize(n + 1);
  // klu_extract skips a factor when one of its arrays is null: never pass an empty
  // vector's data (F has no entries with a single block).
  row.resize(entries + 1);
  value.resize(entries + 1);
}

std::size_t KluFactors::Columns::Bytes() const {
  return CapacityBytes(start) + CapacityBytes(row) + CapacityBytes(value);
}

bool KluFactors::Extract(klu_symbolic* symbolic, klu_numeric* numeric, klu_common* common) {
  n_ = 0;
  const int n = symbolic->n;
  block_start_.resize(symbolic->nblocks + 1);
  row_of_.resize(n);
  column_of_.resize(n);
  inv_row_scale_.resize(n);
  lower_.Resize(n, numeric->lnz);
  upper_.Resize(n, numeric->unz);
  off_.Resize(n, numeric->nzoff);
  inv_diag_.resize(n);
  work_.resize(n);
  if (klu_extract(numeric, symbolic, lower_.start.data(), lower_.row.data(),
                  lower_.value.data(), upper_.start.data(), upper_.row.data(),
                  upper_.value.data(), off_.start.data(), off_.row.data(), off_.value.data(),
                  row_of_.data(), column_of_.data(), inv_row_scale_.data(), block_start_.data(),
                  common) != 1)
    return false;
  SplitColumns(n, 1, lower_.start, lower_.row, lower_.value, nullptr, lower_next_);
  SplitColumns(n, -1, upper_.start, upper_.row, upper_.value, &inv_diag_, upper_previous_);
  // Without scaling klu_extract reports Rs = 1, and the multiplications are skipped.
  scaled_ = common->scale > 0;
  if (!Invert(inv_diag_) || (scaled_ && !Invert(inv_row_scale_))) return false;
  ScaleUpperRows();
  n_ = n;
  return true;
}

void KluFactors::ScaleUpperRows() {
  for (int j = 0; j < static_cast<int>(inv_diag_.size()); ++j) {
    for (int q = upper_.start[j]; q < upper_.start[j + 1]; ++q)
      upper_.value[q] *= inv_diag_[upper_.row[q]];
    if (j > 0) upper_previous_[j] *= inv_diag_[j - 1];
  }
}

void KluFactors::LowerSolve(int k1, int k2, double* x) const {
  double carried = 0.0;  // l_{j,j-1} x_{j-1}
  for (int j = k1; j < k2; ++j) {
    const double xj = x[j] - carried;
    x[j] = xj * inv_diag_[j];  // D^{-1}, off the chain, for UpperSolve
    lower_.Subtract(j, xj, x);
    carried = lower_next_[j] * xj;
  }
}

void KluFactors::UpperSolve(int k1, int k2, double* x) const {
  double carried = 0.0;  // (u_{j,j+1} / u_jj) x_{j+1}
  for (int j = k2 - 1; j >= k1; --j) {
    const double xj = x[j] - carried;
    x[j] = xj;
    upper_.Subtract(j, xj, x);
    carried = upper_previous_[j] * xj;
  }
}

void KluFactors::SubtractOffDiagonal(int k1, int k2, double* x) const {
  for (int k = k1; k < k2; ++k) off_.Subtract(k, x[k], x);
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
         CapacityBytes(inv_row_scale_) + lower_.Bytes() + CapacityBytes(lower_next_) +
         upper_.Bytes() + CapacityBytes(upper_previous_) + CapacityBytes(inv_diag_) +
         off_.Bytes() + CapacityBytes(work_);
}

}  // namespace frode
