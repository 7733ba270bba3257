// Every format writes and reads back a unit cube and a sphere (and point sets, curves) intact.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vfreg/geometry/io/io.hpp"
#include "vfreg/geometry/io/markups.hpp"
#include "vfreg/geometry/primitives.hpp"
#include "vfreg/geometry/sampling.hpp"

namespace vfreg::geometry {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const fs::path dir =
      fs::temp_directory_path() /
      ("vfreg_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
       std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

// The directory goes when the test program ends (ctest runs each case as its own process).
class RemoveTempDir : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
  }
};
[[maybe_unused]] const auto* const remove_temp_dir =
    ::testing::AddGlobalTestEnvironment(new RemoveTempDir);

struct MeshCase {
  std::string name;
  std::string extension;
  Encoding encoding;
  double tolerance;  // relative: binary STL stores floats
};

class MeshRoundTrip : public ::testing::TestWithParam<MeshCase> {};

TEST_P(MeshRoundTrip, CubeAndSphereSurvive) {
  const MeshCase& c = GetParam();
  for (const auto& [label, mesh] :
       {std::pair{"cube", make_box({1, 1, 1})}, std::pair{"sphere", make_icosphere(12.5, 3)}}) {
    const fs::path path = temp_dir() / (std::string(label) + "_" + c.name + c.extension);
    write_mesh(path, mesh, {.encoding = c.encoding});
    const TriangleMesh back = read_mesh(path);
    ASSERT_EQ(back.face_count(), mesh.face_count()) << label;
    ASSERT_EQ(back.vertex_count(), mesh.vertex_count()) << label;
    const double scale = mesh.vertices.cwiseAbs().maxCoeff();
    // Faces keep their order and corner order in every format; compare corner positions.
    for (Eigen::Index f = 0; f < mesh.face_count(); ++f) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE((back.corner(f, k) - mesh.corner(f, k)).norm(), c.tolerance * scale)
            << label << " face " << f;
      }
    }
    EXPECT_NEAR(surface_area(back), surface_area(mesh), 1e-5 * surface_area(mesh));
    fs::remove(path);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Formats, MeshRoundTrip,
    ::testing::Values(MeshCase{"stl_ascii", ".stl", Encoding::ascii, 0.0},
                      MeshCase{"stl_binary", ".stl", Encoding::binary_little_endian, 1e-7},
                      MeshCase{"ply_ascii", ".ply", Encoding::ascii, 0.0},
                      MeshCase{"ply_le", ".ply", Encoding::binary_little_endian, 0.0},
                      MeshCase{"ply_be", ".ply", Encoding::binary_big_endian, 0.0},
                      MeshCase{"obj", ".obj", Encoding::ascii, 0.0}),
    [](const auto& info) { return info.param.name; });

class PointRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(PointRoundTrip, PointsAndNormalsSurviveExactly) {
  const PointSet set = sample_surface(make_icosphere(20.0, 3), {.count = 300, .seed = 4});
  const fs::path path = temp_dir() / ("points" + GetParam());
  write_point_set(path, set);
  const PointSet back = read_point_set(path);
  ASSERT_EQ(back.size(), set.size());
  EXPECT_EQ(back.points, set.points);
  if (GetParam() != ".mrk.json") {
    EXPECT_EQ(back.normals, set.normals);
  }
  fs::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Formats, PointRoundTrip,
                         ::testing::Values(".xyz", ".csv", ".txt", ".ply", ".obj", ".mrk.json"),
                         [](const auto& info) {
                           return info.param.substr(info.param.rfind('.') + 1);
                         });

TEST(CurveRoundTrip, MarkupsCurveKeepsOrderAndFrame) {
  Points curve(25, 3);
  for (int i = 0; i < 25; ++i) curve.row(i) << i * 1.5, std::sin(i * 0.3) * 4, -2.0 + 0.01 * i;
  const fs::path path = temp_dir() / "curve.mrk.json";
  write_curve(path, curve);
  EXPECT_EQ(read_curve(path), curve);
  const MarkupsCurve m = read_markups(path);
  EXPECT_EQ(m.file_system, CoordinateSystem::LPS);
  EXPECT_EQ(m.type, "Curve");
  fs::remove(path);
}

TEST(CurveRoundTrip, RasFilesAreConvertedToLps) {
  const fs::path path = temp_dir() / "ras.mrk.json";
  std::ofstream(path) << R"({"@schema": "markups-schema-v1.0.3.json#", "markups": [{"type": "Curve",
    "coordinateSystem": "RAS", "coordinateUnits": "mm", "controlPoints": [
      {"id": "1", "position": [1.0, 2.0, 3.0], "positionStatus": "defined"},
      {"id": "2", "position": [9.0, 9.0, 9.0], "positionStatus": "undefined"},
      {"id": "3", "position": [-4.0, 5.5, -6.0]}]}]})";
  const MarkupsCurve m = read_markups(path);
  EXPECT_EQ(m.file_system, CoordinateSystem::RAS);
  EXPECT_EQ(m.points, (Points{{-1.0, -2.0, 3.0}, {4.0, -5.5, -6.0}}));
  // Written back in LPS, the same physical points.
  const fs::path out = temp_dir() / "lps.mrk.json";
  write_markups(out, m);
  const MarkupsCurve again = read_markups(out);
  EXPECT_EQ(again.file_system, CoordinateSystem::LPS);
  EXPECT_EQ(again.points, m.points);
  fs::remove(path);
  fs::remove(out);
}

TEST(FormatOf, KnowsEveryExtensionCaseInsensitively) {
  EXPECT_EQ(format_of("a/b/Model.STL"), FileFormat::stl);
  EXPECT_EQ(format_of("scan.Ply"), FileFormat::ply);
  EXPECT_EQ(format_of("m.obj"), FileFormat::obj);
  EXPECT_EQ(format_of("p.xyz"), FileFormat::xyz);
  EXPECT_EQ(format_of("p.csv"), FileFormat::csv);
  EXPECT_EQ(format_of("curve.mrk.json"), FileFormat::markups);
  EXPECT_THROW(format_of("thing.json"), FormatError);
  EXPECT_THROW(format_of("noextension"), FormatError);
}

}  // namespace
}  // namespace vfreg::geometry
