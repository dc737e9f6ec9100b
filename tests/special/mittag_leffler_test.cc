// Mittag-Leffler functions against the certified mpmath reference
// (special/reference/ml_reference.csv, see generate_ml_reference.py), closed forms,
// identities, the status contract, and the matrix function on diagonalisable and
// defective matrices.
//
// Tolerances (GitHub issue 3, Sec. 5):
//  * |E| >= 1e-10: relative error <= 1e-13;
//  * |E| <  1e-10: absolute error <= 1e-23;
//  * in the growth sector |arg z| < alpha pi / 2 the function's own condition number
//    kappa ~ |z|^{1/alpha} / alpha bounds what any double evaluation can reach: there the
//    tolerance is max(1e-13, 8 eps kappa);
//  * no row may be flagged kReducedAccuracy or withheld (kInaccurate): where the double-
//    precision algorithms cannot certify 1e-13 the multiprecision series takes over; without
//    it (MittagLefflerAccuracy::kDoublePrecision) each miss must be covered by its estimate.
#include <cmath>
#include <complex>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "frode/special/mittag_leffler.h"
#include "frode/special/mittag_leffler_multiprecision.h"

namespace frode {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr double kEps = 2.220446049250313e-16;

struct ReferenceRow {
  std::string kind;  // E, d1, d2
  double alpha, beta, gamma;
  Complex z;
  bool overflow = false;
  Complex value;
  double log_abs;
  std::string certified;
};

std::vector<ReferenceRow> LoadReference() {
  std::ifstream in(FRODE_SOURCE_DIR "/special/reference/ml_reference.csv");
  std::vector<ReferenceRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::stringstream ss(line);
    std::vector<std::string> f;
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() < 10) continue;
    ReferenceRow r;
    r.kind = f[0];
    r.alpha = std::stod(f[1]);
    r.beta = std::stod(f[2]);
    r.gamma = std::stod(f[3]);
    r.z = {std::stod(f[4]), std::stod(f[5])};
    r.overflow = f[6] == "overflow";
    if (!r.overflow) r.value = {std::stod(f[6]), std::stod(f[7])};
    r.log_abs = std::stod(f[8]);
    r.certified = f[9];
    rows.push_back(r);
  }
  return rows;
}

const std::vector<ReferenceRow>& Reference() {
  static const std::vector<ReferenceRow> rows = LoadReference();
  return rows;
}

bool InGrowthSector(double alpha, Complex z) {
  return std::abs(std::arg(z)) < alpha * kPi / 2.0;
}

// The region names used in the accuracy table of docs/mittag-leffler.md.
std::string RegionOf(const ReferenceRow& r) {
  const double az = std::abs(r.z);
  std::string where;
  if (r.z.imag() == 0.0) {
    where = r.z.real() < 0 ? (az <= 10 ? "real z in [-10,0)" : "real z in [-1000,-10)")
                           : "real z in (0,20]";
  } else {
    where = InGrowthSector(r.alpha, r.z) ? "complex z, growth sector" : "complex z, other";
  }
  std::string what = r.kind == "E" ? (r.gamma == 1.0 ? "E_{a,b}" : "Prabhakar") : r.kind;
  return what + " | " + where;
}

MittagLefflerResult Evaluate(const ReferenceRow& r,
                             MittagLefflerAccuracy accuracy = MittagLefflerAccuracy::kCertified) {
  if (r.kind == "E") return MittagLefflerWithStatus(r.alpha, r.beta, r.gamma, r.z, accuracy);
  return MittagLefflerDerivativeWithStatus(r.kind == "d1" ? 1 : 2, r.alpha, r.beta, r.z,
                                           accuracy);
}

// The tolerance of one row (see the file comment), for |E| >= 1e-10.
double Tolerance(const ReferenceRow& r) {
  double tolerance = 1e-13;
  if (InGrowthSector(r.alpha, r.z)) {
    const double kappa = std::pow(std::abs(r.z), 1.0 / r.alpha) / r.alpha;
    tolerance = std::max(tolerance, 8.0 * kEps * kappa);
  }
  return tolerance;
}

TEST(MittagLefflerReference, HasEnoughCertifiedRows) {
  const auto& rows = Reference();
  ASSERT_GE(rows.size(), 1000u) << "reference CSV missing or truncated";
  int real_negative = 0, complex_rows = 0, derivative = 0, prabhakar = 0, overflow = 0;
  for (const auto& r : rows) {
    real_negative += r.z.imag() == 0.0 && r.z.real() <= -100;
    complex_rows += r.z.imag() != 0.0;
    derivative += r.kind != "E";
    prabhakar += r.kind == "E" && r.gamma != 1.0;
    overflow += r.overflow;
  }
  EXPECT_GT(real_negative, 50);
  EXPECT_GT(complex_rows, 300);
  EXPECT_GT(derivative, 100);
  EXPECT_GT(prabhakar, 100);
  EXPECT_GT(overflow, 5);
}

