# vfreg_robot_teleop: TeleOp and its behaviours (hold, follow, VF teleoperation, scanning, safe),
# the scan controller, and the slave MLC adapters. Real-time safe cycles; no threads here.
add_library(vfreg_robot_teleop src/teleop.cpp src/scan.cpp src/slave_mlc.cpp)
add_library(vfreg::robot_teleop ALIAS vfreg_robot_teleop)
target_include_directories(vfreg_robot_teleop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_teleop PUBLIC vfreg::robot_model vfreg::robot_control
                      vfreg::robot_estimation vfreg::robot_planning vfreg::robot_hw
                      PRIVATE vfreg::warnings)
