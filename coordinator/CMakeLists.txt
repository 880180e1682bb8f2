# roverloop_coordinator: the simulation host (world, clock, agents over links, trace).
# The TCP link (link_server.cc) is built on Boost.Asio, header-only.
find_package(Boost 1.74 CONFIG REQUIRED)
find_package(Threads REQUIRED)
file(GLOB ROVERLOOP_COORDINATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(roverloop_coordinator ${ROVERLOOP_COORDINATOR_SOURCES})
target_include_directories(roverloop_coordinator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roverloop_coordinator PUBLIC roverloop_world roverloop_agents roverloop_proto
  Boost::headers Threads::Threads PRIVATE roverloop_warnings)
