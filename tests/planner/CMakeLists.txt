# One test binary per planner source module; ctest sees every gtest case.
include(GoogleTest)
foreach(name collision_world scene_cost dbscan objective_memory objective_extractor trajectory_evaluator
             trajectory_problem planner rrt_connect
             robot_model pose builtin_scenes hard_scenes motion_clearance warm_starts stop_condition
             ipopt_solver)
  add_executable(${name}_test ${name}_test.cc)
  target_link_libraries(${name}_test PRIVATE aquavis::scenes GTest::gtest_main aquavis_warnings)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS planner)
endforeach()

# Internal units of the planner (headers under planner/src).
foreach(name voxel_boxes answer_choice attempt_runner cost_terms)
  add_executable(${name}_test ${name}_test.cc)
  target_include_directories(${name}_test PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
  target_link_libraries(${name}_test PRIVATE aquavis::scenes GTest::gtest_main aquavis_warnings)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS planner)
endforeach()
