# vfreg_registration: CPD rigid / affine / nonrigid, the E-step kernels and the M-step solvers.
add_library(vfreg_registration
  src/estep.cpp
  src/estep_dispatch.cpp
  src/estep_kernel_generic.cpp
  src/estep_kernel_avx2.cpp
  src/estep_kernel_avx512.cpp
  src/kernel.cpp
  src/transform.cpp
  src/em.cpp
  src/procrustes.cpp
  src/rigid.cpp
  src/nonrigid.cpp
  src/deformable.cpp
  src/moved_normals.cpp
  src/by_mode.cpp
  src/motion_field_dense.cpp
  src/motion_field_lowrank.cpp
  src/motion_field_sparse.cpp
  src/tall_products.cpp
  src/fit_check.cpp
  src/global_start.cpp
  src/surface_score.cpp
  src/fpfh.cpp
  src/feature_ransac.cpp)
add_library(vfreg::registration ALIAS vfreg_registration)
target_include_directories(vfreg_registration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_registration
  PUBLIC vfreg::api vfreg::geometry Eigen3::Eigen
  PRIVATE TBB::tbb CHOLMOD::CHOLMOD vfreg::warnings)

# One E-step kernel per instruction set, chosen at run time by the CPU (estep_dispatch.cpp).
# Contraction to FMA is what these kernels are written for.
set_source_files_properties(src/estep_kernel_generic.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
set_source_files_properties(src/estep_kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast")
set_source_files_properties(src/estep_kernel_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma;-ffp-contract=fast")
