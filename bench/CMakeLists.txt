# Benchmarks: programs, not tests. Results and the commands that produced them: docs/benchmarks.md.
add_executable(dbscan_bench dbscan_bench.cc)
target_link_libraries(dbscan_bench PRIVATE aquavis::planner aquavis_warnings)

add_executable(collision_bench collision_bench.cc)
target_link_libraries(collision_bench PRIVATE aquavis::planner fcl octomap benchmark::benchmark
                      aquavis_warnings)
