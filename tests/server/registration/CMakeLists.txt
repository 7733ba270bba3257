vfreg_add_test(registration_test
  SOURCES estep_test.cpp reference_agreement_test.cpp recovery_test.cpp api_test.cpp em_features_test.cpp
          tall_products_test.cpp plane_rigid_test.cpp global_start_test.cpp fit_check_test.cpp
  LIBS vfreg::registration vfreg::phantom TBB::tbb)
# tall_products_test and plane_rigid_test check internal helpers of the solvers.
target_include_directories(registration_test PRIVATE ${PROJECT_SOURCE_DIR}/server/registration/src)

vfreg_add_test(deformable_test SOURCES deformable_test.cpp LIBS vfreg::registration vfreg::phantom)
