#pragma once
// Algorithm 1, the master virtual-fixture law: per axis of the compliance frame {C}, a one-sided
// spring-damper with a force bias whose gains are picked by the sign of the position error.
// Real-time safe: no allocation, no throw.

#include "vfreg/robot/hw/master_arm.hpp"

namespace vfreg::robot {

// τ = R_c·g with e = R_cᵀ(p − p_c), v = R_cᵀ·ṗ and, for each i ∈ {x, y, z},
// g_i = a_i⁺ + k_i⁺ e_i + b_i⁺ v_i when e_i > 0, else a_i⁻ + k_i⁻ e_i + b_i⁻ v_i.
// Zero when the spec is disabled. p, ṗ and τ in the master base frame.
Vec3 vf_force(const ImpedanceSpec& spec, const Vec3& p, const Vec3& p_dot);

// The sum of several fixtures (surface following plus curve following, section 2.3).
template <class Range>
Vec3 vf_force_sum(const Range& specs, const Vec3& p, const Vec3& p_dot) {
  Vec3 f = Vec3::Zero();
  for (const ImpedanceSpec& s : specs) f += vf_force(s, p, p_dot);
  return f;
}

}  // namespace vfreg::robot