TEST(MittagLefflerReference, AccuracyAcrossTheDomain) {
  struct Worst {
    double rel = 0.0;  // worst error / tolerance-unit (relative, or absolute for tiny)
    double tiny_abs = 0.0;
    int count = 0;
    int reduced = 0;
    int withheld = 0;
    std::string where;
  };
  std::map<std::string, Worst> table;
  std::ofstream errors;
  if (const char* path = std::getenv("FRODE_ML_ERROR_CSV")) {
    errors.open(path);
    errors << "kind,alpha,beta,gamma,re_z,im_z,abs_z,arg_z,rel_error,abs_error,method,status\n";
    errors.precision(17);
  }
  int failures = 0, above_target = 0, withheld = 0, reduced = 0;
  for (const auto& r : Reference()) {
    const MittagLefflerResult got = Evaluate(r);
    const std::string region = RegionOf(r);
    Worst& w = table[region];
    ++w.count;
    const std::string label = r.kind + " alpha=" + std::to_string(r.alpha) +
                              " beta=" + std::to_string(r.beta) + " gamma=" +
                              std::to_string(r.gamma) + " z=(" + std::to_string(r.z.real()) +
                              "," + std::to_string(r.z.imag()) + ")";
    if (r.overflow) {
      EXPECT_EQ(got.status, MittagLefflerStatus::kOverflow) << label;
      EXPECT_TRUE(std::isinf(got.value.real()) || std::isinf(got.value.imag())) << label;
      continue;
    }
    ASSERT_NE(got.status, MittagLefflerStatus::kInvalidArgument) << label;
    ASSERT_NE(got.status, MittagLefflerStatus::kOverflow) << label << " " << got.message;
    const double abs_err = std::abs(got.value - r.value);
    const double mag = std::abs(r.value);
    const double rel_err = abs_err / mag;
    if (errors.is_open()) {
      errors << r.kind << "," << r.alpha << "," << r.beta << "," << r.gamma << ","
             << r.z.real() << "," << r.z.imag() << "," << std::abs(r.z) << ","
             << std::arg(r.z) << "," << rel_err << "," << abs_err << ","
             << ToString(got.method) << "," << ToString(got.status) << "\n";
    }
    if (got.status == MittagLefflerStatus::kInaccurate ||
        got.status == MittagLefflerStatus::kReducedAccuracy) {
      const bool is_withheld = got.status == MittagLefflerStatus::kInaccurate;
      ++(is_withheld ? w.withheld : w.reduced);
      ++(is_withheld ? withheld : reduced);
      ADD_FAILURE() << label << " " << ToString(got.status) << ": " << got.message;
      continue;
    }
    if (mag < 1e-10) {
      w.tiny_abs = std::max(w.tiny_abs, abs_err);
      if (!(abs_err <= 1e-23)) {
        ++failures;
        ADD_FAILURE() << label << " |E|=" << mag << " abs error " << abs_err << " method "
                      << ToString(got.method);
      }
      continue;
    }
    const double tolerance = Tolerance(r);
    if (rel_err / tolerance > w.rel) {
      w.rel = rel_err / tolerance;
      w.where = label;
    }
    if (!(rel_err <= tolerance)) {
      ++above_target;
      ADD_FAILURE() << label << " E=" << r.value << " got " << got.value << " rel error "
                    << rel_err << " > " << tolerance << " method " << ToString(got.method);
    }
  }
  // The table of docs/mittag-leffler.md: worst error as a fraction of the tolerance.
  std::ostringstream summary;
  for (const auto& [region, w] : table) {
    summary << region << ": rows " << w.count << ", worst error/tolerance " << w.rel
            << ", worst abs error of |E|<1e-10 rows " << w.tiny_abs << ", flagged reduced "
            << w.reduced << ", withheld " << w.withheld << "  [" << w.where << "]\n";
  }
  std::cout << summary.str();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(above_target, 0) << "rows above the 1e-13 target";
  // The multiprecision fallback leaves no row to withhold or to flag.
  EXPECT_EQ(withheld, 0) << "values withheld as kInaccurate";
  EXPECT_EQ(reduced, 0) << "values flagged kReducedAccuracy";
}

// Without the multiprecision fallback the double-precision algorithms miss 1e-13 on some
// rows, but their error estimates must say so: every value is within its tolerance or
// within its own estimate (which, above 1e-13 |E|, is what makes the certified mode fall
// back). The count is printed for docs/mittag-leffler.md.
TEST(MittagLefflerReference, DoublePrecisionEstimatesCoverTheirErrors) {
  int above_target = 0, rows = 0, withheld = 0;
  for (const auto& r : Reference()) {
    if (r.overflow) continue;
    const MittagLefflerResult got = Evaluate(r, MittagLefflerAccuracy::kDoublePrecision);
    ++rows;
    if (got.status == MittagLefflerStatus::kInaccurate) {
      ++withheld;
      continue;
    }
    const double abs_err = std::abs(got.value - r.value);
    const double mag = std::abs(r.value);
    const bool within = mag < 1e-10 ? abs_err <= 1e-23 : abs_err <= Tolerance(r) * mag;
    if (within) continue;
    ++above_target;
    EXPECT_LE(abs_err, got.error_estimate)
        << r.kind << " alpha=" << r.alpha << " beta=" << r.beta << " gamma=" << r.gamma
        << " z=" << r.z << " rel error " << abs_err / mag << " estimate "
        << got.error_estimate / mag << " method " << ToString(got.method);
  }
  std::cout << "double precision only: " << above_target << " of " << rows
            << " rows above target, " << withheld << " withheld\n";
}

