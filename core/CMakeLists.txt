# roverloop_core: the scheduling engine, pure C++ (no protobuf, Box2D or Asio); Eigen
# for the 2D geometry of terrain routes.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
file(GLOB ROVERLOOP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(roverloop_core ${ROVERLOOP_CORE_SOURCES})
target_include_directories(roverloop_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roverloop_core PUBLIC Eigen3::Eigen)
target_link_libraries(roverloop_core PRIVATE roverloop_warnings)
# The scheduler's inner loops (ESTA's conflict scans, the network's propagation) gain
# 2-4% a pass at -O3 over RelWithDebInfo's -O2 (robot_esta_benchmark, alternated runs).
target_compile_options(roverloop_core PRIVATE $<$<CONFIG:RelWithDebInfo>:-O3>)
