#include "fuzz_shapes.h"

#include <cmath>
#include <sstream>
#include <string>

#include "cmaps/maps/initial_map_csv.h"

namespace cmaps::fuzz {
namespace {

Shape CubeShape(const std::string& name) {
  Shape s;
  s.name = name;
  s.mesh.name = name;
  s.metric = Metric::kEuclidean;
  s.mesh.vertices.resize(8, 3);
  for (int v = 0; v < 8; ++v) {
    s.mesh.vertices.row(v) << (v & 1), (v >> 1) & 1, (v >> 2) & 1;
  }
  s.mesh.faces.resize(12, 3);
  s.mesh.faces << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7,
      0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  s.area = 6.0;
  s.scale = std::sqrt(s.area);
  s.samples = {0, 3, 5, 6};
  s.vertex_to_sample = {0, 0, 1, 1, 2, 2, 3, 3};
  s.distances.resize(4, 4);
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      s.distances(a, b) = static_cast<float>(
          (s.mesh.vertices.row(s.samples[a]) - s.mesh.vertices.row(s.samples[b])).norm() /
          s.scale);
    }
  }
  s.max_distance = s.distances.maxCoeff();
  return s;
}

}  // namespace

const std::vector<Shape>& FuzzShapes() {
  static const std::vector<Shape>* shapes =
      new std::vector<Shape>{CubeShape("a"), CubeShape("b"), CubeShape("c")};
  return *shapes;
}

std::string FuzzInitialMapsCsv(bool with_weight) {
  std::ostringstream csv;
  csv << (with_weight ? kInitialMapCsvHeader
                      : "source_shape,target_shape,source_vertex,target_vertex")
      << "\n";
  const char* names[] = {"a", "b", "c"};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      for (int v = 0; v < 8; ++v) {
        csv << names[i] << "," << names[j] << "," << v << "," << (v + i + j) % 8;
        if (with_weight) csv << "," << 0.5 + v / 16.0;
        csv << "\n";
      }
    }
  }
  return csv.str();
}

}  // namespace cmaps::fuzz
