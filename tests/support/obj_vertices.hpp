#pragma once

/// @file
/// Test-only reader of the vertex positions of a Wavefront OBJ file (`v x y z` lines; faces,
/// normals and texture coordinates are ignored), for the hull tests on the shared meshes
/// (`../shared/meshes`, GRASPKIT_SHARED_DIR). The library's mesh loading belongs to a later issue.

#include <Eigen/Core>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspkit {
namespace test {

/// Directory of the shared meshes, or "" when the build defines no GRASPKIT_SHARED_DIR.
inline std::string shared_mesh_dir() {
#ifdef GRASPKIT_SHARED_DIR
  return std::string(GRASPKIT_SHARED_DIR) + "/meshes";
#else
  return {};
#endif
}

/// True if `path` can be opened for reading.
inline bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

/// The `v` positions of an OBJ file as a 3 × N matrix (duplicates kept, in file order); an
/// empty matrix if the file cannot be read. Throws std::runtime_error naming the file and line
/// on a malformed `v` line.
inline Eigen::Matrix3Xd read_obj_vertices(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> xyz;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    std::istringstream s(line.substr(2));
    double x = 0, y = 0, z = 0;
    if (!(s >> x >> y >> z))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": bad vertex line");
    xyz.insert(xyz.end(), {x, y, z});
  }
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(xyz.size() / 3));
  for (Eigen::Index j = 0; j < p.cols(); ++j)
    for (int i = 0; i < 3; ++i) p(i, j) = xyz[static_cast<std::size_t>(3 * j + i)];
  return p;
}

}  // namespace test
}  // namespace graspkit
