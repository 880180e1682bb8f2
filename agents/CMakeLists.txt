# roverloop_agents: one rover's Sense-Plan-Act loop (DESIGN.md, "The SPA loop"). It sees
# the world only through proto Observation messages and acts only through Commands:
# it links the scheduling engine and the message vocabulary, never world/. The agent
# process's TCP client (agent_client.cc) is built on Boost.Asio, header-only.
find_package(Boost 1.74 CONFIG REQUIRED)
find_package(Threads REQUIRED)
file(GLOB ROVERLOOP_AGENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(roverloop_agents ${ROVERLOOP_AGENTS_SOURCES})
target_include_directories(roverloop_agents PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roverloop_agents PUBLIC roverloop_core roverloop_proto Threads::Threads)
target_link_libraries(roverloop_agents PRIVATE Boost::headers roverloop_warnings)
