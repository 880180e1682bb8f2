# One GoogleTest executable per library, tests/<folder>/*_test.cc.
add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(agents)
add_subdirectory(world)
add_subdirectory(coordinator)
add_subdirectory(cli)
