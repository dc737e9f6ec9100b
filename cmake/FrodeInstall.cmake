# The installed package: libraries, public headers, the `frode` command and the CMake
# config that exports the frode:: targets (docs/library.md, "Installing").
#
#   P/lib/libfrode_<component>.so.0.2.0    (SONAME libfrode_<component>.so.0.2)
#   P/include/frode/<folder>/<header>.h    (the spelling of the source tree)
#   P/bin/frode                            (RUNPATH $ORIGIN/../lib: relocatable)
#   P/lib/frode/libfrode_cli_*.so          the command's modules (RUNPATH $ORIGIN/..), loaded by
#                                          bin/frode from ../lib/frode (cli/CMakeLists.txt)
#   P/lib/cmake/frode/frodeConfig.cmake, frodeConfigVersion.cmake, frodeTargets.cmake
#   P/lib/pkgconfig/frode.pc               (solvers + special, shared builds, for non-CMake builds)

include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FRODE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/frode)

# Installed binaries find the installed libraries relative to themselves; the build tree
# keeps CMake's absolute build RPATH. Libraries outside the prefix (Debian's) are found by
# the system loader, so no RPATH entry names them.
file(RELATIVE_PATH _frode_bin_to_lib
     ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_frode_bin_to_lib}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH OFF)

# frode_library(<target> <component>): makes `target` the installed, exported library
# frode::<component>, with the same name in the build tree (an ALIAS), so in-tree and
# installed consumers write the same target_link_libraries line.
function(frode_library target component)
  add_library(frode::${component} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
                        EXPORT_NAME ${component}
                        VERSION ${PROJECT_VERSION}
                        # 0.x: every minor release may change the ABI.
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target} PUBLIC
                             $<BUILD_INTERFACE:${FRODE_INCLUDE_ROOT}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(BUILD_SHARED_LIBS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # -fPIC lets GCC assume any exported function may be interposed, which stops it
    # inlining calls inside the library (clang does not assume that). frode's libraries
    # do not support interposition, so keep the static build's code.
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  install(TARGETS ${target} EXPORT frodeTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_property(GLOBAL APPEND PROPERTY FRODE_COMPONENTS ${component})
endfunction()

# frode_install_headers(<folder> PUBLIC <h>... [INTERNAL <h>...]): installs headers of the
# source folder `folder` (paths relative to it) under include/frode/<folder>/. PUBLIC ones
# are the documented API (docs/library.md, "Public headers"). INTERNAL ones are installed
# only because a public header still includes them; nothing outside frode may include
# them, and each is a debt to pay by moving the public type out of it.
function(frode_install_headers folder)
  cmake_parse_arguments(ARG "" "" "PUBLIC;INTERNAL" ${ARGN})
  foreach(header ${ARG_PUBLIC} ${ARG_INTERNAL})
    get_filename_component(subdir ${header} DIRECTORY)
    install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/${header}
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frode/${folder}/${subdir})
    set_property(GLOBAL APPEND PROPERTY FRODE_INSTALLED_HEADERS
                 "frode/${folder}/${header}")
  endforeach()
endfunction()

# Every "frode/..." include of an installed header must be installed too, or a consumer's
# #include fails: checked when configuring, so a new include cannot break the package.
function(frode_check_installed_headers)
  get_property(installed GLOBAL PROPERTY FRODE_INSTALLED_HEADERS)
  foreach(header ${installed})
    string(REGEX REPLACE "^frode/" "" relative ${header})
    file(STRINGS ${PROJECT_SOURCE_DIR}/${relative} includes
         REGEX "^#include [\"<]frode/")
    foreach(line ${includes})
      string(REGEX REPLACE "^#include [\"<]([^\">]+)[\">].*" "\\1" included "${line}")
      if(NOT included IN_LIST installed)
        message(FATAL_ERROR "${header} is installed and includes ${included}, which is not: "
                            "add it to the frode_install_headers() of its folder")
      endif()
    endforeach()
  endforeach()
endfunction()

# The `all` target frode::frode, the config files and the pkg-config file.
function(frode_install_package)
  get_property(components GLOBAL PROPERTY FRODE_COMPONENTS)
  add_library(frode_all INTERFACE)
  set_target_properties(frode_all PROPERTIES EXPORT_NAME frode)
  foreach(component ${components})
    target_link_libraries(frode_all INTERFACE frode_${component})
  endforeach()
  add_library(frode::frode ALIAS frode_all)
  install(TARGETS frode_all EXPORT frodeTargets)

  install(EXPORT frodeTargets NAMESPACE frode:: DESTINATION ${FRODE_INSTALL_CMAKEDIR})
  set(FRODE_INSTALLED_COMPONENTS ${components})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/frodeConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/frodeConfig.cmake
                                INSTALL_DESTINATION ${FRODE_INSTALL_CMAKEDIR})
  # 0.x: a minor release may break the API, so 0.2 accepts 0.2.* only.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/frodeConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/frodeConfig.cmake
                ${PROJECT_BINARY_DIR}/frodeConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/FrodeImportedTargets.cmake
          DESTINATION ${FRODE_INSTALL_CMAKEDIR})

  # pkg-config: shared libraries only (a static frode would need every private
  # dependency in Libs.private; use the CMake package for that).
  if(BUILD_SHARED_LIBS)
    file(RELATIVE_PATH FRODE_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig
         ${CMAKE_INSTALL_PREFIX})
    string(REGEX REPLACE "/$" "" FRODE_PC_TO_PREFIX "${FRODE_PC_TO_PREFIX}")
    configure_file(${PROJECT_SOURCE_DIR}/cmake/frode.pc.in ${PROJECT_BINARY_DIR}/frode.pc @ONLY)
    install(FILES ${PROJECT_BINARY_DIR}/frode.pc
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endif()
endfunction()

# frode_install_python(<module target> <package source dir>): the Python package frode
# into P/${FRODE_PYTHON_INSTALL_DIR}/frode (P/lib/python3.X/site-packages/frode, from
# the interpreter's sysconfig; cmake/FrodePython.cmake): its .py and .pyi files and the
# extension module, whose RUNPATH finds P/lib relative to itself, so the prefix can move.
function(frode_install_python module package_dir)
  set(destination ${FRODE_PYTHON_INSTALL_DIR}/frode)
  file(RELATIVE_PATH to_lib ${CMAKE_INSTALL_PREFIX}/${destination} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(${module} PROPERTIES INSTALL_RPATH "$ORIGIN/${to_lib}")
  install(TARGETS ${module} LIBRARY DESTINATION ${destination})
  file(GLOB files CONFIGURE_DEPENDS ${package_dir}/*.py ${package_dir}/*.pyi ${package_dir}/py.typed)
  install(FILES ${files} DESTINATION ${destination})
endfunction()
