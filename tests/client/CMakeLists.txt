# The client library against real servers on loopback (tests/server's helper starts them); each test
# starts its own servers with one worker, so they may run beside one another (ctest -j2).
include(GoogleTest)
add_executable(client_test client_test.cc)
target_link_libraries(client_test PRIVATE aquavis::client aquavis::program aquavis_server_testing GTest::gtest_main
                      aquavis_warnings)
add_dependencies(client_test aquavis-server)
gtest_discover_tests(client_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1)

add_executable(cli_test cli_test.cc)
target_link_libraries(cli_test PRIVATE aquavis_server_testing GTest::gtest_main aquavis_warnings)
target_compile_definitions(cli_test PRIVATE AQUAVIS_CLI_BINARY="$<TARGET_FILE:aquavis>")
add_dependencies(cli_test aquavis-server aquavis)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1)

add_executable(follow_test follow_test.cc)
target_link_libraries(follow_test PRIVATE aquavis_server_testing GTest::gtest_main aquavis_warnings)
target_compile_definitions(follow_test PRIVATE AQUAVIS_CLI_BINARY="$<TARGET_FILE:aquavis>"
  AQUAVIS_RECEIVER_BINARY="$<TARGET_FILE:aquavis-follower-receiver>")
add_dependencies(follow_test aquavis-server aquavis aquavis-follower-receiver)
gtest_discover_tests(follow_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1)

# The flag table and build info every program shares (client/program).
add_executable(flag_table_test flag_table_test.cc)
target_link_libraries(flag_table_test PRIVATE aquavis::program GTest::gtest_main aquavis_warnings)
gtest_discover_tests(flag_table_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS client)
