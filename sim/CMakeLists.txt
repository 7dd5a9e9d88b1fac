# The main job for now: objectives and trajectory metrics on a built-in scene.
add_executable(aquavis-demo aquavis_demo.cc)
target_link_libraries(aquavis-demo PRIVATE aquavis::planner aquavis_warnings)
install(TARGETS aquavis-demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
add_executable(plan_probe plan_probe.cc)
target_link_libraries(plan_probe PRIVATE aquavis::planner aquavis_warnings)
# Built-in scenes as JSON plan requests for the CLI (the demo script uses it).
add_executable(aquavis-scene aquavis_scene.cc)
target_link_libraries(aquavis-scene PRIVATE aquavis::service aquavis_warnings)
install(TARGETS aquavis-scene RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# aquavis::sim — the simulator's models: the lidar standing in for VIO features, the vehicle.
add_library(aquavis_sim STATIC src/lidar.cc src/vehicle.cc)
add_library(aquavis::sim ALIAS aquavis_sim)
target_include_directories(aquavis_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquavis_sim PUBLIC aquavis::planner PRIVATE aquavis_warnings)
