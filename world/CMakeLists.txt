# roverloop_world: the ground truth (Box2D bodies, terrain, arms, batteries,
# facilities, exogenous events). Box2D is linked privately: no Box2D type in a header.
find_package(box2d 2.4 REQUIRED)

file(GLOB ROVERLOOP_WORLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(roverloop_world ${ROVERLOOP_WORLD_SOURCES})
target_include_directories(roverloop_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(roverloop_world PUBLIC roverloop_proto roverloop_core)
target_link_libraries(roverloop_world PRIVATE box2d::box2d roverloop_warnings)
