file(GLOB ROVERLOOP_PROTO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(roverloop_proto_test ${ROVERLOOP_PROTO_TESTS})
target_link_libraries(roverloop_proto_test PRIVATE roverloop_proto roverloop_warnings GTest::gtest_main)
target_compile_definitions(roverloop_proto_test PRIVATE
  ROVERLOOP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(roverloop_proto_test DISCOVERY_TIMEOUT 30)
