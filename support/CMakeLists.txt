# The support floor: what every program may use and that uses no other AquaVis module. The
# server, the client, the simulator, the benchmarks and the tools stand on it as siblings.

# aquavis::status — Status and StatusOr, the one error convention at every public API. Header-only
# and dependency-free; installed with the planner (whose public headers return it).
add_library(aquavis_status INTERFACE)
add_library(aquavis::status ALIAS aquavis_status)
set_target_properties(aquavis_status PROPERTIES EXPORT_NAME status)
target_include_directories(aquavis_status INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/status/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(aquavis_status INTERFACE cxx_std_17)
install(TARGETS aquavis_status EXPORT AquaVisplannerTargets)
install(DIRECTORY status/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# aquavis::program — the command-line conventions every program shares (flag tables, --help,
# --version, build info).
add_subdirectory(program)

# aquavis::plot — readable SVG figures (axes, ticks, legend, title, scale bar); the CLI's pictures
# and the experiments' figures share it. Strings and doubles only.
add_library(aquavis_plot STATIC plot/src/figure.cc)
add_library(aquavis::plot ALIAS aquavis_plot)
target_include_directories(aquavis_plot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/plot/include>)
target_link_libraries(aquavis_plot PRIVATE aquavis_warnings)
set_target_properties(aquavis_plot PROPERTIES POSITION_INDEPENDENT_CODE ON)

# aquavis::digest — SHA-256, the content digest that names a cached map (server, clients).
add_library(aquavis_digest STATIC digest/src/sha256.cc)
add_library(aquavis::digest ALIAS aquavis_digest)
target_include_directories(aquavis_digest PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/digest/include>)
target_link_libraries(aquavis_digest PRIVATE aquavis_warnings)
set_target_properties(aquavis_digest PROPERTIES POSITION_INDEPENDENT_CODE ON)
