# The `frode` executable: one file per subcommand, each registering itself, so a new
# subcommand is a new file here and nothing else. Without FRODE_WITH_TUNING the `tune`
# subcommand (tune.cc) is left out and the others are unchanged.
#
# A light core and loadable modules (docs/architecture.md, "The frode command: a light core
# and loadable modules"; cli/cli_modules.h). The executable links the core: solve, verify,
# ml, simulate and what they share. What needs heavy libraries is in shared modules that
# the executable loads only when a command line needs them:
#   libfrode_cli_farm.so           sweep, tune (frode_sweep with Open MPI, Ceres)
#   libfrode_cli_problem_files.so  the --problem-file loader (frode_problems: GiNaC, CLN)
# in build/lib/frode/ and P/lib/frode/, so `frode solve --problem relaxation` starts with
# 22 libraries instead of 55. A static build (BUILD_SHARED_LIBS=OFF) has one copy of each
# library per executable only if there are no modules, so there the executable links
# everything, as before.
#
# The three parts are object libraries (position-independent) and frode_cli_commands is
# all of them: the Python module links it and runs `frode verify`, `frode simulate
# automobile` and `frode tune automobile` in-process, so their JSON and files are the CLI's
# by construction (docs/python.md); with every object linked in it never loads a module.
file(GLOB FRODE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM FRODE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/frode_main.cc)
set(FRODE_CLI_FARM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sweep.cc
                           ${CMAKE_CURRENT_SOURCE_DIR}/sweep_output.cc)
set(FRODE_CLI_FARM_COMMANDS sweep)
file(GLOB FRODE_CLI_TUNE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/tune.cc
                                 ${CMAKE_CURRENT_SOURCE_DIR}/tune_*.cc)
if(FRODE_WITH_TUNING)
  list(APPEND FRODE_CLI_FARM_SOURCES ${FRODE_CLI_TUNE_SOURCES})
  list(APPEND FRODE_CLI_FARM_COMMANDS tune)
endif()
set(FRODE_CLI_PROBLEM_FILES_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/problem_file_module.cc)
list(REMOVE_ITEM FRODE_CLI_SOURCES ${FRODE_CLI_TUNE_SOURCES} ${FRODE_CLI_FARM_SOURCES}
                 ${FRODE_CLI_PROBLEM_FILES_SOURCES})

# What every part's code includes.
add_library(frode_cli_base INTERFACE)
target_link_libraries(frode_cli_base INTERFACE frode::models frode::verification frode::special
                                               frode::solvers CLI11::CLI11
                                               nlohmann_json::nlohmann_json yaml-cpp
                                               Threads::Threads)

function(frode_cli_objects target)
  add_library(${target} OBJECT ${ARGN})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_definitions(${target} PRIVATE FRODE_VERSION="${PROJECT_VERSION}"
                                               FRODE_GNUPLOT="${FRODE_GNUPLOT}")
  target_link_libraries(${target} PUBLIC frode_cli_base)
  frode_set_warnings(${target})
endfunction()
frode_cli_objects(frode_cli_core ${FRODE_CLI_SOURCES})
frode_cli_objects(frode_cli_farm_objects ${FRODE_CLI_FARM_SOURCES})
target_link_libraries(frode_cli_farm_objects PUBLIC frode::sweep)
if(FRODE_WITH_TUNING)
  target_link_libraries(frode_cli_farm_objects PUBLIC frode::tuning)
endif()
frode_cli_objects(frode_cli_problem_files_objects ${FRODE_CLI_PROBLEM_FILES_SOURCES})
target_link_libraries(frode_cli_problem_files_objects PUBLIC frode::problems)

add_library(frode_cli_commands INTERFACE)
foreach(part frode_cli_core frode_cli_farm_objects frode_cli_problem_files_objects)
  target_sources(frode_cli_commands INTERFACE $<TARGET_OBJECTS:${part}>)
  target_link_libraries(frode_cli_commands INTERFACE ${part})
endforeach()

add_executable(frode ${CMAKE_CURRENT_SOURCE_DIR}/frode_main.cc)
frode_set_warnings(frode)
# The first `frode solve` imports the build's FFTW wisdom (cmake/FrodeFftwWisdom.cmake).
add_dependencies(frode frode_fftw_wisdom_file)
install(TARGETS frode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(NOT BUILD_SHARED_LIBS)
  target_link_libraries(frode PRIVATE frode_cli_commands)
  return()
endif()

# The modules sit at the same path relative to the executable in the build tree
# (build/cli/frode, build/lib/frode/) and the install tree (P/bin/frode, P/lib/frode/):
# one binary, relocatable, found without any environment (cli/cli_modules.cc).
file(RELATIVE_PATH _frode_bin_to_modules ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/frode)
set(FRODE_CLI_MODULE_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/${_frode_bin_to_modules})
cmake_path(NORMAL_PATH FRODE_CLI_MODULE_BUILD_DIR)
file(RELATIVE_PATH _frode_modules_to_lib ${CMAKE_INSTALL_FULL_LIBDIR}/frode
     ${CMAKE_INSTALL_FULL_LIBDIR})

# frode_cli_module(<target> <objects>): a module of the executable. Its references to the
# core (RegisterCommand, the shared helpers) resolve against the executable, which exports
# its symbols (ENABLE_EXPORTS); its own dependencies through its RUNPATH.
function(frode_cli_module target objects)
  add_library(${target} MODULE)
  target_link_libraries(${target} PRIVATE ${objects})
  set_target_properties(${target} PROPERTIES
                        LIBRARY_OUTPUT_DIRECTORY ${FRODE_CLI_MODULE_BUILD_DIR}
                        INSTALL_RPATH "$ORIGIN/${_frode_modules_to_lib}")
  add_dependencies(frode ${target})  # `--target frode` builds a working command
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/frode)
endfunction()
frode_cli_module(frode_cli_farm frode_cli_farm_objects)
frode_cli_module(frode_cli_problem_files frode_cli_problem_files_objects)

target_link_libraries(frode PRIVATE frode_cli_core)
set_target_properties(frode PROPERTIES ENABLE_EXPORTS ON)
list(JOIN FRODE_CLI_FARM_COMMANDS "," _frode_farm_commands)
# Where the modules are and what they hold, for cli_modules.cc only.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cli_modules.cc APPEND PROPERTY COMPILE_DEFINITIONS
  FRODE_CLI_MODULE_DIR_RELATIVE="${_frode_bin_to_modules}"
  FRODE_CLI_COMMAND_MODULES="$<TARGET_FILE_NAME:frode_cli_farm>:${_frode_farm_commands}"
  FRODE_CLI_PROBLEM_FILES_MODULE="$<TARGET_FILE_NAME:frode_cli_problem_files>")
