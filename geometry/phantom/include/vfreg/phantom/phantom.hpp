#pragma once
// The synthetic organ phantom and its simulated scans (paper section 4, Figs. 14–16), with every
// ground truth known: an 80 × 60 mm silicone-like surface with a planned VF curve on it, a laser
// scan and a digitized curve of the undeformed phantom (in the digitizer's frame), and a robot
// exploration of the phantom after it moved and bent. Seeded: the same options give the same data.

#include <cstdint>

#include "vfreg/geometry/mesh.hpp"
#include "vfreg/geometry/transform.hpp"

namespace vfreg::phantom {

using geometry::Points;
using geometry::PointSet;
using geometry::Vec3;

struct PhantomOptions {
  std::uint64_t seed = 1;
  double size_x_mm = 80.0;  // phantom extent
  double size_y_mm = 60.0;
  double cell_mm = 1.0;  // a-priori mesh resolution
  // The true motion of the tissue: a smooth bend of a few mm, then a rigid displacement.
  double bend_mm = 3.0;          // droop of the ends, shear and a local push, each of this order
  double rotation_deg = 15.0;    // about a tilted axis
  double translation_mm = 10.0;  // length of the rigid shift
  // Laser scan and digitized curve of the undeformed phantom (Faro arm in the paper).
  Eigen::Index laser_points = 20000;
  double laser_noise_mm = 0.1;
  double digitizer_noise_mm = 0.1;
  double digitized_spacing_mm = 2.0;
  // Robot exploration of the deformed phantom: raster lines along x (Fig. 12a).
  double explore_x_mm = 64.0;  // explored extent, centred (partial coverage)
  double explore_y_mm = 44.0;
  double line_spacing_mm = 2.5;    // between raster lines
  double sample_spacing_mm = 0.5;  // along a line
  int skipped_lines = 3;           // consecutive lines never touched (a strip-shaped hole)
  double exploration_noise_mm = 0.3;
  double normal_noise_deg = 3.0;   // error of the force-based contact normal estimate
  double outlier_fraction = 0.05;  // share of extra points uniform in the explored box
};

struct Phantom {
  PhantomOptions options;
  geometry::TriangleMesh model;  // the a-priori mesh (model frame, mm)
  Points curve_model;            // the planned VF curve on the model surface, dense (0.1 mm)
  geometry::Similarity laser_from_model;  // where the digitizer's frame sits
  PointSet laser_scan;                    // P_ls: the undeformed surface, laser frame
  Points curve_digitized;                 // C_dig: points along the curve, laser frame
  PointSet exploration;  // P̃_a: the deformed surface, robot frame, contact normals
  Eigen::Index exploration_inliers = 0;  // rows of `exploration` on the surface; outliers follow
  Points curve_deformed;                 // C̃_gt: the true deformed curve, dense
  // The ground truth as the paper got it (section 4.3): the digitizer touching points along the
  // curve on the moved tissue (robot frame, the digitizer's noise and spacing). Its curve fit's
  // residual is ε_gt.
  Points curve_truth_digitized;

  // The exploration's first `share` (0–1) of its raster contacts and of its outliers: a batch of
  // the scan while it is under way (issue 29's provisional updates).
  PointSet exploration_share(double share) const;

  // The true map from the model frame to the deformed phantom in the robot frame.
  Vec3 deform(const Vec3& model_point) const;
  Points deform(const Points& model_points) const;
  // The a-priori mesh moved by the true map: the tissue as it is now (robot frame, mm, normals).
  geometry::TriangleMesh deformed_mesh() const;
  // Height of the undeformed surface above (x, y), model frame.
  double height(double x, double y) const;
};

// Throws std::invalid_argument for non-positive sizes, negative noise, or an explored region
// larger than the phantom.
Phantom make_phantom(const PhantomOptions& options = {});

// A dense laser scan of the deformed phantom in the robot frame (the paper's reference scan of
// Table 1): `count` random surface points with isotropic noise, no outliers.
PointSet deformed_laser_scan(const Phantom& phantom, Eigen::Index count, double noise_mm,
                             std::uint64_t seed);

}  // namespace vfreg::phantom
