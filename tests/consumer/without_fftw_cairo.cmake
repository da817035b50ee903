# cmake -P helper of the options_without_fftw_cairo test (tests/CMakeLists.txt): granular configured
# in BUILD with FFTW and Cairo off and every other option at its default (tests, examples,
# benchmarks on) must configure, leave out exactly what needs them (with a configure message),
# and install into PREFIX (both wiped first). GENERATOR and CXX_COMPILER go to the configure step.
foreach(var SOURCE BUILD PREFIX GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "without_fftw_cairo.cmake: -D${var}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE "${BUILD}" "${PREFIX}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE}" -B "${BUILD}" -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
          -DGRANULAR_WITH_FFTW=OFF -DGRANULAR_WITH_PNG=OFF
  OUTPUT_VARIABLE log ERROR_VARIABLE log RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring with FFTW and Cairo off failed (${rc}):\n${log}")
endif()
# What needs FFTW or Cairo is announced as left out...
foreach(part vibrated_mixture structure_analysis analysis_bench "test analysis/structure_factor.test.cpp")
  if(NOT log MATCHES "granular: ${part} not built: needs")
    message(FATAL_ERROR "no configure message that ${part} is left out:\n${log}")
  endif()
endforeach()
# ... and is absent: asking to build it fails at once.
foreach(target vibrated_mixture structure_analysis analysis_bench granular_python_core)
  execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BUILD}" --target ${target}
                  OUTPUT_QUIET ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0)
    message(FATAL_ERROR "target ${target} exists without FFTW and Cairo")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${PREFIX}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT EXISTS "${PREFIX}/include/granular/granular.hpp")
  message(FATAL_ERROR "installing the build without FFTW and Cairo failed (${rc})")
endif()
message(STATUS "FFTW and Cairo off, the rest at defaults: configured, parts left out, installed")