// ---- Closed forms and identities ----------------------------------------------------

TEST(MittagLeffler, ClosedForms) {
  for (double x : {-700.0, -40.0, -3.0, -0.25, 0.0, 0.7, 2.0, 15.0, 300.0}) {
    EXPECT_NEAR(MittagLeffler(1.0, 1.0, x), std::exp(x), 4e-16 * std::exp(x) * (1 + std::abs(x)));
    const double c = x >= 0 ? std::cosh(std::sqrt(x)) : std::cos(std::sqrt(-x));
    // std::cosh(std::sqrt(x)) itself is off by about eps sqrt|x| |c| (the rounding of the
    // square root), so the tolerance is relative to that, not to 1 + |x|.
    EXPECT_NEAR(MittagLeffler(2.0, 1.0, x), c,
                4.0 * kEps * (1.0 + std::sqrt(std::abs(x))) * std::max(1.0, std::abs(c)));
  }
  // E_{1/2}(x) = exp(x^2) erfc(-x), for x <= 0 where erfc does not overflow.
  for (double x : {-25.0, -6.0, -1.0, -0.1}) {
    const double expected = std::exp(x * x) * std::erfc(-x);
    // exp(x^2) erfc(-x) loses accuracy for large |x| in double: compare loosely there.
    EXPECT_NEAR(MittagLeffler(0.5, 1.0, x), expected, 1e-13 * expected * (1 + x * x)) << x;
  }
  // E_{1,2}(z) = (e^z - 1)/z and E_{2,2}(z) = sinh(sqrt z)/sqrt z for complex z.
  for (Complex z : {Complex(-3, 4), Complex(0.5, -0.2), Complex(10, 10), Complex(-50, 1)}) {
    const Complex e12 = (std::exp(z) - 1.0) / z;
    EXPECT_LE(std::abs(MittagLeffler(1.0, 2.0, 1.0, z) - e12), 1e-14 * std::abs(e12)) << z;
    const Complex r = std::sqrt(z);
    const Complex e22 = std::sinh(r) / r;
    EXPECT_LE(std::abs(MittagLeffler(2.0, 2.0, 1.0, z) - e22), 1e-14 * std::abs(e22)) << z;
  }
}

// E_2(-x) = cos(sqrt x) near its zeros: the two residues e^{+-i sqrt x} / 2 cancel, and a
// double pole location (error eps sqrt x) would leave a relative error of eps sqrt x / |E|
// (3e-13 at x = 200, |E| = 5e-3). The poles are located in extended precision there; the
// reference is cos(sqrt x) in long double.
TEST(MittagLeffler, ResiduesThatCancelKeepRelativeAccuracy) {
  for (double x : {200.0, 1088.0, 9792.6}) {  // |E| = 5.0e-3, 1.9e-3, 2.6e-3
    const long double reference = cosl(sqrtl(static_cast<long double>(x)));
    const double expected = static_cast<double>(reference);
    EXPECT_LE(std::abs(MittagLeffler(2.0, 1.0, -x) - expected), 4.0 * kEps * std::abs(expected))
        << x << " cos(sqrt x) = " << expected;
  }
}

// Arguments whose double-precision contour cancels (sum|terms| 1e2-1e3 |E|, typical of
// beta = -1 and beta = alpha near the negative axis): the certified mode takes the contour
// in extended precision, whose value must agree with the independent multiprecision series
// to a few eps, while the double-precision mode says it cannot certify 1e-13.
struct ExtendedCase {
  double alpha, beta;
  Complex z;
};

// A fresh evaluator certifies c by the extended-precision contour, within 8 eps of the
// multiprecision series.
void ExpectExtendedContourMatchesTheSeries(const ExtendedCase& c) {
  MittagLefflerEvaluator evaluator(c.alpha, c.beta);
  const MittagLefflerResult certified = evaluator.Evaluate(c.z);
  EXPECT_EQ(certified.method, MittagLefflerMethod::kLaplaceExtended) << c.alpha << " " << c.z;
  EXPECT_LE(certified.error_estimate, 1e-13 * std::abs(certified.value));
  internal::MultiprecisionSeries series(c.alpha, c.beta, 1.0);
  const internal::MultiprecisionSeriesResult reference = series.Evaluate(c.z);
  ASSERT_TRUE(reference.ok) << reference.message;
  EXPECT_LE(std::abs(certified.value - reference.value), 8.0 * kEps * std::abs(reference.value))
      << c.alpha << " " << c.z << " " << certified.value << " vs " << reference.value;
}

