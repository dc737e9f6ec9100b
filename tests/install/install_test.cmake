# The installed package works for a user: installs frode to a temporary prefix, builds
# examples/ against it with find_package(frode) as a separate project, and runs its tests
# (each example checks its own numbers). docs/library.md, "Installing".
#
#   cmake -DMODE=full|solvers-only -DSOURCE_DIR=<frode> -DBUILD_DIR=<build> \
#         -DWORK_DIR=<scratch> [-DSHARED=ON] -P install_test.cmake
#
# full:         installs BUILD_DIR (every component). With shared libraries (-DSHARED=ON)
#               the consumer is configured with SUNDIALS, Ceres, yaml-cpp, ... disabled:
#               the config may look for Eigen only.
# solvers-only: configures and builds frode itself with verification, models, tuning,
#               the CLI, tests, benchmarks and MPC off, and Ceres, GTest, benchmark, CLI11,
#               yaml-cpp and nlohmann-json made unfindable; static libraries, so the
#               installed config must re-create SUNDIALS and FFTW for the consumer.
cmake_minimum_required(VERSION 3.25)

foreach(var MODE SOURCE_DIR BUILD_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}= is required")
  endif()
endforeach()

function(run)
  string(JOIN " " line ${ARGN})
  message(STATUS "$ ${line}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (exit ${rc}): ${line}\n${out}")
  endif()
  set(RUN_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

set(work ${WORK_DIR}/${MODE})
set(prefix ${work}/prefix)
file(REMOVE_RECURSE ${prefix} ${work}/examples)
cmake_host_system_information(RESULT jobs QUERY NUMBER_OF_LOGICAL_CORES)
find_program(CCACHE ccache)
set(launcher)
if(NOT CCACHE)
  set(CCACHE "")
else()
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
set(unfindable)
foreach(package Ceres GTest benchmark CLI11 yaml-cpp nlohmann_json)
  list(APPEND unfindable -DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON)
endforeach()

if(MODE STREQUAL "full")
  run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  # Static libraries need their private dependencies at the consumer's link.
  set(consumer_flags)
  if(SHARED)
    set(consumer_flags ${unfindable} -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON)
  endif()
  # The installed command finds its libraries through its RUNPATH, with no environment.
  run(${prefix}/bin/frode --version)
  if(NOT RUN_OUTPUT MATCHES "frode 0\\.2\\.0")
    message(FATAL_ERROR "installed frode --version printed: ${RUN_OUTPUT}")
  endif()
  # Its modules (cli/cli_modules.h), found in P/lib/frode relative to the command, with the
  # installed libraries they need through their own RUNPATH.
  if(SHARED)
    run(${CMAKE_COMMAND} -E env --unset=FRODE_CLI_MODULE_DIR ${prefix}/bin/frode sweep --list)
    run(${CMAKE_COMMAND} -E env --unset=FRODE_CLI_MODULE_DIR ${prefix}/bin/frode solve
        --problem-file ${SOURCE_DIR}/examples/problems/relaxation.yaml --h 2^-6 --quiet)
  endif()
  set(expected_headers solvers/solve.h special/mittag_leffler.h verification/verify_run.h
                       models/automobile/simulate.h tuning/tune.h)
  # The Python package (docs/python.md), when the build has it: imported from the prefix's
  # site-packages, its module finding the installed libraries through its RUNPATH.
  load_cache(${BUILD_DIR} READ_WITH_PREFIX cache_ Python_EXECUTABLE FRODE_PYTHON_INSTALL_DIR)
  file(GLOB python_module ${BUILD_DIR}/python/frode/_frode*.so)
  if(python_module AND EXISTS ${prefix}/${cache_FRODE_PYTHON_INSTALL_DIR}/frode/__init__.py)
    run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${cache_FRODE_PYTHON_INSTALL_DIR}
        ${cache_Python_EXECUTABLE} -c
        "import frode; s = frode.solve(lambda t, y: -y, 0.5, 1.0, T=1.0, h=2**-6); assert s.success and frode.__file__.startswith('${prefix}'); print('python', frode.__version__, frode.__file__)")
  elseif(python_module)
    message(FATAL_ERROR "the build has the Python module but ${prefix}/${cache_FRODE_PYTHON_INSTALL_DIR}/frode was not installed")
  endif()
  # A build without CMake (shared installations have frode.pc): its flags compile and link
  # the first example.
  find_program(PKG_CONFIG pkg-config)
  find_program(CXX NAMES c++ g++)
  if(PKG_CONFIG AND CXX AND SHARED)
    set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
    run(${PKG_CONFIG} --cflags --libs frode)
    separate_arguments(pc_flags UNIX_COMMAND "${RUN_OUTPUT}")
    file(MAKE_DIRECTORY ${work}/pkg-config)
    run(${CCACHE} ${CXX} -std=c++20 -O1 ${SOURCE_DIR}/examples/first_solve.cc ${pc_flags}
        -Wl,-rpath,${prefix}/lib -o ${work}/pkg-config/first_solve)
    run(${work}/pkg-config/first_solve)
  endif()
