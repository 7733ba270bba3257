# The robot side: laws, kinematics, estimation, planning, simulators, closed loops (label: robot).
set(robot_libs vfreg::robot_sim vfreg::robot_control vfreg::robot_estimation
               vfreg::robot_planning vfreg::robot_hw vfreg::geometry vfreg::phantom)
vfreg_add_test(robot_control_test SOURCES control_test.cpp kinematics_test.cpp LIBS ${robot_libs}
               LABELS robot)
vfreg_add_test(robot_estimation_planning_test SOURCES estimation_planning_test.cpp
               LIBS ${robot_libs} LABELS robot)
vfreg_add_test(robot_sim_test SOURCES sim_test.cpp LIBS ${robot_libs} LABELS robot)
vfreg_add_test(robot_closed_loop_test SOURCES closed_loop_test.cpp
               LIBS ${robot_libs} vfreg_test_support LABELS robot)
vfreg_add_test(robot_rt_test SOURCES rt_test.cpp
               LIBS vfreg::robot_rt vfreg::robot_model vfreg::geometry LABELS robot)
vfreg_add_test(robot_teleop_test SOURCES teleop_test.cpp
               LIBS vfreg::robot_teleop vfreg::geometry LABELS robot)
vfreg_add_test(robot_safety_test SOURCES safety_test.cpp fixture_check_test.cpp
               LIBS vfreg::robot_safety vfreg::robot_sim vfreg::geometry vfreg_test_support
               LABELS robot)
vfreg_add_test(robot_process_test SOURCES robot_process_test.cpp
               LIBS vfreg_robot_app vfreg::client nlohmann_json::nlohmann_json vfreg_test_support
               LABELS robot)
target_compile_definitions(robot_process_test PRIVATE VFREG_ROBOT="$<TARGET_FILE:vfreg-robot>"
                                                      VFREG_SERVER="$<TARGET_FILE:vfreg-server>"
                                                      VFREG_CYCLE_HOOKS=$<BOOL:${VFREG_CYCLE_HOOKS}>)
add_dependencies(robot_process_test vfreg-robot vfreg-server)
if(VFREG_CYCLE_HOOKS)
  target_link_libraries(robot_rt_test PRIVATE vfreg::robot_rt_hooks)
endif()
vfreg_add_test(robot_server_link_test
               SOURCES server_link_test.cpp server_link_scripted_test.cpp turned_down_test.cpp
               LIBS vfreg_robot_app vfreg::client vfreg::phantom vfreg_test_support LABELS robot)
target_compile_definitions(robot_server_link_test PRIVATE VFREG_SERVER="$<TARGET_FILE:vfreg-server>")
add_dependencies(robot_server_link_test vfreg-server)
vfreg_add_test(robot_ati_test SOURCES ati_test.cpp LIBS vfreg::robot_ati LABELS robot PREFIX ati.)
vfreg_add_test(robot_dvrk_test SOURCES dvrk_test.cpp
               LIBS vfreg::robot_dvrk vfreg::robot_net nlohmann_json::nlohmann_json vfreg_test_support
               LABELS robot PREFIX dvrk.)
vfreg_add_test(robot_stage_test SOURCES stage_test.cpp
               LIBS vfreg_stage_server vfreg::robot_cartesian vfreg_test_support LABELS robot PREFIX stage.)
# The process against fakes (dvrk) and against vfreg-stage-sim (stage), on loopback.
vfreg_add_test(robot_dvrk_loop_test SOURCES dvrk_loop_test.cpp
               LIBS vfreg::robot_dvrk vfreg::robot_ati vfreg::robot_net nlohmann_json::nlohmann_json
               vfreg_test_support LABELS robot PREFIX dvrk. SERIAL)
vfreg_add_test(robot_stage_loop_test SOURCES stage_loop_test.cpp
               LIBS vfreg::robot_net vfreg::robot_control nlohmann_json::nlohmann_json vfreg_test_support
               LABELS robot PREFIX stage. SERIAL)
foreach(t robot_dvrk_loop_test robot_stage_loop_test)
  target_compile_definitions(${t} PRIVATE VFREG_ROBOT="$<TARGET_FILE:vfreg-robot>"
                                          VFREG_STAGE_SIM="$<TARGET_FILE:vfreg-stage-sim>"
                                          VFREG_CYCLE_HOOKS=$<BOOL:${VFREG_CYCLE_HOOKS}>)
  add_dependencies(${t} vfreg-robot vfreg-stage-sim)
endforeach()
vfreg_add_test(robot_shipped_configs_test SOURCES shipped_configs_test.cpp
               LIBS vfreg_robot_app nlohmann_json::nlohmann_json LABELS robot PREFIX dvrk.)
target_compile_definitions(robot_shipped_configs_test PRIVATE VFREG_SHARE_DIR="${PROJECT_SOURCE_DIR}/share")
# A bad fixture version from a (fake, in-test) gRPC Fixtures service changes nothing.
vfreg_add_test(robot_fixture_refusal_test SOURCES fixture_refusal_test.cpp
               LIBS vfreg::proto vfreg::wire_geometry vfreg::geometry vfreg_test_support LABELS robot)
target_compile_definitions(robot_fixture_refusal_test PRIVATE VFREG_ROBOT="$<TARGET_FILE:vfreg-robot>")
add_dependencies(robot_fixture_refusal_test vfreg-robot)
# A suspect version (its fit check) from a scripted Fixtures service is not rendered.
vfreg_add_test(robot_fixture_suspect_test SOURCES fixture_suspect_test.cpp
               LIBS vfreg::proto vfreg::wire_geometry vfreg::geometry vfreg_test_support LABELS robot)
target_compile_definitions(robot_fixture_suspect_test PRIVATE VFREG_ROBOT="$<TARGET_FILE:vfreg-robot>")
add_dependencies(robot_fixture_suspect_test vfreg-robot)
# The scan's speed governor, alone and driving ScanController's raster.
vfreg_add_test(robot_scan_governor_test SOURCES scan_governor_test.cpp
               LIBS vfreg::robot_teleop vfreg::geometry vfreg_test_support LABELS robot)
# The adaptive exploration's planner: its region, the surface below, the gain model, the next
# touch and the stop rule (issue 29 items 2-3).
vfreg_add_test(robot_explore_planning_test
               SOURCES explore_region_test.cpp surface_below_test.cpp touch_gain_test.cpp
                       next_touch_test.cpp explore_stop_test.cpp
               LIBS vfreg::robot_planning vfreg::robot_model vfreg::geometry LABELS robot)
