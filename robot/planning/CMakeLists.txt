# vfreg_robot_planning: the raster scan planner (section 3.3), its speed governor and the wrist
# optimizer (eq. 2).
add_library(vfreg_robot_planning src/raster.cpp src/scan_governor.cpp src/wrist_optimizer.cpp)
add_library(vfreg::robot_planning ALIAS vfreg_robot_planning)
target_include_directories(vfreg_robot_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_planning PUBLIC vfreg::robot_control vfreg::geometry
                                           PRIVATE vfreg::warnings)
