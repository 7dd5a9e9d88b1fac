# aquavis::proto — the generated protobuf and gRPC code of the public contract (aquavis.v1) and
# of the standard health service (grpc.health.v1, from Debian's grpc-proto) that clients call.
set(AQUAVIS_PROTO_SRC ${CMAKE_CURRENT_SOURCE_DIR})
set(HEALTH_PROTO_ROOT /usr/share/grpc-proto)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GEN})

# generate(<root> <relative .proto> <with grpc>): appends the generated sources to GEN_SRCS.
set(GEN_SRCS "")
set(GEN_HDRS "")
function(aquavis_generate root rel grpc)
  get_filename_component(dir ${rel} DIRECTORY)
  get_filename_component(stem ${rel} NAME_WE)
  set(outs ${GEN}/${dir}/${stem}.pb.cc ${GEN}/${dir}/${stem}.pb.h)
  set(args --cpp_out=${GEN})
  if(grpc)
    list(APPEND outs ${GEN}/${dir}/${stem}.grpc.pb.cc ${GEN}/${dir}/${stem}.grpc.pb.h)
    list(APPEND args --grpc_out=${GEN} --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>)
  endif()
  add_custom_command(
    OUTPUT ${outs}
    COMMAND protobuf::protoc ARGS -I ${AQUAVIS_PROTO_SRC} -I ${HEALTH_PROTO_ROOT} ${args} ${root}/${rel}
    DEPENDS ${root}/${rel} protobuf::protoc
    COMMENT "protoc ${rel}"
    VERBATIM)
  set(srcs ${GEN_SRCS})
  set(hdrs ${GEN_HDRS})
  foreach(f ${outs})
    if(f MATCHES "\\.cc$")
      list(APPEND srcs ${f})
    else()
      list(APPEND hdrs ${f})
    endif()
  endforeach()
  set(GEN_SRCS ${srcs} PARENT_SCOPE)
  set(GEN_HDRS ${hdrs} PARENT_SCOPE)
endfunction()

aquavis_generate(${AQUAVIS_PROTO_SRC} aquavis/v1/types.proto OFF)
aquavis_generate(${AQUAVIS_PROTO_SRC} aquavis/v1/planner_service.proto ON)
aquavis_generate(${HEALTH_PROTO_ROOT} grpc/health/v1/health.proto ON)

add_library(aquavis_proto SHARED ${GEN_SRCS} src/eigen_conversions.cc src/status_names.cc)
add_library(aquavis::proto ALIAS aquavis_proto)
set_target_properties(aquavis_proto PROPERTIES
  EXPORT_NAME proto
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(aquavis_proto PUBLIC
  $<BUILD_INTERFACE:${GEN}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aquavis_proto PUBLIC protobuf::libprotobuf gRPC::grpc++ Eigen3::Eigen)
set_source_files_properties(src/eigen_conversions.cc PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra")

install(TARGETS aquavis_proto EXPORT AquaVisprotoTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${GEN}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${AQUAVIS_PROTO_SRC}/aquavis DESTINATION ${CMAKE_INSTALL_DATADIR}/aquavis/proto
  FILES_MATCHING PATTERN "*.proto")
install(EXPORT AquaVisprotoTargets NAMESPACE AquaVis::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/AquaVis)

# aquavis::proto_convert — the translation between the contract and the planner's types
# (convert/): validation with the request's field names, the request limits, the responses. The
# server, the simulator, the benchmarks and the tools use it; it knows nothing of the service.
add_library(aquavis_proto_convert STATIC convert/src/convert.cc)
add_library(aquavis::proto_convert ALIAS aquavis_proto_convert)
target_include_directories(aquavis_proto_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/convert/include)
target_link_libraries(aquavis_proto_convert PUBLIC aquavis::planner aquavis::proto
                      PRIVATE aquavis::digest aquavis_warnings)
