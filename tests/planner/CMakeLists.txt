# The planner's tests: one source per planner module (the tree mirrored), one binary (one link and
# one test discovery instead of 21 in CI); ctest sees every gtest case. The internal units' tests
# (voxel_boxes, answer_choice, attempt_runner, cost_terms) include headers under planner/src.
include(GoogleTest)
set(_planner_tests
  collision_world scene_cost dbscan objective_memory objective_extractor trajectory_evaluator
  trajectory_problem planner rrt_connect robot_model pose builtin_scenes hard_scenes
  motion_clearance warm_starts stop_condition ipopt_solver
  voxel_boxes answer_choice attempt_runner cost_terms map_interpretation observed_space
  aabb_grid surface_closing visibility objective_points)
list(TRANSFORM _planner_tests APPEND _test.cc)
add_executable(planner_tests ${_planner_tests})
target_include_directories(planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
# aquavis_convex_distance: the tests' own geometry (the ray caster of the visibility conformance).
target_link_libraries(planner_tests PRIVATE aquavis::scenes aquavis_convex_distance
                      GTest::gtest_main aquavis_warnings)
# Every test source parses these; compiled once.
target_precompile_headers(planner_tests PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry>
                          <vector> <string>)
gtest_discover_tests(planner_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS planner)
