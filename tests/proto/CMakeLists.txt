vfreg_add_test(proto_test SOURCES geometry_proto_test.cpp LIBS vfreg::proto)
