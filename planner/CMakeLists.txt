# aquavis::planner — the pure planning library: Eigen, FCL, PCL, Ipopt only. It must never link
# gRPC, protobuf or prometheus; the link line below is the enforcement.
add_library(aquavis_planner SHARED
  src/aabb_grid.cc
  src/attempt_runner.cc
  src/answer_choice.cc
  src/clearance_constraints.cc
  src/collision_world.cc
  src/cost_terms.cc
  src/dbscan.cc
  src/ipopt_solver.cc
  src/map_interpretation.cc
  src/objective_extractor.cc
  src/objective_memory.cc
  src/objective_points.cc
  src/observed_space.cc
  src/obstacle.cc
  src/optimizer_options.cc
  src/pcl_backend.cc
  src/planner.cc
  src/point_cloud.cc
  src/pose.cc
  src/motion_clearance.cc
  src/robot_model.cc
  src/rrt_connect.cc
  src/scene.cc
  src/scene_cost.cc
  src/status.cc
  src/surface_closing.cc
  src/stop_condition.cc
  src/trajectory_evaluator.cc
  src/trajectory_problem.cc
  src/trajectory_states.cc
  src/visibility.cc
  src/voxel_boxes.cc
  src/warm_starts.cc
)
add_library(aquavis::planner ALIAS aquavis_planner)
set_target_properties(aquavis_planner PROPERTIES
  OUTPUT_NAME aquavis_planner
  EXPORT_NAME planner
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET default)
target_include_directories(aquavis_planner
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_compile_features(aquavis_planner PUBLIC cxx_std_17)
# Public headers expose Eigen only; FCL, PCL and Ipopt stay behind the implementation.
target_link_libraries(aquavis_planner
  PUBLIC Eigen3::Eigen
  PRIVATE fcl ${PCL_LIBRARIES} PkgConfig::IPOPT aquavis_warnings)
target_include_directories(aquavis_planner SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(aquavis_planner PRIVATE ${PCL_DEFINITIONS})

install(TARGETS aquavis_planner EXPORT AquaVisplannerTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT AquaVisplannerTargets NAMESPACE AquaVis::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AquaVis)

# aquavis::scenes — the built-in demonstration and benchmark scenes (scenes/), beside the planner.
add_subdirectory(scenes)
