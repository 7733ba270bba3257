#include "vfreg/geometry/io/markups.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "parse_support.hpp"

namespace vfreg::geometry {
namespace {

using nlohmann::json;

constexpr const char* kSchema =
    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/"
    "Schema/markups-schema-v1.0.3.json#";

}  // namespace

MarkupsCurve read_markups(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = io_detail::read_file(path);
  json doc;
  try {
    doc = json::parse(data);
  } catch (const json::parse_error& e) {
    throw FormatError(file, "byte " + std::to_string(e.byte), "malformed JSON");
  }
  auto fail = [&](const std::string& where, const std::string& what) -> void {
    throw FormatError(file, where, what);
  };
  if (!doc.is_object() || !doc.contains("markups") || !doc["markups"].is_array()) {
    fail("", "not a Slicer markups file (no 'markups' array)");
  }
  const json* markup = nullptr;
  size_t which = 0;
  for (const auto& m : doc["markups"]) {
    const auto type = m.is_object() ? m.value("type", std::string()) : std::string();
    if (type == "Curve" || type == "ClosedCurve" || type == "Fiducial") {
      markup = &m;
      break;
    }
    ++which;
  }
  if (!markup) fail("", "no Curve, ClosedCurve or Fiducial markup in the file");
  const std::string where = "markups[" + std::to_string(which) + "]";
  MarkupsCurve out;
  out.type = (*markup)["type"].get<std::string>();
  if (markup->contains("name") && (*markup)["name"].is_string()) out.name = (*markup)["name"];
  const std::string system =
      markup->contains("coordinateSystem") && (*markup)["coordinateSystem"].is_string()
          ? (*markup)["coordinateSystem"].get<std::string>()
          : std::string("LPS");
  if (system == "RAS")
    out.file_system = CoordinateSystem::RAS;
  else if (system != "LPS")
    fail(where, "unknown coordinateSystem '" + system + "' (LPS or RAS)");
  if (markup->contains("coordinateUnits")) {
    const auto& units = (*markup)["coordinateUnits"];
    if (!units.is_string() || units.get<std::string>() != "mm")
      fail(where, "coordinateUnits must be \"mm\"");
  }
  if (!markup->contains("controlPoints") || !(*markup)["controlPoints"].is_array()) {
    fail(where, "no 'controlPoints' array");
  }
  const auto& cps = (*markup)["controlPoints"];
  std::vector<Vec3> points;
  for (size_t i = 0; i < cps.size(); ++i) {
    const auto& cp = cps[i];
    const std::string at = where + ".controlPoints[" + std::to_string(i) + "]";
    if (!cp.is_object()) fail(at, "expected an object");
    if (cp.value("positionStatus", std::string("defined")) == "undefined") continue;
    if (!cp.contains("position") || !cp["position"].is_array() || cp["position"].size() != 3) {
      fail(at, "expected 'position' with 3 numbers");
    }
    Vec3 p;
    for (int d = 0; d < 3; ++d) {
      const auto& v = cp["position"][d];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        fail(at, "position is not 3 finite numbers");
      p[d] = v.get<double>();
    }
    if (out.file_system == CoordinateSystem::RAS) p.x() = -p.x(), p.y() = -p.y();
    points.push_back(p);
  }
  if (points.empty()) fail(where, "the markup has no defined control points");
  out.points = io_detail::to_points(points);
  return out;
}

void write_markups(const std::filesystem::path& path, const MarkupsCurve& curve) {
  require_finite(curve.points, path.string() + " control points");
  json cps = json::array();
  for (Eigen::Index i = 0; i < curve.points.rows(); ++i) {
    cps.push_back({{"id", std::to_string(i + 1)},
                   {"label", (curve.name.empty() ? std::string("P") : curve.name) + "-" +
                                 std::to_string(i + 1)},
                   {"position", {curve.points(i, 0), curve.points(i, 1), curve.points(i, 2)}},
                   {"positionStatus", "defined"}});
  }
  json markup = {{"type", curve.type},
                 {"coordinateSystem", "LPS"},
                 {"coordinateUnits", "mm"},
                 {"controlPoints", cps}};
  if (!curve.name.empty()) markup["name"] = curve.name;
  const json doc = {{"@schema", kSchema}, {"markups", json::array({markup})}};
  io_detail::write_file(path, doc.dump(2) + "\n");
}

}  // namespace vfreg::geometry
