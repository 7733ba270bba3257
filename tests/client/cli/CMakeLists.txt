vfreg_add_test(cli_test SOURCES cli_test.cpp
               LIBS vfreg::geometry vfreg::phantom nlohmann_json::nlohmann_json vfreg_test_support)
target_compile_definitions(cli_test PRIVATE VFREG_CLI="$<TARGET_FILE:vfreg>")
add_dependencies(cli_test vfreg)
vfreg_add_test(cli_server_test SOURCES cli_server_test.cpp
               LIBS vfreg::geometry nlohmann_json::nlohmann_json vfreg_test_support)
target_compile_definitions(cli_server_test PRIVATE VFREG_CLI="$<TARGET_FILE:vfreg>"
                                                   VFREG_SERVER="$<TARGET_FILE:vfreg-server>")
add_dependencies(cli_server_test vfreg vfreg-server)
