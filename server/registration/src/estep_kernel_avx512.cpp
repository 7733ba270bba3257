// The E-step tile kernel for the avx512 instruction set (flags set in CMakeLists.txt).
#define VFREG_KERNEL_NS avx512
#define VFREG_KERNEL_NAME "avx512"
#define VFREG_LANES 8
#include "estep_kernel.inc"
