#include "maps_service.h"

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/network/cycle_errors.h"
#include "grpc_status.h"
#include "map_request.h"
#include "map_stream.h"
#include "point_lookup.h"
#include "refused.h"

namespace cmaps::server {
namespace {

using MapWriter = grpc::ServerWriteReactor<v1::MapChunk>;

void FillStats(const QualityStats& stats, v1::StatPair* out) {
  out->set_mean(stats.mean);
  out->set_max(stats.max);
}

// StreamCycleErrors: computes the cycles on the pool, then streams them in chunks of at
// most max_stream_message_bytes (a cycle costs up to 3 names of 64 bytes).
class CycleErrorStream final : public StreamWriter<v1::CycleErrorChunk> {
 public:
  CycleErrorStream(grpc::CallbackServerContext* context, const ServiceContext& service,
                   VersionPtr version, int shape, int max_cycles)
      : StreamWriter(context, service.pool),
        version_(std::move(version)),
        shape_(shape),
        max_cycles_(max_cycles),
        max_bytes_(static_cast<size_t>(service.limits().max_stream_message_bytes)) {
    Start();
  }

 private:
  grpc::Status Work() override {
    absl::StatusOr<std::vector<CycleError>> errors =
        CycleErrorsFrom(version_->network(), version_->collection().shapes,
                        version_->collection().sigma, shape_, max_cycles_);
    if (!errors.ok()) return ToGrpcStatus(errors.status());
    errors_ = *std::move(errors);
    computed_ = true;
    return grpc::Status::OK;
  }

  Produced Next(v1::CycleErrorChunk* out) override {
    if (!computed_) return Produced::kNeedsWork;
    if (sent_all_) return Produced::kEnd;
    out->Clear();
    out->set_version(version_->version());
    // Room for `last` (2 bytes); each cycle adds its size, a tag and a length (<= 3).
    size_t bytes = out->ByteSizeLong() + 2;
    for (; next_ < errors_.size(); ++next_) {
      v1::CycleError* cycle = out->add_cycles();
      for (const int s : errors_[next_].shapes)
        cycle->add_shapes(version_->shape(s).name);
      cycle->set_mean_error(errors_[next_].mean);
      cycle->set_max_error(errors_[next_].max);
      bytes += cycle->ByteSizeLong() + 3;
      if (bytes > max_bytes_ && out->cycles_size() > 1) {
        out->mutable_cycles()->RemoveLast();
        break;
      }
    }
    sent_all_ = next_ == errors_.size();
    out->set_last(sent_all_);
    return Produced::kMessage;
  }

  const VersionPtr version_;
  const int shape_;
  const int max_cycles_;
  const size_t max_bytes_;
  bool computed_ = false;
  bool sent_all_ = false;
  std::vector<CycleError> errors_;
  size_t next_ = 0;
};

}  // namespace

absl::StatusOr<VersionPtr> MapsService::OpenMapRequest(
    const grpc::CallbackServerContext& context, const v1::CollectionRef& ref,
    v1::MapLevel level) const {
  if (grpc::Status s = service_.auth->Check(context, Access::kRead); !s.ok()) {
    return absl::Status(static_cast<absl::StatusCode>(s.error_code()), s.error_message());
  }
  CMAPS_RETURN_IF_ERROR(CheckMapLevel(level));
  return service_.registry->Resolve(ref);
}

MapWriter* MapsService::GetMap(grpc::CallbackServerContext* context,
                               const v1::GetMapRequest* request) {
  absl::StatusOr<VersionPtr> version =
      OpenMapRequest(*context, request->ref(), request->level());
  if (!version.ok()) {
    return new RefusedWrite<v1::MapChunk>(ToGrpcStatus(version.status()));
  }
  absl::StatusOr<std::pair<int, int>> ij = MapRequestPair(**version, *request);
  if (!ij.ok()) return new RefusedWrite<v1::MapChunk>(ToGrpcStatus(ij.status()));
  return new MapStream(context, service_, *std::move(version), {*ij}, request->level());
}

MapWriter* MapsService::GetMaps(grpc::CallbackServerContext* context,
                                const v1::GetMapsRequest* request) {
  absl::StatusOr<VersionPtr> version =
      OpenMapRequest(*context, request->ref(), request->level());
  if (!version.ok()) {
    return new RefusedWrite<v1::MapChunk>(ToGrpcStatus(version.status()));
  }
  absl::StatusOr<std::vector<std::pair<int, int>>> pairs =
      MapsRequestPairs(**version, *request);
  if (!pairs.ok()) return new RefusedWrite<v1::MapChunk>(ToGrpcStatus(pairs.status()));
  return new MapStream(context, service_, *std::move(version), *std::move(pairs),
                       request->level(), request->initial());
}

grpc::ServerUnaryReactor* MapsService::LookupPoints(
    grpc::CallbackServerContext* context, const v1::LookupPointsRequest* request,
    v1::LookupPointsResponse* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return FinishUnary(context, s);
  }
  absl::StatusOr<VersionPtr> version = service_.registry->Resolve(request->ref());
  if (!version.ok()) return FinishUnary(context, ToGrpcStatus(version.status()));
  // The answer must reach a stock client, whose receive limit is 4 MiB.
  const LookupBounds bounds{service_.limits().max_lookup_points,
                            GRPC_DEFAULT_MAX_RECV_MESSAGE_LENGTH};
  const auto answer = [request, response, bounds, version = *std::move(version)] {
    return server::LookupPoints(*version, *request, bounds, response);
  };
  if (PointCount(*request) <= kInlineLookupPoints) return FinishUnary(context, answer());
  return FinishUnaryOnPool(context, *service_.pool, answer);
}