TEST(MittagLeffler, ExtendedPrecisionContourAgreesWithTheMultiprecisionSeries) {
  using Case = ExtendedCase;
  for (const Case& c : {Case{1.2, -1.0, {-57.0, 0.0}}, Case{1.111, 1.111, {-63.2, 0.0}},
                        Case{0.926, 0.926, {-14.9, 0.0}},
                        Case{1.016, 1.016, std::polar(28.6, 0.732 * kPi)}}) {
    const MittagLefflerResult fast = MittagLefflerWithStatus(
        c.alpha, c.beta, 1.0, c.z, MittagLefflerAccuracy::kDoublePrecision);
    EXPECT_GT(fast.error_estimate, 1e-13 * std::abs(fast.value)) << c.alpha << " " << c.z;
    ExpectExtendedContourMatchesTheSeries(c);
  }
}

// The extended contour halves its step where the step-2h comparison says the rule is
// still discretisation-bound, and then reuses the exponentials of the even nodes (the same
// u): on arguments where that refinement runs (measured: these refine from 19 to 38 and
// 27 to 54 nodes), the value is still the multiprecision series' to a few eps.
TEST(MittagLeffler, RefinedExtendedContourAgreesWithTheMultiprecisionSeries) {
  using Case = ExtendedCase;
  for (const Case& c : {Case{0.76688150415157852, -1.0, {-12.618332630288203, 0.0}},
                        Case{0.96036337343525369, -1.0, {-7.6592138930390714, 0.0}},
                        Case{1.753972571369842, -1.0, {-929.74038520536408, 0.0}}}) {
    ExpectExtendedContourMatchesTheSeries(c);
  }
}

// The series and expansion coefficients are computed one at a time as sums reach them,
// with (gamma)_k / k! carried from one to the next: a value must not depend on which
// values the evaluator computed before (a fresh evaluator per z, increasing |z|,
// decreasing |z|), bit for bit, for gamma = 1 and for Prabhakar's gamma where
// (gamma)_k / k! is not 1, in the series, the expansion and the contour ranges.
TEST(MittagLeffler, CoefficientsComputedOnDemandDoNotDependOnTheOrderOfEvaluation) {
  std::vector<Complex> zs;
  for (double r : {0.05, 0.3, 0.9, 3.0, 40.0, 300.0, 2000.0}) {
    for (double theta : {0.0, 0.4, 0.9, 1.0}) zs.push_back(std::polar(r, theta * kPi));
  }
  struct Parameters {
    double alpha, beta, gamma;
  };
  for (const Parameters& p : {Parameters{0.6, 1.0, 1.0}, Parameters{1.3, 0.5, 2.5},
                              Parameters{0.9, -1.0, 0.7}}) {
    // Double precision: the certified mode's choice of fallback depends on how many came
    // before, by design; the coefficients must not.
    constexpr auto kDouble = MittagLefflerAccuracy::kDoublePrecision;
    MittagLefflerEvaluator increasing(p.alpha, p.beta, p.gamma, kDouble);
    MittagLefflerEvaluator decreasing(p.alpha, p.beta, p.gamma, kDouble);
    std::vector<MittagLefflerResult> up, down(zs.size());
    for (const Complex& z : zs) up.push_back(increasing.Evaluate(z));
    for (std::size_t i = zs.size(); i-- > 0;) down[i] = decreasing.Evaluate(zs[i]);
    for (std::size_t i = 0; i < zs.size(); ++i) {
      const MittagLefflerResult fresh =
          MittagLefflerEvaluator(p.alpha, p.beta, p.gamma, kDouble).Evaluate(zs[i]);
      const std::string where = "alpha=" + std::to_string(p.alpha) + " gamma=" +
                                std::to_string(p.gamma) + " z=" + std::to_string(zs[i].real()) +
                                "+" + std::to_string(zs[i].imag()) + "i";
      // Bitwise, so that a withheld NaN compares equal to the same NaN.
      auto same = [](const MittagLefflerResult& a, const MittagLefflerResult& b) {
        return std::memcmp(&a.value, &b.value, sizeof a.value) == 0 &&
               std::memcmp(&a.error_estimate, &b.error_estimate, sizeof(double)) == 0 &&
               a.status == b.status && a.method == b.method;
      };
      EXPECT_TRUE(same(fresh, up[i])) << where << ": " << fresh.value << " vs " << up[i].value;
      EXPECT_TRUE(same(fresh, down[i])) << where << ": " << fresh.value << " vs " << down[i].value;
    }
  }
}

