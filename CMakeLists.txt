cmake_minimum_required(VERSION 3.20)
project(granular VERSION 0.1.0 DESCRIPTION "Header-only C++20 discrete element method library" LANGUAGES CXX)

# Tests, examples and benchmarks are built only when granular is the top-level project
# (range-v3 style), so that add_subdirectory()/FetchContent users get just the target.
option(GRANULAR_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(GRANULAR_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(GRANULAR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
# Off by default: binaries stay portable. On, our own examples/tests/benchmarks use the build
# machine's instruction set (FMA, AVX2...): faster, and bit-identical only within that build.
option(GRANULAR_NATIVE "Compile granular's own programs with -march=native" OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(OpenMP COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# --- the library: one INTERFACE target ------------------------------------------------------
add_library(granular INTERFACE)
add_library(granular::granular ALIAS granular)
target_include_directories(granular INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(granular INTERFACE cxx_std_20)
target_link_libraries(granular INTERFACE Eigen3::Eigen Boost::headers)
if(OpenMP_CXX_FOUND)
  target_link_libraries(granular INTERFACE OpenMP::OpenMP_CXX)
endif()

# Structure factor with FFTW is opt-in: granular::fftw adds the FFTW link on top of granular.
add_library(granular_fftw INTERFACE)
add_library(granular::fftw ALIAS granular_fftw)
set_target_properties(granular_fftw PROPERTIES EXPORT_NAME fftw)
target_link_libraries(granular_fftw INTERFACE granular PkgConfig::FFTW3)

# PNG snapshots with Cairo are opt-in too: granular::png.
add_library(granular_png INTERFACE)
add_library(granular::png ALIAS granular_png)
set_target_properties(granular_png PROPERTIES EXPORT_NAME png)
target_link_libraries(granular_png INTERFACE granular PkgConfig::CAIRO)

# --- install and export ----------------------------------------------------------------------
install(DIRECTORY include/granular DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS granular granular_fftw granular_png EXPORT granularTargets)
install(EXPORT granularTargets NAMESPACE granular:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granular)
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
if(GRANULAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRANULAR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
