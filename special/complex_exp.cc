#include "frode/special/complex_exp.h"

namespace frode::internal {

// Building a Mittag-Leffler contour with new parameters (every mixed-argument evaluation)
// spends a third of its instructions in this loop. GCC's target_clones compiles it for
// each listed target and picks one at load time (an IFUNC resolver reading CPUID); this
// file is compiled with -ffp-contract=off, so no version fuses a multiply and an add and
// all give ExpComplexManyPortable's bits (tests/special/complex_exp_test.cc). Elsewhere
// (other compilers, other architectures) the portable loop runs as it is.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void ExpComplexMany(const double* re, const double* im, std::complex<double>* out, int n) {
  ExpComplexManyPortable(re, im, out, n);
}

}  // namespace frode::internal
