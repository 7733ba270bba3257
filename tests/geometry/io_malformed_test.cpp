// Truncated and hostile files: each gives a FormatError naming the file, where, and what.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "vfreg/geometry/io/io.hpp"

namespace vfreg::geometry {
namespace {

namespace fs = std::filesystem;

struct BadFile {
  std::string name;      // file name; the extension picks the reader
  std::string content;   // bytes
  std::string expected;  // a piece of the message
  std::string location;  // "line N", "byte N", or "" (whole file)
  bool as_mesh = true;   // read_mesh, or read_point_set
};

void PrintTo(const BadFile& b, std::ostream* os) {
  *os << b.name;
}

std::string le32(std::uint32_t v) {
  std::string s(4, '\0');
  std::memcpy(s.data(), &v, 4);
  return s;
}
std::string lef(float v) {
  std::string s(4, '\0');
  std::memcpy(s.data(), &v, 4);
  return s;
}
std::string stl_binary(std::uint32_t declared, int records, float x = 0.0f) {
  std::string s(80, ' ');
  s += le32(declared);
  for (int r = 0; r < records; ++r) {
    for (int i = 0; i < 12; ++i) s += lef(i == 3 ? x : static_cast<float>(i));
    s += std::string(2, '\0');
  }
  return s;
}
const std::string kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
    "z\n";
const std::string kStlFacet =
    "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n "
    "endloop\nendfacet\n";

std::vector<BadFile> cases() {
  return {
      {"empty.stl", "", "84-byte header", "byte 0"},
      {"short_binary.stl", stl_binary(2, 1), "declares 2 triangles", "byte 80"},
      {"huge_count.stl", stl_binary(0xFFFFFFFFu, 0), "declares 4294967295 triangles", "byte 80"},
      {"no_triangles.stl", stl_binary(0, 0), "declares no triangles", "byte 80"},
      {"nan_binary.stl", stl_binary(1, 1, std::numeric_limits<float>::quiet_NaN()), "NaN",
       "byte 96"},
      {"cut_ascii.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n",
       "'vertex' was expected", "line 4"},
      {"word_ascii.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 abc 0\n",
       "expected a number for vertex y, found 'abc'", "line 4"},
      {"nan_ascii.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex nan 0 0\n", "NaN",
       "line 4"},
      {"inf_ascii.stl",
       "solid x\n" + kStlFacet + "facet normal 0 0 1\n outer loop\n vertex 1e999 0 0\n", "",
       "line 11"},
      {"no_facets.stl", "solid x\nendsolid x\n", "no facets", "line 2"},
      {"not_ply.ply", "plx\n", "starts with 'ply'", "line 1"},
      {"no_end.ply", kPlyHead, "without 'end_header'", "line 6"},
      {"bad_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format",
       "line 2"},
      {"bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
       "unknown property type 'quad'", "line 4"},
      {"huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float "
       "x\nproperty float y\nproperty float z\nend_header\n",
       "declares 1000000000000 'vertex' elements", "byte 127"},
      {"huge_ascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 99999999\nproperty float x\nproperty float "
       "y\nproperty float z\nend_header\n1 2 3\n",
       "declares 99999999 'vertex' elements", "line 7"},
      {"cut_binary.ply",
       "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty float x\nproperty float "
       "y\nproperty float z\nend_header\n" +
           std::string(16, '\0'),
       "declares 2 'vertex' elements (at least 12 bytes each) but only 16 bytes remain",
       "byte 112"},
      {"cut_list.ply",
       "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int "
       "vertex_indices\nend_header\n" +
           std::string(1, '\xff') + std::string(8, '\0'),
       "file ends inside a face index", "byte 110"},
      {"face_past.ply",
       kPlyHead + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
                  "0\n0 1 0\n3 0 1 7\n",
       "face 0 refers to vertex 7 of 3", "line 13"},
      {"two_corners.ply",
       kPlyHead + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 "
                  "0\n0 1 0\n2 0 1\n",
       "face 0 has 2 corners", "line 13"},
      {"nan.ply", kPlyHead + "end_header\n0 0 0\nnan 1 0\n0 1 0\n",
       "expected a finite number for x", "line 9"},
      {"few_values.ply", kPlyHead + "end_header\n0 0 0\n1 0\n0 1 0\n", "too few values", "line 9"},
      {"many_values.ply", kPlyHead + "end_header\n0 0 0 5\n", "more values", "line 8"},
      {"short_rows.ply", kPlyHead + "end_header\n0 0 0\n", "file ends before all vertex elements",
       "line 8"},
      {"no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n",
       "no x, y, z", "line 5"},
      {"junk.ply", "ply\nformat binary_little_endian 1.0\nelement junk 1000\nend_header\n",
       "has no properties", "byte 65"},
      {"points_only.ply", kPlyHead + "end_header\n0 0 0\n1 0 0\n0 1 0\n", "no faces", ""},
      {"obj_past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
       "refers to vertex 9 but the file has 3", "line 4"},
      {"obj_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0", "line 4"},
      {"obj_word.obj", "v 1 2 x\n", "expected a number for z, found 'x'", "line 1"},
      {"obj_short.obj", "v 1 2\n", "needs x y z", "line 1"},
      {"obj_face.obj", "v 0 0 0\nf 1 1\n", "at least 3 corners", "line 2"},
      {"obj_empty.obj", "# nothing\n", "no 'v' lines", ""},
      {"four.xyz", "1 2 3\n4 5 6 7\n", "found 4", "line 2", false},
      {"mixed.csv", "x,y,z\n1,2,3\n1,2,3,0,0,1\n", "like the lines before", "line 3", false},
      {"nan.xyz", "1 2 3\nnan 2 3\n", "NaN", "line 2", false},
      {"nan_first.xyz", "nan 2 3\n", "NaN", "line 1", false},
      {"inf.csv", "1,2,inf\n", "NaN or infinite", "line 1", false},
      {"empty.xyz", "# only a comment\n\n", "no points", "", false},
      {"cut.mrk.json", R"({"markups": [{"type": "Curve", "controlPoints": [{"position": [1, 2)",
       "malformed JSON", "byte", false},
      {"nomarkups.mrk.json", R"({"something": 1})", "no 'markups' array", "", false},
      {"twonums.mrk.json",
       R"({"markups": [{"type": "Curve", "controlPoints": [{"position": [1, 2]}]}]})",
       "with 3 numbers", "markups[0].controlPoints[0]", false},
      {"frame.mrk.json",
       R"({"markups": [{"type": "Curve", "coordinateSystem": "XYZ", "controlPoints": []}]})",
       "unknown coordinateSystem", "markups[0]", false},
      {"units.mrk.json",
       R"({"markups": [{"type": "Curve", "coordinateUnits": "um", "controlPoints": []}]})",
       "coordinateUnits", "markups[0]", false},
      {"angle.mrk.json", R"({"markups": [{"type": "Angle", "controlPoints": []}]})", "no Curve", "",
       false},
      {"nopoints.mrk.json", R"({"markups": [{"type": "Curve", "controlPoints": []}]})",
       "no defined control points", "markups[0]", false},
      {"strpos.mrk.json",
       R"({"markups": [{"type": "Curve", "controlPoints": [{"position": ["a", 2, 3]}]}]})",
       "3 finite numbers", "markups[0].controlPoints[0]", false},
  };
}

class MalformedFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(MalformedFile, GivesAnErrorNamingTheProblem) {
  const BadFile& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("vfreg_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / c.name;
  std::ofstream(path, std::ios::binary) << c.content;
  try {
    if (c.as_mesh)
      read_mesh(path);
    else
      read_point_set(path);
    FAIL() << "no error for " << c.name;
  } catch (const FormatError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(c.name), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
    EXPECT_EQ(e.location().substr(0, c.location.size()), c.location) << msg;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Files, MalformedFile, ::testing::ValuesIn(cases()), [](const auto& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

TEST(MalformedFile, MissingFileAndUnknownExtension) {
  try {
    read_mesh("/nonexistent/dir/model.stl");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  EXPECT_THROW(read_point_set("points.las"), FormatError);
  const fs::path dir = fs::temp_directory_path() / ("vfreg_dir_" + std::to_string(::getpid()) + ".xyz");
  fs::create_directories(dir);
  try {
    read_point_set(dir);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": is a directory"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
  EXPECT_THROW(write_mesh("/nonexistent/dir/out.ply", TriangleMesh{}), FormatError);
  EXPECT_THROW(write_mesh("out.stl", TriangleMesh{}), std::invalid_argument);
}

}  // namespace
}  // namespace vfreg::geometry
