#include "frode/special/complex_exp.h"

namespace frode::internal {

// Building a Mittag-Leffler contour with new parameters (every mixed-argument evaluation)
// spent a third of its instructions in this loop, two lanes wide. This file is compiled
// with -ffp-contract=off, so no version fuses a multiply and an add and all give
// ExpComplexManyPortable's bits (tests/special/complex_exp_test.cc).
FRODE_INTERNAL_WIDE_VECTOR_CLONES
void ExpComplexMany(const double* re, const double* im, std::complex<double>* out, int n) {
  ExpComplexManyPortable(re, im, out, n);
}

}  // namespace frode::internal
