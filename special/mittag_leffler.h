#ifndef FRODE_VERIFICATION_MITTAG_LEFFLER_H_
#define FRODE_VERIFICATION_MITTAG_LEFFLER_H_

// Mittag-Leffler functions: the exact solutions of linear fractional-order ODEs.
//
//   E_{alpha,beta}(z)        = sum_k z^k / Gamma(alpha k + beta),
//   E^gamma_{alpha,beta}(z)  = sum_k (gamma)_k z^k / (k! Gamma(alpha k + beta))   (Prabhakar),
//
// with (gamma)_k the rising factorial. The Caputo problem D^alpha y = lambda y, y(0) = y0,
// 0 < alpha <= 1, has y(t) = y0 E_alpha(lambda t^alpha), and D^alpha y = A y has
// y(t) = E_alpha(A t^alpha) y0 (see MittagLefflerMatrix below).
//
// Method (docs/mittag-leffler.md has the details and the measured accuracy):
//  * |z| small: the Taylor series, accepted only when its own cancellation estimate
//    (sum |terms| / |sum|) says it is accurate;
//  * |z| large, where the exponentially small remainder is negligible: the asymptotic
//    expansion (Hankel part in powers of 1/z plus the residues of the poles of the Laplace
//    transform in the principal sheet);
//  * everywhere else: R. Garrappa, "Numerical evaluation of two and three parameter
//    Mittag-Leffler functions", SIAM J. Numer. Anal. 53(3), 1350-1369 (2015): the inverse
//    Laplace transform of s^{alpha gamma - beta} / (s^alpha - z)^gamma by the trapezoidal
//    rule on an optimal parabolic contour placed between the singularities, plus the
//    residues of the poles left to its right.
//  * alpha in {1, 2}, integer gamma and alpha gamma - beta a nonnegative integer: the
//    Laplace transform is rational and the value is exactly the sum of its residues;
//  * where the chosen double-precision result's own error estimate exceeds 1e-13 |E|
//    (near-cancelling parts, branch points of non-integer gamma): the contour in x87
//    extended precision with a tolerance relative to |E| (integer gamma), then, for
//    |z|^{1/alpha} <= 400, the Taylor series in multiprecision arithmetic (GNU MPC/MPFR),
//    its working precision raised by its own cancellation.
// The target accuracy is Garrappa's, |E - E~| <= 1e-15 (1 + |E|), with relative accuracy
// close to the conditioning of the function wherever the magnitude allows it.
//
// Domain: alpha in (0, 2] (the tested range; larger alpha is accepted), any real beta,
// gamma > 0, any complex z. Numerical outcomes are never exceptions: the *Status functions
// say when a value overflows a double (returned as +-Inf) or when an argument is invalid
// (NaN returned).

#include <complex>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace frode {

// E^gamma_{alpha,beta}(z). Overflow gives +-Inf, invalid arguments NaN; use
// MittagLefflerWithStatus to tell these apart from ordinary values.
std::complex<double> MittagLeffler(double alpha, double beta, double gamma,
                                   std::complex<double> z);

// E_{alpha,beta}(z) for real z (gamma = 1). The function is real on the real axis and the
// result is real to the last bit (the imaginary round-off of the complex evaluation is
// dropped, not folded in).
double MittagLeffler(double alpha, double beta, double z);

enum class MittagLefflerStatus {
  kOk,                // value accurate to the documented tolerance
  kOverflow,          // |E| exceeds the largest double: value is +-Inf (or Inf in each part)
  kReducedAccuracy,   // computed, but the (conservative) error estimate exceeds 1e-10 |E|
  kInaccurate,        // no trustworthy digit: the estimate exceeds 1e-2 |E|; value is NaN,
                      // error_estimate and message say how far off the computation was
  kInvalidArgument,   // alpha <= 0, gamma <= 0, NaN or infinite input: value is NaN
};

// Canonical snake_case names ("ok", "overflow", "reduced_accuracy", "inaccurate",
// "invalid_argument").
const char* ToString(MittagLefflerStatus status);

