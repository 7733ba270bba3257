#pragma once
// 3D Slicer markups JSON (.mrk.json): the control points of a Curve, ClosedCurve or Fiducial list.
//
// Frames: a file states its `coordinateSystem`, LPS (Slicer's default since 4.11) or RAS. vfreg
// always hands out LPS: points of a RAS file are converted (x, y negated) on reading, and the
// frame the file used is reported. Files are written in LPS and say so.

#include <filesystem>
#include <string>

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

enum class CoordinateSystem { LPS, RAS };

struct MarkupsCurve {
  Points points;  // control points, in order, LPS, millimetres
  CoordinateSystem file_system = CoordinateSystem::LPS;  // the frame the file was written in
  std::string type = "Curve";                            // Curve, ClosedCurve or Fiducial
  std::string name;                                      // the markup's name, if any
};

// The first markup of a curve or point-list type. Control points whose positionStatus is
// "undefined" are skipped. Throws FormatError (with the byte offset for malformed JSON).
MarkupsCurve read_markups(const std::filesystem::path& path);

void write_markups(const std::filesystem::path& path, const MarkupsCurve& curve);

}  // namespace vfreg::geometry