// The free functions keep four evaluators per thread and, when the parameters change,
// recycle the least recently used one (its tables, caches and scratch storage reused). A
// recycled evaluator must give what a fresh one gives, bit for bit: six parameter sets in
// turn (one invalid) make every call a recycling, with z in the series, expansion and
// contour ranges and one certified fallback (E_{0.767,-1}(-12.6), the extended contour).
TEST(MittagLeffler, RecycledCacheEvaluatorsGiveTheValuesOfFreshOnes) {
  struct Parameters {
    double alpha, beta, gamma;
  };
  const Parameters sets[] = {{0.6, 1.0, 1.0},  {1.3, 0.5, 2.5},  {0.9, -1.0, 0.7},
                             {-1.0, 1.0, 1.0}, {1.75, 1.75, 1.0}, {0.76688150415157852, -1.0, 1.0}};
  const Complex zs[] = {{0.3, 0.2}, {-12.618332630288203, 0.0}, {40.0, 30.0}, {-500.0, 0.0},
                        {2.0, -3.0}};
  auto same = [](const MittagLefflerResult& a, const MittagLefflerResult& b) {
    return std::memcmp(&a.value, &b.value, sizeof a.value) == 0 &&
           std::memcmp(&a.error_estimate, &b.error_estimate, sizeof(double)) == 0 &&
           a.status == b.status && a.method == b.method;
  };
  int recycled_fallbacks = 0;
  for (MittagLefflerAccuracy accuracy :
       {MittagLefflerAccuracy::kCertified, MittagLefflerAccuracy::kDoublePrecision}) {
    for (int round = 0; round < 2; ++round) {
      for (const Complex& z : zs) {
        for (const Parameters& p : sets) {
          const MittagLefflerResult cached =
              MittagLefflerWithStatus(p.alpha, p.beta, p.gamma, z, accuracy);
          const MittagLefflerResult fresh =
              MittagLefflerEvaluator(p.alpha, p.beta, p.gamma, accuracy).Evaluate(z);
          EXPECT_TRUE(same(cached, fresh))
              << "alpha=" << p.alpha << " beta=" << p.beta << " gamma=" << p.gamma << " z=" << z
              << " " << ToString(accuracy) << ": " << cached.value << " vs " << fresh.value;
          recycled_fallbacks += cached.method == MittagLefflerMethod::kLaplaceExtended;
        }
      }
    }
  }
  EXPECT_GE(recycled_fallbacks, 1);  // the certified fallback was among the recycled calls
}

TEST(MittagLeffler, PrabhakarSeriesIsRightBeyondItsFirstBlockOfCoefficients) {
  // d/dz E_{a,b}(z) = E^2_{a,a+b}(z) = (E_{a,b-1}(z) - (b-1) E_{a,b}(z)) / (a z): the left
  // side is a gamma = 2 series, the right one gamma = 1 series. Small alpha and |z| near 1
  // need hundreds of terms, so the coefficients are extended several times (a resumed
  // extension once counted (gamma)_k / k! twice at the block boundary).
  for (double a : {0.1, 0.25}) {
    for (double b : {1.0, 1.5}) {
      for (Complex z : {Complex(0.9, 0.0), Complex(-0.95, 0.0), Complex(0.3, 0.8)}) {
        const Complex lhs = MittagLeffler(a, a + b, 2.0, z);
        const Complex rhs =
            (MittagLeffler(a, b - 1.0, 1.0, z) - (b - 1.0) * MittagLeffler(a, b, 1.0, z)) / (a * z);
        EXPECT_LE(std::abs(lhs - rhs), 1e-12 * std::abs(rhs)) << "a=" << a << " b=" << b << " z=" << z;
      }
    }
  }
}

TEST(MittagLeffler, ShiftIdentityLinksBetaAndAlphaPlusBeta) {
  // E_{a,b}(z) = 1/Gamma(b) + z E_{a,a+b}(z): different parameters, different contours.
  for (double a : {0.3, 0.8, 1.3, 1.8}) {
    for (double b : {0.5, 1.0, 1.7}) {
      for (Complex z : {Complex(-7, 0), Complex(-0.9, 0.3), Complex(2, 2), Complex(-30, -5)}) {
        const Complex lhs = MittagLeffler(a, b, 1.0, z);
        const Complex rhs = 1.0 / std::tgamma(b) + z * MittagLeffler(a, a + b, 1.0, z);
        EXPECT_LE(std::abs(lhs - rhs), 5e-14 * (std::abs(lhs) + 1.0 / std::tgamma(b)))
            << a << " " << b << " " << z;
      }
    }
  }
}

TEST(MittagLeffler, DerivativeRecurrence) {
  // alpha z E'_{a,b}(z) = E_{a,b-1}(z) - (b-1) E_{a,b}(z).
  for (double a : {0.4, 0.9, 1.6}) {
    for (Complex z : {Complex(-4, 0), Complex(1.5, -0.5), Complex(-20, 8)}) {
      const double b = 1.5;
      const Complex lhs = a * z * MittagLefflerDerivative(1, a, b, z);
      const Complex rhs = MittagLeffler(a, b - 1, 1.0, z) - (b - 1) * MittagLeffler(a, b, 1.0, z);
      EXPECT_LE(std::abs(lhs - rhs), 1e-13 * (std::abs(lhs) + std::abs(rhs))) << a << " " << z;
    }
  }
}

