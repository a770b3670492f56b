#include "point_lookup.h"

#include "absl/strings/str_cat.h"
#include "grpc_status.h"

namespace cmaps::server {

namespace {

// InvalidArgument unless every id of `ids` (field `field`) is in [0, count).
grpc::Status CheckIds(const google::protobuf::RepeatedField<int32_t>& ids,
                      absl::string_view field, absl::string_view what, int count,
                      const std::string& shape) {
  for (int k = 0; k < ids.size(); ++k) {
    if (ids[k] < 0 || ids[k] >= count) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          absl::StrCat(field, "[", k, "]: ", ids[k], " is not a ", what,
                                       " of ", shape, " (0..", count - 1, ")"));
    }
  }
  return grpc::Status::OK;
}

grpc::Status AnswerTooBig(size_t max_bytes, int answered, int64_t points) {
  return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                      absl::StrCat("vertices and samples: the answer outgrows ",
                                   max_bytes, " bytes after ", answered, " of ", points,
                                   " points; ask for fewer points per request"));
}

}  // namespace

int64_t PointCount(const v1::LookupPointsRequest& request) {
  return int64_t{request.vertices_size()} + request.samples_size();
}

grpc::Status LookupPoints(const LoadedVersion& version,
                          const v1::LookupPointsRequest& request,
                          const LookupBounds& bounds,
                          v1::LookupPointsResponse* response) {
  const absl::StatusOr<int> i = version.FindShape(request.source(), "source");
  if (!i.ok()) return ToGrpcStatus(i.status());
  const absl::StatusOr<int> j = version.FindShape(request.target(), "target");
  if (!j.ok()) return ToGrpcStatus(j.status());
  const int64_t points = PointCount(request);
  if (points > bounds.max_points) {
    return grpc::Status(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat("vertices and samples: ", points, " points, more than the limit of ",
                     bounds.max_points));
  }
  const Shape& source = version.shape(*i);
  const Shape& target = version.shape(*j);
  if (grpc::Status s = CheckIds(request.vertices(), "vertices", "vertex",
                                source.mesh.num_vertices(), source.name);
      !s.ok()) {
    return s;
  }
  if (grpc::Status s = CheckIds(request.samples(), "samples", "sample",
                                source.num_samples(), source.name);
      !s.ok()) {
    return s;
  }
  response->set_version(version.version());
  response->mutable_images()->Reserve(static_cast<int>(points));
  // Each image adds its size, a tag and a length (<= 3 bytes).
  size_t bytes = response->ByteSizeLong();
  // A vertex goes through its nearest sample; a sample is its own vertex's image.
  const auto look_up = [&](int vertex, int sample) -> grpc::Status {
    absl::StatusOr<PointLookup> found = PointLookup{};
    if (request.with_route()) {
      found = version.network().Lookup(*i, sample, *j, /*with_route=*/true);
      if (!found.ok()) return ToGrpcStatus(found.status());
    } else {  // the ids are checked above: no status per point
      float distance;
      found->image = version.network().index().Image(*i, sample, *j, &distance);
      if (found->image != kUnmapped) found->distance = distance;
    }
    v1::PointImage* image = response->add_images();
    image->set_source_vertex(vertex);
    image->set_source_sample(sample);
    image->set_target_sample(found->image == kUnmapped ? -1 : found->image);
    image->set_target_vertex(found->image == kUnmapped ? -1
                                                       : target.samples[found->image]);
    image->set_distance(found->distance);
    for (const int shape : found->route) image->add_route(version.shape(shape).name);
    bytes += image->ByteSizeLong() + 3;
    if (bytes > bounds.max_bytes) {
      return AnswerTooBig(bounds.max_bytes, response->images_size() - 1, points);
    }
    return grpc::Status::OK;
  };
  for (const int v : request.vertices()) {
    if (grpc::Status s = look_up(v, source.vertex_to_sample[v]); !s.ok()) return s;
  }
  for (const int sample : request.samples()) {
    if (grpc::Status s = look_up(source.samples[sample], sample); !s.ok()) return s;
  }
  return grpc::Status::OK;
}

