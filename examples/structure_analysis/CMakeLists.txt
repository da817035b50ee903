# structure_analysis: g(R), S(k), Psi6 of the large spheres in LAMMPS text dumps.
# CLI11 and nlohmann-json are header-only Debian packages found on the default include path.
granular_components_missing(missing ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp) # S(k) needs FFTW
if(missing)
  granular_skip_message(structure_analysis ${missing})
  return()
endif()
add_executable(structure_analysis main.cpp)
target_link_libraries(structure_analysis PRIVATE granular::fftw)
if(TARGET granular_warnings)
  target_link_libraries(structure_analysis PRIVATE granular_warnings)
endif()
