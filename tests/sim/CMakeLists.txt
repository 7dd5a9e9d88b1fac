# The simulator's models (sim/include/aquavis/sim).
include(GoogleTest)
foreach(name feature_map lidar vehicle regression)
  add_executable(${name}_test ${name}_test.cc)
  target_link_libraries(${name}_test PRIVATE aquavis::sim GTest::gtest_main aquavis_warnings)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)
endforeach()

# The closed loop and the sensitivity runs against the real aquavis-server on loopback.
foreach(name closed_loop sensitivity)
  add_executable(${name}_test ${name}_test.cc)
  target_link_libraries(${name}_test PRIVATE aquavis::sim_loop aquavis_server_testing
                        GTest::gtest_main aquavis_warnings)
  add_dependencies(${name}_test aquavis-server)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS sim TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()

# The experiments command end to end on built binaries (deploy/experiments.sh without the build).
add_test(NAME sim.experiments
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiments_test.sh $<TARGET_FILE:aquavis-server>
          $<TARGET_FILE:aquavis-experiments> ${CMAKE_CURRENT_BINARY_DIR}/experiments)
set_tests_properties(sim.experiments PROPERTIES LABELS sim TIMEOUT 600 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "experiments test: ok")
