# vfreg_geometry: point sets, meshes, curves, kd-trees, closest points, file formats.
add_library(vfreg_geometry
  src/types.cpp
  src/mesh.cpp
  src/primitives.cpp
  src/transform.cpp
  src/kdtree.cpp
  src/mesh_closest_point.cpp
  src/sampling.cpp
  src/normals.cpp
  src/pose_stability.cpp
  src/polyline.cpp
  src/bernstein.cpp
  src/io/parse_support.cpp
  src/io/stl.cpp
  src/io/ply.cpp
  src/io/obj.cpp
  src/io/xyz.cpp
  src/io/markups.cpp
  src/io/io.cpp)
add_library(vfreg::geometry ALIAS vfreg_geometry)
target_include_directories(vfreg_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vfreg_geometry
  PUBLIC Eigen3::Eigen nanoflann::nanoflann
  PRIVATE nlohmann_json::nlohmann_json vfreg::warnings)
add_subdirectory(phantom)
