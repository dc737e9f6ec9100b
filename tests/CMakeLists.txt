# One GoogleTest executable per source area; the test files mirror the source folders and
# are picked up by glob, so adding a test is adding a *_test.cc file.
set(FRODE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

file(GLOB_RECURSE FRODE_SOLVERS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solvers/*_test.cc)
# MPFR (through FrodeDeps::MPC) for the weight-accuracy references (weights_mpfr_test.cc).
frode_add_test(NAME frode_solvers_tests SOURCES ${FRODE_SOLVERS_TESTS}
               LIBS frode::solvers frode::verification FrodeDeps::MPC)
# KLU itself for klu_factors_test.cc, which checks frode's solve against klu_solve.
target_link_libraries(frode_solvers_tests PRIVATE SUNDIALS::KLU)

file(GLOB_RECURSE FRODE_SPECIAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/special/*_test.cc)
frode_add_test(NAME frode_special_tests SOURCES ${FRODE_SPECIAL_TESTS} LIBS frode::special)
if(TARGET frode_special_tests)
  target_compile_definitions(frode_special_tests PRIVATE FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

file(GLOB_RECURSE FRODE_VERIFICATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*_test.cc)
frode_add_test(NAME frode_verification_tests SOURCES ${FRODE_VERIFICATION_TESTS}
               LIBS frode::verification frode::solvers)
if(TARGET frode_verification_tests)
  target_compile_definitions(frode_verification_tests PRIVATE
                             FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

file(GLOB_RECURSE FRODE_MODELS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/*_test.cc)
frode_add_test(NAME frode_models_tests SOURCES ${FRODE_MODELS_TESTS}
               LIBS frode::models frode::solvers frode::verification)
if(TARGET frode_models_tests)
  target_compile_definitions(frode_models_tests PRIVATE FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

file(GLOB_RECURSE FRODE_TUNING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tuning/*_test.cc)
if(NOT FRODE_WITH_TUNING)
  set(FRODE_TUNING_TESTS)
endif()
frode_add_test(NAME frode_tuning_tests SOURCES ${FRODE_TUNING_TESTS}
               LIBS frode::tuning frode::models frode::solvers frode::verification)
if(TARGET frode_tuning_tests)
  target_compile_definitions(frode_tuning_tests PRIVATE FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Problem files (issue 14): parser, symbolic Jacobians, the catalog as files.
file(GLOB_RECURSE FRODE_PROBLEMS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/problems/*_test.cc)
list(APPEND FRODE_PROBLEMS_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/problems/ginac_leak_suppressions.cc)
if(NOT FRODE_WITH_PROBLEM_FILES)
  set(FRODE_PROBLEMS_TESTS)
endif()
frode_add_test(NAME frode_problems_tests SOURCES ${FRODE_PROBLEMS_TESTS}
               LIBS frode::problems frode::verification frode::solvers frode::special)
if(TARGET frode_problems_tests)
  target_compile_definitions(frode_problems_tests PRIVATE FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# CLI tests run the built `frode` binary as a user would.
file(GLOB_RECURSE FRODE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cc)
if(NOT FRODE_WITH_TUNING)
  list(REMOVE_ITEM FRODE_CLI_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/tune_cli_test.cc)
endif()
# The executable's heap setup is tested in-process (tests/cli/process_heap_test.cc).
list(APPEND FRODE_CLI_TESTS ${PROJECT_SOURCE_DIR}/cli/process_heap.cc)
frode_add_test(NAME frode_cli_tests SOURCES ${FRODE_CLI_TESTS} LIBS nlohmann_json::nlohmann_json)
if(TARGET frode_cli_tests)
  add_dependencies(frode_cli_tests frode)
  target_include_directories(frode_cli_tests PRIVATE ${FRODE_INCLUDE_ROOT})
  target_compile_definitions(frode_cli_tests PRIVATE FRODE_BINARY="$<TARGET_FILE:frode>"
                             FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A shared build splits the command into a light executable and modules (cli/CMakeLists.txt).
  target_compile_definitions(frode_cli_tests PRIVATE
                             FRODE_CLI_HAS_MODULES=$<BOOL:${BUILD_SHARED_LIBS}>)
endif()

# The installed package, used as a user would: install to a temporary prefix and build
# examples/ against it with find_package, once from this build (every component) and once
# from a solvers-only build of the same sources (tests/install/install_test.cmake).
# Not in sanitizer builds: the consumer project is built uninstrumented, and linking it
# against instrumented libraries tests the sanitizer runtime, not the package; the
# Release suite runs both.
set(_frode_install_modes full solvers-only)
if(FRODE_SANITIZE OR FRODE_BUILD_FUZZERS)
  set(_frode_install_modes)
endif()
foreach(mode ${_frode_install_modes})
  add_test(NAME install.${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
                   -DSHARED=${BUILD_SHARED_LIBS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
  # COST: the longest tests of the suite (a configure and build each, ~45 and ~135 s), so
  # ctest -j starts them first instead of after the ~1300 short ones (a fresh clone has no
  # CTestCostData.txt to order by).
  set_tests_properties(install.${mode} PROPERTIES LABELS install TIMEOUT 1500 COST 1000)
endforeach()

# The sweep (tests/sweep): the spec, the farm on threads and the command without MPI run
# in every build; the `mpirun -n 2` cases only in plain builds with MPI (an instrumented
# binary under mpirun tests the sanitizer runtime and Open MPI's own leaks, not frode).
file(GLOB FRODE_SWEEP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*_test.cc)
list(REMOVE_ITEM FRODE_SWEEP_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_mpi_test.cc)
if(NOT FRODE_WITH_TUNING)
  list(REMOVE_ITEM FRODE_SWEEP_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/scenario_runner_test.cc)
endif()
frode_add_test(NAME frode_sweep_tests SOURCES ${FRODE_SWEEP_TESTS}
               LIBS frode::sweep nlohmann_json::nlohmann_json)
if(TARGET frode_sweep_tests)
  add_dependencies(frode_sweep_tests frode)
  target_compile_definitions(frode_sweep_tests PRIVATE FRODE_BINARY="$<TARGET_FILE:frode>"
                             FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(FRODE_WITH_MPI AND FRODE_WITH_TUNING AND NOT FRODE_SANITIZE AND NOT FRODE_BUILD_FUZZERS)
  frode_add_test(NAME frode_sweep_mpi_tests SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sweep/sweep_mpi_test.cc
                 LIBS nlohmann_json::nlohmann_json)
  add_dependencies(frode_sweep_mpi_tests frode)
  target_include_directories(frode_sweep_mpi_tests PRIVATE ${FRODE_INCLUDE_ROOT})
  target_compile_definitions(frode_sweep_mpi_tests PRIVATE FRODE_BINARY="$<TARGET_FILE:frode>"
                             FRODE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The TSan stage's binary (scripts/sanitize.sh): every test file of solvers/, models/ and
# tuning/ (the libraries it links) that defines a TEST whose Suite.Name matches
# FRODE_TSAN_TESTS (the stage passes its regex), instead of the ~55 files of the three
# binaries those tests belong to: most of the stage's time was that build. Its tests keep
# their names; it exists only in a thread-sanitizer tree and is built only on request
# (EXCLUDE_FROM_ALL), so a full build of such a tree registers each test once.
set(FRODE_TSAN_TESTS "" CACHE STRING "Regex of the tests of frode_tsan_tests (TSan trees)")
if(FRODE_SANITIZE MATCHES "thread" AND FRODE_WITH_TUNING AND FRODE_TSAN_TESTS)
  file(GLOB_RECURSE _frode_tsan_candidates CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/solvers/*_test.cc ${CMAKE_CURRENT_SOURCE_DIR}/models/*_test.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/tuning/*_test.cc)
  set(_frode_tsan_sources)
  foreach(src ${_frode_tsan_candidates})
    file(STRINGS ${src} _tests REGEX "^TEST(_F)?\\([A-Za-z0-9_]+, *[A-Za-z0-9_]+\\)")
    foreach(line ${_tests})
      string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)\\).*" "\\2.\\3" _name "${line}")
      if(_name MATCHES "${FRODE_TSAN_TESTS}")
        list(APPEND _frode_tsan_sources ${src})
        break()
      endif()
    endforeach()
  endforeach()
  if(NOT _frode_tsan_sources)
    message(FATAL_ERROR "FRODE_TSAN_TESTS matches no TEST in tests/{solvers,models,tuning}")
  endif()
  frode_add_test(NAME frode_tsan_tests SOURCES ${_frode_tsan_sources}
                 LIBS frode::tuning frode::models frode::solvers frode::verification)
  set_target_properties(frode_tsan_tests PROPERTIES EXCLUDE_FROM_ALL ON)
  target_compile_definitions(frode_tsan_tests PRIVATE FRODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(LENGTH _frode_tsan_sources _n)
  message(STATUS "frode_tsan_tests: ${_n} test files")
endif()
