// cmaps.v1.Collections (proto/cmaps/v1/collections.proto): uploads and build jobs,
// and the collections the server holds.
#ifndef CMAPS_SERVER_COLLECTIONS_SERVICE_H_
#define CMAPS_SERVER_COLLECTIONS_SERVICE_H_

#include "cmaps/v1/collections.grpc.pb.h"
#include "service_context.h"

namespace cmaps::server {

class CollectionsService final : public v1::Collections::CallbackService {
 public:
  explicit CollectionsService(const ServiceContext& service) : service_(service) {}

  grpc::ServerReadReactor<v1::BuildUpload>* BuildCollection(
      grpc::CallbackServerContext* context, v1::BuildJob* response) override;
  grpc::ServerWriteReactor<v1::BuildEvent>* WatchBuild(
      grpc::CallbackServerContext* context,
      const v1::WatchBuildRequest* request) override;
  grpc::ServerUnaryReactor* CancelBuild(grpc::CallbackServerContext* context,
                                        const v1::CancelBuildRequest* request,
                                        v1::BuildJob* response) override;
  grpc::ServerUnaryReactor* ListCollections(
      grpc::CallbackServerContext* context, const v1::ListCollectionsRequest* request,
      v1::ListCollectionsResponse* response) override;
  grpc::ServerUnaryReactor* GetCollection(grpc::CallbackServerContext* context,
                                          const v1::GetCollectionRequest* request,
                                          v1::CollectionInfo* response) override;
  grpc::ServerUnaryReactor* DeleteCollection(
      grpc::CallbackServerContext* context, const v1::DeleteCollectionRequest* request,
      v1::DeleteCollectionResponse* response) override;

 private:
  const ServiceContext& service_;
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_COLLECTIONS_SERVICE_H_
