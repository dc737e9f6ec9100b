cmake_minimum_required(VERSION 3.25)
project(frode VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Stiff and implicit fractional-order ODEs and fractional-order control")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, where installed, makes rebuilds across build folders cheap; it changes no output.
find_program(FRODE_CCACHE ccache)
# The test binaries' precompiled header (cmake/FrodeTesting.cmake) is cacheable only with
# this sloppiness (otherwise ccache runs every test file uncached: "could not use
# precompiled header"); nothing here uses __DATE__ or __TIME__.
if(FRODE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${FRODE_CCACHE})
endif()

# What to build (docs/library.md, "Installing"). Each part that is off drops the packages
# only it needs; the solvers-only build is
#   -DFRODE_WITH_VERIFICATION=OFF -DFRODE_WITH_MODELS=OFF -DFRODE_WITH_TUNING=OFF
#   -DFRODE_WITH_MULTIPRECISION=OFF -DFRODE_BUILD_CLI=OFF -DFRODE_BUILD_TESTS=OFF
#   -DFRODE_BUILD_BENCHMARKS=OFF
# and needs SUNDIALS, Eigen and FFTW only.
option(BUILD_SHARED_LIBS "Build frode's libraries as shared libraries" ON)
option(FRODE_WITH_MULTIPRECISION
       "GNU MPC/MPFR series for the certified Mittag-Leffler accuracy (special/)" ON)
option(FRODE_WITH_VERIFICATION "The problem catalog and convergence studies (verification/)" ON)
option(FRODE_WITH_MODELS "The control models (models/, needs yaml-cpp)" ON)
option(FRODE_WITH_TUNING "Ceres gain tuning of the models (tuning/, needs Ceres)" ON)
# Problem files (problems/, issue 14): YAML of expressions with symbolic Jacobians. They
# build on the catalog (verification) and the models' YAML reader, so the solvers-only
# configuration turns them off by itself.
include(CMakeDependentOption)
cmake_dependent_option(FRODE_WITH_PROBLEM_FILES
                       "Problem files of expressions (problems/, needs GiNaC, yaml-cpp)" ON
                       "FRODE_WITH_VERIFICATION;FRODE_WITH_MODELS" OFF)
option(FRODE_BUILD_CLI "The frode command (needs CLI11, nlohmann-json, yaml-cpp)" ON)
option(FRODE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FRODE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer harnesses in fuzz/ (docs/reliability.md). Needs clang (Debian: clang,
# libclang-rt-14-dev); instruments every library of the build with ASan + UBSan and
# libFuzzer's coverage, so it is a build folder of its own:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DFRODE_BUILD_FUZZERS=ON
option(FRODE_BUILD_FUZZERS "Build the libFuzzer harnesses (clang only)" OFF)
if(FRODE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FRODE_BUILD_FUZZERS needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# A part that is on cannot go without the parts it builds on: say which switch to flip.
function(frode_require part needs reason)
  if(${part} AND NOT ${needs})
    message(FATAL_ERROR "${part}=ON needs ${needs}=ON (${reason}); "
                        "turn ${needs} on or ${part} off")
  endif()
endfunction()
frode_require(FRODE_WITH_TUNING FRODE_WITH_MODELS "tuning tunes the models' controllers")
frode_require(FRODE_BUILD_CLI FRODE_WITH_MODELS "`frode simulate` runs the models")
frode_require(FRODE_BUILD_CLI FRODE_WITH_VERIFICATION "`frode solve` and `frode verify` use the catalog")
frode_require(FRODE_BUILD_CLI FRODE_WITH_PROBLEM_FILES "`frode solve --problem-file`")
frode_require(FRODE_BUILD_TESTS FRODE_WITH_VERIFICATION "the test suite tests every library")
frode_require(FRODE_BUILD_TESTS FRODE_WITH_MODELS "the test suite tests every library")
frode_require(FRODE_BUILD_TESTS FRODE_WITH_MULTIPRECISION
              "the suite asserts the certified Mittag-Leffler accuracy")
frode_require(FRODE_BUILD_BENCHMARKS FRODE_WITH_VERIFICATION "the benchmarks use the catalog")
frode_require(FRODE_BUILD_BENCHMARKS FRODE_WITH_MULTIPRECISION
              "bench/ times the multiprecision Mittag-Leffler series")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FrodeDependencies)
include(FrodeWarnings)
include(FrodeInstall)
if(FRODE_BUILD_TESTS)
  include(FrodeTesting)
endif()
include(FrodeSanitizers)

# Every frode header is included with the prefix frode/, in the source tree as installed:
# #include "frode/solvers/solve.h". In the build tree, include/frode is a link to the
# source root, so the folders stay the architecture and nothing is copied.
set(FRODE_INCLUDE_ROOT ${CMAKE_CURRENT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${FRODE_INCLUDE_ROOT})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${FRODE_INCLUDE_ROOT}/frode SYMBOLIC)

add_subdirectory(solvers)
# FFTW wisdom for the fft history, written at build time (issue 21, first solve).
include(FrodeFftwWisdom)
add_subdirectory(special)
if(FRODE_WITH_VERIFICATION)
  add_subdirectory(verification)
endif()
if(FRODE_WITH_MODELS)
  add_subdirectory(models)
endif()
if(FRODE_WITH_PROBLEM_FILES)
  add_subdirectory(problems)
endif()
if(FRODE_WITH_TUNING)
  add_subdirectory(tuning)
endif()
# Parameter sweeps and the job farm (sweep/, docs/distributed.md), with MPI where it is
# found: `mpirun -n K frode sweep|tune ...` spreads the jobs over ranks. Debian:
# libopenmpi-dev openmpi-bin. -DFRODE_WITH_MPI=OFF runs the same sweeps on threads, with
# the same results.
if(FRODE_WITH_MODELS)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, from C++
  find_package(MPI QUIET COMPONENTS CXX)
  option(FRODE_WITH_MPI "MPI ranks for frode sweep and frode tune (sweep/)" ${MPI_CXX_FOUND})
  if(FRODE_WITH_MPI)
    find_package(MPI REQUIRED COMPONENTS CXX)
  endif()
  add_subdirectory(sweep)
endif()
if(FRODE_BUILD_CLI)
  add_subdirectory(cli)
endif()

frode_check_installed_headers()
frode_install_package()

if(FRODE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(FRODE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(FRODE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Python bindings: the package `frode` (python/, docs/python.md), on by default where a
# python3 with numpy, its development files and pybind11 are found and the CLI is built
# (frode.verify and frode.automobile run its commands). Never in sanitizer or fuzz
# builds: an instrumented extension cannot be loaded by an uninstrumented python3.
include(FrodePython)
set(_frode_python_default OFF)
if(FRODE_PYTHON_AVAILABLE AND FRODE_BUILD_CLI)
  set(_frode_python_default ON)
endif()
option(FRODE_BUILD_PYTHON "The Python package frode (needs pybind11, python3-dev, numpy)"
       ${_frode_python_default})
if(FRODE_BUILD_PYTHON AND NOT FRODE_PYTHON_AVAILABLE)
  message(STATUS "FRODE_BUILD_PYTHON: not built (${FRODE_PYTHON_SKIP_REASON})")
elseif(FRODE_BUILD_PYTHON)
  frode_require(FRODE_BUILD_PYTHON FRODE_BUILD_CLI
                "frode.verify and frode.automobile run the CLI's commands in-process")
  add_subdirectory(python)
endif()
