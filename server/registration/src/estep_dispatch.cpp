#include "estep_kernels.hpp"

namespace vfreg::registration::detail {

const KernelSet& kernels() {
  static const KernelSet& chosen = []() -> const KernelSet& {
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return avx512::kernel_set();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return avx2::kernel_set();
    return generic::kernel_set();
  }();
  return chosen;
}

}  // namespace vfreg::registration::detail
