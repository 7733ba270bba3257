# vfreg_robot_estimation: contact and surface normal estimation (section 3.1).
add_library(vfreg_robot_estimation src/contact_estimator.cpp)
add_library(vfreg::robot_estimation ALIAS vfreg_robot_estimation)
target_include_directories(vfreg_robot_estimation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_estimation PUBLIC vfreg::robot_hw PRIVATE vfreg::warnings)