elseif(MODE STREQUAL "solvers-only")
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${work}/build -DCMAKE_BUILD_TYPE=Release
      -DBUILD_SHARED_LIBS=OFF -DFRODE_WITH_VERIFICATION=OFF -DFRODE_WITH_MODELS=OFF
      -DFRODE_WITH_TUNING=OFF -DFRODE_WITH_MULTIPRECISION=OFF -DFRODE_BUILD_CLI=OFF
      -DFRODE_BUILD_TESTS=OFF -DFRODE_BUILD_BENCHMARKS=OFF -DFRODE_WITH_PROBLEM_FILES=OFF
      ${unfindable})
  run(${CMAKE_COMMAND} --build ${work}/build -j ${jobs})
  run(${CMAKE_COMMAND} --install ${work}/build --prefix ${prefix})
  set(consumer_flags ${unfindable})
  set(expected_headers solvers/solve.h special/mittag_leffler.h)
  foreach(absent bin/frode include/frode/verification include/frode/models
                 include/frode/tuning)
    if(EXISTS ${prefix}/${absent})
      message(FATAL_ERROR "a solvers-only installation has ${absent}")
    endif()
  endforeach()
else()
  message(FATAL_ERROR "MODE must be full or solvers-only, not '${MODE}'")
endif()

# Public headers in, internal ones out, and no path of the build machine in the config.
foreach(header ${expected_headers})
  if(NOT EXISTS ${prefix}/include/frode/${header})
    message(FATAL_ERROR "public header frode/${header} is not installed")
  endif()
endforeach()
foreach(internal solvers/timer.h solvers/schemes/abm.h solvers/history/fft.h
                 special/double_double.h special/mittag_leffler_multiprecision.h
                 models/yaml_field_reader.h models/automobile/loop.h)
  if(EXISTS ${prefix}/include/frode/${internal})
    message(FATAL_ERROR "internal header frode/${internal} is installed")
  endif()
endforeach()
file(GLOB config_files ${prefix}/lib/cmake/frode/*.cmake ${prefix}/lib/pkgconfig/frode.pc)
foreach(file ${config_files})
  file(READ ${file} content)
  foreach(path ${SOURCE_DIR} ${BUILD_DIR} ${work})
    string(FIND "${content}" "${path}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${file} names the build machine's path ${path}")
    endif()
  endforeach()
endforeach()

# The user's project.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${work}/examples -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} ${launcher} ${consumer_flags})
run(${CMAKE_COMMAND} --build ${work}/examples -j ${jobs})
run(${CMAKE_CTEST_COMMAND} --test-dir ${work}/examples --output-on-failure -V)
message("${RUN_OUTPUT}")
