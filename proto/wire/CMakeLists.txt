# vfreg_wire: conversions between the wire messages and vfreg's types, with full validation.
add_library(vfreg_wire src/convert.cpp)
add_library(vfreg::wire ALIAS vfreg_wire)
target_include_directories(vfreg_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_wire PUBLIC vfreg::proto vfreg::fixture vfreg::registration
                                        vfreg::geometry PRIVATE vfreg::warnings)
