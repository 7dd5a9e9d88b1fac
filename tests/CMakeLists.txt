add_subdirectory(planner)

# The installed package works for a downstream find_package() user.
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer "${AQUAVIS_SANITIZE}")
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 300
  PASS_REGULAR_EXPRESSION "consumer: 3 objectives")

# The demo binary (Quick start 1) runs and prints its table.
add_test(NAME sim.demo COMMAND aquavis-demo --robot aqua2_dual)
set_tests_properties(sim.demo PROPERTIES LABELS sim
  PASS_REGULAR_EXPRESSION "straight +0\\.[0-9]+ +12\\.000.*detour")
