# The test code's own flags (AQUAVIS_TEST_CXX_FLAGS; deploy/run-tests.sh passes -Og): optimizing
# the test bodies at -O2 under the sanitizers is most of CI's build, while the code they exercise
# (the libraries, the programs) keeps the build type's flags. Set before any test target exists.
if(AQUAVIS_TEST_CXX_FLAGS)
  separate_arguments(_aquavis_test_flags UNIX_COMMAND "${AQUAVIS_TEST_CXX_FLAGS}")
  add_compile_options(${_aquavis_test_flags})
endif()

add_subdirectory(support)
add_subdirectory(planner)
add_subdirectory(proto)

# The installed package works for a downstream find_package() user.
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer "${AQUAVIS_SANITIZE}")
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 300
  PASS_REGULAR_EXPRESSION "consumer: 3 objectives")

# The installed client package works for a downstream user, against the installed server.
add_test(NAME consumer.client
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_client_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/consumer_client "${AQUAVIS_SANITIZE}")
set_tests_properties(consumer.client PROPERTIES LABELS consumer TIMEOUT 300 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "client consumer: CONVERGED")

# Every installed program's --help, --version, bad-flag line, man page; the bash completion.
set(_uninstalled_programs "")
if(AQUAVIS_BUILD_BENCH)
  foreach(p dbscan_bench collision_bench plan_bench cloud_bench plan_probe service_bench)
    if(TARGET ${p})
      list(APPEND _uninstalled_programs $<TARGET_FILE:${p}>)
    endif()
  endforeach()
endif()
add_test(NAME programs.conventions
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/programs_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/programs ${_uninstalled_programs})
set_tests_properties(programs.conventions PROPERTIES LABELS consumer TIMEOUT 300
  PASS_REGULAR_EXPRESSION "programs: conventions hold" COST 22)

# The container image (deploy/container/test.sh) around this build's binaries: built with podman
# on a debootstrap base, run on loopback, a plan through it, SIGTERM with a plan in flight.
add_test(NAME deploy.container
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/container/test.sh --prebuilt ${CMAKE_BINARY_DIR})
# Skipped (77, with the reason) where podman cannot run at all; passes only on "PASSED".
set_tests_properties(deploy.container PROPERTIES LABELS deploy TIMEOUT 900
  SKIP_RETURN_CODE 77 PASS_REGULAR_EXPRESSION "container: PASSED")
# COST (here and beside the other long tests): seconds under the sanitizers on 2 cores, so that
# ctest starts the long tests first (tests/property/CMakeLists.txt says why).
set_tests_properties(deploy.container PROPERTIES COST 100)

# The compose and swarm stacks (deploy/compose/test.sh, deploy/swarm/test.sh) are run by hand:
# with them, CI would pass its 20 minutes on 2 cores (figures: docs/benchmarks.md).

# The Prometheus rules: valid, and every alert tested firing and not firing.
add_test(NAME deploy.prometheus_rules
  COMMAND sh -c "promtool check rules rules.yml && promtool test rules rules_test.yml && echo 'rules: tested'"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/prometheus)
set_tests_properties(deploy.prometheus_rules PROPERTIES LABELS deploy TIMEOUT 120
  PASS_REGULAR_EXPRESSION "rules: tested")

# The Kubernetes manifests: rendered with kustomize, every object validated against the schema
# offline, broken copies refused.
add_test(NAME deploy.k8s
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/k8s/validate/validate.sh ${CMAKE_CURRENT_BINARY_DIR}/k8s)
set_tests_properties(deploy.k8s PROPERTIES LABELS deploy TIMEOUT 300
  PASS_REGULAR_EXPRESSION "k8s: PASSED" COST 17)

# The main job of Quick start 1 on this build: server on loopback, AquaVis and AquaNav plans of
# Pillars through the CLI, the side-by-side table, the pictures.
add_test(NAME deploy.main_job
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/main-job.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/main_job)
set_tests_properties(deploy.main_job PROPERTIES LABELS sim TIMEOUT 300 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "aquavis +CONVERGED[^\n]*\naquanav +CONVERGED +0\.000")

# The demo binary runs and prints its table.
add_test(NAME sim.demo COMMAND aquavis-demo --robot aqua2_dual)
set_tests_properties(sim.demo PROPERTIES LABELS sim
  PASS_REGULAR_EXPRESSION "straight +0\\.[0-9]+ +12\\.000.*detour")

# The architecture's include and link rules (the planner pure, the client free of planner code,
# sim and bench without the server library).
add_test(NAME architecture.include_rules
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_rules_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(architecture.include_rules PROPERTIES LABELS lint TIMEOUT 60
  PASS_REGULAR_EXPRESSION "include rules: hold")
# ... and it bites: every rule broken once on a copy of the tree must fail it.
add_test(NAME architecture.include_rules_bite
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_rules_bite_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(architecture.include_rules_bite PROPERTIES LABELS lint TIMEOUT 120
  PASS_REGULAR_EXPRESSION "include rules bite: [0-9]+ of [0-9]+ planted violations caught")

# .clang-format is used, not just committed: the tree must be formatted. clang-tidy runs beside
# ctest in deploy/run-tests.sh (deploy/lint.sh with the build's compile commands, its findings
# cached), not as a ctest: it would hold both cores for minutes on a machine without its cache.
# The lint's cache key (deploy/tidy_cached.py): the same in every checkout, new when a header, a
# flag or the checks change.
add_test(NAME lint.tidy_cache
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/tidy_cache_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(lint.tidy_cache PROPERTIES LABELS lint TIMEOUT 60
  PASS_REGULAR_EXPRESSION "tidy cache: keys hold")

find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME lint.clang_format
    COMMAND ${CMAKE_SOURCE_DIR}/deploy/lint.sh --format-only)
  set_tests_properties(lint.clang_format PROPERTIES LABELS lint TIMEOUT 120
    PASS_REGULAR_EXPRESSION "lint: clean")
endif()

add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(sim)
add_subdirectory(tools/load)
add_subdirectory(fuzz)
add_subdirectory(property)
