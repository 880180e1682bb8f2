# roverloop_proto: the shared vocabulary. Generated protobuf code for every proto/*.proto
# (others include "proto/<name>.pb.h") and the hand-written code next to it
# (scenario loader and validation, generated scenario families).
find_package(Protobuf 3.21 REQUIRED)

file(GLOB ROVERLOOP_PROTO_SCHEMAS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
file(GLOB ROVERLOOP_PROTO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)

add_library(roverloop_proto ${ROVERLOOP_PROTO_SCHEMAS} ${ROVERLOOP_PROTO_SOURCES})
# Generated files land in <build>/proto/<name>.pb.{h,cc}. FindProtobuf (CMake 3.25)
# puts this folder first on protoc's path, so schemas import each other as
# `import "<name>.proto";`.
protobuf_generate(TARGET roverloop_proto LANGUAGE cpp
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(roverloop_proto PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(roverloop_proto PUBLIC roverloop_core protobuf::libprotobuf)
# protoc 3.21's output compiles clean under our flags, so they cover the whole target.
target_link_libraries(roverloop_proto PRIVATE roverloop_warnings)
