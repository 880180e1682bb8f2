# roverloop_agents: one rover's Sense-Plan-Act loop (DESIGN.md, "The SPA loop"). It sees
# the world only through proto Observation messages and acts only through Commands:
# it links the scheduling engine and the message vocabulary, never world/.
file(GLOB ROVERLOOP_AGENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(roverloop_agents ${ROVERLOOP_AGENTS_SOURCES})
target_include_directories(roverloop_agents PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roverloop_agents PUBLIC roverloop_core roverloop_proto)
target_link_libraries(roverloop_agents PRIVATE roverloop_warnings)
