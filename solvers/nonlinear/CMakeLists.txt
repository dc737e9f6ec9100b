# Nonlinear solvers for implicit steps. Only kinsol_newton.cc includes SUNDIALS headers (and
# modified_newton.cc and klu_factors.cc KLU's, from SUNDIALS::KLU), so
# SUNDIALS is a private dependency of frode_solvers: nothing that includes frode's headers
# needs the SUNDIALS include paths.
target_sources(frode_solvers PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/nonlinear_solver.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/kinsol_newton.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/modified_newton.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/klu_factors.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/fixed_point.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/implicit_step_system.cc
)
# SUNDIALS::sunlinsolklu brings SUNDIALS::KLU (klu, amd, colamd, btf, suitesparseconfig).
target_link_libraries(frode_solvers PRIVATE
  SUNDIALS::kinsol
  SUNDIALS::nvecserial
  SUNDIALS::sunmatrixdense
  SUNDIALS::sunmatrixsparse
  SUNDIALS::sunlinsoldense
  SUNDIALS::sunlinsolklu
  SUNDIALS::KLU
)
