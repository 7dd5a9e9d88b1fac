# aquavis-demo: objectives and trajectory metrics on a built-in scene, in process (no server).
add_executable(aquavis-demo aquavis_demo.cc)
target_link_libraries(aquavis-demo PRIVATE aquavis::scenes aquavis::program aquavis_warnings)
install(TARGETS aquavis-demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(AQUAVIS_BUILD_BENCH)  # a development probe, built with the benchmarks
  add_executable(plan_probe plan_probe.cc)
  target_link_libraries(plan_probe PRIVATE aquavis::scenes aquavis::program aquavis_warnings)
endif()
# Built-in scenes as JSON plan requests for the CLI (the demo script uses it).
add_executable(aquavis-scene aquavis_scene.cc)
target_link_libraries(aquavis-scene PRIVATE aquavis::proto_convert aquavis::scenes aquavis::program
                      aquavis_warnings)
install(TARGETS aquavis-scene RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# aquavis::sim — the simulator's models: the lidar standing in for VIO features, the vehicle.
add_library(aquavis_sim STATIC src/feature_map.cc src/lidar.cc src/regression.cc src/vehicle.cc src/worlds.cc)
add_library(aquavis::sim ALIAS aquavis_sim)
target_include_directories(aquavis_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquavis_sim PUBLIC aquavis::scenes PRIVATE aquavis_warnings)

# aquavis::sim_loop — the closed loop and the sensitivity runs, through the client library against
# a real aquavis-server (aquavis::proto_convert builds the requests from the worlds).
add_library(aquavis_sim_loop STATIC src/closed_loop.cc src/sensitivity.cc)
add_library(aquavis::sim_loop ALIAS aquavis_sim_loop)
target_link_libraries(aquavis_sim_loop PUBLIC aquavis::sim aquavis::client PRIVATE aquavis::proto_convert
                      aquavis_warnings)

# aquavis-experiments: the paper's experiments end to end; deploy/experiments.sh runs it against a
# server it starts and writes docs/experiments.md and its pictures.
add_executable(aquavis-experiments aquavis_experiments.cc experiment_report.cc)
target_link_libraries(aquavis-experiments PRIVATE aquavis::sim_loop aquavis::program aquavis::plot
                      aquavis_warnings)
install(TARGETS aquavis-experiments RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
