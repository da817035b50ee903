cmake_minimum_required(VERSION 3.20)
project(granular VERSION 0.1.0 DESCRIPTION "Header-only C++20 discrete element method library" LANGUAGES CXX)

# Tests, examples and benchmarks are built only when granular is the top-level project
# (range-v3 style), so that add_subdirectory()/FetchContent users get just the target.
option(GRANULAR_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(GRANULAR_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(GRANULAR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
# Off by default: binaries stay portable. On, our own examples/tests/benchmarks use the build
# machine's instruction set (FMA, AVX2...): faster, and bit-identical only within that build.
# The Python module `granular` (python/): built whenever pybind11 and a Python with numpy are found.
option(GRANULAR_BUILD_PYTHON "Build the Python module granular (needs pybind11 and numpy)" ${PROJECT_IS_TOP_LEVEL})
option(GRANULAR_NATIVE "Compile granular's own programs with -march=native" OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(GranularComponents)
include(CMakePackageConfigHelpers)

# Optional components, each found through pkg-config:
#   GRANULAR_WITH_FFTW (default ON): look for FFTW (fftw3); granular::fftw exists only if found.
#   GRANULAR_WITH_PNG  (default ON): look for Cairo (cairo); granular::png exists only if found.
# ON means "look, and use it if found" (configure does not fail without it); OFF means "do not
# look" (no granular::fftw / granular::png, nothing about them in the installed package).
# Our own tests, examples and benchmarks build with any combination: what needs a component
# this build lacks (structure_analysis, vibrated_mixture, the Python module, the tests and
# benchmarks that include structure_factor.hpp or png_snapshot.hpp) is left out, each with a
# configure message (cmake/GranularComponents.cmake); everything else builds and installs.
option(GRANULAR_WITH_FFTW "Look for FFTW and provide granular::fftw when it is found" ON)
option(GRANULAR_WITH_PNG "Look for Cairo and provide granular::png when it is found" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(OpenMP COMPONENTS CXX)

if(GRANULAR_WITH_FFTW OR GRANULAR_WITH_PNG)
  find_package(PkgConfig)
endif()
if(PKG_CONFIG_FOUND)
  if(GRANULAR_WITH_FFTW)
    pkg_check_modules(FFTW3 IMPORTED_TARGET fftw3)
  endif()
  if(GRANULAR_WITH_PNG)
    pkg_check_modules(CAIRO IMPORTED_TARGET cairo)
  endif()
endif()

# --- the library: one INTERFACE target ------------------------------------------------------
add_library(granular INTERFACE)
add_library(granular::granular ALIAS granular)
target_include_directories(granular INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(granular INTERFACE cxx_std_20)
target_link_libraries(granular INTERFACE Eigen3::Eigen Boost::headers)
set(GRANULAR_USES_OPENMP OFF) # recorded in the package config: find OpenMP there only if used here
if(OpenMP_CXX_FOUND)
  target_link_libraries(granular INTERFACE OpenMP::OpenMP_CXX)
  set(GRANULAR_USES_OPENMP ON)
endif()

# Optional components (exported one export set each, so that the package config loads a
# component's targets only after finding its library). GRANULAR_PACKAGE_COMPONENTS lists
# "<component>|<pkg-config prefix>|<pkg-config module>" for granularConfig.cmake.
set(GRANULAR_PACKAGE_COMPONENTS)

# A component target granular::<name> = granular + the pkg-config library <prefix>, when found.
function(granular_add_component name pc_prefix pc_module)
  if(TARGET PkgConfig::${pc_prefix})
    add_library(granular_${name} INTERFACE)
    add_library(granular::${name} ALIAS granular_${name})
    set_target_properties(granular_${name} PROPERTIES EXPORT_NAME ${name})
    target_link_libraries(granular_${name} INTERFACE granular PkgConfig::${pc_prefix})
    set(GRANULAR_PACKAGE_COMPONENTS ${GRANULAR_PACKAGE_COMPONENTS} "${name}|${pc_prefix}|${pc_module}" PARENT_SCOPE)
  endif()
endfunction()
# Structure factor with FFTW (granular::fftw) and PNG snapshots with Cairo (granular::png) are opt-in.
granular_add_component(fftw FFTW3 fftw3)
granular_add_component(png CAIRO cairo)

set(granular_components_summary)
foreach(entry IN LISTS GRANULAR_PACKAGE_COMPONENTS)
  string(REGEX REPLACE "\\|.*" "" comp "${entry}")
  list(APPEND granular_components_summary granular::${comp})
endforeach()
list(PREPEND granular_components_summary granular::granular)
string(JOIN " " granular_components_summary ${granular_components_summary})
message(STATUS "granular: targets ${granular_components_summary} (OpenMP: ${GRANULAR_USES_OPENMP})")

# --- install and export ----------------------------------------------------------------------
install(DIRECTORY include/granular DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS granular EXPORT granularTargets)
install(EXPORT granularTargets NAMESPACE granular:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granular)
foreach(entry IN LISTS GRANULAR_PACKAGE_COMPONENTS)
  string(REGEX REPLACE "\\|.*" "" comp "${entry}")
  install(TARGETS granular_${comp} EXPORT granular_${comp}Targets)
  install(EXPORT granular_${comp}Targets NAMESPACE granular:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granular)
endforeach()
configure_package_config_file(cmake/granularConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/granularConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granular)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/granularConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/granularConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/granularConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granular)

# Warnings for our own code only (not propagated to users).
add_library(granular_warnings INTERFACE)
target_compile_options(granular_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(GRANULAR_NATIVE)
  add_compile_options(-march=native) # directory scope: never propagated to users of the target
endif()

if(GRANULAR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GRANULAR_BUILD_PYTHON AND GRANULAR_BUILD_EXAMPLES)
  add_subdirectory(python) # after examples: it shares vibrated_mixture's set-up and run
endif()
if(GRANULAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANULAR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
