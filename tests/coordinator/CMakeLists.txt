file(GLOB ROVERLOOP_COORDINATOR_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
find_package(Boost 1.74 CONFIG REQUIRED)  # the link tests drive raw sockets
add_executable(roverloop_coordinator_test ${ROVERLOOP_COORDINATOR_TESTS})
target_link_libraries(roverloop_coordinator_test PRIVATE roverloop_coordinator Boost::headers roverloop_warnings GTest::gtest_main)
target_compile_definitions(roverloop_coordinator_test PRIVATE ROVERLOOP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(roverloop_coordinator_test DISCOVERY_TIMEOUT 30)
