# Benchmarks: programs, not tests. Results and the commands that produced them: docs/benchmarks.md.
add_executable(dbscan_bench dbscan_bench.cc)
target_link_libraries(dbscan_bench PRIVATE aquavis::scenes aquavis::program aquavis_warnings)

add_executable(collision_bench collision_bench.cc)
target_link_libraries(collision_bench PRIVATE aquavis::scenes aquavis::program fcl octomap
                      benchmark::benchmark aquavis_warnings)

# OMPL only here, for the side-by-side comparison: the planner library never links it.
find_package(ompl REQUIRED)
add_executable(plan_bench plan_bench.cc)
target_include_directories(plan_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(plan_bench PRIVATE aquavis::scenes aquavis::program ${OMPL_LIBRARIES}
                      aquavis_warnings)

# Service benchmarks start the real server through the tests' helper, so they need the tests.
if(AQUAVIS_BUILD_TESTS)
  add_executable(service_bench service_bench.cc)
  target_link_libraries(service_bench PRIVATE aquavis_server_testing aquavis::program aquavis_warnings)
  add_dependencies(service_bench aquavis-server)
  # Replanning over one map (issue 29): by value, by digest, by delta; the round trip's stages.
  add_executable(replan_bench replan_bench.cc)
  target_link_libraries(replan_bench PRIVATE aquavis_server_testing aquavis::client
                        aquavis::digest aquavis::program aquavis_warnings)
  add_dependencies(replan_bench aquavis-server)
endif()

# Clouds at real scale (issue 10): the hard scenes as primitives and as dense surface clouds.
add_executable(cloud_bench cloud_bench.cc)
target_link_libraries(cloud_bench PRIVATE aquavis::scenes aquavis::program aquavis_warnings)
