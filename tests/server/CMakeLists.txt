# Tests that start the real aquavis-server binary on loopback.
include(GoogleTest)
add_library(aquavis_server_testing STATIC server_process.cc)
target_link_libraries(aquavis_server_testing PUBLIC aquavis::proto_convert aquavis::scenes
                      aquavis::proto GTest::gtest)
target_include_directories(aquavis_server_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(aquavis_server_testing PUBLIC
  AQUAVIS_SERVER_BINARY="$<TARGET_FILE:aquavis-server>")

# The service edge's tests, one source per concern, one binary (one link and one discovery in CI):
# each test starts its own server, most with one worker, so they may run beside one another (ctest
# -j2 on 2 cores). worker_pool_test drives the pool against fake_worker (it speaks the pipe
# protocol, plans nothing); the hardening sources (docs/hardening.md: worker faults, cost and
# connection limits, the authorization policy, randomized traffic with faults) use the
# independent clearance checker; the TLS tests also drive the client library and the CLI.
add_executable(fake_worker fake_worker.cc)
target_link_libraries(fake_worker PRIVATE aquavis::service aquavis_warnings)
set(_server_tests
  server round_trip bad_input admission observability server_options shutdown tls status_mapping
  framing worker_pool worker_faults limits connection_limits authz_policy fault_traffic map_cache)
list(TRANSFORM _server_tests APPEND _test.cc)
add_executable(server_tests ${_server_tests})
target_link_libraries(server_tests PRIVATE aquavis::service aquavis::client aquavis_server_testing
                      aquavis_convex_distance aquavis::digest GTest::gtest_main aquavis_warnings)
target_compile_definitions(server_tests PRIVATE AQUAVIS_CLI_BINARY="$<TARGET_FILE:aquavis>"
  AQUAVIS_FAKE_WORKER="$<TARGET_FILE:fake_worker>")
target_precompile_headers(server_tests PRIVATE <gtest/gtest.h> <grpcpp/grpcpp.h>
                          <aquavis/v1/planner_service.pb.h> <vector> <string>)
add_dependencies(server_tests aquavis-server aquavis fake_worker)
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS server TIMEOUT 300 PROCESSORS 1)

# A second language: Debian's python3-grpcio (only /usr/bin/python3 has it) against the C++
# server, with stubs generated from the proto at test time.
add_test(NAME server.python_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_client_test.py
          --server $<TARGET_FILE:aquavis-server> --proto-root ${CMAKE_SOURCE_DIR}/proto
          --work ${CMAKE_CURRENT_BINARY_DIR}/python)
set_tests_properties(server.python_client PROPERTIES LABELS server TIMEOUT 300 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "python client: ok")