grpc::ServerBidiReactor<v1::LookupPointsRequest, v1::StreamLookupResponse>*
MapsService::StreamLookup(grpc::CallbackServerContext* context) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return new RefusedBidi<v1::LookupPointsRequest, v1::StreamLookupResponse>(s);
  }
  return new LookupStream(context, service_);
}

grpc::ServerUnaryReactor* MapsService::GetCycleStats(
    grpc::CallbackServerContext* context, const v1::GetCycleStatsRequest* request,
    v1::CycleStats* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return FinishUnary(context, s);
  }
  absl::StatusOr<VersionPtr> version = service_.registry->Resolve(request->ref());
  if (!version.ok()) return FinishUnary(context, ToGrpcStatus(version.status()));
  // The first call evaluates every map (tens of ms): on the pool.
  return FinishUnaryOnPool(
      context, *service_.pool, [response, version = *std::move(version)] {
        const absl::StatusOr<QualityReport> quality = version->Quality();
        if (!quality.ok()) return ToGrpcStatus(quality.status());
        response->set_version(version->version());
        FillStats(quality->neighbor, response->mutable_neighbor());
        FillStats(quality->cycle, response->mutable_cycle());
        response->set_qual_nb(quality->qual_nb);
        response->set_qual_cycle(quality->qual_cycle);
        response->set_num_two_cycles(quality->num_two_cycles);
        response->set_num_three_cycles(quality->num_three_cycles);
        response->set_cycles_sampled(quality->cycles_sampled);
        response->set_sigma(quality->sigma);
        for (size_t i = 0; i < quality->per_shape.size(); ++i) {
          v1::ShapeCycleStats* shape = response->add_shapes();
          shape->set_shape(version->shape(static_cast<int>(i)).name);
          FillStats(quality->per_shape[i].neighbor, shape->mutable_neighbor());
          FillStats(quality->per_shape[i].cycle, shape->mutable_cycle());
        }
        return grpc::Status::OK;
      });
}

grpc::ServerWriteReactor<v1::CycleErrorChunk>* MapsService::StreamCycleErrors(
    grpc::CallbackServerContext* context, const v1::StreamCycleErrorsRequest* request) {
  using Refused = RefusedWrite<v1::CycleErrorChunk>;
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return new Refused(s);
  }
  absl::StatusOr<VersionPtr> version = service_.registry->Resolve(request->ref());
  if (!version.ok()) return new Refused(ToGrpcStatus(version.status()));
  absl::StatusOr<int> shape = (*version)->FindShape(request->shape(), "shape");
  if (!shape.ok()) return new Refused(ToGrpcStatus(shape.status()));
  if (request->max_cycles() < 0) {
    return new Refused(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                    "max_cycles: must be >= 0 (0: the default 10,000)"));
  }
  const int max_cycles = request->max_cycles() == 0 ? 10'000 : request->max_cycles();
  return new CycleErrorStream(context, service_, *std::move(version), *shape, max_cycles);
}

}  // namespace cmaps::server
