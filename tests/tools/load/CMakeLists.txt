# aquavis-load against real servers on loopback (tools/load).
add_test(NAME load.aquavis_load
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/load_test.py $<TARGET_FILE:aquavis-server>
          $<TARGET_FILE:aquavis-load> $<TARGET_FILE:aquavis-probe> $<TARGET_FILE:aquavis-scene>
          ${CMAKE_SOURCE_DIR}/deploy/container/slow_request.py ${CMAKE_SOURCE_DIR}/docs/load.md
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(load.aquavis_load PROPERTIES LABELS load TIMEOUT 300 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "load test: ok" COST 15)
