# frode_special: the Mittag-Leffler family E_{α,β}(z), E^γ_{α,β}(z), their derivatives and
# the matrix function, with double-double arithmetic and the multiprecision fallback.
# A general special-function library: it depends on Eigen (and GNU MPC/MPFR) only, not on
# the solvers, so a user who wants E_{α,β}(z) links nothing else of frode.
add_library(frode_special
  complex_exp.cc
  mittag_leffler.cc
  matrix_mittag_leffler.cc
)
frode_library(frode_special special)
target_link_libraries(frode_special PUBLIC Eigen3::Eigen)
# MPC/MPFR for the multiprecision series (mittag_leffler_multiprecision.cc only). Without
# it (FRODE_WITH_MULTIPRECISION=OFF) the certified accuracy says where it is unavailable.
if(FRODE_WITH_MULTIPRECISION)
  target_sources(frode_special PRIVATE mittag_leffler_multiprecision.cc)
  target_compile_definitions(frode_special PRIVATE FRODE_WITH_MULTIPRECISION=1)
  target_link_libraries(frode_special PRIVATE FrodeDeps::MPC)
endif()
frode_set_warnings(frode_special)

# double_double.h, complex_exp.h, reciprocal_gamma.h and mittag_leffler_multiprecision.h
# are internal (namespace internal).
frode_install_headers(special PUBLIC mittag_leffler.h)

# The evaluation loops take square roots of squared moduli (never negative): without errno
# they are one instruction each and the contour sums vectorise. Values are unchanged (sqrt
# is exact in IEEE arithmetic either way); nothing in special/ reads errno.
# -ffp-contract=off: its contour loops are compiled for AVX2 and AVX-512 as well
# (FRODE_INTERNAL_WIDE_VECTOR_CLONES), which must not fuse multiplies and adds to give the
# baseline's bits; the baseline has no fused multiply-add, so nothing else changes.
set_source_files_properties(mittag_leffler.cc PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-ffp-contract=off")
# ExpComplexMany's versions for wider vectors give the baseline's bits only without fused
# multiply-adds (AVX-512 has them): complex_exp.h.
set_source_files_properties(complex_exp.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