// Which algorithm produced a value; reported for diagnostics and for the accuracy tables.
enum class MittagLefflerMethod {
  kNone,          // invalid input or z = 0 handled directly
  kSeries,        // Taylor series
  kAsymptotic,    // asymptotic expansion for large |z|
  kLaplace,       // Garrappa's optimal parabolic contour (+ residues)
  kResidues,      // rational Laplace transform: exact residue sum
  kMultiprecisionSeries,  // Taylor series in MPFR/MPC at a precision set by its cancellation
  kLaplaceExtended,       // the contour in x87 long double, tolerance relative to |E|
};
const char* ToString(MittagLefflerMethod method);

struct MittagLefflerResult {
  std::complex<double> value;
  MittagLefflerStatus status = MittagLefflerStatus::kOk;
  MittagLefflerMethod method = MittagLefflerMethod::kNone;
  // Estimated absolute error of `value` (round-off of the chosen algorithm plus its
  // truncation or discretisation error). Infinite for overflow, NaN for invalid input.
  double error_estimate = 0.0;
  std::string message;  // empty when status is kOk

  bool ok() const { return status == MittagLefflerStatus::kOk; }
};

// How far an evaluation goes to make its value accurate.
enum class MittagLefflerAccuracy {
  // The default. Where the double-precision result's own error estimate exceeds
  // 1e-13 |E|, the contour in extended precision (integer gamma, 25-130 us) and then,
  // for |z|^{1/alpha} <= 400, the multiprecision series (0.4-2.4 ms on the first such
  // argument of a parameter set, 15-190 us on later ones) replace it, so the relative
  // error stays below 1e-13 (in the growth sector: the conditioning, a few
  // eps |z|^{1/alpha}/alpha). docs/mittag-leffler.md has the figures. A build without
  // GNU MPC (FRODE_WITH_MULTIPRECISION=OFF) has no series: where it would have run and
  // the estimate misses 1e-13 |E|, the result is kReducedAccuracy with a message saying so.
  kCertified,
  // Double-precision algorithms only (contours, expansions, extended-precision poles):
  // the same values wherever they are certifiable, and on the hard arguments (about 1%
  // of random ones: near-cancellation, zeros of oscillating E, branch points of
  // non-integer gamma) a value whose error_estimate says how far it may be off, flagged
  // kReducedAccuracy above 1e-10 |E|.
  kDoublePrecision,
};
// "certified", "double_precision".
const char* ToString(MittagLefflerAccuracy accuracy);

// E^gamma_{alpha,beta}(z) with a status.
MittagLefflerResult MittagLefflerWithStatus(
    double alpha, double beta, double gamma, std::complex<double> z,
    MittagLefflerAccuracy accuracy = MittagLefflerAccuracy::kCertified);

// d^k/dz^k E_{alpha,beta}(z) for k = 0, 1, 2 (any k >= 0 is accepted), through
// E^{(k)}_{alpha,beta}(z) = k! E^{k+1}_{alpha, alpha k + beta}(z): the contour integral
// has an integrand with a pole of order k+1 and the residues are the k-th z-derivatives of
// the simple-pole residues, computed in closed form.
std::complex<double> MittagLefflerDerivative(int k, double alpha, double beta,
                                             std::complex<double> z);
double MittagLefflerDerivative(int k, double alpha, double beta, double z);
MittagLefflerResult MittagLefflerDerivativeWithStatus(
    int k, double alpha, double beta, std::complex<double> z,
    MittagLefflerAccuracy accuracy = MittagLefflerAccuracy::kCertified);

