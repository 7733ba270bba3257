// The E-step tile kernel for the avx2 instruction set (flags set in CMakeLists.txt).
#define VFREG_KERNEL_NS avx2
#define VFREG_KERNEL_NAME "avx2"
#define VFREG_LANES 4
#include "estep_kernel.inc"
