# The translation library (proto/convert): defaults of absent fields, presets and overrides,
# cloud packing, budgets and limits, the responses.
include(GoogleTest)
add_executable(convert_test convert_test.cc)
target_link_libraries(convert_test PRIVATE aquavis::proto_convert GTest::gtest_main aquavis_warnings)
gtest_discover_tests(convert_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS proto)

# docs/architecture.md's table of request field ranges, checked against the code.
add_executable(ranges_doc_test ranges_doc_test.cc)
target_link_libraries(ranges_doc_test PRIVATE aquavis::proto_convert GTest::gtest_main
                      aquavis_warnings)
target_compile_definitions(ranges_doc_test PRIVATE
  AQUAVIS_ARCHITECTURE_MD="${PROJECT_SOURCE_DIR}/docs/architecture.md")
gtest_discover_tests(ranges_doc_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS proto)
