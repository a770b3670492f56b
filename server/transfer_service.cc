#include "transfer_service.h"

#include <mutex>

#include "absl/strings/str_cat.h"
#include "cmaps/transfer/attributes.h"
#include "convert/attribute_kind.h"
#include "grpc_status.h"
#include "map_stream.h"
#include "refused.h"

namespace cmaps::server {
namespace {

grpc::Status Invalid(std::string message) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::move(message));
}

// Reads the source's attributes, computes phi_ji on the pool, then streams the
// target's attributes one message at a time.
class TransferStream final
    : public grpc::ServerBidiReactor<v1::TransferRequest, v1::TransferResult> {
 public:
  TransferStream(grpc::CallbackServerContext* context, const ServiceContext& service)
      : context_(context), service_(service) {
    StartRead(&request_);
  }

 private:
  void OnReadDone(bool ok) override {
    grpc::Status status;
    if (!ok) {
      if (context_->IsCancelled()) {
        Finish(grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client"));
        return;
      }
      status = Compute();
      if (!status.ok()) Finish(status);
      return;
    }
    if (request_.has_header()) {
      status = TakeHeader(request_.header());
    } else if (request_.has_chunk()) {
      status = TakeChunk(request_.chunk());
    } else {
      status = Invalid("a message holds neither a header nor a chunk");
    }
    if (!status.ok()) {
      Finish(status);
      return;
    }
    StartRead(&request_);
  }

  grpc::Status TakeHeader(const v1::TransferHeader& header) {
    if (version_) return Invalid("header: sent twice");
    absl::StatusOr<VersionPtr> version = service_.registry->Resolve(header.ref());
    if (!version.ok()) return ToGrpcStatus(version.status());
    absl::StatusOr<int> i = (*version)->FindShape(header.source(), "header.source");
    if (!i.ok()) return ToGrpcStatus(i.status());
    absl::StatusOr<int> j = (*version)->FindShape(header.target(), "header.target");
    if (!j.ok()) return ToGrpcStatus(j.status());
    if (header.channels_size() == 0) return Invalid("header.channels: none");
    if (header.channels_size() > kMaxTransferChannels) {
      return grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("header.channels: more than ", kMaxTransferChannels));
    }
    source_vertices_ = (*version)->shape(*i).mesh.num_vertices();
    int64_t components = 0;
    for (int k = 0; k < header.channels_size(); ++k) {
      const v1::AttributeChannel& in = header.channels(k);
      absl::StatusOr<AttributeKind> kind = convert::FromProtoKind(in.kind());
      if (!kind.ok()) {
        return Invalid(
            absl::StrCat("header.channels[", k, "].", kind.status().message()));
      }
      AttributeChannel channel{
          in.name(),
          *kind,
          in.components() == 0 ? DefaultComponents(*kind) : in.components(),
          {},
          {}};
      if (absl::Status s = channel.Validate(0); !s.ok()) {
        return Invalid(absl::StrCat("header.channels[", k, "]: ", s.message()));
      }
      components += channel.components;
      channels_.push_back(std::move(channel));
    }
    if (components > kMaxTransferComponents ||
        components * source_vertices_ > kMaxTransferValues) {
      return grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("header.channels: ", components, " components per vertex x ",
                       source_vertices_, " vertices is more than the server takes"));
    }
    version_ = *std::move(version);
    source_ = *i;
    target_ = *j;
    return grpc::Status::OK;
  }

  grpc::Status TakeChunk(const v1::AttributeChunk& chunk) {
    if (!version_) return Invalid("the first message must be the header");
    if (chunk.channel() >= channels_.size()) {
      return Invalid(
          absl::StrCat("chunk.channel: ", chunk.channel(), " is not a channel"));
    }
    AttributeChannel& channel = channels_[chunk.channel()];
    if (chunk.first_vertex() != channel.num_vertices()) {
      return Invalid(absl::StrCat("chunk.first_vertex: ", chunk.first_vertex(),
                                  " for channel '", channel.name, "', expected ",
                                  channel.num_vertices()));
    }
    const bool labels = channel.kind == AttributeKind::kLabel;
    if (labels ? chunk.values_size() > 0 : chunk.labels_size() > 0) {
      return Invalid(absl::StrCat("chunk: channel '", channel.name, "' takes ",
                                  labels ? "labels" : "values"));
    }
    const int64_t count = labels ? chunk.labels_size() : chunk.values_size();
    if (!labels && count % channel.components != 0) {
      return Invalid(absl::StrCat("chunk.values: ", count, " is not a multiple of ",
                                  channel.components, " components"));
    }
    const int64_t vertices = labels ? count : count / channel.components;
    if (chunk.first_vertex() + vertices > source_vertices_) {
      return Invalid(absl::StrCat("chunk: values beyond the ", source_vertices_,
                                  " vertices of the source"));
    }
    if (labels) {
      channel.labels.insert(channel.labels.end(), chunk.labels().begin(),
                            chunk.labels().end());
    } else {
      channel.values.insert(channel.values.end(), chunk.values().begin(),
                            chunk.values().end());
    }
    return grpc::Status::OK;
  }

  // The upload is complete: check it, then gather on the pool.
  grpc::Status Compute() {
    if (!version_) return Invalid("no header was sent");
    for (const AttributeChannel& channel : channels_) {
      if (channel.num_vertices() != source_vertices_) {
        return Invalid(absl::StrCat("channel '", channel.name, "': values for ",
                                    channel.num_vertices(), " of the ", source_vertices_,
                                    " source vertices"));
      }
    }
    if (!service_.pool->TrySubmit([this] { Gather(); })) return ServerBusy();
    return grpc::Status::OK;
  }

  void Gather() {
    // phi_ji: target vertices to source vertices.
    absl::StatusOr<MapRows> rows = ComputeMapRows(
        *version_, target_, source_, v1::MAP_LEVEL_VERTICES, *service_.dense_maps);
    absl::StatusOr<std::vector<AttributeChannel>> target =
        rows.ok()
            ? TransferAttributes(channels_, source_vertices_, *rows->target_vertices)
            : absl::StatusOr<std::vector<AttributeChannel>>(rows.status());
    if (!target.ok()) {
      Finish(ToGrpcStatus(target.status()));
      return;
    }
    target_channels_ = *std::move(target);
    target_vertices_ = static_cast<int64_t>(rows->target_vertices->size());
    channels_.clear();
    result_.set_version(version_->version());
    result_.set_target_vertices(static_cast<uint32_t>(target_vertices_));
    StartWrite(&result_);
  }

  void OnWriteDone(bool ok) override {
    if (!ok) {
      Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
      return;
    }
    if (!NextResult()) {
      Finish(grpc::Status::OK);
      return;
    }
    StartWrite(&result_);
  }

  // The next chunk of the target's values into result_, false after the last one.
  bool NextResult() {
    if (sent_last_) return false;
    result_.Clear();
    result_.set_version(version_->version());
    const AttributeChannel& channel = target_channels_[channel_];
    v1::AttributeChunk* chunk = result_.mutable_chunk();
    chunk->set_channel(static_cast<uint32_t>(channel_));
    chunk->set_first_vertex(static_cast<uint32_t>(next_vertex_));
    const bool labels = channel.kind == AttributeKind::kLabel;
    const int64_t per_vertex = labels ? 1 : channel.components;
    const int64_t vertices = std::max<int64_t>(1, kTransferChunkValues / per_vertex);
    const int64_t end = std::min(target_vertices_, next_vertex_ + vertices);
    if (labels) {
      chunk->mutable_labels()->Add(channel.labels.begin() + next_vertex_,
                                   channel.labels.begin() + end);
    } else {
      chunk->mutable_values()->Add(channel.values.begin() + next_vertex_ * per_vertex,
                                   channel.values.begin() + end * per_vertex);
    }
    next_vertex_ = end;
    if (next_vertex_ == target_vertices_) {
      next_vertex_ = 0;
      ++channel_;
    }
    sent_last_ = channel_ == target_channels_.size();
    result_.set_last(sent_last_);
    return true;
  }

  void OnDone() override { delete this; }

  grpc::CallbackServerContext* const context_;
  const ServiceContext& service_;
  v1::TransferRequest request_;
  VersionPtr version_;
  int source_ = 0, target_ = 0;
  int64_t source_vertices_ = 0, target_vertices_ = 0;
  std::vector<AttributeChannel> channels_, target_channels_;
  v1::TransferResult result_;
  size_t channel_ = 0;
  int64_t next_vertex_ = 0;
  bool sent_last_ = false;
};

}  // namespace

grpc::ServerBidiReactor<v1::TransferRequest, v1::TransferResult>*
TransferService::TransferAttributes(grpc::CallbackServerContext* context) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return new RefusedBidi<v1::TransferRequest, v1::TransferResult>(s);
  }
  return new TransferStream(context, service_);
}

}  // namespace cmaps::server
