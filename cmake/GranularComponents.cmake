# What our own programs, tests and benchmarks need of the optional components, read from the
# headers they #include, so that a build without FFTW or Cairo leaves out exactly those and says so:
#   fftw: analysis/structure_factor.hpp (or analysis/analysis.hpp, which includes it), fftw3.h
#   png:  io/png_snapshot.hpp, cairo.h
# A component is present when its target granular::<component> exists (found at configure time).

# granular_components_needed(<out> <file>...): the components that the files include.
function(granular_components_needed out)
  set(needed)
  foreach(file IN LISTS ARGN)
    file(READ ${file} text)
    if(text MATCHES "#[ \t]*include[ \t]*[<\"](granular/analysis/(structure_factor|analysis)\\.hpp|fftw3\\.h)")
      list(APPEND needed fftw)
    endif()
    if(text MATCHES "#[ \t]*include[ \t]*[<\"](granular/io/png_snapshot\\.hpp|cairo\\.h)")
      list(APPEND needed png)
    endif()
  endforeach()
  list(REMOVE_DUPLICATES needed)
  set(${out} ${needed} PARENT_SCOPE)
endfunction()

# granular_components_missing(<out> <file>...): the components that the files include and this
# build lacks (empty: the files can be built here).
function(granular_components_missing out)
  granular_components_needed(needed ${ARGN})
  set(missing)
  foreach(component IN LISTS needed)
    if(NOT TARGET granular::${component})
      list(APPEND missing ${component})
    endif()
  endforeach()
  set(${out} ${missing} PARENT_SCOPE)
endfunction()

# granular_skip_message(<what> <missing components>...): the configure message for a left-out part.
function(granular_skip_message what)
  set(names)
  foreach(component IN LISTS ARGN)
    if(component STREQUAL "fftw")
      list(APPEND names "FFTW (granular::fftw)")
    else()
      list(APPEND names "Cairo (granular::png)")
    endif()
  endforeach()
  string(JOIN " and " names ${names})
  message(STATUS "granular: ${what} not built: needs ${names}, which this build lacks")
endfunction()

# granular_component_targets(<out>): granular::granular and every component this build has.
function(granular_component_targets out)
  set(targets granular::granular)
  foreach(component fftw png)
    if(TARGET granular::${component})
      list(APPEND targets granular::${component})
    endif()
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
