file(GLOB ROVERLOOP_AGENTS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# fake_functional_layer: the test double of world/ the agent tests (and others) run against.
add_executable(roverloop_agents_test ${ROVERLOOP_AGENTS_TESTS} fake_functional_layer.cc)
target_link_libraries(roverloop_agents_test PRIVATE roverloop_agents roverloop_warnings GTest::gtest_main)
gtest_discover_tests(roverloop_agents_test DISCOVERY_TIMEOUT 30)
