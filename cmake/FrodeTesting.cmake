# frode_add_test(NAME name SOURCES a_test.cc ... LIBS lib ...)
# One GoogleTest executable; each TEST becomes its own ctest entry.
#
# Every test binary reuses one precompiled header (FRODE_TEST_PCH, on by default): GoogleTest
# and the standard headers the test files include are about a third of a test file's
# compile time with gcc and clang alike (measured in docs/reliability.md, "CI and its
# time"), and CI compiles the ~90 test files twice (Release and ASan). It holds external
# headers only, so editing a frode header rebuilds exactly what it did before; Eigen is
# left out because the CLI tests do not see it. The header is built once, in the object
# library frode_test_pch, so building one test binary does not build another first.
option(FRODE_TEST_PCH "Precompile GoogleTest and the standard headers for the test binaries" ON)

function(frode_test_pch_target)
  if(TARGET frode_test_pch)
    return()
  endif()
  set(src ${CMAKE_BINARY_DIR}/frode_test_pch.cc)
  file(CONFIGURE OUTPUT ${src} CONTENT "// The host of the test binaries' precompiled header.\n")
  add_library(frode_test_pch OBJECT ${src})
  target_link_libraries(frode_test_pch PRIVATE GTest::gtest)
  frode_set_warnings(frode_test_pch)
  target_precompile_headers(frode_test_pch PRIVATE
                            <gtest/gtest.h> <algorithm> <cmath> <filesystem> <fstream>
                            <functional> <limits> <memory> <sstream> <string> <vector>)
endfunction()

function(frode_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  frode_set_warnings(${ARG_NAME})
  if(FRODE_TEST_PCH)
    frode_test_pch_target()
    target_precompile_headers(${ARG_NAME} REUSE_FROM frode_test_pch)
  endif()
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit)
endfunction()
