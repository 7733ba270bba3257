# vfreg_robot_sim: simulators behind the robot interfaces (PSM, MTM, Cartesian stage, F/T sensor),
# the deformable phantom contact, and an operator model.
add_library(vfreg_robot_sim src/contact.cpp src/ft_sensor_sim.cpp src/psm_sim.cpp src/mtm_sim.cpp
                            src/stage_sim.cpp src/operator_model.cpp)
add_library(vfreg::robot_sim ALIAS vfreg_robot_sim)
target_include_directories(vfreg_robot_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_sim PUBLIC vfreg::robot_control vfreg::robot_hw vfreg::geometry
                                             vfreg::phantom PRIVATE vfreg::warnings)
