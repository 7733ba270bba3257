// The E-step tile kernel for the generic instruction set (flags set in CMakeLists.txt).
#define VFREG_KERNEL_NS generic
#define VFREG_KERNEL_NAME "generic"
#define VFREG_LANES 2
#include "estep_kernel.inc"
