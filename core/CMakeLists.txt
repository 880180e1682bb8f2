# roverloop_core: the scheduling engine, pure C++ (no protobuf, Box2D or Asio).
file(GLOB ROVERLOOP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(roverloop_core ${ROVERLOOP_CORE_SOURCES})
target_include_directories(roverloop_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roverloop_core PRIVATE roverloop_warnings)
