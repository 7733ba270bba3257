# vfreg_robot_ati: the ATI Net F/T backend (RDT over UDP). No ROS, no vendor library.
find_package(Threads REQUIRED)
add_library(vfreg_robot_ati STATIC src/rdt.cpp src/net_ft.cpp)
add_library(vfreg::robot_ati ALIAS vfreg_robot_ati)
target_include_directories(vfreg_robot_ati PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_ati PUBLIC vfreg::robot_hw vfreg::robot_rt vfreg::robot_net PRIVATE Threads::Threads
                      vfreg::warnings)
