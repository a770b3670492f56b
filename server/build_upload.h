// BuildCollection: reads the upload (a BuildHeader, then the files' chunks), checks it
// against the limits as it arrives (declared sizes first, so memory never exceeds what
// the header announced and the limit allows), and queues the build job.
#ifndef CMAPS_SERVER_BUILD_UPLOAD_H_
#define CMAPS_SERVER_BUILD_UPLOAD_H_

#include <optional>
#include <string>
#include <vector>

#include "cmaps/v1/collections.grpc.pb.h"
#include "service_context.h"

namespace cmaps::server {

// The core build options a header asks for, or INVALID_ARGUMENT naming the field.
absl::StatusOr<BuildOptions> ToBuildOptions(const v1::BuildOptions& options,
                                            const ServerLimits& limits);

// The header's checks, free of the reactor (fuzz/server_requests_fuzzer.cc reaches
// them): the collection name, the options (ToBuildOptions), each declared file (a plain
// name, a mesh extension or the one initial-maps file, sizes within max_upload_bytes,
// at most max_shapes meshes). Fills `request` (files empty, their bytes still to come)
// or says which field is wrong: INVALID_ARGUMENT or RESOURCE_EXHAUSTED.
grpc::Status ReadBuildHeader(const v1::BuildHeader& header, const ServerLimits& limits,
                             BuildRequest* request);

class BuildUpload final : public grpc::ServerReadReactor<v1::BuildUpload> {
 public:
  BuildUpload(grpc::CallbackServerContext* context, const ServiceContext& service,
              v1::BuildJob* response);

 private:
  void OnReadDone(bool ok) override;
  void OnDone() override { delete this; }

  grpc::Status TakeHeader(const v1::BuildHeader& header);
  grpc::Status TakeChunk(const v1::FileChunk& chunk);
  grpc::Status StartJob();

  grpc::CallbackServerContext* const context_;
  const ServiceContext& service_;
  v1::BuildJob* const response_;
  v1::BuildUpload message_;
  std::optional<v1::BuildHeader> header_;
  BuildRequest request_;
  std::vector<std::string*> contents_;  // per header file: where its bytes go
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_BUILD_UPLOAD_H_
