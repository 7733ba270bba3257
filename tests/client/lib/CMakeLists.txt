# The client library's channel: --server targets and round-robin balancing over replicas.
vfreg_add_test(channel_test SOURCES channel_test.cpp
               LIBS vfreg::client vfreg::service vfreg::phantom vfreg_test_support)
# The one WatchFixture reconnect loop, against an in-test Fixtures service.
vfreg_add_test(fixture_watch_test SOURCES fixture_watch_test.cpp
               LIBS vfreg::client_channel vfreg_test_support LABELS concurrency)
# The fit check as both clients decode it, against an in-test server (an unknown verdict included).
vfreg_add_test(fit_check_decode_test SOURCES fit_check_decode_test.cpp
               LIBS vfreg::client vfreg::fixture_link vfreg::wire)
# What a program that links only the client carries (ldd): a bare one and the example scan tool.
add_executable(client_only client_only.cpp)
target_link_libraries(client_only PRIVATE vfreg::client vfreg::warnings)
vfreg_add_test(links_test SOURCES links_test.cpp LIBS vfreg_test_support)
target_compile_definitions(links_test PRIVATE VFREG_CLIENT_ONLY="$<TARGET_FILE:client_only>"
                                              VFREG_SCAN_TOOL="$<TARGET_FILE:scan_tool>")
add_dependencies(links_test client_only scan_tool)
