# vfreg_robot_dvrk: the dVRK backend — PSM and MTM behind a console's sawSocketStreamer (JSON over
# UDP). No ROS, no cisst: the wire format is written here from the streamer's and cisst's sources.
find_package(Threads REQUIRED)
add_library(vfreg_robot_dvrk STATIC src/streamer_json.cpp src/streamer_link.cpp
                                    src/streamed_arm.cpp src/psm_arm.cpp src/mtm_arm.cpp)
add_library(vfreg::robot_dvrk ALIAS vfreg_robot_dvrk)
target_include_directories(vfreg_robot_dvrk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_dvrk
  PUBLIC vfreg::robot_hw vfreg::robot_rt vfreg::robot_net vfreg::robot_control
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads vfreg::warnings)
