add_executable(vibrated_mixture main.cpp)
target_link_libraries(vibrated_mixture PRIVATE granular::png CLI11::CLI11 nlohmann_json::nlohmann_json granular_warnings)
