# aquavis::program — the command-line conventions every AquaVis program shares (flag tables,
# --help, --version, build info). Plain C++ with no dependency, so that the server, the client,
# the simulator, the benchmarks and the tools all link it; linked statically, not installed as a
# library.
set(AQUAVIS_GRPC_VERSION "${gRPC_VERSION}")
set(AQUAVIS_PROTOBUF_VERSION "${Protobuf_VERSION}")
set(AQUAVIS_IPOPT_VERSION "${IPOPT_VERSION}")
set(AQUAVIS_FCL_VERSION "${fcl_VERSION}")
set(AQUAVIS_PCL_VERSION "${PCL_VERSION}")
set(AQUAVIS_EIGEN_VERSION "${Eigen3_VERSION}")
# prometheus-cpp's CMake package carries no version; its pkg-config file does.
pkg_get_variable(_prom_version prometheus-cpp-core version)
if(NOT _prom_version)
  execute_process(COMMAND ${PKG_CONFIG_EXECUTABLE} --modversion prometheus-cpp-core
                  OUTPUT_VARIABLE _prom_version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
set(AQUAVIS_PROMETHEUS_CPP_VERSION "${_prom_version}")
set(AQUAVIS_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
set(AQUAVIS_BUILD_TYPE "${CMAKE_BUILD_TYPE}")
configure_file(src/build_info.cc.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)

# The git revision, read at every build; revision.cc changes only when the revision does.
add_custom_target(aquavis_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/revision.cc -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/revision.cc
  COMMENT "aquavis: git revision"
  VERBATIM)

add_library(aquavis_program STATIC
  src/flag_table.cc
  src/man_include.cc
  src/version_text.cc
  ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc
  ${CMAKE_CURRENT_BINARY_DIR}/revision.cc)
add_library(aquavis::program ALIAS aquavis_program)
add_dependencies(aquavis_program aquavis_revision)
target_include_directories(aquavis_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aquavis_program PRIVATE aquavis_warnings)
set_target_properties(aquavis_program PROPERTIES POSITION_INDEPENDENT_CODE ON)
