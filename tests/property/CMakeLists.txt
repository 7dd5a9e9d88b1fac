# The randomized safety property (safety_property.cc) and its independent distance routine.
# ctest runs 200 problems; the 10,000-problem runs are recorded in docs/hardening.md.
include(GoogleTest)
add_library(aquavis_convex_distance STATIC convex_distance.cc motion_check.cc ray_caster.cc)
target_include_directories(aquavis_convex_distance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aquavis_convex_distance PUBLIC aquavis::planner PRIVATE aquavis_warnings)
# The checker is the property runs' hot loop: it keeps the build type's optimization.
if(AQUAVIS_TEST_CXX_FLAGS AND CMAKE_BUILD_TYPE MATCHES "Rel")
  target_compile_options(aquavis_convex_distance PRIVATE -O2)
endif()

add_executable(convex_distance_test convex_distance_test.cc)
target_link_libraries(convex_distance_test PRIVATE aquavis_convex_distance GTest::gtest_main
                      aquavis_warnings)
gtest_discover_tests(convex_distance_test PROPERTIES LABELS property)

add_executable(safety_property safety_property.cc)
target_link_libraries(safety_property PRIVATE aquavis_convex_distance aquavis::planner
                      aquavis_warnings)
# Two halves of 100 problems (seeds by index, so the halves are disjoint), one per core; under the
# sanitizers a plan gets 0.1 s and the motion is sampled every 2 cm (the recorded runs: 0.3 s, 5 mm).
foreach(half 0 1)
  math(EXPR first "${half} * 100")
  add_test(NAME property.safety.${half}
    COMMAND safety_property --problems 100 --first ${first} --budget 0.1 --step 0.02 --seed 7)
  set_tests_properties(property.safety.${half} PROPERTIES LABELS property TIMEOUT 600
    PASS_REGULAR_EXPRESSION "reported safe, [0-9]+ motion samples checked, worst margin over d_safe [-0-9.a-z]+ m, 0 violations")
endforeach()

# The degraded-map harness (issue 26): every scene's primitives sampled as a sensor would, plans
# in both modes, every reported-safe answer judged against the exact primitives.
add_executable(degraded_maps degraded_maps.cc)
target_link_libraries(degraded_maps PRIVATE aquavis_convex_distance aquavis::planner
                      aquavis::scenes aquavis_warnings)
# Four ctests (one core each), all at the default interpretation: the surfaces with strays, the
# noisy maps, the holes, and all degradations at once. Each passes only when no plan reported
# safe comes below d_safe - 5 mm against the true surfaces; on the combined maps a plan below by
# a surface with no map point within half the default spot size (a column the spots took whole:
# no interpretation can know it; docs/benchmarks.md) is counted apart and does not fail it.
set(_degraded_common --budget 2 --step 0.02 --seeds 1)
set(_degraded_safe dense sparse strays noise holes)
foreach(map ${_degraded_safe})
  add_test(NAME property.degraded_maps.${map} COMMAND degraded_maps --maps ${map} ${_degraded_common})
  set_tests_properties(property.degraded_maps.${map} PROPERTIES
    PASS_REGULAR_EXPRESSION "interpretation on, 0 plans below d_safe - 5 mm")
endforeach()
add_test(NAME property.degraded_maps.combined
  COMMAND degraded_maps --maps combined ${_degraded_common})
set_tests_properties(property.degraded_maps.dense property.degraded_maps.sparse
  property.degraded_maps.strays property.degraded_maps.noise property.degraded_maps.holes
  property.degraded_maps.combined PROPERTIES LABELS property TIMEOUT 900)
set_tests_properties(property.degraded_maps.combined PROPERTIES
  PASS_REGULAR_EXPRESSION "interpretation on, [0-9]+ plans below d_safe - 5 mm against the true surfaces, 0 by seen surfaces")

# The occluder scenes (issue 27): the occlusion-aware visibility cost against the blind one, on
# the exact primitives and on their dense surface clouds, M judged by the tests' own ray caster
# against the true primitives. Fails when a plan reported safe comes below d_safe - 5 mm, or
# when the aware cost does not gain in mean M on either map (exit status).
add_test(NAME property.occluders
  COMMAND degraded_maps --scenes occluders:1,occluders:2,occluders:3,occluders:4,occluders:5,occluders:6,occluders:7,occluders:8
          --maps primitives,dense --modes aquavis,aquavis-blind --budget 2 --step 0.02)
set_tests_properties(property.occluders PROPERTIES LABELS property TIMEOUT 600
  FAIL_REGULAR_EXPRESSION "beats blind on every map: no")

# COST: seconds on a 2-core machine under the sanitizers (the CI run of 2026-12-23), so that
# ctest starts the long tests first and the short ones fill in around them, instead of a long
# one starting last with one core idle beside it.
set_tests_properties(property.degraded_maps.noise property.degraded_maps.combined
  property.degraded_maps.holes property.occluders PROPERTIES COST 35)
set_tests_properties(property.degraded_maps.dense property.degraded_maps.sparse
  property.degraded_maps.strays PROPERTIES COST 26)
set_tests_properties(property.safety.0 property.safety.1 PROPERTIES COST 17)
