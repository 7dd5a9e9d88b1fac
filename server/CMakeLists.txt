# aquavis-server: the gRPC front end and its solver worker processes (the same binary, started
# with --worker). server/ is the service edge only: the front end, the workers, metrics, logs, the
# status mapping (status_mapping.cc); the translation is aquavis::proto_convert (proto/convert).
set(WGEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${WGEN})
add_custom_command(
  OUTPUT ${WGEN}/worker.pb.cc ${WGEN}/worker.pb.h
  COMMAND protobuf::protoc ARGS -I ${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${WGEN}
          ${CMAKE_CURRENT_SOURCE_DIR}/worker.proto
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/worker.proto protobuf::protoc
  COMMENT "protoc worker.proto"
  VERBATIM)

# Everything but main(), so that tests can link the service directly.
add_library(aquavis_service STATIC
  authz_policy.cc
  cloud_resolver.cc
  framing.cc
  map_cache.cc
  metrics.cc
  planner_service.cc
  request_log.cc
  server_options.cc
  status_mapping.cc
  worker.cc
  worker_pool.cc
  ${WGEN}/worker.pb.cc
)
add_library(aquavis::service ALIAS aquavis_service)
target_include_directories(aquavis_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${WGEN})
target_link_libraries(aquavis_service
  PUBLIC aquavis::proto_convert aquavis::planner aquavis::status aquavis::proto aquavis::program gRPC::grpc++ protobuf::libprotobuf
         prometheus-cpp::pull
  PRIVATE aquavis::digest aquavis_warnings)
set_source_files_properties(${WGEN}/worker.pb.cc PROPERTIES COMPILE_OPTIONS "-w")

add_executable(aquavis-server main.cc)
target_link_libraries(aquavis-server PRIVATE aquavis::service gRPC::grpc++_reflection aquavis_warnings)
install(TARGETS aquavis-server RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
