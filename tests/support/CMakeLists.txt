# The support floor (support/): the flag table every program shares and the SVG figures.
include(GoogleTest)
add_executable(support_tests flag_table_test.cc plot_test.cc)
target_link_libraries(support_tests PRIVATE aquavis::program aquavis::plot GTest::gtest_main
                      aquavis_warnings)
gtest_discover_tests(support_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS support)
