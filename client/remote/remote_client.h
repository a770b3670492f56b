// RemoteClient: the cmaps.v1 RPCs the remote commands make, over the generated stubs,
// with every error an absl::Status naming the gRPC code (grpc_errors.h). One channel per
// process; the bearer token (if any) goes into every call's metadata.
#ifndef CMAPS_CLIENT_REMOTE_REMOTE_CLIENT_H_
#define CMAPS_CLIENT_REMOTE_REMOTE_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "cmaps/transfer/attributes.h"
#include "cmaps/v1/collections.grpc.pb.h"
#include "cmaps/v1/maps.grpc.pb.h"
#include "cmaps/v1/transfer.grpc.pb.h"

namespace cmaps::cli::remote {

// Upload chunks: the contract's limit (FileChunk.data at most 1 MiB).
inline constexpr size_t kUploadChunkBytes = size_t{1} << 20;
// Attribute values per AttributeChunk sent: 64k doubles, half a MiB on the wire.
inline constexpr int kTransferChunkValues = 65536;

// What came back from TransferAttributes.
struct TransferredAttributes {
  uint64_t version = 0;
  int64_t target_vertices = 0;
  std::vector<AttributeChannel> channels;  // in the order of the request's channels
};

class RemoteClient {
 public:
  // `address` is host:port; `token` may be empty (no authorization metadata);
  // `credentials` plaintext or TLS. The channel connects lazily, at the first call.
  RemoteClient(std::string address, std::string token,
               std::shared_ptr<grpc::ChannelCredentials> credentials =
                   grpc::InsecureChannelCredentials());

  const std::string& address() const { return address_; }

  // Uploads files[k] (read from disk in kUploadChunkBytes chunks) as header.files(k);
  // header.files' sizes must already be set. Returns the queued job.
  absl::StatusOr<v1::BuildJob> UploadBuild(const v1::BuildHeader& header,
                                           std::span<const std::filesystem::path> files);
  // Streams the job's events to `on_event` until the final one, which is returned.
  absl::StatusOr<v1::BuildEvent> WatchBuild(
      const std::string& job_id,
      const std::function<void(const v1::BuildEvent&)>& on_event);
  // Ends a WatchBuild running on another thread (it returns CANCELLED); a no-op
  // when none runs.
  void StopWatching();
  absl::StatusOr<v1::BuildJob> CancelBuild(const std::string& job_id);

  absl::StatusOr<v1::CollectionInfo> GetCollection(const v1::CollectionRef& ref);

  // Streams the chunks of GetMaps to `consume`; an error it returns cancels the call
  // and is returned.
  absl::Status GetMaps(const v1::GetMapsRequest& request,
                       const std::function<absl::Status(const v1::MapChunk&)>& consume);

  absl::StatusOr<v1::LookupPointsResponse> LookupPoints(
      const v1::LookupPointsRequest& request);
  absl::StatusOr<v1::CycleStats> GetCycleStats(const v1::CollectionRef& ref);

  // The source's channels (each holding one value set per source vertex) carried to
  // the target by the server's dense map phi_ji.
  absl::StatusOr<TransferredAttributes> TransferAttributes(
      const v1::CollectionRef& ref, const std::string& source, const std::string& target,
      std::span<const AttributeChannel> channels);

 private:
  // A context with the token and, for calls that must answer soon, a deadline.
  std::unique_ptr<grpc::ClientContext> NewContext(bool with_deadline = true) const;
  absl::Status Error(const grpc::Status& status, absl::string_view rpc) const;

  std::string address_;
  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::Collections::Stub> collections_;
  std::unique_ptr<v1::Maps::Stub> maps_;
  std::unique_ptr<v1::Transfer::Stub> transfer_;
  std::mutex watch_mutex_;
  grpc::ClientContext* watch_context_ = nullptr;  // of the running WatchBuild
};

}  // namespace cmaps::cli::remote

#endif  // CMAPS_CLIENT_REMOTE_REMOTE_CLIENT_H_
