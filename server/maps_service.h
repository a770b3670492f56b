// cmaps.v1.Maps (proto/cmaps/v1/maps.proto): whole maps, point lookups and the
// cycle-consistency statistics of a loaded version.
#ifndef CMAPS_SERVER_MAPS_SERVICE_H_
#define CMAPS_SERVER_MAPS_SERVICE_H_

#include "cmaps/v1/maps.grpc.pb.h"
#include "collection_registry.h"
#include "service_context.h"

namespace cmaps::server {

class MapsService final : public v1::Maps::CallbackService {
 public:
  explicit MapsService(const ServiceContext& service) : service_(service) {}

  grpc::ServerWriteReactor<v1::MapChunk>* GetMap(
      grpc::CallbackServerContext* context, const v1::GetMapRequest* request) override;
  grpc::ServerWriteReactor<v1::MapChunk>* GetMaps(
      grpc::CallbackServerContext* context, const v1::GetMapsRequest* request) override;
  grpc::ServerUnaryReactor* LookupPoints(grpc::CallbackServerContext* context,
                                         const v1::LookupPointsRequest* request,
                                         v1::LookupPointsResponse* response) override;
  grpc::ServerBidiReactor<v1::LookupPointsRequest, v1::StreamLookupResponse>*
  StreamLookup(grpc::CallbackServerContext* context) override;
  grpc::ServerUnaryReactor* GetCycleStats(grpc::CallbackServerContext* context,
                                          const v1::GetCycleStatsRequest* request,
                                          v1::CycleStats* response) override;
  grpc::ServerWriteReactor<v1::CycleErrorChunk>* StreamCycleErrors(
      grpc::CallbackServerContext* context,
      const v1::StreamCycleErrorsRequest* request) override;

 private:
  // The token check, the level check and the version of a GetMap / GetMaps request.
  absl::StatusOr<VersionPtr> OpenMapRequest(const grpc::CallbackServerContext& context,
                                            const v1::CollectionRef& ref,
                                            v1::MapLevel level) const;

  const ServiceContext& service_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_MAPS_SERVICE_H_
