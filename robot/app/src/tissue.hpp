#pragma once
// The tissue a run works on and where it lies: the deformed phantom (or a mesh file, mm) with
// its true curve, and its default placement in the slave's task frame. Shared by vfreg-robot and
// vfreg-stage-sim, so that the stage simulator puts the tissue where the robot expects it.

#include <array>
#include <stdexcept>
#include <string>

#include "vfreg/geometry/mesh.hpp"
#include "vfreg/robot/hw/types.hpp"
#include "vfreg/robot/model/fixture_geometry.hpp"

namespace vfreg::robot::app {

struct InputError : std::runtime_error {  // a bad input file: exit 3
  using std::runtime_error::runtime_error;
};

struct Tissue {
  geometry::TriangleMesh mesh_mm;  // the deformed tissue the simulator touches (its own frame)
  geometry::Points curve_mm;       // the true path on it (empty when unknown)
};

// `phantom` empty: the generated phantom (deformed) and its curve. Throws InputError.
Tissue load_tissue(const std::string& phantom, const std::string& true_curve);

// Default placement: the tissue's XY centre under the tool, its top a clearance below the probe,
// turned by yaw_deg about z and moved by offset_mm.
Placement place(const Tissue& t, const std::array<double, 3>& offset_mm, double yaw_deg,
                double probe_radius_m);

}  // namespace vfreg::robot::app
