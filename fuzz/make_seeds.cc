// Writes the seed corpus of every fuzz target (fuzz/CMakeLists.txt) under OUT/<target>/:
// inputs the readers accept, made by the project's own writers and test helpers, never
// copied data. Each seed is checked to be accepted, so a seed that rots fails here.
// Usage: cmaps_fuzz_seeds OUT
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cmaps/base/progress.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/network/network_codec.h"
#include "cmaps/network/quality.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/model_graph_codec.h"
#include "cmaps/store/shape_codec.h"
#include "cmaps/store/snapshot_file.h"
#include "fuzz_shapes.h"
#include "testing/mesh_files.h"

namespace cmaps::fuzz {
namespace {

namespace fs = std::filesystem;

bool g_failed = false;

void Fail(const std::string& what) {
  std::fprintf(stderr, "make_seeds: %s\n", what.c_str());
  g_failed = true;
}

void Write(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Fail("cannot write " + (dir / name).string());
}

void MeshSeed(const fs::path& out, const std::string& target, const std::string& name,
              const std::string& bytes) {
  const absl::StatusOr<TriangleMesh> mesh = ParseMesh(bytes, name);
  if (!mesh.ok()) Fail(name + ": " + std::string(mesh.status().message()));
  Write(out / target, name, bytes);
}

void MeshSeeds(const fs::path& out) {
  using test::PlyEncoding;
  for (const auto& [label, soup] : {std::pair{"tetrahedron", test::Tetrahedron()},
                                    std::pair{"cube", test::UnitCubeQuads()},
                                    std::pair{"cube3", test::UnitCubeTriangles()}}) {
    const std::string stem(label);
    MeshSeed(out, "mesh_off", stem + ".off", test::ToOff(soup));
    MeshSeed(out, "mesh_obj", stem + ".obj", test::ToObj(soup));
    MeshSeed(out, "mesh_ply", stem + "_ascii.ply",
             test::ToPly(soup, PlyEncoding::kAscii));
    MeshSeed(out, "mesh_ply", stem + "_le.ply",
             test::ToPly(soup, PlyEncoding::kLittleEndian));
    MeshSeed(out, "mesh_ply", stem + "_be.ply",
             test::ToPly(soup, PlyEncoding::kBigEndian));
    if (stem != "cube") {  // STL is triangles only
      MeshSeed(out, "mesh_stl", stem + "_ascii.stl", test::ToStlAscii(soup));
      MeshSeed(out, "mesh_stl", stem + "_binary.stl", test::ToStlBinary(soup));
    }
  }
}

// Every ordered pair of the three shapes, each vertex to a vertex of the target.
std::string InitialMapsCsv(bool with_weight) {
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

absl::StatusOr<ModelGraph> CsvSeeds(const fs::path& out) {
  for (const bool with_weight : {true, false}) {
    const std::string csv = InitialMapsCsv(with_weight);
    std::istringstream in(csv);
    if (!ParseInitialMapsCsv(in, FuzzShapes()).ok()) Fail("initial-map CSV seed refused");
    Write(out / "initial_map_csv", with_weight ? "weighted.csv" : "plain.csv", csv);
  }
  std::istringstream in(InitialMapsCsv(true));
  return ParseModelGraphCsv(in, "seed", FuzzShapes());
}

// A collection of the three shapes with its initial maps and network (no dense data:
// its eigenfunctions need more vertices than a seed should hold).
void SnapshotSeeds(const fs::path& out, const ModelGraph& initial) {
  Write(out / "shape_codec", "three_cubes.shps", EncodeShapes(FuzzShapes()));
  BuiltCollection collection;
  collection.shapes = FuzzShapes();
  collection.sigma = CollectionSigma(collection.shapes);
  std::vector<std::pair<std::string, SnapshotFile>> files;
  {
    BuiltCollection shapes_only = collection;
    files.emplace_back("shapes_only.cmaps", ToSnapshot(shapes_only));
  }
  collection.initial = initial;
  Write(out / "model_graph_codec", "three_cubes.init", EncodeModelGraph(initial));
  files.emplace_back("initial_maps.cmaps", ToSnapshot(collection));
  NullProgress progress;
  BuildSummary summary;
  const absl::Status built =
      BuildMaps(collection, initial, ConsistentMapsOptions{}, progress, &summary);
  if (!built.ok()) {
    Fail("BuildMaps: " + std::string(built.message()));
  } else {
    files.emplace_back("network.cmaps", ToSnapshot(collection));
    Write(out / "network_codec", "three_cubes.netw",
          EncodeNetwork(collection.maps->network));
  }
  for (const auto& [name, file] : files) {
    const std::string bytes = file.Serialize();
    const absl::StatusOr<SnapshotFile> parsed = SnapshotFile::Parse(bytes);
    if (!parsed.ok() || !FromSnapshot(*parsed).ok()) Fail(name + " does not load");
    Write(out / "snapshot", name, bytes);
    Write(out / "snapshot_sections", name, bytes);
  }
}

}  // namespace
}  // namespace cmaps::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: cmaps_fuzz_seeds OUT\n");
    return 2;
  }
  const std::filesystem::path out(argv[1]);
  cmaps::fuzz::MeshSeeds(out);
  const absl::StatusOr<cmaps::ModelGraph> initial = cmaps::fuzz::CsvSeeds(out);
  if (!initial.ok()) {
    cmaps::fuzz::Fail("model graph: " + std::string(initial.status().message()));
  } else {
    cmaps::fuzz::SnapshotSeeds(out, *initial);
  }
  return cmaps::fuzz::g_failed ? 1 : 0;
}
