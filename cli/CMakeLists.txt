# The one `roverloop` command and its subcommands.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB ROVERLOOP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(roverloop ${ROVERLOOP_CLI_SOURCES})
target_link_libraries(roverloop PRIVATE roverloop_core roverloop_proto roverloop_coordinator roverloop_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json)
