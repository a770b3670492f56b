// The collection a load run serves: generated (the default collection's figures, with
// initial maps from their ground truth, so a build takes seconds, as the server tests
// do), uploaded with BuildCollection and watched to its end. A swap uploads it again.
#ifndef CMAPS_CLIENT_LOAD_COLLECTION_UPLOAD_H_
#define CMAPS_CLIENT_LOAD_COLLECTION_UPLOAD_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "cmaps/v1/collections.grpc.pb.h"

namespace cmaps::load {

struct GeneratedFiles {
  struct File {
    std::string name;
    std::string bytes;
    v1::FileKind kind = v1::FILE_KIND_MESH;
  };
  std::vector<File> files;  // the meshes, then the initial-maps CSV
};

struct GenerateOptions {
  int shapes = 4;  // 2..20
  int min_vertices = 1500;
  int max_vertices = 2500;
};

// Writes the meshes and their ground truth under `dir`, and returns them with an
// initial-maps CSV made from the ground truth.
absl::StatusOr<GeneratedFiles> GenerateCollectionFiles(const GenerateOptions& options,
                                                       const std::filesystem::path& dir);

// Uploads `files` as `collection` (BuildCollection, 1 MiB chunks) and watches the
// job; returns the version made. Fails with the job's error when it fails.
absl::StatusOr<uint64_t> BuildOverRpc(v1::Collections::Stub& stub,
                                      const std::string& collection,
                                      const GeneratedFiles& files, int samples);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_COLLECTION_UPLOAD_H_
