# vfreg_robot_net: the UDP endpoints the hardware backends share (dVRK streamer, Net F/T, stage).
add_library(vfreg_robot_net STATIC src/udp.cpp src/sequence.cpp src/stream_meter.cpp src/period_estimate.cpp)
add_library(vfreg::robot_net ALIAS vfreg_robot_net)
target_include_directories(vfreg_robot_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_net PRIVATE vfreg::warnings)
