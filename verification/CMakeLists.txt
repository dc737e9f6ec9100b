# frode_verification: exact solutions (Mittag-Leffler functions) and the problem catalog.
add_library(frode_verification
  mittag_leffler.cc
  mittag_leffler_multiprecision.cc
  matrix_mittag_leffler.cc
  problem_catalog.cc
  convergence.cc
  rational_approximation.cc
  cvode_rational_solve.cc
  verify_run.cc
  cross_check.cc
)
target_include_directories(frode_verification PUBLIC ${FRODE_INCLUDE_ROOT})
target_link_libraries(frode_verification PUBLIC frode_solvers Eigen3::Eigen)
# CVODE for the rational-approximation cross-check (cvode_rational_solve.cc only).
target_link_libraries(frode_verification PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
# MPC/MPFR for the multiprecision series (mittag_leffler_multiprecision.cc only).
target_link_libraries(frode_verification PRIVATE Multiprecision::MPC)
frode_set_warnings(frode_verification)
