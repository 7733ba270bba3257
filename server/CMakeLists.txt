# The server side: the CPD engine, the fixture pipeline, the gRPC service and vfreg-server.
add_subdirectory(registration)
add_subdirectory(fixture)
add_subdirectory(service)
add_executable(vfreg-server main.cc)
target_link_libraries(vfreg-server PRIVATE vfreg::service CLI11::CLI11 vfreg::warnings)
