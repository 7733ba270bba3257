vfreg_add_test(registration_test
  SOURCES estep_test.cpp reference_agreement_test.cpp recovery_test.cpp api_test.cpp
  LIBS vfreg::registration TBB::tbb)
