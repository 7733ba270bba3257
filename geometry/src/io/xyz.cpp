#include "vfreg/geometry/io/xyz.hpp"

#include <charconv>

#include "parse_support.hpp"

namespace vfreg::geometry {

PointSet read_xyz(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string data = io_detail::read_file(path);
  io_detail::Lines lines(file, data);
  std::vector<Vec3> points, normals;
  size_t columns = 0;
  bool first = true;
  std::string_view line;
  while (lines.next(line)) {
    const auto hash = line.find('#');
    const auto t =
        io_detail::split(hash == std::string_view::npos ? line : line.substr(0, hash), true);
    if (t.empty()) continue;
    double probe = 0.0;
    const auto token = t[0].starts_with('+') ? t[0].substr(1) : t[0];
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), probe);
    const bool header = first && (ec != std::errc() || end != token.data() + token.size());
    first = false;
    if (header) continue;
    if (t.size() != 3 && t.size() != 6) {
      lines.fail("expected 3 (x y z) or 6 (x y z nx ny nz) values, found " +
                 std::to_string(t.size()));
    }
    if (columns != 0 && t.size() != columns) {
      lines.fail("expected " + std::to_string(columns) + " values like the lines before, found " +
                 std::to_string(t.size()));
    }
    columns = t.size();
    static const char* names[6] = {"x", "y", "z", "nx", "ny", "nz"};
    double v[6];
    for (size_t k = 0; k < t.size(); ++k) v[k] = lines.number_at(t[k], names[k]);
    points.emplace_back(v[0], v[1], v[2]);
    if (columns == 6) normals.emplace_back(v[3], v[4], v[5]);
  }
  if (points.empty()) throw FormatError(file, "", "the file holds no points");
  return {io_detail::to_points(points), io_detail::to_points(normals)};
}

void write_xyz(const std::filesystem::path& path, const PointSet& set, TextDelimiter delimiter) {
  require_valid(set, path.string());
  const char sep = delimiter == TextDelimiter::comma ? ',' : ' ';
  std::string out;
  if (delimiter == TextDelimiter::comma) out = set.has_normals() ? "x,y,z,nx,ny,nz\n" : "x,y,z\n";
  for (Eigen::Index i = 0; i < set.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      if (d > 0) out += sep;
      io_detail::append_number(out, set.points(i, d));
    }
    for (int d = 0; set.has_normals() && d < 3; ++d)
      out += sep, io_detail::append_number(out, set.normals(i, d));
    out += '\n';
  }
  io_detail::write_file(path, out);
}

}  // namespace vfreg::geometry
