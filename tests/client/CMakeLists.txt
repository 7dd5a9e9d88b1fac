# The client library, the CLI and the follower bridge against real servers on loopback (tests/server's
# helper starts them). One binary; each test starts its own servers with one worker, so they may
# run beside one another (ctest -j2).
include(GoogleTest)
add_executable(client_tests client_test.cc cli_test.cc follow_test.cc load_balancer_test.cc)
target_link_libraries(client_tests PRIVATE aquavis::client aquavis::program aquavis_server_testing
                      GTest::gtest_main aquavis_warnings)
target_compile_definitions(client_tests PRIVATE AQUAVIS_CLI_BINARY="$<TARGET_FILE:aquavis>"
  AQUAVIS_RECEIVER_BINARY="$<TARGET_FILE:aquavis-follower-receiver>")
target_precompile_headers(client_tests PRIVATE <gtest/gtest.h> <grpcpp/grpcpp.h>
                          <aquavis/v1/planner_service.pb.h> <vector> <string>)
add_dependencies(client_tests aquavis-server aquavis aquavis-follower-receiver)
gtest_discover_tests(client_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1)

# The Python package (client/python): installed from this checkout into a fresh venv (stubs
# generated at build time), its tests against this build's server.
add_test(NAME client.python_package
  COMMAND ${PROJECT_SOURCE_DIR}/client/python/tests/run.sh $<TARGET_FILE:aquavis-server>
          ${CMAKE_CURRENT_BINARY_DIR}/python_package)
set_tests_properties(client.python_package PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1
  PASS_REGULAR_EXPRESSION "python package: ok")

# The ROS 1 bridge (client/ros): its conversions alone, then the node installed into a scratch
# prefix and started through its launch file with a roscore on loopback (ros_bridge_test.sh). Where ROS is not installed the test says so
# and is skipped (exit 77).
if(AQUAVIS_ROS_FOUND)
  add_executable(ros_bridge_tests ros_bridge_test.cc)
  target_link_libraries(ros_bridge_tests PRIVATE aquavis_ros_messages aquavis::client GTest::gtest
                        PkgConfig::TF2_ROS aquavis_warnings)
  add_dependencies(ros_bridge_tests aquavis_ros_bridge aquavis-server)
  add_test(NAME client.ros_bridge
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros_bridge_test.sh $<TARGET_FILE:ros_bridge_tests>
            $<TARGET_FILE:aquavis-server> ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/ros_bridge)
elseif(AQUAVIS_BUILD_ROS STREQUAL "OFF")
  add_test(NAME client.ros_bridge
    COMMAND sh -c "echo 'client.ros_bridge: skipped, the bridge is not built (AQUAVIS_BUILD_ROS=OFF)'; exit 77")
else()
  add_test(NAME client.ros_bridge
    COMMAND sh -c "echo 'client.ros_bridge: skipped, ROS 1 (roscpp and the message headers) is \
not installed here: deploy/install-deps.sh installs it, then configure again'; exit 77")
endif()
set_tests_properties(client.ros_bridge PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1
  SKIP_RETURN_CODE 77)

# The 3D viewer (aquavis plan --html) in headless Chromium: loads without errors, the screenshot
# shows the trajectory's colours. Skipped (77) with the reason where chromium is missing.
add_test(NAME client.viewer
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.py
          --server $<TARGET_FILE:aquavis-server> --cli $<TARGET_FILE:aquavis>
          --scene $<TARGET_FILE:aquavis-scene> --work ${CMAKE_CURRENT_BINARY_DIR}/viewer)
set_tests_properties(client.viewer PROPERTIES LABELS client TIMEOUT 300 PROCESSORS 1
  SKIP_RETURN_CODE 77)
