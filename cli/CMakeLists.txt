# The one `roverloop` command and its subcommands.
file(GLOB ROVERLOOP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(roverloop ${ROVERLOOP_CLI_SOURCES})
target_link_libraries(roverloop PRIVATE roverloop_core roverloop_warnings)
