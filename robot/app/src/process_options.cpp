#include "process_options.hpp"

#include <spdlog/spdlog.h>

#include "backend.hpp"
#include "scan_region.hpp"
#include "vfreg/geometry/io/io.hpp"

namespace vfreg::robot::app {
namespace {

// The raster's waypoints (Fig. 12a) in the tissue's frame, mm, at the height of its top.
void write_plan(const std::string& path, const RasterPlan& plan, const Placement& p,
                const Tissue& t) {
  const double top = p.to_task(t.mesh_mm.vertices).col(2).maxCoeff();
  geometry::Points task(plan.P_xy.rows(), 3);
  task.leftCols(2) = plan.P_xy;
  task.col(2).setConstant(top);
  try {
    geometry::write_curve(path, p.to_file(task));
  } catch (const std::exception& e) {
    throw InputError(e.what());
  }
}

RasterPlan plan_scan(const Tissue& t, const Placement& p, const RobotConfig& c) {
  geometry::Points refs;
  if (c.scan_region_mm[2] > c.scan_region_mm[0]) {
    const double x0 = c.scan_region_mm[0], y0 = c.scan_region_mm[1], x1 = c.scan_region_mm[2],
                 y1 = c.scan_region_mm[3];
    const double z = t.mesh_mm.vertices.col(2).maxCoeff();
    refs.resize(4, 3);
    refs << x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z;
  } else {  // default: the tissue's footprint less the margin
    refs = footprint_inside(t.mesh_mm, c.scan_margin_mm);
    if (refs.rows() < 3) throw ConfigError("scan_margin: leaves no region to scan");
  }
  RasterOptions ro;
  ro.line_spacing_m = c.scan_spacing_mm * 1e-3;
  ro.speed_m_s = c.scan_speed_mm_s * 1e-3;
  RasterPlan plan = plan_raster(p.to_task(refs), ro);
  spdlog::info("scan plan: {} lines, {:.0f} mm at {} mm/s ({:.0f} s)", (plan.P_xy.rows() - 1) / 2,
               plan.duration() * ro.speed_m_s * 1e3, c.scan_speed_mm_s, plan.duration());
  if (!c.out_plan.empty()) write_plan(c.out_plan, plan, p, t);
  return plan;
}

}  // namespace

Mat3 registration(const RobotConfig& c) {  // roll, pitch, yaw (deg) about x, y, z: z·y·x
  const double d = M_PI / 180.0;
  return (Eigen::AngleAxisd(c.registration_rpy_deg[2] * d, Vec3::UnitZ()) *
          Eigen::AngleAxisd(c.registration_rpy_deg[1] * d, Vec3::UnitY()) *
          Eigen::AngleAxisd(c.registration_rpy_deg[0] * d, Vec3::UnitX()))
      .toRotationMatrix();
}

ProcessOptions process_options(const RobotConfig& c, const Tissue& tissue,
                               const Placement& placement) {
  ProcessOptions po;
  po.psm = c.slave == "psm";
  po.realtime = c.realtime;
  po.clock = *rt::parse_clock(c.clock);  // validated
  po.rt_cpu = c.rt_cpu;
  po.stale_cycles = c.stale_cycles;
  po.contact.stiffness_N_m = c.tissue_stiffness_N_m;
  po.tissue_task_m = tissue.mesh_mm;
  po.tissue_task_m.vertices = placement.to_task(tissue.mesh_mm.vertices);
  po.tissue_top_z_m = po.tissue_task_m.vertices.col(2).maxCoeff();
  po.teleop.scale = c.scale;
  po.teleop.R_task_master = registration(c);
  po.teleop.force_N = c.force_N;
  po.teleop.render_vf = c.vf;
  po.teleop.fixture.probe_radius_m = po.contact.probe_radius_m;
  po.psm_kinematics = psm_tool(c);
  po.safety.force_limit_N = c.force_limit_N;
  po.safety.master_force_limit_N = c.master_force_limit_N;
  po.safe_stop.timeout_s = c.safe_stop_timeout_s;
  po.scan.force_N = c.force_N;
  po.scan.stiffness_N_m = c.stiffness_N_m;
  po.scan.floor_z_m = po.tissue_task_m.vertices.col(2).minCoeff() - 0.003;
  po.scan.governor.enabled = c.governor.on;
  po.scan.governor.force_tolerance_N = c.governor.force_N;
  po.scan.governor.tracking_tolerance_m = c.governor.tracking_mm * 1e-3;
  po.scan.governor.min_fraction = c.governor.min_speed;
  po.scan.governor.dead_band = c.governor.dead_band;
  po.scan.arrive_m = c.governor.arrive_mm * 1e-3;
  po.scan.governor.slow_down_rate_1_s = c.governor.slow_down_rate_1_s;
  po.scan.governor.speed_up_rate_1_s = c.governor.speed_up_rate_1_s;
  if (c.scenario == "explore" || c.scenario == "full") po.plan = plan_scan(tissue, placement, c);
  return po;
}

}  // namespace vfreg::robot::app
