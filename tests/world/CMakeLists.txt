file(GLOB ROVERLOOP_WORLD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(roverloop_world_test ${ROVERLOOP_WORLD_TESTS})
target_link_libraries(roverloop_world_test PRIVATE roverloop_world roverloop_warnings GTest::gtest_main)
target_compile_definitions(roverloop_world_test PRIVATE
  ROVERLOOP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(roverloop_world_test DISCOVERY_TIMEOUT 30)
