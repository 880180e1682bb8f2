file(GLOB ROVERLOOP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(source ${ROVERLOOP_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE roverloop_core roverloop_warnings benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ROVERLOOP_BENCHMARKS_DIR="${ROVERLOOP_BENCHMARKS_DIR}")
endforeach()
# The link benchmark is a plain main() over the TCP link (coordinator and agents).
target_link_libraries(link_benchmark PRIVATE roverloop_coordinator)
# The fleet benchmark draws its fleets from the scenario generator.
target_link_libraries(fleet_solve_benchmark PRIVATE roverloop_proto)
# The repair benchmark drives the agent's re-scheduling manager on a generated scenario.
target_link_libraries(robot_repair_benchmark PRIVATE roverloop_agents roverloop_proto)
# The travel matrix benchmark builds scenarios (proto).
target_link_libraries(travel_matrix_benchmark PRIVATE roverloop_proto)
# The world benchmark drives the Box2D world over a scenario file.
target_link_libraries(world_benchmark PRIVATE roverloop_world roverloop_proto)
target_compile_definitions(world_benchmark PRIVATE ROVERLOOP_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The bid benchmark drives one agent's session (agents) on a generated scenario.
target_link_libraries(bid_benchmark PRIVATE roverloop_agents roverloop_proto)
target_link_libraries(scenario_loading_benchmark PRIVATE roverloop_proto)
# The chaining benchmark draws its scenarios from the generator (proto).
target_link_libraries(chaining_benchmark PRIVATE roverloop_proto)
