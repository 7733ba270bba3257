# vfreg_client: a typed C++ client of vfreg-server.
add_library(vfreg_client src/client.cpp)
add_library(vfreg::client ALIAS vfreg_client)
target_include_directories(vfreg_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_client PUBLIC vfreg::fixture vfreg::registration gRPC::grpc++
                                   PRIVATE vfreg::wire vfreg::warnings)
