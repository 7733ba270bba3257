# vfreg_robot_safety: the one owner of safety between TeleOp and the devices — the force limit
# where the measurement enters, the NaN guard and the master's force cap on every command, the
# behaviours a rig may run, and the safe stop every way out of the process passes through.
add_library(vfreg_robot_safety src/supervisor.cpp src/safe_stop.cpp src/stop_signals.cpp)
add_library(vfreg::robot_safety ALIAS vfreg_robot_safety)
target_include_directories(vfreg_robot_safety PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_safety PUBLIC vfreg::robot_teleop vfreg::robot_rt vfreg::robot_hw
                      PRIVATE vfreg::warnings)
