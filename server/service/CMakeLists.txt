# vfreg_service: the gRPC services, the job scheduler and the server class; vfreg-server runs it.
add_library(vfreg_service src/config.cpp src/scheduler.cpp src/call.cpp
                          src/registration_service.cpp src/fixtures_service.cpp src/server.cpp)
add_library(vfreg::service ALIAS vfreg_service)
target_include_directories(vfreg_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_service
  PUBLIC vfreg::wire vfreg::fixture TBB::tbb gRPC::grpc++
  PRIVATE gRPC::grpc++_reflection tomlplusplus::tomlplusplus spdlog::spdlog vfreg::warnings)
