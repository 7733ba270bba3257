#pragma once
// A family of organ-patch phantoms for choosing and checking registration defaults on cases they
// were not tuned on. Each member draws, independently and from its seed: the organ's shape and
// extent, the exploration (raster lines 1–5 mm apart over a box, or random patches; a hole inside
// the explored area; an unexplored strip along one edge; 50–95 % coverage), where the VF curve
// runs (fully explored, across the hole, out past the explored edge), the deformation (a bend of
// 0–8 mm along a random axis, local pushes 10–25 mm wide, a twist), the rigid motion (5–30°,
// 5–20 mm), exploration noise 0.1–0.5 mm and 0–15 % outliers, how the model's points are sampled
// (even, random, the mesh's vertices) and whether the model and the scan carry normals. Every
// ground truth is kept: the true map, the deformed curve, which curve samples and model points lie
// in explored tissue. Members with odd seeds form the held-out half.

#include <cstdint>
#include <string>
#include <vector>

#include "vfreg/geometry/mesh.hpp"
#include "vfreg/geometry/transform.hpp"

namespace vfreg::phantom {

using geometry::Points;
using geometry::PointSet;
using geometry::Vec3;

enum class ExplorePattern { raster, patches };
enum class CurveRoute { explored, crosses_hole, runs_out };
enum class ModelSampling { even, random, vertices };

struct Push {
  double x = 0.0, y = 0.0;  // centre, model frame (mm)
  double width_mm = 15.0;   // 2σ of the Gaussian dent
  double depth_mm = 2.0;
};

struct MemberSpec {
  int index = 0;
  std::uint64_t seed = 1;
  bool held_out = false;
  // The organ: a dome, a ripple and a saddle over size_x × size_y (mm).
  double size_x_mm = 80.0, size_y_mm = 60.0;
  double dome_mm = 12.0, dome_sx_mm = 24.0, dome_sy_mm = 17.0;
  double ripple_mm = 4.0, ripple_px_mm = 6.0, ripple_py_mm = 7.0, ripple_phase = 0.0;
  double saddle = 0.007;  // z += saddle·x·y
  // The exploration, in the model's (x, y).
  ExplorePattern pattern = ExplorePattern::raster;
  double line_spacing_mm = 2.5;
  double box_x0 = -32, box_y0 = -22, box_x1 = 32, box_y1 = 22;  // raster: the explored box
  std::vector<Vec3> patches;   // patches: discs (x, y, radius)
  double hole_x = 0, hole_y = 0, hole_r_mm = 0;  // 0: no hole
  int strip_edge = -1;         // -1 none; 0..3: x0, x1, y0, y1 side of the explored area
  double strip_mm = 0.0;
  CurveRoute route = CurveRoute::explored;
  // The deformation, then the rigid motion.
  double bend_mm = 3.0;
  double bend_axis_deg = 0.0;  // in the model's XY
  double bend_centre_mm = 0.0; // where the crease lies along that axis (the family keeps it at 0)
  std::vector<Push> pushes;
  double twist_deg = 0.0;      // about the model's x axis, end to end
  double rotation_deg = 15.0, translation_mm = 10.0;
  Vec3 rotation_axis = Vec3(0.3, -0.2, 1.0), translation_dir = Vec3(0.8, -0.5, 0.33);
  // Measurement.
  double noise_mm = 0.3, outlier_fraction = 0.05, normal_noise_deg = 3.0;
  ModelSampling sampling = ModelSampling::even;
  bool model_normals = true, scan_normals = true;

  std::string describe() const;  // one line: the values that vary
};

struct Member {
  MemberSpec spec;
  geometry::TriangleMesh model;  // the a-priori mesh, model frame (mm); irregular for `random`
  PointSet model_points;         // a point-set model as sampled (normals only if model_normals)
  Points curve_model;            // the planned VF curve on the model, dense (0.1 mm)
  geometry::Similarity laser_from_model;
  PointSet laser_scan;           // the undeformed surface in the digitizer's frame
  Points curve_digitized;        // the curve digitized in that frame
  PointSet scan;                 // the exploration, robot frame (normals only if scan_normals)
  Eigen::Index scan_inliers = 0; // rows on the surface; outliers follow
  Points curve_truth;            // the deformed curve, dense
  std::vector<char> curve_explored;  // per curve_truth sample: over explored tissue
  double coverage = 0.0;             // explored share of the organ's area
  double curve_explored_share = 0.0;

  Vec3 deform(const Vec3& model_point) const;  // the true map, model → robot frame
  Points deform(const Points& model_points) const;
  geometry::TriangleMesh deformed_mesh() const;  // the model mesh moved by the true map (normals)
  bool explored(double x, double y) const;     // the coverage mask, model (x, y)
  double height(double x, double y) const;     // the undeformed surface
};

// `count` members (at least 2), seeds first_seed, first_seed + 1, …; odd seeds are held out.
std::vector<MemberSpec> family_specs(int count = 24, std::uint64_t first_seed = 1);
// Throws std::invalid_argument for a spec whose exploration leaves fewer than 100 points.
Member make_member(const MemberSpec& spec);

const char* to_string(ExplorePattern p);
const char* to_string(CurveRoute r);
const char* to_string(ModelSampling s);

}  // namespace vfreg::phantom
