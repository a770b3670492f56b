#include "collection_upload.h"

#include <grpcpp/grpcpp.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/collection/default_collection.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/maps/synthetic_initial_maps.h"

namespace cmaps::load {
namespace {

namespace fs = std::filesystem;
constexpr size_t kChunkBytes = 1 << 20;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::unique_ptr<grpc::ClientContext> Context(int seconds) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
  return context;
}

absl::Status Upload(v1::Collections::Stub& stub, const std::string& collection,
                    const GeneratedFiles& files, int samples, v1::BuildJob* job) {
  v1::BuildUpload header;
  header.mutable_header()->set_collection(collection);
  header.mutable_header()->mutable_options()->set_samples(samples);
  for (const GeneratedFiles::File& file : files.files) {
    v1::UploadFile* declared = header.mutable_header()->add_files();
    declared->set_name(file.name);
    declared->set_kind(file.kind);
    declared->set_size(file.bytes.size());
  }
  auto context = Context(120);
  auto writer = stub.BuildCollection(context.get(), job);
  bool ok = writer->Write(header);
  for (size_t f = 0; ok && f < files.files.size(); ++f) {
    const std::string& bytes = files.files[f].bytes;
    for (size_t offset = 0; ok && offset < bytes.size(); offset += kChunkBytes) {
      v1::BuildUpload chunk;
      chunk.mutable_chunk()->set_file(static_cast<uint32_t>(f));
      chunk.mutable_chunk()->set_offset(offset);
      chunk.mutable_chunk()->set_data(bytes.substr(offset, kChunkBytes));
      ok = writer->Write(chunk);
    }
  }
  writer->WritesDone();
  const grpc::Status status = writer->Finish();
  if (!status.ok()) {
    return absl::UnavailableError(absl::StrCat("BuildCollection: ", status.error_code(),
                                               " ", status.error_message()));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<GeneratedFiles> GenerateCollectionFiles(const GenerateOptions& options,
                                                       const fs::path& dir) {
  DefaultCollectionOptions generate;
  generate.num_shapes = std::max(8, options.shapes);  // the generator makes at least 8
  generate.min_vertices = options.min_vertices;
  generate.max_vertices = options.max_vertices;
  generate.num_template_points = std::min(1000, options.min_vertices / 2);
  CMAPS_ASSIGN_OR_RETURN(GeneratedCollection collection,
                         GenerateDefaultCollection(generate));
  collection.meshes.resize(options.shapes);
  collection.ground_truth.resize(options.shapes);
  collection.template_positions.resize(options.shapes);
  collection.symmetric_pose.resize(options.shapes);
  fs::remove_all(dir);
  CMAPS_RETURN_IF_ERROR(WriteCollection(collection, dir));
  CMAPS_ASSIGN_OR_RETURN(const SyntheticMaps maps, MakeSyntheticInitialMaps(dir, {}));
  GeneratedFiles result;
  for (const std::string& name : maps.shape_names) {
    result.files.push_back(
        {name + ".off", ReadBytes(dir / (name + ".off")), v1::FILE_KIND_MESH});
  }
  std::ostringstream csv;
  CMAPS_RETURN_IF_ERROR(WriteInitialMapsCsv(maps.maps, maps.shape_names, csv));
  result.files.push_back({"initial_maps.csv", csv.str(), v1::FILE_KIND_INITIAL_MAPS});
  return result;
}

absl::StatusOr<uint64_t> BuildOverRpc(v1::Collections::Stub& stub,
                                      const std::string& collection,
                                      const GeneratedFiles& files, int samples) {
  v1::BuildJob job;
  CMAPS_RETURN_IF_ERROR(Upload(stub, collection, files, samples, &job));
  auto context = Context(1800);
  v1::WatchBuildRequest watch;
  watch.set_job_id(job.job_id());
  auto reader = stub.WatchBuild(context.get(), watch);
  v1::BuildEvent event, last;
  while (reader->Read(&event)) last = event;
  const grpc::Status status = reader->Finish();
  if (!status.ok()) {
    return absl::UnavailableError(
        absl::StrCat("WatchBuild: ", status.error_code(), " ", status.error_message()));
  }
  if (last.state() != v1::JOB_STATE_SUCCEEDED) {
    return absl::AbortedError(absl::StrCat("build of ", collection, " ended in state ",
                                           last.state(), ": ", last.error().message()));
  }
  return last.version();
}

}  // namespace cmaps::load
