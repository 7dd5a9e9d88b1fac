# aquavis::planner — the pure planning library: Eigen, FCL, PCL, Ipopt only. It must never link
# gRPC, protobuf or prometheus; the link line below is the enforcement.
# The sources by wing (docs/architecture.md): core types at the root; collision/ (the map's
# interpretation, the collision index, motion clearance, observed space); objectives/ (extraction,
# memory, visibility); optimization/ (the trajectory program, its costs and constraints, Ipopt);
# planning/ (the Plan call, its attempts, the baselines, the evaluator).
add_library(aquavis_planner SHARED
  src/obstacle.cc
  src/point_cloud.cc
  src/pose.cc
  src/prepared_cloud.cc
  src/robot_model.cc
  src/scene.cc
  src/stop_condition.cc
  src/collision/aabb_grid.cc
  src/collision/cloud_delta.cc
  src/collision/fcl_shapes.cc
  src/collision/segment_tests.cc
  src/collision/sight_lines.cc
  src/collision/swept_witness.cc
  src/collision/world_build.cc
  src/collision/world_query.cc
  src/collision/map_interpretation.cc
  src/collision/motion_clearance.cc
  src/collision/observed_space.cc
  src/collision/scene_cost.cc
  src/collision/surface_closing.cc
  src/collision/voxel_boxes.cc
  src/objectives/dbscan.cc
  src/objectives/objective_extractor.cc
  src/objectives/objective_memory.cc
  src/objectives/objective_points.cc
  src/objectives/pcl_backend.cc
  src/objectives/visibility.cc
  src/optimization/clearance_constraints.cc
  src/optimization/cost_terms.cc
  src/optimization/ipopt_solver.cc
  src/optimization/optimizer_options.cc
  src/optimization/trajectory_problem.cc
  src/optimization/trajectory_states.cc
  src/planning/answer_choice.cc
  src/planning/attempt_runner.cc
  src/planning/planner.cc
  src/planning/rrt_connect.cc
  src/planning/trajectory_evaluator.cc
  src/planning/warm_starts.cc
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
# Public headers expose Eigen and the support floor's Status only; FCL, PCL and Ipopt stay behind
# the implementation.
target_link_libraries(aquavis_planner
  PUBLIC Eigen3::Eigen aquavis::status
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
