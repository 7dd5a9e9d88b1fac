# A downstream project that uses the installed AquaVis package, as a user would.
cmake_minimum_required(VERSION 3.22)
project(aquavis_consumer LANGUAGES CXX)
find_package(AquaVis CONFIG REQUIRED COMPONENTS planner scenes)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE AquaVis::planner AquaVis::scenes)
