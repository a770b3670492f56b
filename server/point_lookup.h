// LookupPoints and StreamLookup: images of source vertices through their nearest
// samples (eq 15), as `cmaps lookup --vertex` computes them.
#ifndef CMAPS_SERVER_POINT_LOOKUP_H_
#define CMAPS_SERVER_POINT_LOOKUP_H_

#include <map>
#include <string>

#include "cmaps/v1/maps.pb.h"
#include "collection_registry.h"
#include "service_context.h"

namespace cmaps::server {

// What one answer may hold: points asked, and bytes of the serialized response (a
// stock client's 4 MiB for the unary RPC, one streamed message for StreamLookup).
struct LookupBounds {
  int max_points = 0;
  size_t max_bytes = 0;
};

// Requests of up to this many points are answered in the reaction (a few hundred
// microseconds at most); bigger ones on the worker pool.
inline constexpr int kInlineLookupPoints = 4096;

// Vertices and samples asked by `request`.
int64_t PointCount(const v1::LookupPointsRequest& request);

// Answers `request` from `version`. Every vertex id is checked before any is looked
// up, so a bad request answers nothing but its error; an answer that would outgrow
// bounds.max_bytes stops with RESOURCE_EXHAUSTED as soon as it does.
grpc::Status LookupPoints(const LoadedVersion& version,
                          const v1::LookupPointsRequest& request,
                          const LookupBounds& bounds, v1::LookupPointsResponse* response);

// StreamLookup: reads a request, answers it (on the pool when it is big), reads the
// next. Up to kMaxPending answers wait for their write while the next requests are
// read (while they are under kMaxPendingBytes serialized), so a client that pipelines
// small requests is not held to one round trip each, and a slow reader holds the
// server to one answer of at most max_stream_message_bytes at a time.
class LookupStream final
    : public grpc::ServerBidiReactor<v1::LookupPointsRequest, v1::StreamLookupResponse> {
 public:
  LookupStream(grpc::CallbackServerContext* context, const ServiceContext& service);

 private:
  static constexpr size_t kMaxPending = 8;
  static constexpr size_t kMaxPendingBytes = size_t{1} << 20;

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnDone() override { delete this; }

  v1::StreamLookupResponse Answer(const v1::LookupPointsRequest& request);
  // Queues `answer` for its write and goes on.
  void Answered(v1::StreamLookupResponse answer);
  // mutex_ held. Starts the next write or read, or finishes, as the state allows.
  void Continue(std::unique_lock<std::mutex>& lock);

  grpc::CallbackServerContext* const context_;
  const ServiceContext& service_;
  // The version each collection is answered from, fixed at its first request.
  std::map<std::string, VersionPtr, std::less<>> pinned_;

  std::mutex mutex_;
  v1::LookupPointsRequest request_;
  std::deque<v1::StreamLookupResponse> pending_;  // front: being written when writing_
  std::deque<size_t> pending_sizes_;              // their serialized sizes
  size_t pending_bytes_ = 0;                      // and their sum
  bool reading_ = false;
  bool answering_ = false;  // request_ is being answered on the pool
  bool writing_ = false;
  bool reads_done_ = false;
  bool failed_ = false;
  bool finished_ = false;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_POINT_LOOKUP_H_
