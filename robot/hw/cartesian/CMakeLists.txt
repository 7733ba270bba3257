# vfreg_robot_cartesian: the Cartesian stage backend over vfreg's stage protocol (UDP, version 1,
# docs/stage-protocol.md); vfreg-stage-sim serves the same protocol in front of the simulator.
find_package(Threads REQUIRED)
add_library(vfreg_robot_cartesian STATIC src/stage_protocol.cpp src/stage_client.cpp)
add_library(vfreg::robot_cartesian ALIAS vfreg_robot_cartesian)
target_include_directories(vfreg_robot_cartesian PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_cartesian PUBLIC vfreg::robot_hw vfreg::robot_rt vfreg::robot_net
                      PRIVATE Threads::Threads vfreg::warnings)