TEST(MittagLeffler, RealArgumentGivesARealBitForBitEqualResult) {
  for (double a : {0.2, 0.9, 1.5, 1.95}) {
    for (double x : {-800.0, -12.0, -0.3, 0.4, 3.0, 11.0}) {
      const double real = MittagLeffler(a, 1.0, x);
      const MittagLefflerResult complex = MittagLefflerWithStatus(a, 1.0, 1.0, {x, 0.0});
      EXPECT_EQ(real, complex.value.real());
      EXPECT_LE(std::abs(complex.value.imag()), 1e-15 * std::abs(real)) << a << " " << x;
    }
  }
}

TEST(MittagLeffler, AtZeroIsReciprocalGamma) {
  EXPECT_EQ(MittagLeffler(0.7, 1.0, 0.0), 1.0);
  EXPECT_EQ(MittagLeffler(0.7, 0.0, 0.0), 0.0);
  EXPECT_EQ(MittagLeffler(0.7, -2.0, 0.0), 0.0);
  EXPECT_NEAR(MittagLeffler(0.7, 2.5, 0.0), 1.0 / std::tgamma(2.5), 1e-16);
  EXPECT_NEAR(MittagLefflerDerivative(2, 0.7, 1.0, 0.0), 2.0 / std::tgamma(2.4), 1e-15);
}

// ---- Status contract ----------------------------------------------------------------

