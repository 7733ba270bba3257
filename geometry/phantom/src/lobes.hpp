#pragma once
// Internal to vfreg_phantom: the second family's organ shape, its deformation and how a member's
// are drawn (family.hpp, FamilyKind::lobes).

#include <random>

#include "vfreg/phantom/family.hpp"

namespace vfreg::phantom::detail {

// The undeformed organ's height at (x, y): the lobes over the curl.
double lobes_height(const LobesSpec& s, double x, double y);

// The deformation of a model point, before the rigid motion: presses and stretch in the model's
// frame, then the fold.
Vec3 lobes_deform(const LobesSpec& s, const Vec3& p);

// The organ's lobes and curl over size_x × size_y, and, where `deformed`, a fold, presses and a
// stretch (each drawn apart from the others).
LobesSpec draw_lobes(double size_x_mm, double size_y_mm, bool deformed, std::mt19937_64& rng);

}  // namespace vfreg::phantom::detail
