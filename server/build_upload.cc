#include "build_upload.h"

#include "absl/strings/str_cat.h"
#include "cmaps/pipeline/shape_files.h"
#include "collection_store.h"
#include "grpc_status.h"

namespace cmaps::server {
namespace {

grpc::Status Invalid(std::string message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::move(message));
}

// A plain file name: no folders, no control characters, no comma (names become CSV
// fields and shape names).
bool IsPlainFileName(const std::string& name) {
  if (name.empty() || name.size() > 255 || name == "." || name == "..") return false;
  for (const unsigned char c : name) {
    if (c < 0x20 || c == 0x7f || c == '/' || c == '\\' || c == ',') return false;
  }
  return true;
}

}  // namespace

absl::StatusOr<BuildOptions> ToBuildOptions(const v1::BuildOptions& options,
                                            const ServerLimits& limits) {
  BuildOptions build;
  if (options.samples() != 0) build.preprocess.num_samples = options.samples();
  if (options.max_bases() < 0) {
    return absl::InvalidArgumentError("header.options.max_bases: must be >= 0");
  }
  if (options.max_bases() != 0) build.maps.max_bases = options.max_bases();
  switch (options.metric()) {
    case v1::METRIC_UNSPECIFIED:
    case v1::METRIC_GEODESIC:
      build.preprocess.metric = Metric::kGeodesic;
      break;
    case v1::METRIC_EUCLIDEAN:
      build.preprocess.metric = Metric::kEuclidean;
      break;
    default:
      return absl::InvalidArgumentError("header.options.metric: unknown value");
  }
  build.skip_invalid = options.skip_invalid();
  build.load.max_vertices = limits.max_vertices;
  build.load.max_file_bytes = limits.max_upload_bytes;
  if (absl::Status status = build.Validate(); !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("header.options: ", status.message()));
  }
  return build;
}

BuildUpload::BuildUpload(grpc::CallbackServerContext* context,
                         const ServiceContext& service, v1::BuildJob* response)
    : context_(context), service_(service), response_(response) {
  StartRead(&message_);
}

void BuildUpload::OnReadDone(bool ok) {
  grpc::Status status;
  if (!ok) {
    // The client half-closed (the upload is complete) or went away.
    Finish(context_->IsCancelled()
               ? grpc::Status(grpc::StatusCode::CANCELLED, "the upload was cancelled")
               : StartJob());
    return;
  }
  if (message_.has_header()) {
    status = TakeHeader(message_.header());
  } else if (message_.has_chunk()) {
    status = TakeChunk(message_.chunk());
  } else {
    status = Invalid("upload: a message holds neither a header nor a chunk");
  }
  if (!status.ok()) {
    Finish(status);
    return;
  }
  StartRead(&message_);
}

grpc::Status ReadBuildHeader(const v1::BuildHeader& header, const ServerLimits& limits,
                             BuildRequest* request) {
  if (absl::Status s = CheckCollectionName(header.collection(), "header.collection");
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  absl::StatusOr<BuildOptions> options = ToBuildOptions(header.options(), limits);
  if (!options.ok()) return ToGrpcStatus(options.status());
  int meshes = 0;
  uint64_t bytes = 0;
  request->input.meshes.reserve(header.files_size());
  for (int k = 0; k < header.files_size(); ++k) {
    const v1::UploadFile& file = header.files(k);
    const std::string field = absl::StrCat("header.files[", k, "]");
    if (!IsPlainFileName(file.name())) {
      return Invalid(absl::StrCat(field, ".name: not a plain file name"));
    }
    bytes += file.size();
    if (file.size() > static_cast<uint64_t>(limits.max_upload_bytes) ||
        bytes > static_cast<uint64_t>(limits.max_upload_bytes)) {
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          absl::StrCat("header.files: more than max_upload_bytes (",
                                       limits.max_upload_bytes, ") in all"));
    }
    if (file.kind() == v1::FILE_KIND_MESH) {
      if (!IsMeshFile(file.name())) {
        return Invalid(absl::StrCat(field, ".name: '", file.name(),
                                    "' is not .off, .obj, .ply or .stl"));
      }
      if (++meshes > limits.max_shapes) {
        return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                            absl::StrCat("header.files: more than max_shapes (",
                                         limits.max_shapes, ") meshes"));
      }
      request->input.meshes.push_back({file.name(), std::string()});
    } else if (file.kind() == v1::FILE_KIND_INITIAL_MAPS) {
      if (request->input.initial_maps_csv) {
        return Invalid(absl::StrCat(field, ": a second initial-maps file"));
      }
      request->input.initial_maps_csv.emplace();
      request->input.initial_maps_name = file.name();
    } else {
      return Invalid(absl::StrCat(field, ".kind: must be MESH or INITIAL_MAPS"));
    }
  }
  request->collection = header.collection();
  request->options = *std::move(options);
  return grpc::Status::OK;
}

grpc::Status BuildUpload::TakeHeader(const v1::BuildHeader& header) {
  if (header_) return Invalid("header: sent twice");
  if (grpc::Status s = ReadBuildHeader(header, service_.limits(), &request_); !s.ok()) {
    return s;
  }
  // Pointers into the strings are taken once the vectors no longer grow.
  int mesh = 0;
  for (const v1::UploadFile& file : header.files()) {
    contents_.push_back(file.kind() == v1::FILE_KIND_MESH
                            ? &request_.input.meshes[mesh++].bytes
                            : &*request_.input.initial_maps_csv);
  }
  header_ = header;
  return grpc::Status::OK;
}

grpc::Status BuildUpload::TakeChunk(const v1::FileChunk& chunk) {
  if (!header_) return Invalid("upload: the first message must be the header");
  if (chunk.file() >= contents_.size()) {
    return Invalid(
        absl::StrCat("chunk.file: ", chunk.file(), " is not a file of the header"));
  }
  std::string& content = *contents_[chunk.file()];
  const v1::UploadFile& file = header_->files(static_cast<int>(chunk.file()));
  if (chunk.offset() != content.size()) {
    return Invalid(absl::StrCat("chunk.offset: ", chunk.offset(), " for ", file.name(),
                                ", expected ", content.size()));
  }
  if (content.size() + chunk.data().size() > file.size()) {
    return Invalid(absl::StrCat("chunk.data: ", file.name(), " is longer than its size ",
                                file.size()));
  }
  if (content.empty()) content.reserve(file.size());  // size checked against the limit
  content.append(chunk.data());
  return grpc::Status::OK;
}

grpc::Status BuildUpload::StartJob() {
  if (!header_) return Invalid("upload: no header was sent");
  for (size_t k = 0; k < contents_.size(); ++k) {
    const v1::UploadFile& file = header_->files(static_cast<int>(k));
    if (contents_[k]->size() != file.size()) {
      return Invalid(absl::StrCat("header.files[", k, "]: ", file.name(), " has ",
                                  contents_[k]->size(), " of its ", file.size(),
                                  " bytes"));
    }
  }
  absl::StatusOr<std::shared_ptr<BuildJob>> job =
      service_.jobs->Start(std::move(request_));
  if (!job.ok()) return ToGrpcStatus(job.status());
  response_->set_job_id((*job)->id());
  response_->set_collection((*job)->collection());
  response_->set_state((*job)->state());
  return grpc::Status::OK;
}

}  // namespace cmaps::server
