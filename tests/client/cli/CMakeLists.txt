vfreg_add_test(cli_test SOURCES cli_test.cpp LIBS vfreg::geometry nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE VFREG_CLI="$<TARGET_FILE:vfreg>")
add_dependencies(cli_test vfreg)