LookupStream::LookupStream(grpc::CallbackServerContext* context,
                           const ServiceContext& service)
    : context_(context), service_(service) {
  std::unique_lock lock(mutex_);
  Continue(lock);
}

v1::StreamLookupResponse LookupStream::Answer(const v1::LookupPointsRequest& request) {
  v1::StreamLookupResponse answer;
  answer.set_request_id(request.request_id());
  VersionPtr version;
  if (const auto found = pinned_.find(request.ref().collection());
      found != pinned_.end() && (request.ref().version() == 0 ||
                                 request.ref().version() == found->second->version())) {
    version = found->second;
  } else {
    absl::StatusOr<VersionPtr> resolved = service_.registry->Resolve(request.ref());
    if (!resolved.ok()) {
      ToItemStatus(ToGrpcStatus(resolved.status()), answer.mutable_status());
      return answer;
    }
    version = *std::move(resolved);
    pinned_.try_emplace(request.ref().collection(), version);
  }
  answer.set_version(version->version());
  // Room for the answer's own request_id, version and the response's tag and length.
  const size_t envelope = 32;
  const LookupBounds bounds{
      service_.limits().max_lookup_points,
      static_cast<size_t>(service_.limits().max_stream_message_bytes) - envelope};
  const grpc::Status status =
      LookupPoints(*version, request, bounds, answer.mutable_response());
  if (!status.ok()) {
    answer.clear_response();
    ToItemStatus(status, answer.mutable_status());
  }
  return answer;
}

void LookupStream::OnReadDone(bool ok) {
  {
    std::lock_guard lock(mutex_);
    reading_ = false;
    reads_done_ = !ok;
    answering_ = ok;  // request_ is in use: no read and no Finish until it is answered
  }
  if (!ok) {
    std::unique_lock lock(mutex_);
    Continue(lock);
  } else if (PointCount(request_) <= kInlineLookupPoints) {
    Answered(Answer(request_));  // small: here, in the reaction
  } else if (!service_.pool->TrySubmit([this] { Answered(Answer(request_)); })) {
    v1::StreamLookupResponse busy;
    busy.set_request_id(request_.request_id());
    ToItemStatus(ServerBusy(), busy.mutable_status());
    Answered(std::move(busy));
  }
}

void LookupStream::Answered(v1::StreamLookupResponse answer) {
  std::unique_lock lock(mutex_);
  answering_ = false;
  pending_sizes_.push_back(answer.ByteSizeLong());
  pending_bytes_ += pending_sizes_.back();
  pending_.push_back(std::move(answer));
  Continue(lock);
}

void LookupStream::OnWriteDone(bool ok) {
  std::unique_lock lock(mutex_);
  writing_ = false;
  pending_bytes_ -= pending_sizes_.front();
  pending_sizes_.pop_front();
  pending_.pop_front();
  if (!ok) failed_ = true;
  Continue(lock);
}

void LookupStream::Continue(std::unique_lock<std::mutex>& lock) {
  if (finished_) return;
  if (failed_ || context_->IsCancelled()) {
    // Finish once the operation in flight ends.
    if (reading_ || writing_ || answering_) return;
    finished_ = true;
    lock.unlock();
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the stream was cancelled"));
    return;
  }
  if (!writing_ && !pending_.empty()) {
    writing_ = true;
    StartWrite(&pending_.front());
  }
  if (!reading_ && !answering_ && !reads_done_ && pending_.size() < kMaxPending &&
      pending_bytes_ < kMaxPendingBytes) {
    reading_ = true;
    StartRead(&request_);
  }
  if (reads_done_ && !reading_ && !answering_ && !writing_ && pending_.empty()) {
    finished_ = true;
    lock.unlock();
    Finish(grpc::Status::OK);
  }
}

}  // namespace cmaps::server
