# One GoogleTest executable per library, tests/<folder>/*_test.cc; tests/cli runs the
# roverloop command (golden exit codes, messages and JSON); tests/layout checks the folder
# boundaries of DESIGN.md; tests/browser opens the replay viewer in headless Chromium;
# tests/scripts runs the experiment scripts' quick modes.
add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(agents)
add_subdirectory(world)
add_subdirectory(coordinator)
add_subdirectory(cli)
add_subdirectory(layout)
add_subdirectory(browser)
add_subdirectory(scripts)

# Parameterised suites print their parameters by name (a PrintTo per parameter struct): no
# ctest name shows a parameter's raw bytes, which change from build to build.
add_test(NAME CtestNames.NoParameterPrintedAsRawBytes
         COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${CMAKE_BINARY_DIR} -N)
set_tests_properties(CtestNames.NoParameterPrintedAsRawBytes PROPERTIES
                     FAIL_REGULAR_EXPRESSION "-byte object <")
