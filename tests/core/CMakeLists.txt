file(GLOB ROVERLOOP_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(roverloop_core_test ${ROVERLOOP_CORE_TESTS})
target_link_libraries(roverloop_core_test PRIVATE roverloop_core roverloop_warnings GTest::gtest_main)
target_compile_definitions(roverloop_core_test PRIVATE
  ROVERLOOP_BENCHMARKS_DIR="${ROVERLOOP_BENCHMARKS_DIR}")
gtest_discover_tests(roverloop_core_test DISCOVERY_TIMEOUT 30)
