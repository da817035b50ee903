find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

add_executable(binary_collision binary_collision.cpp)
target_link_libraries(binary_collision PRIVATE granular::granular CLI11::CLI11 nlohmann_json::nlohmann_json granular_warnings)

# Example programs that live in their own folder bring their own CMakeLists.txt.
file(GLOB example_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS example_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