// Evaluates E^gamma_{alpha,beta} for many z at fixed (alpha, beta, gamma), as on the time
// grid of an exact solution E_alpha(lambda t^alpha). It keeps what does not depend on z:
// the series and asymptotic coefficients (Gamma function values), and the quadrature
// nodes of the parabolic contours. Contours are chosen from a geometric grid of
// singularity distances (ratio 2^(1/8), always rounded towards the safe side, so the
// error bound of the exact optimal contour still holds) and then reused for every z whose
// singularities fall in the same cell: the per-z cost is one complex division per node.
//
// Not thread-safe (the contour cache is filled on demand): use one evaluator per thread.
// The free functions above keep a small thread_local cache of evaluators, so repeated
// calls with the same parameters are fast too.
class MittagLefflerEvaluator {
 public:
  MittagLefflerEvaluator(double alpha, double beta, double gamma = 1.0,
                         MittagLefflerAccuracy accuracy = MittagLefflerAccuracy::kCertified);
  ~MittagLefflerEvaluator();
  MittagLefflerEvaluator(MittagLefflerEvaluator&&) noexcept;
  MittagLefflerEvaluator& operator=(MittagLefflerEvaluator&&) noexcept;

  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  double gamma() const { return gamma_; }
  MittagLefflerAccuracy accuracy() const { return accuracy_; }

  MittagLefflerResult Evaluate(std::complex<double> z);
  // Real z (only meaningful as a real function for gamma = 1 or real results in
  // general): the imaginary part of the complex evaluation is dropped. The value of
  // Evaluate({z, 0}) bit for bit; where the Taylor series decides it (0 < |z| <= 1, the
  // series accepted by its own estimate) without building a MittagLefflerResult, at about
  // a third of the cost (the series in real arithmetic, whose sums on the real axis are the
  // complex ones' real parts, bit for bit).
  double EvaluateReal(double z);
  // The same, with Evaluate's status (its message and estimate are not kept).
  MittagLefflerStatus EvaluateRealWithStatus(double z, double* value);
  // A grid: out[i] = EvaluateReal(z[i]) for i < count, in that order; returns the worst
  // status seen.
  MittagLefflerStatus EvaluateMany(const double* z, std::size_t count, double* out);
  MittagLefflerStatus EvaluateMany(const std::vector<double>& z, std::vector<double>* out);

  // Number of contours currently cached (for tests and benchmarks).
  std::size_t NumCachedContours() const;

 private:
  struct Impl;
  // The state of MittagLefflerEvaluator(alpha, beta, gamma, accuracy), reusing this one's
  // storage: for the free functions' thread_local cache, which recycles its least recently
  // used evaluator when the parameters change.
  void Reset(double alpha, double beta, double gamma, MittagLefflerAccuracy accuracy);
  friend MittagLefflerEvaluator& CachedMittagLefflerEvaluator(double alpha, double beta,
                                                              double gamma,
                                                              MittagLefflerAccuracy accuracy);

  double alpha_;
  double beta_;
  double gamma_;
  MittagLefflerAccuracy accuracy_;
  std::unique_ptr<Impl> impl_;
};

// E_{alpha,beta}(A) for a square matrix, by the Schur-Parlett algorithm with blocking of
// close eigenvalues (Davies & Higham 2003; for the Mittag-Leffler function Garrappa &
// Popolizio, "Computing the matrix Mittag-Leffler function with applications to fractional
// calculus", J. Sci. Comput. 77 (2018) 129-153). Defined in matrix_mittag_leffler.cc.
struct MittagLefflerMatrixResult {
  Eigen::MatrixXcd value;
  MittagLefflerStatus status = MittagLefflerStatus::kOk;
  std::string message;
  int num_blocks = 0;           // blocks of the eigenvalue partition
  int max_block_size = 0;
  int max_taylor_terms = 0;     // terms used in the largest Taylor expansion of a block
};
MittagLefflerMatrixResult MittagLefflerMatrixWithStatus(double alpha, double beta,
                                                        const Eigen::MatrixXcd& a);
Eigen::MatrixXcd MittagLefflerMatrix(double alpha, double beta, const Eigen::MatrixXcd& a);
// Real matrix: the result is real (imaginary round-off dropped).
Eigen::MatrixXd MittagLefflerMatrix(double alpha, double beta, const Eigen::MatrixXd& a);

}  // namespace frode

#endif  // FRODE_VERIFICATION_MITTAG_LEFFLER_H_
