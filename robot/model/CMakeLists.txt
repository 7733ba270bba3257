# vfreg_robot_model: immutable fixture snapshots and their real-time-safe hand-over.
add_library(vfreg_robot_model src/fixture_geometry.cpp src/fixture_slot.cpp)
add_library(vfreg::robot_model ALIAS vfreg_robot_model)
target_include_directories(vfreg_robot_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_model PUBLIC vfreg::geometry PRIVATE vfreg::warnings)
