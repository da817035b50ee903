# A minimal downstream project: it only knows the installed package.
#   GRANULAR_CONSUMER_COMPONENTS  components to ask for ("fftw,png" or "fftw;png"): each must exist,
#                                 and components_app (using them) is built too.
#   GRANULAR_CONSUMER_MINIMAL     the package was installed without FFTW and Cairo: fail if any
#                                 of their targets is visible.
cmake_minimum_required(VERSION 3.20)
project(granular_consumer LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE) # the extension apps run ~10^6 steps
endif()
set(GRANULAR_CONSUMER_COMPONENTS "" CACHE STRING "granular components to require")
option(GRANULAR_CONSUMER_MINIMAL "granular was installed without FFTW and Cairo" OFF)
string(REPLACE "," ";" GRANULAR_CONSUMER_COMPONENTS "${GRANULAR_CONSUMER_COMPONENTS}")
if(GRANULAR_CONSUMER_COMPONENTS)
  find_package(granular 0.1 CONFIG REQUIRED COMPONENTS ${GRANULAR_CONSUMER_COMPONENTS})
else()
  find_package(granular 0.1 CONFIG REQUIRED)
endif()
add_executable(consumer_app main.cpp)
target_link_libraries(consumer_app PRIVATE granular::granular)
# The consumer_build tests run this project's own tests (ctest --test-command).
enable_testing()
add_test(NAME consumer_app COMMAND consumer_app)
# Extensions written from docs/architecture.md alone (the page's code blocks are these files):
# a rolling model and an observer in the page's minimal scene (extension_app); a neighbour
# search, a stepper and the body of a new phase (policies_app); rolling and twisting resistance
# together (torques_app). Not rebuilt by the components test, which is about the components.
if(NOT GRANULAR_CONSUMER_COMPONENTS)
  foreach(app extension policies torques)
    add_executable(${app}_app ${app}.cpp)
    target_link_libraries(${app}_app PRIVATE granular::granular)
    add_test(NAME ${app}_app COMMAND ${app}_app)
  endforeach()
endif()

foreach(component IN LISTS GRANULAR_CONSUMER_COMPONENTS)
  if(NOT TARGET granular::${component} OR NOT granular_${component}_FOUND)
    message(FATAL_ERROR "find_package(granular COMPONENTS ${component}) succeeded without granular::${component}")
  endif()
endforeach()
if("fftw" IN_LIST GRANULAR_CONSUMER_COMPONENTS AND "png" IN_LIST GRANULAR_CONSUMER_COMPONENTS)
  add_executable(components_app components.cpp)
  target_link_libraries(components_app PRIVATE granular::fftw granular::png)
endif()

if(GRANULAR_CONSUMER_MINIMAL)
  foreach(target granular::fftw granular::png PkgConfig::FFTW3 PkgConfig::CAIRO)
    if(TARGET ${target})
      message(FATAL_ERROR "${target} is visible, but granular was installed without FFTW and Cairo")
    endif()
  endforeach()
  get_target_property(links granular::granular INTERFACE_LINK_LIBRARIES)
  if(links MATCHES "[Ff][Ff][Tt][Ww]|[Cc][Aa][Ii][Rr][Oo]|PkgConfig")
    message(FATAL_ERROR "granular::granular links ${links}")
  endif()
endif()
