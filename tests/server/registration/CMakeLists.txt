vfreg_add_test(registration_test
  SOURCES estep_test.cpp reference_agreement_test.cpp recovery_test.cpp api_test.cpp em_features_test.cpp
  LIBS vfreg::registration vfreg::phantom TBB::tbb)

vfreg_add_test(deformable_test SOURCES deformable_test.cpp LIBS vfreg::registration vfreg::phantom)
