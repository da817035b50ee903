find_package(Catch2 2.13 REQUIRED)
include(Catch)
include(GranularHeaderCheck)

# Catch2's main is compiled once; every *.test.cpp under tests/ joins one executable.
add_library(granular_catch_main OBJECT catch_main.cpp)
target_link_libraries(granular_catch_main PUBLIC Catch2::Catch2)

# A test file that includes a header of a component this build lacks is left out.
file(GLOB_RECURSE all_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.test.cpp)
set(test_sources)
foreach(src IN LISTS all_test_sources)
  granular_components_missing(missing ${src})
  if(missing)
    file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
    granular_skip_message("test ${rel}" ${missing})
  else()
    list(APPEND test_sources ${src})
  endif()
endforeach()
granular_component_targets(granular_targets)
add_executable(granular_tests ${test_sources} $<TARGET_OBJECTS:granular_catch_main>)
target_link_libraries(granular_tests PRIVATE ${granular_targets} Catch2::Catch2 granular_warnings)
target_compile_definitions(granular_tests PRIVATE
  GRANULAR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GRANULAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
catch_discover_tests(granular_tests PROPERTIES TIMEOUT 600)

# Every public header compiles on its own.
granular_add_header_check(granular_header_check ${PROJECT_SOURCE_DIR}/include)
add_test(NAME header_self_containment
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target granular_header_check)

# Compile-fail tests (Eigen's ei_add_failtest idea): each file in compile_fail/ must NOT
# compile, and the compiler output must contain the concept's diagnostic named in the file's
# first line as "// expect: <regex>".
file(GLOB fail_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(src IN LISTS fail_sources)
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} first_line LIMIT_COUNT 1)
  string(REGEX REPLACE "^// expect: " "" expected "${first_line}")
  add_executable(compile_fail_${name} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(compile_fail_${name} PRIVATE granular::granular)
  add_test(NAME compile_fail_${name}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target compile_fail_${name})
  set_tests_properties(compile_fail_${name} PROPERTIES WILL_FAIL FALSE
    PASS_REGULAR_EXPRESSION "${expected}" FAIL_REGULAR_EXPRESSION "Built target compile_fail_${name}")
endforeach()

# A downstream project finds the installed package with find_package(granular CONFIG).
# Each test has its own build folder (ctest -j); the two installs have their own prefixes.
# consumer_build and consumer_minimal_build run the consumer's own tests: consumer_app, and the
# extensions of docs/architecture.md (extension_app, policies_app).
add_test(NAME consumer_install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${PROJECT_BINARY_DIR}/consumer_prefix)
add_test(NAME consumer_build
  COMMAND ${CMAKE_COMMAND} -E env CMAKE_PREFIX_PATH=${PROJECT_BINARY_DIR}/consumer_prefix
          ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${PROJECT_BINARY_DIR}/consumer_build
          --build-generator ${CMAKE_GENERATOR} --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
set_tests_properties(consumer_build PROPERTIES DEPENDS consumer_install FIXTURES_REQUIRED consumer)
set_tests_properties(consumer_install PROPERTIES FIXTURES_SETUP consumer)
# The same install asked for its optional components: find_package(granular COMPONENTS fftw png).
if(TARGET granular::fftw AND TARGET granular::png)
add_test(NAME consumer_build_components
  COMMAND ${CMAKE_COMMAND} -E env CMAKE_PREFIX_PATH=${PROJECT_BINARY_DIR}/consumer_prefix
          ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${PROJECT_BINARY_DIR}/consumer_build_components
          --build-generator ${CMAKE_GENERATOR} --build-options -DGRANULAR_CONSUMER_COMPONENTS=fftw,png
          --test-command components_app)
set_tests_properties(consumer_build_components PROPERTIES DEPENDS consumer_install FIXTURES_REQUIRED consumer)
else()
  message(STATUS "granular: test consumer_build_components not added: needs FFTW and Cairo")
endif()

# A second, minimal configuration of granular (no tests/examples/benchmarks, FFTW and Cairo off,
# pkg-config disabled), installed into its own prefix: plain granular::granular must work from it,
# and its package config must not name FFTW or Cairo.
set(granular_minimal_build ${PROJECT_BINARY_DIR}/consumer_minimal/granular_build)
set(granular_minimal_prefix ${PROJECT_BINARY_DIR}/consumer_minimal/prefix)
add_test(NAME consumer_minimal_install
  COMMAND ${CMAKE_COMMAND} -DSTEP=install -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${granular_minimal_build}
          -DPREFIX=${granular_minimal_prefix} -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/minimal_package.cmake)
set_tests_properties(consumer_minimal_install PROPERTIES FIXTURES_SETUP consumer_minimal)
add_test(NAME consumer_minimal_config
  COMMAND ${CMAKE_COMMAND} -DSTEP=check -DBUILD=${granular_minimal_build} -DPREFIX=${granular_minimal_prefix}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/minimal_package.cmake)
add_test(NAME consumer_minimal_build
  COMMAND ${CMAKE_COMMAND} -E env CMAKE_PREFIX_PATH=${granular_minimal_prefix}
          ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          ${PROJECT_BINARY_DIR}/consumer_minimal/consumer_build
          --build-generator ${CMAKE_GENERATOR}
          --build-options -DGRANULAR_CONSUMER_MINIMAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON
          --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
# Asking the minimal install for a component it lacks must fail, and say why.
add_test(NAME consumer_minimal_missing_component
  COMMAND ${CMAKE_COMMAND} -E env CMAKE_PREFIX_PATH=${granular_minimal_prefix}
          ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -B ${PROJECT_BINARY_DIR}/consumer_minimal/missing_component_build -G ${CMAKE_GENERATOR}
          -DGRANULAR_CONSUMER_COMPONENTS=fftw)
set_tests_properties(consumer_minimal_config consumer_minimal_build consumer_minimal_missing_component
  PROPERTIES DEPENDS consumer_minimal_install FIXTURES_REQUIRED consumer_minimal)
set_tests_properties(consumer_minimal_missing_component PROPERTIES
  PASS_REGULAR_EXPRESSION "fftw:[\r\n\t ]+this[\r\n\t ]+granular[\r\n\t ]+was[\r\n\t ]+built[\r\n\t ]+without")
# FFTW and Cairo off, every other option at its default: configures, leaves out what needs them,
# installs (configure and install only: no compilation).
add_test(NAME options_without_fftw_cairo
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}/without_fftw_cairo/build
          -DPREFIX=${PROJECT_BINARY_DIR}/without_fftw_cairo/prefix -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/without_fftw_cairo.cmake)
# docs/architecture.md shows the consumer's extension files: each code block must be a copy of one.
add_test(NAME consumer_doc_code
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_doc_code.sh ${PROJECT_SOURCE_DIR}/docs/architecture.md
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer)

# granular_add_script_test(<name> <script>): the test <name> running `bash <script> BUILD_DIR
# SOURCE_DIR`, unless the script runs a program (vibrated_mixture, structure_analysis) that
# this build lacks (left out for a missing component, or examples off): then a message instead.
function(granular_add_script_test name script)
  file(READ ${script} text)
  set(missing)
  foreach(program vibrated_mixture structure_analysis)
    if(text MATCHES "${program}" AND NOT TARGET ${program})
      list(APPEND missing ${program})
    endif()
  endforeach()
  if(missing)
    string(JOIN " and " missing ${missing})
    message(STATUS "granular: test ${name} not added: ${missing} not built")
  else()
    add_test(NAME ${name} COMMAND bash ${script} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  endif()
endfunction()

# Example programs are tested through their command lines (tests/cli/*.sh get the build dir).
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script IN LISTS cli_tests)
  get_filename_component(name ${script} NAME_WE)
  granular_add_script_test(cli_${name} ${script})
  if(TEST cli_${name})
    set_tests_properties(cli_${name} PROPERTIES TIMEOUT 900)
  endif()
endforeach()

# The state-point workflow (Snakemake): locally, and on a private single-node Slurm.
file(GLOB workflow_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/workflow/*.sh)
foreach(script IN LISTS workflow_tests)
  get_filename_component(name ${script} NAME_WE)
  granular_add_script_test(workflow_${name} ${script})
  if(TEST workflow_${name})
    set_tests_properties(workflow_${name} PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIPPED:" LABELS workflow)
  endif()
endforeach()

# The study tools (python/granular/study/): pytest on synthetic run folders and every refusal.
add_test(NAME python_study COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/study)
set_tests_properties(python_study PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/python" TIMEOUT 300 LABELS python)

# The Python module (python/) with pytest: tests/python but its study/ (python_study above), run with the interpreter
# the module was built for, the built package on PYTHONPATH and the programs' paths.
if(GRANULAR_PYTHON_EXECUTABLE)
  add_test(NAME python_pytest
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
            GRANULAR_VIBRATED_MIXTURE=$<TARGET_FILE:vibrated_mixture>
            GRANULAR_STRUCTURE_ANALYSIS=$<TARGET_FILE:structure_analysis>
            MPLBACKEND=Agg
            ${GRANULAR_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
            --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/study)
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 900)
  # The study tools' tests that need the compiled module (Psi6 of the dense-state comparison).
  add_test(NAME python_study_dense
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
            ${GRANULAR_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs ${CMAKE_CURRENT_SOURCE_DIR}/python/study/test_dense.py)
  set_tests_properties(python_study_dense PROPERTIES TIMEOUT 300 LABELS python)
endif()

# The headers' shape: no function in include/ longer than 60 lines (a text scan, itself tested).
add_test(NAME include_function_length_scanner COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/shape/function_length.py --self-test)
add_test(NAME include_function_length COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/shape/function_length.py ${PROJECT_SOURCE_DIR}/include 60)
