// python_test_collection: writes a small default collection (cmaps/collection/
// default_collection.h) and initial maps from its ground truth, for the Python client
// test (test_client.py), which cannot call the library itself. The initial maps let a
// build skip the built-in matcher, so the test's build takes seconds.
//
//   python_test_collection DIR [NUM_SHAPES]
//
// writes DIR/shapes/<name>.off (+ DIR/shapes/corres/) and DIR/initial_maps.csv.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cmaps/collection/default_collection.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: python_test_collection DIR [NUM_SHAPES]\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const int keep = argc == 3 ? std::atoi(argv[2]) : 4;
  if (keep < 2 || keep > 20) {
    std::fprintf(stderr, "python_test_collection: NUM_SHAPES must be in [2, 20]\n");
    return 2;
  }
  cmaps::DefaultCollectionOptions options;
  options.num_shapes = std::max(keep, 8);  // the generator makes at least 8 shapes
  options.min_vertices = 400;
  options.max_vertices = 600;
  options.num_template_points = 300;
  absl::StatusOr<cmaps::GeneratedCollection> collection =
      cmaps::GenerateDefaultCollection(options);
  if (!collection.ok()) {
    std::fprintf(stderr, "python_test_collection: %s\n",
                 collection.status().ToString().c_str());
    return 1;
  }
  collection->meshes.resize(keep);
  collection->ground_truth.resize(keep);
  collection->template_positions.resize(keep);
  collection->symmetric_pose.resize(keep);
  const std::filesystem::path shapes = dir / "shapes";
  if (absl::Status status = cmaps::WriteCollection(*collection, shapes); !status.ok()) {
    std::fprintf(stderr, "python_test_collection: %s\n", status.ToString().c_str());
    return 1;
  }
  cmaps::SyntheticMapsOptions maps_options;
  maps_options.ground_truth = cmaps::GroundTruthSource::kTemplate;
  absl::StatusOr<cmaps::SyntheticMaps> maps =
      cmaps::MakeSyntheticInitialMaps(shapes, maps_options);
  if (!maps.ok()) {
    std::fprintf(stderr, "python_test_collection: %s\n",
                 maps.status().ToString().c_str());
    return 1;
  }
  if (absl::Status status = cmaps::WriteInitialMapsCsv(maps->maps, maps->shape_names,
                                                       dir / "initial_maps.csv");
      !status.ok()) {
    std::fprintf(stderr, "python_test_collection: %s\n", status.ToString().c_str());
    return 1;
  }
  std::printf("%d shapes in %s, initial maps in %s\n", keep, shapes.c_str(),
              (dir / "initial_maps.csv").c_str());
  return 0;
}
