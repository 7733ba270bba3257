# The end-to-end demo's short run through ctest (label `demo`), and its report's statistics: needs
# the three programs and the Debian python3 with numpy, scipy and matplotlib (scripts/setup
# installs them).
find_program(VFREG_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(VFREG_PYTHON NAMES python3)
vfreg_add_test(demo_test SOURCES demo_test.cpp demo_analysis_test.cpp
               LIBS nlohmann_json::nlohmann_json vfreg_test_support LABELS demo TIMEOUT 600)
target_compile_definitions(demo_test PRIVATE VFREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VFREG_PYTHON="${VFREG_PYTHON}"
                                             VFREG_CLI="$<TARGET_FILE:vfreg>"
                                             VFREG_SERVER="$<TARGET_FILE:vfreg-server>"
                                             VFREG_ROBOT="$<TARGET_FILE:vfreg-robot>")
add_dependencies(demo_test vfreg vfreg-server vfreg-robot)
