# The folder boundaries of DESIGN.md, checked on the #include lines of the source tree.
add_executable(roverloop_layout_test layout_test.cc)
target_link_libraries(roverloop_layout_test PRIVATE roverloop_warnings GTest::gtest_main)
target_compile_definitions(roverloop_layout_test PRIVATE ROVERLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(roverloop_layout_test DISCOVERY_TIMEOUT 30)
