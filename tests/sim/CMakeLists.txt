# The simulator's models (sim/include/aquavis/sim).
include(GoogleTest)
foreach(name lidar vehicle regression)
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