TEST(MittagLefflerStatus, OverflowIsInfinityWithAStatusNeverAFiniteNumber) {
  const MittagLefflerResult r = MittagLefflerWithStatus(0.1, 1.0, 1.0, {20.0, 0.0});
  EXPECT_EQ(r.status, MittagLefflerStatus::kOverflow);
  EXPECT_EQ(r.value.real(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.value.imag(), 0.0);
  EXPECT_FALSE(r.message.empty());
  EXPECT_EQ(MittagLeffler(0.5, 1.0, 800.0), std::numeric_limits<double>::infinity());
  // Just below the limit: finite. E_1(709) = e^709.
  EXPECT_TRUE(std::isfinite(MittagLeffler(1.0, 1.0, 709.0)));
  EXPECT_EQ(MittagLefflerWithStatus(1.0, 1.0, 1.0, {710.0, 0.0}).status,
            MittagLefflerStatus::kOverflow);
  // Complex overflow: infinite in the direction of the value.
  const MittagLefflerResult c = MittagLefflerWithStatus(0.1, 1.0, 1.0, std::polar(3.0, 0.04 * kPi));
  EXPECT_EQ(c.status, MittagLefflerStatus::kOverflow);
  EXPECT_TRUE(std::isinf(c.value.real()) || std::isinf(c.value.imag()));
  EXPECT_EQ(MittagLefflerDerivativeWithStatus(1, 0.1, 1.0, {20.0, 0.0}).status,
            MittagLefflerStatus::kOverflow);
}

TEST(MittagLefflerStatus, InvalidArgumentsGiveNaNAndSayWhy) {
  for (const auto& [a, g] : std::vector<std::pair<double, double>>{
           {0.0, 1.0}, {-1.0, 1.0}, {0.5, 0.0}, {0.5, -1.0}, {NAN, 1.0}}) {
    const MittagLefflerResult r = MittagLefflerWithStatus(a, 1.0, g, {1.0, 0.0});
    EXPECT_EQ(r.status, MittagLefflerStatus::kInvalidArgument);
    EXPECT_TRUE(std::isnan(r.value.real()));
    EXPECT_NE(r.message.find("alpha"), std::string::npos);
  }
  EXPECT_EQ(MittagLefflerWithStatus(0.5, 1.0, 1.0, {NAN, 0.0}).status,
            MittagLefflerStatus::kInvalidArgument);
  EXPECT_EQ(MittagLefflerDerivativeWithStatus(-1, 0.5, 1.0, {1.0, 0.0}).status,
            MittagLefflerStatus::kInvalidArgument);
  EXPECT_STREQ(ToString(MittagLefflerStatus::kOverflow), "overflow");
}

// ---- Evaluator ----------------------------------------------------------------------

// Real z with gamma = 1 sums the contour in one vectorised pass over the even and the odd
// nodes (special/mittag_leffler.cc, FirstPowerParitySums);
// the same z a hair off the axis (Im z = 1e-200, far below any digit of E) goes through
// the general complex loop over all 2n+1 nodes. Both must give E to within their
// estimates, on the time grids that use the contour (E_alpha(-t^alpha), alpha > 1, where
// the residues join in) and for beta != 1.
TEST(MittagLefflerEvaluator, RealContourPassAgreesWithTheComplexOne) {
  int contour_values = 0;
  for (double alpha : {0.7, 1.5, 1.9}) {
    for (double beta : {1.0, 0.5, -1.0}) {
      MittagLefflerEvaluator evaluator(alpha, beta, 1.0, MittagLefflerAccuracy::kDoublePrecision);
      for (int i = 1; i <= 60; ++i) {
        const double x = -std::pow(0.5 * i, alpha);
        const MittagLefflerResult real = evaluator.Evaluate({x, 0.0});
        if (real.method != MittagLefflerMethod::kLaplace) continue;
        ++contour_values;
        const MittagLefflerResult off_axis = evaluator.Evaluate({x, 1e-200});
        EXPECT_EQ(off_axis.method, MittagLefflerMethod::kLaplace) << alpha << " " << x;
        EXPECT_LE(std::abs(real.value - off_axis.value),
                  real.error_estimate + off_axis.error_estimate + 4 * kEps * std::abs(real.value))
            << "alpha=" << alpha << " beta=" << beta << " x=" << x << ": " << real.value
            << " vs " << off_axis.value;
      }
    }
  }
  EXPECT_GT(contour_values, 200);
}

TEST(MittagLefflerEvaluator, TimeGridReusesContoursAndMatchesFreshEvaluations) {
  for (double alpha : {0.6, 1.4, 1.9}) {
    MittagLefflerEvaluator evaluator(alpha, 1.0);
    std::vector<double> z;
    for (int i = 1; i <= 4000; ++i) z.push_back(-2.0 * std::pow(i * 0.01, alpha));
    std::vector<double> values;
    EXPECT_NE(evaluator.EvaluateMany(z, &values), MittagLefflerStatus::kInvalidArgument);
    // Bounded cache: one contour per grid cell of singularity distances, not per z.
    EXPECT_LT(evaluator.NumCachedContours(), 200u);
    for (std::size_t i = 0; i < z.size(); i += 397) {
      // An evaluator of its own builds the contour for this z alone.
      MittagLefflerEvaluator fresh(alpha, 1.0);
      EXPECT_NEAR(values[i], fresh.EvaluateReal(z[i]), 1e-15 * (1 + std::abs(values[i])));
    }
  }
}

// ---- Matrix function ----------------------------------------------------------------

double RelativeError(const Eigen::MatrixXcd& got, const Eigen::MatrixXcd& expected) {
  return (got - expected).norm() / expected.norm();
}

Complex E05(Complex z) {  // closed form for real z <= 0 used below
  return std::exp(z * z) * std::erfc(-z.real());
}

TEST(MittagLefflerMatrix, DiagonalisableAgainstEigendecomposition) {
  // Eigenvalues chosen so that two are within the blocking distance 0.1.
  const Eigen::Vector4d lambda(-0.5, -0.55, -2.0, -6.0);
  Eigen::Matrix4d v;
  v << 1, 2, 0, 1, 0, 1, 1, 0, 1, 0, 2, 1, 0, 1, 1, 3;
  const Eigen::Matrix4d a = v * lambda.asDiagonal() * v.inverse();
  for (double alpha : {0.5, 1.0, 2.0}) {
    Eigen::Vector4cd f;
    for (int i = 0; i < 4; ++i) {
      const double x = lambda(i);
      f(i) = alpha == 1.0 ? std::exp(x) : alpha == 2.0 ? std::cos(std::sqrt(-x)) : E05(x).real();
    }
    const Eigen::MatrixXcd expected = v.cast<Complex>() * f.asDiagonal() * v.inverse().cast<Complex>();
    const auto r = MittagLefflerMatrixWithStatus(alpha, 1.0, a.cast<Complex>());
    EXPECT_NE(r.status, MittagLefflerStatus::kOverflow);
    EXPECT_NE(r.status, MittagLefflerStatus::kInvalidArgument);
    EXPECT_EQ(r.num_blocks, 3);
    EXPECT_LT(RelativeError(r.value, expected), 1e-13) << alpha;
    const Eigen::MatrixXd real = MittagLefflerMatrix(alpha, 1.0, Eigen::MatrixXd(a));
    EXPECT_LT((real - expected.real()).norm() / expected.norm(), 1e-13);
  }
}

TEST(MittagLefflerMatrix, ComplexEigenvaluesOfARealMatrix) {
  // Rotation-dilation: eigenvalues -1 +- 3i; E_1 is the matrix exponential in closed form.
  Eigen::Matrix2d a;
  a << -1, 3, -3, -1;
  Eigen::Matrix2d expected;
  expected << std::cos(3.0), std::sin(3.0), -std::sin(3.0), std::cos(3.0);
  expected *= std::exp(-1.0);
  EXPECT_LT((MittagLefflerMatrix(1.0, 1.0, Eigen::MatrixXd(a)) - expected).norm(), 1e-15);
  // General alpha: E(A) = Re E(l) I + Im E(l) / 3 * (A + I) with l = -1 + 3i.
  const Complex e = MittagLeffler(0.7, 1.2, 1.0, Complex(-1, 3));
  Eigen::Matrix2d g = e.real() * Eigen::Matrix2d::Identity() +
                      e.imag() / 3.0 * (a + Eigen::Matrix2d::Identity());
  EXPECT_LT((MittagLefflerMatrix(0.7, 1.2, Eigen::MatrixXd(a)) - g).norm(), 1e-14 * g.norm());
}

// Jordan block J = l I + N: E(J)_{i,i+k} = E^{(k)}(l) / k!.
Eigen::MatrixXcd Jordan(int n, Complex l) {
  Eigen::MatrixXcd j = l * Eigen::MatrixXcd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) j(i, i + 1) = 1.0;
  return j;
}

