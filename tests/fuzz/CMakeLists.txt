# Fuzz targets (docs/hardening.md). Every target is built twice:
#  - <target>_replay, in every build: the target with replay_main.cc, run by ctest over the
#    committed corpus (corpus/<target>) under the build's sanitizers;
#  - <target>_fuzz, with -DAQUAVIS_FUZZ=ON and clang: the libFuzzer binary (tests/fuzz/fuzz.sh).
set(AQUAVIS_FUZZ_TARGETS request_fuzz collision_world_fuzz dbscan_fuzz framing_fuzz)
set(_fuzz_deps_request_fuzz aquavis::service)  # the worker's HandleJob
set(_fuzz_deps_framing_fuzz aquavis::service)
set(_fuzz_deps_collision_world_fuzz aquavis::planner)
set(_fuzz_deps_dbscan_fuzz aquavis::planner)

foreach(t ${AQUAVIS_FUZZ_TARGETS})
  add_executable(${t}_replay ${t}.cc replay_main.cc)
  target_include_directories(${t}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${t}_replay PRIVATE ${_fuzz_deps_${t}} aquavis_warnings)
  add_test(NAME fuzz.${t} COMMAND ${t}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 300
    PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* inputs")
  if(AQUAVIS_FUZZ)
    add_executable(${t}_fuzz ${t}.cc)
    target_include_directories(${t}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${t}_fuzz PRIVATE ${_fuzz_deps_${t}} aquavis_warnings)
    target_link_options(${t}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# Regenerates the seeds (not part of the default build): cmake --build B --target fuzz_make_seeds
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cc)
target_link_libraries(fuzz_make_seeds PRIVATE aquavis::service aquavis::scenes aquavis_warnings)
