# The Python module `granular`: the package's .py files and the pybind11 extension granular._core,
# assembled in ${PROJECT_BINARY_DIR}/python/granular so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import granular"
# works after a build, and installed beside the library.
#
# The interpreter is the first of Python_EXECUTABLE (if given), python3 on the PATH and
# /usr/bin/python3 that imports numpy (the module hands numpy arrays out): on a Debian machine
# with a pyenv python3 first on the PATH that is Debian's /usr/bin/python3.

find_package(CLI11 CONFIG QUIET)
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT TARGET granular::fftw OR NOT TARGET granular::png OR NOT TARGET CLI11::CLI11 OR NOT TARGET nlohmann_json::nlohmann_json)
  message(STATUS "granular: Python module not built: it needs FFTW, Cairo, CLI11 and nlohmann_json")
  return()
endif()

set(granular_python_candidates)
if(Python_EXECUTABLE)
  list(APPEND granular_python_candidates ${Python_EXECUTABLE})
endif()
find_program(GRANULAR_PATH_PYTHON3 NAMES python3 DOC "the python3 first on the PATH")
if(GRANULAR_PATH_PYTHON3)
  list(APPEND granular_python_candidates ${GRANULAR_PATH_PYTHON3})
endif()
list(APPEND granular_python_candidates /usr/bin/python3)
set(granular_python)
foreach(candidate IN LISTS granular_python_candidates)
  if(EXISTS ${candidate})
    execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE has_numpy OUTPUT_QUIET ERROR_QUIET)
    if(has_numpy EQUAL 0)
      set(granular_python ${candidate})
      break()
    endif()
  endif()
endforeach()
if(NOT granular_python)
  message(STATUS "granular: Python module not built: no interpreter with numpy among ${granular_python_candidates}")
  return()
endif()

set(Python_EXECUTABLE ${granular_python} CACHE FILEPATH "Python interpreter of the granular module" FORCE)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_Development.Module_FOUND)
  message(STATUS "granular: Python module not built: no development files for ${granular_python} (Debian: python3-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "granular: Python module not built: pybind11 not found (Debian: pybind11-dev python3-pybind11)")
  return()
endif()
message(STATUS "granular: Python module for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")
set(GRANULAR_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

set(granular_python_dir ${PROJECT_BINARY_DIR}/python/granular)
file(GLOB granular_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(granular_python_core ${granular_python_sources})
set_target_properties(granular_python_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${granular_python_dir})
target_include_directories(granular_python_core PRIVATE ${PROJECT_SOURCE_DIR}/examples/vibrated_mixture)
target_link_libraries(granular_python_core PRIVATE granular::fftw granular::png CLI11::CLI11
                      nlohmann_json::nlohmann_json granular_warnings)

# The pure-Python files, copied at build time (again whenever one changes or a new one appears).
file(GLOB_RECURSE granular_python_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/granular
     ${CMAKE_CURRENT_SOURCE_DIR}/granular/*.py)
set(granular_python_copies)
foreach(rel IN LISTS granular_python_files)
  add_custom_command(OUTPUT ${granular_python_dir}/${rel}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/granular/${rel} ${granular_python_dir}/${rel}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/granular/${rel} COMMENT "granular python: ${rel}" VERBATIM)
  list(APPEND granular_python_copies ${granular_python_dir}/${rel})
endforeach()
add_custom_target(granular_python_files ALL DEPENDS ${granular_python_copies})
add_dependencies(granular_python_core granular_python_files)
add_custom_target(granular_python DEPENDS granular_python_core granular_python_files)

# Installed as <prefix>/lib/python3/dist-packages/granular (Debian's layout; override with
# GRANULAR_PYTHON_INSTALL_DIR).
set(GRANULAR_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH
    "where `make install` puts the granular Python package, relative to the prefix")
install(TARGETS granular_python_core LIBRARY DESTINATION ${GRANULAR_PYTHON_INSTALL_DIR}/granular)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/granular/ DESTINATION ${GRANULAR_PYTHON_INSTALL_DIR}/granular
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
