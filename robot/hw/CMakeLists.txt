# vfreg_robot_hw: the CRTK-named interfaces every robot backend (sim or hardware) implements.
add_library(vfreg_robot_hw INTERFACE)
add_library(vfreg::robot_hw ALIAS vfreg_robot_hw)
target_include_directories(vfreg_robot_hw INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_hw INTERFACE Eigen3::Eigen)
