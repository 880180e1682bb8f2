# Golden tests of the `roverloop` command: they run the built binary and pin its exit
# codes, its main error texts and the JSON fields README documents.
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB ROVERLOOP_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(roverloop_cli_test ${ROVERLOOP_CLI_TESTS})
target_link_libraries(roverloop_cli_test PRIVATE roverloop_warnings nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(roverloop_cli_test roverloop)
target_compile_definitions(roverloop_cli_test PRIVATE ROVERLOOP_EXE="$<TARGET_FILE:roverloop>"
  ROVERLOOP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(roverloop_cli_test DISCOVERY_TIMEOUT 30)
