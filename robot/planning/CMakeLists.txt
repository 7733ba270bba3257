# vfreg_robot_planning: the raster scan planner (section 3.3), its speed governor and the wrist
# optimizer (eq. 2).
add_library(vfreg_robot_planning src/raster.cpp src/scan_governor.cpp src/wrist_optimizer.cpp)
add_library(vfreg::robot_planning ALIAS vfreg_robot_planning)
target_include_directories(vfreg_robot_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_planning PUBLIC vfreg::robot_control vfreg::geometry
                                           PRIVATE vfreg::warnings)
# The adaptive exploration (issue 29 items 2-3): the next touch from the fixture's confidence and
# the contacts' pose information, and the stop rule.
target_sources(vfreg_robot_planning PRIVATE src/explore_region.cpp src/surface_below.cpp
                                            src/touch_gain.cpp src/next_touch.cpp
                                            src/explore_stop.cpp)
target_link_libraries(vfreg_robot_planning PUBLIC vfreg::robot_model)
