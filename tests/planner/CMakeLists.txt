# The planner's tests: one source per planner unit, in the planner's wings (collision/,
# objectives/, optimization/, planning/; core types at the root; scenes/ for planner/scenes), one
# binary (one link and one test discovery instead of 30 in CI); ctest sees every gtest case. The internal units' tests
# (voxel_boxes, segment_tests, swept_witness, answer_choice, attempt_runner, cost_terms) include
# headers under planner/src.
include(GoogleTest)
set(_planner_tests
  pose prepared_cloud robot_model stop_condition
  collision/aabb_grid collision/cloud_delta collision/collision_world collision/map_interpretation
  collision/motion_clearance collision/observed_space collision/scene_cost
  collision/segment_tests collision/surface_closing collision/swept_witness collision/voxel_boxes
  objectives/dbscan objectives/objective_extractor objectives/objective_memory
  objectives/objective_points objectives/visibility
  optimization/cost_terms optimization/ipopt_solver optimization/trajectory_problem
  planning/answer_choice planning/attempt_runner planning/planner planning/rrt_connect
  planning/trajectory_evaluator planning/warm_starts
  scenes/builtin_scenes scenes/hard_scenes)
list(TRANSFORM _planner_tests APPEND _test.cc)
add_executable(planner_tests ${_planner_tests})
target_include_directories(planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src
                           ${CMAKE_CURRENT_SOURCE_DIR})
# aquavis_convex_distance: the tests' own geometry (the ray caster of the visibility conformance).
# fcl: the swept-witness test holds the internal query volumes, FCL objects.
target_link_libraries(planner_tests PRIVATE aquavis::scenes aquavis_convex_distance fcl
                      GTest::gtest_main aquavis_warnings)
# Every test source parses these; compiled once.
target_precompile_headers(planner_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                          <vector> <string>)
gtest_discover_tests(planner_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS planner)
