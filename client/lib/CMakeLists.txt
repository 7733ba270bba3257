# vfreg_client_channel: the connection every client shares (options, errors, call patterns, the one
# WatchFixture reconnect loop).
# vfreg_fixture_link: the robot's thin link (the wire's geometry and plain types; vfreg-robot links
# it).
# vfreg_client: the full typed client of vfreg-server (the CLI's --server backend, scan tools).
# None of them links the engine: they speak vfreg::api, geometry and the wire.
add_library(vfreg_client_channel src/channel.cpp src/fixture_watch.cpp)
add_library(vfreg::client_channel ALIAS vfreg_client_channel)
target_include_directories(vfreg_client_channel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_client_channel PUBLIC vfreg::proto gRPC::grpc++ PRIVATE vfreg::warnings)

add_library(vfreg_fixture_link src/fixture_link.cpp src/fixture_decode.cpp)
add_library(vfreg::fixture_link ALIAS vfreg_fixture_link)
target_link_libraries(vfreg_fixture_link PUBLIC vfreg::client_channel vfreg::api vfreg::geometry
                                         vfreg::wire_geometry  # UndecodableVersion is a WireError
                                         PRIVATE vfreg::wire vfreg::warnings)

add_library(vfreg_client src/client.cpp)
add_library(vfreg::client ALIAS vfreg_client)
target_link_libraries(vfreg_client PUBLIC vfreg::client_channel vfreg::api vfreg::geometry
                                   PRIVATE vfreg::fixture_link vfreg::wire vfreg::warnings)
