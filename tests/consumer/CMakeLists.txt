# A minimal downstream project: it only knows the installed package.
cmake_minimum_required(VERSION 3.20)
project(granular_consumer LANGUAGES CXX)
find_package(granular 0.1 CONFIG REQUIRED)
add_executable(consumer_app main.cpp)
target_link_libraries(consumer_app PRIVATE granular::granular)
