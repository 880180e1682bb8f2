# One GoogleTest executable per library, tests/<folder>/*_test.cc; tests/layout checks the
# folder boundaries of DESIGN.md.
add_subdirectory(core)
add_subdirectory(proto)
add_subdirectory(agents)
add_subdirectory(world)
add_subdirectory(coordinator)
add_subdirectory(layout)
