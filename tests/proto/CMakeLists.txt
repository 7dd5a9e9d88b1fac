# The translation library (proto/convert): defaults of absent fields, presets and overrides,
# cloud packing, budgets and limits, the responses.
include(GoogleTest)
add_executable(convert_test convert_test.cc)
target_link_libraries(convert_test PRIVATE aquavis::proto_convert GTest::gtest_main aquavis_warnings)
gtest_discover_tests(convert_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS proto)
