# vfreg_robot_tissue: the tissue a run works on and where it lies (vfreg-robot and the stage sim).
add_library(vfreg_robot_tissue STATIC src/tissue.cpp)
target_include_directories(vfreg_robot_tissue PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vfreg_robot_tissue PUBLIC vfreg::robot_model vfreg::robot_hw vfreg::phantom vfreg::geometry
                      PRIVATE vfreg::warnings)
# vfreg-robot: the robot process. Links geometry, the robot libraries, gRPC and the thin fixture
# link — never the registration engine, the fixture pipeline, TBB or CHOLMOD (tested).
add_library(vfreg_robot_app STATIC src/config.cpp src/robot_process.cpp src/recording.cpp
                                   src/metrics.cpp src/server_link.cpp src/turned_down.cpp src/scenario.cpp src/scenario_steps.cpp src/adaptive_explore.cpp
                                   src/process_options.cpp src/stats_report.cpp src/loop_output.cpp
                                   src/scan_region.cpp src/console.cpp
                                   src/backend.cpp)
target_include_directories(vfreg_robot_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vfreg_robot_app
  PUBLIC vfreg_robot_tissue vfreg::robot_teleop vfreg::robot_safety vfreg::robot_rt vfreg::robot_sim vfreg::robot_model vfreg::phantom
         vfreg::robot_dvrk vfreg::robot_ati vfreg::robot_cartesian
         vfreg::fixture_link vfreg::api vfreg::geometry vfreg::config
         nlohmann_json::nlohmann_json
  PRIVATE spdlog::spdlog vfreg::warnings)
add_executable(vfreg-robot src/main.cpp)
target_link_libraries(vfreg-robot PRIVATE vfreg_robot_app CLI11::CLI11 spdlog::spdlog vfreg::warnings)
if(VFREG_CYCLE_HOOKS)
  target_link_libraries(vfreg-robot PRIVATE vfreg::robot_rt_hooks)
endif()
# vfreg_stage_server: the simulated stage and tissue behind vfreg's stage protocol — a simulator,
# so not part of vfreg-robot; vfreg-stage-sim serves it on a real socket.
add_library(vfreg_stage_server STATIC src/stage_server.cpp)
target_include_directories(vfreg_stage_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vfreg_stage_server PUBLIC vfreg_robot_tissue vfreg::robot_sim vfreg::robot_cartesian
                      vfreg::robot_net vfreg::robot_rt PRIVATE vfreg::warnings)
add_executable(vfreg-stage-sim src/stage_sim_main.cpp)
target_link_libraries(vfreg-stage-sim PRIVATE vfreg_stage_server CLI11::CLI11 vfreg::warnings)
