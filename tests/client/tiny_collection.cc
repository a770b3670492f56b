#include "client/tiny_collection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cmaps/collection/default_collection.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"

namespace cmaps::testing_client {

TinyCollection MakeTinyCollection(const std::filesystem::path& shapes_dir,
                                  const std::filesystem::path& initial_maps_csv) {
  constexpr int kShapes = 6;
  DefaultCollectionOptions options;
  options.num_shapes = 8;  // the generator's minimum; the first 6 are kept
  options.min_vertices = 400;
  options.max_vertices = 600;
  options.num_template_points = 300;
  absl::StatusOr<GeneratedCollection> generated = GenerateDefaultCollection(options);
  EXPECT_TRUE(generated.ok()) << generated.status();
  if (!generated.ok()) return {};
  generated->meshes.resize(kShapes);
  generated->ground_truth.resize(kShapes);
  generated->template_positions.resize(kShapes);
  generated->symmetric_pose.resize(kShapes);
  EXPECT_TRUE(WriteCollection(*generated, shapes_dir).ok());
  const absl::StatusOr<SyntheticMaps> maps = MakeSyntheticInitialMaps(shapes_dir, {});
  EXPECT_TRUE(maps.ok()) << maps.status();
  if (maps.ok()) {
    EXPECT_TRUE(
        WriteInitialMapsCsv(maps->maps, maps->shape_names, initial_maps_csv).ok());
  }
  return {generated->meshes};
}

void WriteColoredPly(const TriangleMesh& mesh, const std::filesystem::path& path) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex " << mesh.num_vertices()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         "element face "
      << mesh.num_faces() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::RowVector3d p = mesh.vertices.row(v);
    const auto wave = [](double t) {
      return static_cast<int>(std::lround(127.5 + 127.5 * std::sin(t)));
    };
    out << p.x() << " " << p.y() << " " << p.z() << " " << wave(3 * p.x()) << " "
        << wave(3 * p.y() + 2) << " " << wave(3 * p.z() + 4) << "\n";
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out << "3 " << mesh.faces(f, 0) << " " << mesh.faces(f, 1) << " " << mesh.faces(f, 2)
        << "\n";
  }
}

}  // namespace cmaps::testing_client
