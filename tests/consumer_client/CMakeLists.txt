# A downstream project that uses the installed AquaVis client package, as a user would.
cmake_minimum_required(VERSION 3.22)
project(aquavis_client_consumer LANGUAGES CXX)
find_package(AquaVis CONFIG REQUIRED COMPONENTS client)
add_executable(client_consumer main.cc)
target_compile_features(client_consumer PRIVATE cxx_std_17)
target_link_libraries(client_consumer PRIVATE AquaVis::client)
