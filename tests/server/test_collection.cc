#include "test_collection.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cmaps/collection/default_collection.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"

namespace cmaps::testing_server {
namespace fs = std::filesystem;

TestCollection MakeTestCollection(const fs::path& dir, int num_shapes) {
  TestCollection result;
  result.dir = dir;
  fs::remove_all(dir);
  DefaultCollectionOptions options;
  options.num_shapes = std::max(8, num_shapes);  // the generator makes at least 8
  options.min_vertices = 400;
  options.max_vertices = 600;
  options.num_template_points = 300;
  const absl::StatusOr<GeneratedCollection> generated =
      GenerateDefaultCollection(options);
  EXPECT_TRUE(generated.ok()) << generated.status();
  GeneratedCollection collection = *generated;
  collection.meshes.resize(num_shapes);
  collection.ground_truth.resize(num_shapes);
  collection.template_positions.resize(num_shapes);
  collection.symmetric_pose.resize(num_shapes);
  EXPECT_TRUE(WriteCollection(collection, dir).ok());

  const absl::StatusOr<SyntheticMaps> maps = MakeSyntheticInitialMaps(dir, {});
  EXPECT_TRUE(maps.ok()) << maps.status();
  for (const std::string& name : maps->shape_names) {
    std::ifstream in(dir / (name + ".off"), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    result.files.push_back({name + ".off", bytes.str(), v1::FILE_KIND_MESH});
  }
  std::ostringstream csv;
  EXPECT_TRUE(WriteInitialMapsCsv(maps->maps, maps->shape_names, csv).ok());
  result.files.push_back({"initial_maps.csv", csv.str(), v1::FILE_KIND_INITIAL_MAPS});
  return result;
}

std::vector<v1::BuildUpload> UploadMessages(const std::string& collection,
                                            const std::vector<UploadFile>& files,
                                            int samples, size_t chunk_bytes) {
  std::vector<v1::BuildUpload> messages(1);
  v1::BuildHeader* header = messages[0].mutable_header();
  header->set_collection(collection);
  header->mutable_options()->set_samples(samples);
  for (const UploadFile& file : files) {
    v1::UploadFile* declared = header->add_files();
    declared->set_name(file.name);
    declared->set_kind(file.kind);
    declared->set_size(file.bytes.size());
  }
  for (size_t f = 0; f < files.size(); ++f) {
    for (size_t offset = 0; offset < files[f].bytes.size(); offset += chunk_bytes) {
      v1::FileChunk* chunk = messages.emplace_back().mutable_chunk();
      chunk->set_file(static_cast<uint32_t>(f));
      chunk->set_offset(offset);
      chunk->set_data(files[f].bytes.substr(offset, chunk_bytes));
    }
  }
  return messages;
}

}  // namespace cmaps::testing_server
