// A small generated collection for the server tests: meshes as uploadable bytes and
// initial maps from its ground truth (so builds skip the slow built-in matcher and
// take about a second), written once per test process.
#ifndef CMAPS_TESTS_SERVER_TEST_COLLECTION_H_
#define CMAPS_TESTS_SERVER_TEST_COLLECTION_H_

#include <filesystem>
#include <string>
#include <vector>

#include "cmaps/v1/collections.grpc.pb.h"

namespace cmaps::testing_server {

struct UploadFile {
  std::string name;
  std::string bytes;
  v1::FileKind kind = v1::FILE_KIND_MESH;
};

struct TestCollection {
  std::filesystem::path dir;      // <dir>/<name>.off and corres/
  std::vector<UploadFile> files;  // the meshes, then the initial-maps CSV
};

// Generates `num_shapes` figures of 400-600 vertices into `dir`.
TestCollection MakeTestCollection(const std::filesystem::path& dir, int num_shapes = 6);

// The messages of a BuildCollection upload of `files`, in chunks of `chunk_bytes`.
std::vector<v1::BuildUpload> UploadMessages(const std::string& collection,
                                            const std::vector<UploadFile>& files,
                                            int samples, size_t chunk_bytes = 1 << 20);

}  // namespace cmaps::testing_server

#endif  // CMAPS_TESTS_SERVER_TEST_COLLECTION_H_
