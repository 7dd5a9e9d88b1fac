# The support floor: what every program may use and that uses no other AquaVis module. The
# server, the client, the simulator, the benchmarks and the tools stand on it as siblings.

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
