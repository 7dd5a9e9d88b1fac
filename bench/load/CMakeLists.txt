# aquavis::load — the load engine (async gRPC on a generic stub), its report and pictures, and the
# built-in scenarios (built from the simulator's worlds; aquavis::proto_convert encodes them).
add_library(aquavis_load STATIC
  src/load_options.cc
  src/load_report.cc
  src/load_runner.cc
  src/load_svg.cc
  src/process_sampler.cc
  src/report_json.cc
  src/scenarios.cc
  src/workload.cc
)
add_library(aquavis::load ALIAS aquavis_load)
target_include_directories(aquavis_load PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquavis_load PUBLIC aquavis::client aquavis::planner
                      PRIVATE aquavis::sim_loop aquavis::proto_convert aquavis_warnings)

# aquavis-load: the installed load tool (docs/load.md).
add_executable(aquavis-load main.cc)
target_link_libraries(aquavis-load PRIVATE aquavis::load aquavis::program aquavis_warnings)
install(TARGETS aquavis-load RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
