# The gRPC service: scheduler, configuration, wire conversions, and the real server in process.
vfreg_add_test(service_test SOURCES config_test.cpp wire_test.cpp
               LIBS vfreg::service vfreg::wire vfreg::phantom)
# The concurrent parts (label `concurrency`: the thread-sanitizer preset runs these and the robot's).
vfreg_add_test(scheduler_test SOURCES scheduler_test.cpp LIBS vfreg::service LABELS concurrency)
vfreg_add_test(watch_test SOURCES watch_test.cpp
               LIBS vfreg::service vfreg::client vfreg::phantom vfreg_test_support LABELS concurrency)
vfreg_add_test(server_test SOURCES server_test.cpp undecodable_request_test.cpp
                                      request_options_test.cpp progress_runs_test.cpp
                                      streamed_job_test.cpp
               LIBS vfreg::service vfreg::client vfreg::wire vfreg::phantom
                    vfreg_test_support spdlog::spdlog)
# streamed_job_test drives the service's own run_streamed.
target_include_directories(server_test PRIVATE ${PROJECT_SOURCE_DIR}/server/service/src)
# Updates while scanning (issue 29): provisional versions through the real server.
vfreg_add_test(provisional_test SOURCES provisional_test.cpp
               LIBS vfreg::service vfreg::client vfreg::fixture_link vfreg::phantom
                    vfreg_test_support)
vfreg_add_test(security_test SOURCES security_test.cpp
               LIBS vfreg::service vfreg::client vfreg::phantom vfreg_test_support)
vfreg_add_test(crash_test SOURCES crash_test.cpp
               LIBS vfreg::client vfreg::service vfreg::phantom vfreg_test_support)
target_compile_definitions(crash_test PRIVATE VFREG_SERVER="$<TARGET_FILE:vfreg-server>")
add_dependencies(crash_test vfreg-server)
# The model-store contract on both stores, and the shared store's own (a real PostgreSQL server;
# label `postgres`: the thread-sanitizer preset runs it). Replicas as real server processes
# (label `replicas`).
vfreg_add_test(store_test SOURCES store_test.cpp
               LIBS vfreg::service vfreg::client vfreg::phantom vfreg_test_support POSTGRES
               LABELS postgres SERIAL)  # alone: under TSan they starve the robot loops into overruns
vfreg_add_test(replica_test SOURCES replica_test.cpp
               LIBS vfreg::client vfreg::fixture_link vfreg::service vfreg::phantom vfreg_test_support
                    POSTGRES LABELS replicas)
target_compile_definitions(replica_test PRIVATE VFREG_SERVER="$<TARGET_FILE:vfreg-server>")
add_dependencies(replica_test vfreg-server)
