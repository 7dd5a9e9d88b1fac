# Tests that start the real aquavis-server binary on loopback.
include(GoogleTest)
add_library(aquavis_server_testing STATIC server_process.cc)
target_link_libraries(aquavis_server_testing PUBLIC aquavis::proto_convert aquavis::scenes
                      aquavis::proto GTest::gtest)
target_include_directories(aquavis_server_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(aquavis_server_testing PUBLIC
  AQUAVIS_SERVER_BINARY="$<TARGET_FILE:aquavis-server>")

# Each test starts its own server, most with one worker: they may run beside one another (ctest
# -j2 on 2 cores).
foreach(name server round_trip bad_input admission observability server_options shutdown tls
             status_mapping framing)
  add_executable(${name}_test ${name}_test.cc)
  target_link_libraries(${name}_test PRIVATE aquavis::service aquavis_server_testing
                        GTest::gtest_main aquavis_warnings)
  add_dependencies(${name}_test aquavis-server)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS server TIMEOUT 300 PROCESSORS 1)
endforeach()

# The worker pool against a fake worker (fake_worker.cc speaks the pipe protocol, plans nothing).
add_executable(fake_worker fake_worker.cc)
target_link_libraries(fake_worker PRIVATE aquavis::service aquavis_warnings)
add_executable(worker_pool_test worker_pool_test.cc)
target_link_libraries(worker_pool_test PRIVATE aquavis::service GTest::gtest_main aquavis_warnings)
target_compile_definitions(worker_pool_test PRIVATE AQUAVIS_FAKE_WORKER="$<TARGET_FILE:fake_worker>")
add_dependencies(worker_pool_test fake_worker)
gtest_discover_tests(worker_pool_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS server TIMEOUT 120)

# Hardening (docs/hardening.md): worker faults, cost and connection limits, the authorization
# policy, randomized traffic with faults. One binary: fewer links in CI.
add_executable(hardening_test worker_faults_test.cc limits_test.cc connection_limits_test.cc
               authz_policy_test.cc fault_traffic_test.cc)
target_link_libraries(hardening_test PRIVATE aquavis::service aquavis_server_testing aquavis_convex_distance
                      GTest::gtest_main aquavis_warnings)
target_compile_definitions(hardening_test PRIVATE AQUAVIS_CLI_BINARY="$<TARGET_FILE:aquavis>")
add_dependencies(hardening_test aquavis-server aquavis)
gtest_discover_tests(hardening_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS server TIMEOUT 300 PROCESSORS 1)

# A second language: Debian's python3-grpcio (only /usr/bin/python3 has it) against the C++
# server, with stubs generated from the proto at test time.
add_test(NAME server.python_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
          --server $<TARGET_FILE:aquavis-server> --proto-root ${CMAKE_SOURCE_DIR}/proto
          --work ${CMAKE_CURRENT_BINARY_DIR}/python)
set_tests_properties(server.python_client PROPERTIES LABELS server TIMEOUT 300 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "python client: ok")

# The TLS tests also drive the client library and the CLI.
target_link_libraries(tls_test PRIVATE aquavis::client)
target_compile_definitions(tls_test PRIVATE AQUAVIS_CLI_BINARY="$<TARGET_FILE:aquavis>")
add_dependencies(tls_test aquavis)

