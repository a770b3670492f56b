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

#include "build_upload.h"
#include "cmaps/base/progress.h"
#include "cmaps/eval/ground_truth.h"
#include "cmaps/eval/side_labels.h"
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
#include "fuzz_version.h"
#include "map_request.h"
#include "pair_list.h"
#include "point_lookup.h"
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

// A .vts of 1-based ids and a side-label file for the 8 vertices of ground_truth_fuzzer.
void GroundTruthSeeds(const fs::path& out) {
  const fs::path dir = out / "ground_truth";
  fs::create_directories(dir);
  const std::vector<int> ids = {0, 3, 7, 2};
  if (!WriteVts(ids, dir / "ids.vts").ok()) Fail("ground-truth .vts seed not written");
  Write(dir, "labels.txt", "-1\n1\n1\n-1\n-1\n1\n1\n-1\n");
  if (!ReadVts(dir / "ids.vts", 8).ok()) Fail("ground-truth .vts seed refused");
  if (!ReadSideLabels(dir / "labels.txt", 8).ok()) Fail("side-label seed refused");
}

absl::StatusOr<ModelGraph> CsvSeeds(const fs::path& out) {
  for (const bool with_weight : {true, false}) {
    const std::string csv = FuzzInitialMapsCsv(with_weight);
    std::istringstream in(csv);
    if (!ParseInitialMapsCsv(in, FuzzShapes()).ok()) Fail("initial-map CSV seed refused");
    Write(out / "initial_map_csv", with_weight ? "weighted.csv" : "plain.csv", csv);
  }
  std::istringstream in(FuzzInitialMapsCsv(true));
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

// --pairs files over the names a, b, c: a header, blank lines, a repeat, CRLF, a BOM.
void PairListSeeds(const fs::path& out) {
  const auto find_shape = [](absl::string_view name) {
    return name == "a" ? 0 : name == "b" ? 1 : name == "c" ? 2 : -1;
  };
  const std::pair<const char*, std::string> seeds[] = {
      {"plain.csv", "a,b\nb,c\nc,a\n"},
      {"header.csv", "source_shape,target_shape\na,b\n\n b , a \na,b\n"},
      {"crlf_bom.csv", "\xEF\xBB\xBFsource_shape,target_shape\r\nc,b\r\n"}};
  for (const auto& [name, bytes] : seeds) {
    std::istringstream in(bytes);
    if (!cli::ParsePairList(in, name, find_shape).ok()) {
      Fail(std::string("pairs seed ") + name + " refused");
    }
    Write(out / "pair_list", name, bytes);
  }
}

// Requests of every RPC the request fuzzer reaches, each accepted by FuzzVersion():
// the first byte picks the message (server_requests_fuzzer.cc), the rest is it.
void ServerRequestSeeds(const fs::path& out) {
  absl::StatusOr<const server::LoadedVersion*> version = FuzzVersion();
  if (!version.ok()) {
    Fail("FuzzVersion: " + std::string(version.status().message()));
    return;
  }
  const auto write = [&](const std::string& name, char rpc,
                         const google::protobuf::MessageLite& message) {
    std::string bytes = message.SerializeAsString();
    bytes.insert(bytes.begin(), rpc);
    Write(out / "server_requests", name, bytes);
  };
  v1::LookupPointsRequest lookup;
  lookup.set_source("a");
  lookup.set_target("b");
  lookup.add_vertices(0);
  lookup.add_vertices(7);
  lookup.add_samples(2);
  v1::LookupPointsResponse answer;
  if (!server::LookupPoints(**version, lookup, {16, 1 << 20}, &answer).ok()) {
    Fail("lookup seed");
  }
  write("lookup", 0, lookup);
  lookup.set_with_route(true);
  write("lookup_route", 0, lookup);
  v1::GetMapRequest map;
  map.set_source("c");
  map.set_target("a");
  for (const v1::MapLevel level : {v1::MAP_LEVEL_SAMPLES, v1::MAP_LEVEL_VERTICES}) {
    map.set_level(level);
    if (!server::MapRequestPair(**version, map).ok()) Fail("map seed");
    write(level == v1::MAP_LEVEL_SAMPLES ? "map_samples" : "map_vertices", 1, map);
  }
  v1::GetMapsRequest maps;
  maps.set_level(v1::MAP_LEVEL_SAMPLES);
  write("maps_all", 2, maps);
  maps.set_initial(true);
  write("maps_initial", 2, maps);
  v1::ShapePair* pair = maps.add_pairs();
  pair->set_source("b");
  pair->set_target("c");
  *maps.add_pairs() = *pair;
  if (!server::MapsRequestPairs(**version, maps).ok()) Fail("maps seed");
  write("maps_pairs", 2, maps);
  v1::BuildHeader header;
  header.set_collection("fuzz");
  header.mutable_options()->set_samples(64);
  header.mutable_options()->set_metric(v1::METRIC_EUCLIDEAN);
  for (const char* name : {"a.off", "b.ply"}) {
    v1::UploadFile* file = header.add_files();
    file->set_name(name);
    file->set_kind(v1::FILE_KIND_MESH);
    file->set_size(1000);
  }
  v1::UploadFile* csv = header.add_files();
  csv->set_name("maps.csv");
  csv->set_kind(v1::FILE_KIND_INITIAL_MAPS);
  csv->set_size(100);
  server::BuildRequest request;
  if (!server::ReadBuildHeader(header, server::ServerLimits{}, &request).ok()) {
    Fail("build header seed");
  }
  write("build_header", 3, header);
  write("build_options", 4, header.options());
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
  cmaps::fuzz::PairListSeeds(out);
  cmaps::fuzz::GroundTruthSeeds(out);
  cmaps::fuzz::ServerRequestSeeds(out);
  const absl::StatusOr<cmaps::ModelGraph> initial = cmaps::fuzz::CsvSeeds(out);
  if (!initial.ok()) {
    cmaps::fuzz::Fail("model graph: " + std::string(initial.status().message()));
  } else {
    cmaps::fuzz::SnapshotSeeds(out, *initial);
  }
  return cmaps::fuzz::g_failed ? 1 : 0;
}
