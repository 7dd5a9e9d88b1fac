# The support floor (support/): the flag table every program shares, the SVG figures, SHA-256.
include(GoogleTest)
add_executable(support_tests flag_table_test.cc plot_test.cc sha256_test.cc)
target_link_libraries(support_tests PRIVATE aquavis::program aquavis::plot aquavis::digest GTest::gtest_main
                      aquavis_warnings)
gtest_discover_tests(support_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS support)
