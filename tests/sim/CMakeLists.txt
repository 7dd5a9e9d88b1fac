# The simulator's models (sim/include/aquavis/sim).
include(GoogleTest)
foreach(name lidar vehicle)
  add_executable(${name}_test ${name}_test.cc)
  target_link_libraries(${name}_test PRIVATE aquavis::sim GTest::gtest_main aquavis_warnings)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim)
endforeach()

