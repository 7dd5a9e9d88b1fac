cmake_minimum_required(VERSION 3.22)
# C too: PCL io pulls in VTK, whose MPI target needs the C language enabled.
project(AquaVis VERSION 0.1.0 LANGUAGES C CXX)

# ---- options -----------------------------------------------------------------------------------
option(AQUAVIS_BUILD_TESTS "Build the test suite" ON)
option(AQUAVIS_BUILD_BENCH "Build benchmarks" ON)
set(AQUAVIS_SANITIZE "" CACHE STRING
    "Comma-separated sanitizers for every target, e.g. address,undefined (empty: none)")
option(AQUAVIS_FUZZ "Build the libFuzzer targets (clang only; tests/fuzz/fuzz.sh)" OFF)
set(AQUAVIS_BUILD_ROS AUTO CACHE STRING
    "The ROS 1 bridge (client/ros): ON, OFF, or AUTO (built where roscpp is found)")
set(AQUAVIS_TEST_CXX_FLAGS "" CACHE STRING
    "Extra compile flags for the test code under tests/ only, e.g. -Og (empty: the build type's)")

# ccache where installed (deploy/install-deps.sh installs it): a rebuild of a tree this machine has
# built before costs minutes less (CI on a machine that built the tree before).
find_program(AQUAVIS_CCACHE ccache)
if(AQUAVIS_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${AQUAVIS_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${AQUAVIS_CCACHE})
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Warnings for our own targets only (third-party headers come in as SYSTEM includes).
add_library(aquavis_warnings INTERFACE)
target_compile_options(aquavis_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-deprecated-copy)

if(AQUAVIS_SANITIZE)
  message(STATUS "AquaVis: sanitizers ${AQUAVIS_SANITIZE}")
  add_compile_options(-fsanitize=${AQUAVIS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${AQUAVIS_SANITIZE})
endif()
if(AQUAVIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AQUAVIS_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Coverage feedback from every library; the targets add -fsanitize=fuzzer (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# Installed binaries find the installed libraries wherever the prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# ---- dependencies (all from Debian packages; deploy/install-deps.sh installs them) --------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree filters)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# The service (never the planner): protobuf, gRPC, prometheus-cpp.
find_package(Protobuf 3.21 REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
# The ROS 1 bridge only: roscpp and the message headers from Debian (pkg-config, not catkin).
set(AQUAVIS_ROS_FOUND OFF)
if(NOT AQUAVIS_BUILD_ROS STREQUAL "OFF")
  set(_ros_required "")
  if(AQUAVIS_BUILD_ROS STREQUAL "ON")
    set(_ros_required REQUIRED)
  endif()
  pkg_check_modules(ROSCPP ${_ros_required} IMPORTED_TARGET roscpp)
  # tf2_ros: inputs stamped in another frame are looked up in tf (client/ros/bridge_node.cc).
  pkg_check_modules(TF2_ROS ${_ros_required} IMPORTED_TARGET tf2_ros)
  find_path(AQUAVIS_ROS_MSGS nav_msgs/Path.h visualization_msgs/MarkerArray.h)
  if(ROSCPP_FOUND AND TF2_ROS_FOUND AND EXISTS ${AQUAVIS_ROS_MSGS}/nav_msgs/Path.h
     AND EXISTS ${AQUAVIS_ROS_MSGS}/visualization_msgs/MarkerArray.h
     AND EXISTS ${AQUAVIS_ROS_MSGS}/diagnostic_msgs/DiagnosticArray.h)
    set(AQUAVIS_ROS_FOUND ON)
    message(STATUS "AquaVis: the ROS 1 bridge is built (roscpp ${ROSCPP_VERSION})")
  elseif(AQUAVIS_BUILD_ROS STREQUAL "ON")
    message(FATAL_ERROR "AQUAVIS_BUILD_ROS=ON: the ROS message headers are missing "
                        "(deploy/install-deps.sh installs them)")
  else()
    message(STATUS "AquaVis: no ROS 1 bridge (roscpp, tf2_ros or message headers not found)")
  endif()
endif()

add_subdirectory(support)
add_subdirectory(planner)
add_subdirectory(proto)
add_subdirectory(client)
add_subdirectory(server)
add_subdirectory(sim)
# The load tool is an installed program (not a benchmark): built with or without the benchmarks.
add_subdirectory(tools/load)
include(cmake/man_pages.cmake)

if(AQUAVIS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(AQUAVIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Who links whom, for the include and link rules test (tests/include_rules_test.sh).
include(cmake/link_graph.cmake)
set(_aquavis_graph_dirs support support/program planner planner/scenes proto client server sim
  tools/load)
if(AQUAVIS_BUILD_BENCH)
  list(APPEND _aquavis_graph_dirs bench)
endif()
aquavis_write_link_graph(${CMAKE_BINARY_DIR}/link_graph.txt ${_aquavis_graph_dirs})

# ---- package config: find_package(AquaVis CONFIG REQUIRED COMPONENTS planner) ------------------
configure_package_config_file(cmake/AquaVisConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/AquaVisConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AquaVis)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/AquaVisConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/AquaVisConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/AquaVisConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AquaVis)
