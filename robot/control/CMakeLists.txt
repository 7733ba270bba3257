# vfreg_robot_control: Algorithm 1, the VF frames, eq. 1 projections, the slave MLCs (Figs. 4-5),
# PSM kinematics and resolved rates. Everything called from a control cycle is real-time safe.
add_library(vfreg_robot_control src/vf_law.cpp src/vf_frames.cpp src/psm_kinematics.cpp
                                src/resolved_rates.cpp src/psm_admittance.cpp src/psm_mlc.cpp
                                src/mtm_kinematics.cpp
                                src/cartesian_mlc.cpp src/fixture_spec.cpp)
add_library(vfreg::robot_control ALIAS vfreg_robot_control)
target_include_directories(vfreg_robot_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_robot_control PUBLIC vfreg::robot_hw vfreg::geometry
                                          PRIVATE vfreg::warnings)
