# What our own programs, tests and benchmarks need of the optional components, read from what
# they #include, so that a build without FFTW or Cairo leaves out exactly those and says so:
#   fftw: fftw3.h, or a granular header that includes it, directly or not (structure_factor.hpp,
#         analysis/analysis.hpp)
#   png:  cairo.h, or a granular header that includes it (io/png_snapshot.hpp)
# A component is present when its target granular::<component> exists (found at configure time).

# granular_include_pattern(<out> <library header regex> <include dir>): a regex matching an
# #include of the library header or of any granular header under <include dir> that includes
# it, directly or through other granular headers (to a fixed point).
function(granular_include_pattern out library include_dir)
  file(GLOB_RECURSE headers RELATIVE ${include_dir} CONFIGURE_DEPENDS ${include_dir}/granular/*.hpp)
  set(pattern "${library}")
  set(found)
  set(changed TRUE)
  while(changed)
    set(changed FALSE)
    foreach(h IN LISTS headers)
      if(NOT h IN_LIST found)
        file(READ ${include_dir}/${h} text)
        if(text MATCHES "#[ \t]*include[ \t]*[<\"](${pattern})[>\"]")
          list(APPEND found ${h})
          string(REPLACE "." "\\." h_regex ${h})
          string(APPEND pattern "|${h_regex}")
          set(changed TRUE)
        endif()
      endif()
    endforeach()
  endwhile()
  set(${out} "#[ \t]*include[ \t]*[<\"](${pattern})[>\"]" PARENT_SCOPE)
endfunction()
granular_include_pattern(GRANULAR_FFTW_INCLUDES "fftw3\\.h" ${CMAKE_CURRENT_LIST_DIR}/../include)
granular_include_pattern(GRANULAR_PNG_INCLUDES "cairo\\.h" ${CMAKE_CURRENT_LIST_DIR}/../include)

# granular_components_needed(<out> <file>...): the components that the files include.
function(granular_components_needed out)
  set(needed)
  foreach(file IN LISTS ARGN)
    file(READ ${file} text)
    if(text MATCHES "${GRANULAR_FFTW_INCLUDES}")
      list(APPEND needed fftw)
    endif()
    if(text MATCHES "${GRANULAR_PNG_INCLUDES}")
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
