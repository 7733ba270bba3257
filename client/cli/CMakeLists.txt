# vfreg: the command line, in process (--local) or against a vfreg-server (--server).
add_executable(vfreg
  main.cpp
  cli_common.cpp
  fit_check_output.cpp
  progress_bar.cpp
  register_command.cpp
  model_command.cpp
  fixture_command.cpp
  phantom_command.cpp
  eval_command.cpp
  health_command.cpp
  local_backend.cpp
  remote_backend.cpp)
target_link_libraries(vfreg PRIVATE vfreg::client vfreg::engine_wire vfreg::fixture vfreg::registration vfreg::phantom vfreg::geometry CLI11::CLI11
                                    nlohmann_json::nlohmann_json vfreg::warnings)
