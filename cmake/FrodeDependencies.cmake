# Finds the whole frode stack. Every package comes from Debian 12 (scripts/install-deps.sh);
# the pitfalls noted here were found by building probes against those packages.

find_package(SUNDIALS 6.4 CONFIG REQUIRED
             COMPONENTS kinsol cvode nvecserial sunmatrixdense sunmatrixsparse
                        sunlinsoldense sunlinsolklu)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(GTest 1.12 CONFIG REQUIRED)
find_package(benchmark 1.7 CONFIG REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(yaml-cpp 0.7 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# FFTW3 ships only a pkg-config file on Debian.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

# GNU MPC on MPFR on GMP for the multiprecision fallback of the Mittag-Leffler series
# (Debian: libmpc-dev brings libmpfr-dev and libgmp-dev). MPFR and GMP ship .pc files,
# MPC 1.3 does not.
pkg_check_modules(FRODE_MPFR IMPORTED_TARGET mpfr gmp)
find_path(FRODE_MPC_INCLUDE_DIR mpc.h)
find_library(FRODE_MPC_LIBRARY mpc)
if(NOT FRODE_MPFR_FOUND OR NOT FRODE_MPC_INCLUDE_DIR OR NOT FRODE_MPC_LIBRARY)
  message(FATAL_ERROR "GNU MPC/MPFR/GMP not found: install the Debian package libmpc-dev "
                      "(scripts/install-deps.sh)")
endif()
add_library(frode_mpc INTERFACE)
target_include_directories(frode_mpc INTERFACE ${FRODE_MPC_INCLUDE_DIR})
target_link_libraries(frode_mpc INTERFACE ${FRODE_MPC_LIBRARY} PkgConfig::FRODE_MPFR)
add_library(Multiprecision::MPC ALIAS frode_mpc)

# Ceres' imported target points at the static archive; link the shared library instead,
# which keeps link times short and avoids duplicate glog/gflags symbols.
foreach(config RELEASE RELWITHDEBINFO DEBUG MINSIZEREL NOCONFIG)
  get_target_property(_ceres_loc Ceres::ceres IMPORTED_LOCATION_${config})
  if(_ceres_loc AND EXISTS /usr/lib/x86_64-linux-gnu/libceres.so.3)
    set_target_properties(Ceres::ceres PROPERTIES
                          IMPORTED_LOCATION_${config} /usr/lib/x86_64-linux-gnu/libceres.so.3)
  endif()
endforeach()

# SuiteSparse 5.12 has neither a CMake config nor a .pc file: build an INTERFACE target.
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
set(_klu_libs)
foreach(lib klu amd colamd btf suitesparseconfig)
  find_library(FRODE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND _klu_libs ${FRODE_${lib}_LIBRARY})
endforeach()
add_library(frode_klu INTERFACE)
target_include_directories(frode_klu INTERFACE ${KLU_INCLUDE_DIR})
target_link_libraries(frode_klu INTERFACE ${_klu_libs})
add_library(SuiteSparse::KLU ALIAS frode_klu)

find_program(FRODE_GNUPLOT gnuplot)
if(NOT FRODE_GNUPLOT)
  message(WARNING "gnuplot not found: frode will write CSV/JSON but no PNG plots")
endif()
