file(GLOB vibrated_mixture_sources ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
granular_components_missing(missing ${vibrated_mixture_sources}) # its PNG snapshots need Cairo
if(missing)
  granular_skip_message(vibrated_mixture ${missing})
  return()
endif()
add_executable(vibrated_mixture main.cpp)
target_link_libraries(vibrated_mixture PRIVATE granular::png CLI11::CLI11 nlohmann_json::nlohmann_json granular_warnings)
