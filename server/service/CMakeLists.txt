# vfreg_service: the gRPC services, the job scheduler, the PostgreSQL model store and the server
# class; vfreg-server runs it.
add_library(vfreg_service src/config.cpp src/scheduler.cpp src/call.cpp
                          src/registration_service.cpp src/fixtures_service.cpp src/server.cpp
                          src/postgres_store.cpp src/pg/connection.cpp src/pg/pool.cpp
                          src/pg/schema.cpp src/pg/listener.cpp)
add_library(vfreg::service ALIAS vfreg_service)
target_include_directories(vfreg_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_service
  PUBLIC vfreg::wire vfreg::fixture TBB::tbb gRPC::grpc++
  PRIVATE PostgreSQL::PostgreSQL gRPC::grpc++_reflection tomlplusplus::tomlplusplus spdlog::spdlog vfreg::warnings)
