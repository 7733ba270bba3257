# The client library's channel: --server targets and round-robin balancing over replicas.
vfreg_add_test(channel_test SOURCES channel_test.cpp
               LIBS vfreg::client vfreg::service vfreg::phantom vfreg_test_support)