Eigen::MatrixXcd ToeplitzUpper(const std::vector<Complex>& c) {
  const int n = static_cast<int>(c.size());
  Eigen::MatrixXcd m = Eigen::MatrixXcd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; i + k < n; ++k) m(i, i + k) = c[k];
  return m;
}

TEST(MittagLefflerMatrix, JordanBlocksAgainstClosedForms) {
  const double rpi = 1.0 / std::sqrt(kPi);
  for (double l : {-3.0, -0.8, 0.0}) {
    // alpha = 1: e^l N^k / k!.
    const double e = std::exp(l);
    EXPECT_LT(RelativeError(MittagLefflerMatrix(1.0, 1.0, Jordan(4, l)),
                            ToeplitzUpper({e, e, e / 2, e / 6})), 1e-15) << l;
    // alpha = 1/2: f = e^{z^2} erfc(-z), f' = 2 z f + 2/sqrt(pi),
    // f'' = (2 + 4 z^2) f + 4 z / sqrt(pi), f''' = (12 z + 8 z^3) f + (8 + 8 z^2)/sqrt(pi).
    const double f = E05(l).real();
    const double f1 = 2 * l * f + 2 * rpi;
    const double f2 = (2 + 4 * l * l) * f + 4 * l * rpi;
    const double f3 = (12 * l + 8 * l * l * l) * f + (8 + 8 * l * l) * rpi;
    const Eigen::MatrixXcd expected = ToeplitzUpper({f, f1, f2 / 2, f3 / 6});
    EXPECT_LT(RelativeError(MittagLefflerMatrix(0.5, 1.0, Jordan(4, l)), expected), 1e-13) << l;
    // The same block hidden by a similarity: Schur form, reordering and Parlett.
    Eigen::MatrixXcd s(4, 4);
    s << 2, 1, 0, 1, 1, 3, 1, 0, 0, 1, 2, 1, 1, 0, 1, 4;
    const Eigen::MatrixXcd hidden = s * Jordan(4, l) * s.inverse();
    const Eigen::MatrixXcd expected_hidden = s * expected * s.inverse();
    const auto r = MittagLefflerMatrixWithStatus(0.5, 1.0, hidden);
    // A defective eigenvalue is a cluster of rounded eigenvalues: one block.
    EXPECT_EQ(r.num_blocks, 1);
    // Perturbation theory: the computed eigenvalues are spread by eps^(1/4) ~ 1e-4, the
    // function values are still accurate to the conditioning of the problem.
    EXPECT_LT(RelativeError(r.value, expected_hidden), 1e-10) << l;
  }
}

TEST(MittagLefflerMatrix, JordanBlocksAgainstReferenceDerivatives) {
  // General alpha, beta: entries E, E', E''/2 against the certified reference.
  int checked = 0;
  std::map<std::tuple<double, double, double>, std::array<Complex, 3>> values;
  std::map<std::tuple<double, double, double>, int> have;
  for (const auto& r : Reference()) {
    if (r.overflow || r.z.imag() != 0.0 || r.gamma != 1.0) continue;
    const auto key = std::make_tuple(r.alpha, r.beta, r.z.real());
    const int slot = r.kind == "E" ? 0 : r.kind == "d1" ? 1 : 2;
    values[key][slot] = r.value;
    have[key] |= 1 << slot;
  }
  for (const auto& [key, mask] : have) {
    if (mask != 7) continue;
    const auto [alpha, beta, x] = key;
    if (std::abs(x) > 50) continue;
    const auto& v = values[key];
    const Eigen::MatrixXcd expected = ToeplitzUpper({v[0], v[1], v[2] / 2.0});
    const Eigen::MatrixXcd got = MittagLefflerMatrix(alpha, beta, Jordan(3, x));
    for (int k = 0; k < 3; ++k) {
      const Complex want = expected(0, k);
      EXPECT_LE(std::abs(got(0, k) - want), 1e-13 * std::abs(want) + 1e-23)
          << "alpha=" << alpha << " beta=" << beta << " x=" << x << " k=" << k;
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(MittagLefflerMatrix, ExactSolutionOfALinearSystem) {
  // D^alpha y = A y with y(t) = E_alpha(A t^alpha) y0; for a diagonal A this is the scalar
  // solution componentwise, and E(A t^a) E(B t^a) products are not needed.
  Eigen::Matrix2d a;
  a << -2, 1, 0, -2;  // defective
  const double alpha = 0.8, t = 1.7;
  const Eigen::MatrixXd e = MittagLefflerMatrix(alpha, 1.0, Eigen::MatrixXd(a * std::pow(t, alpha)));
  const double z = -2 * std::pow(t, alpha);
  EXPECT_NEAR(e(0, 0), MittagLeffler(alpha, 1.0, z), 1e-15);
  EXPECT_NEAR(e(0, 1), std::pow(t, alpha) * MittagLefflerDerivative(1, alpha, 1.0, z), 1e-14);
  EXPECT_EQ(e(1, 0), 0.0);
}

}  // namespace
}  // namespace frode
