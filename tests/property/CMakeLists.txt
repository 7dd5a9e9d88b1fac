# The randomized safety property (safety_property.cc) and its independent distance routine.
# ctest runs a few hundred problems; the 10,000-problem run is recorded in docs/hardening.md.
include(GoogleTest)
add_library(aquavis_convex_distance STATIC convex_distance.cc motion_check.cc)
target_include_directories(aquavis_convex_distance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aquavis_convex_distance PUBLIC aquavis::planner PRIVATE aquavis_warnings)

add_executable(convex_distance_test convex_distance_test.cc)
target_link_libraries(convex_distance_test PRIVATE aquavis_convex_distance GTest::gtest_main
                      aquavis_warnings)
gtest_discover_tests(convex_distance_test PROPERTIES LABELS property)

add_executable(safety_property safety_property.cc)
target_link_libraries(safety_property PRIVATE aquavis_convex_distance aquavis::planner
                      aquavis_warnings)
add_test(NAME property.safety COMMAND safety_property --problems 150 --budget 0.2 --seed 7)
set_tests_properties(property.safety PROPERTIES LABELS property TIMEOUT 600
  PASS_REGULAR_EXPRESSION "reported safe, [0-9]+ motion samples checked, worst margin over d_safe [-0-9.]+ m, 0 violations")
