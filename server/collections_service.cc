#include "collections_service.h"

#include "absl/strings/str_cat.h"
#include "build_upload.h"
#include "build_watch.h"
#include "grpc_status.h"
#include "refused.h"

namespace cmaps::server {

grpc::ServerReadReactor<v1::BuildUpload>* CollectionsService::BuildCollection(
    grpc::CallbackServerContext* context, v1::BuildJob* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kWrite); !s.ok()) {
    return new RefusedRead<v1::BuildUpload>(s);
  }
  return new BuildUpload(context, service_, response);
}

grpc::ServerWriteReactor<v1::BuildEvent>* CollectionsService::WatchBuild(
    grpc::CallbackServerContext* context, const v1::WatchBuildRequest* request) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return new RefusedWrite<v1::BuildEvent>(s);
  }
  absl::StatusOr<std::shared_ptr<BuildJob>> job = service_.jobs->Find(request->job_id());
  if (!job.ok()) return new RefusedWrite<v1::BuildEvent>(ToGrpcStatus(job.status()));
  return new BuildWatch(*std::move(job));
}

grpc::ServerUnaryReactor* CollectionsService::CancelBuild(
    grpc::CallbackServerContext* context, const v1::CancelBuildRequest* request,
    v1::BuildJob* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kWrite); !s.ok()) {
    return FinishUnary(context, s);
  }
  absl::StatusOr<std::shared_ptr<BuildJob>> job = service_.jobs->Find(request->job_id());
  if (!job.ok()) return FinishUnary(context, ToGrpcStatus(job.status()));
  if ((*job)->finished()) {
    return FinishUnary(context, grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                                             "job_id: the job has already ended"));
  }
  (*job)->RequestCancel();
  response->set_job_id((*job)->id());
  response->set_collection((*job)->collection());
  response->set_state((*job)->state());
  return FinishUnary(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* CollectionsService::ListCollections(
    grpc::CallbackServerContext* context, const v1::ListCollectionsRequest*,
    v1::ListCollectionsResponse* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return FinishUnary(context, s);
  }
  for (const auto& [name, versions] : *service_.registry->state()) {
    if (versions.empty()) continue;
    v1::CollectionBrief* brief = response->add_collections();
    brief->set_name(name);
    brief->set_current_version(versions.rbegin()->first);
    brief->set_num_shapes(versions.rbegin()->second->num_shapes());
  }
  return FinishUnary(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* CollectionsService::GetCollection(
    grpc::CallbackServerContext* context, const v1::GetCollectionRequest* request,
    v1::CollectionInfo* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kRead); !s.ok()) {
    return FinishUnary(context, s);
  }
  const auto state = service_.registry->state();
  absl::StatusOr<VersionPtr> version = service_.registry->Resolve(request->ref());
  if (!version.ok()) return FinishUnary(context, ToGrpcStatus(version.status()));
  const LoadedVersion& v = **version;
  response->set_name(v.name());
  response->set_version(v.version());
  if (const auto found = state->find(v.name()); found != state->end()) {
    response->set_current_version(found->second.rbegin()->first);
    for (const auto& [number, loaded] : found->second) response->add_versions(number);
  }
  const std::vector<int>& bases = v.network().base_shapes();
  for (int i = 0; i < v.num_shapes(); ++i) {
    v1::ShapeInfo* shape = response->add_shapes();
    shape->set_name(v.shape(i).name);
    shape->set_num_vertices(v.shape(i).mesh.num_vertices());
    shape->set_num_samples(v.shape(i).num_samples());
    shape->set_is_base(std::find(bases.begin(), bases.end(), i) != bases.end());
  }
  response->set_sigma(v.collection().sigma);
  response->set_snapshot_bytes(v.snapshot_bytes());
  return FinishUnary(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* CollectionsService::DeleteCollection(
    grpc::CallbackServerContext* context, const v1::DeleteCollectionRequest* request,
    v1::DeleteCollectionResponse* response) {
  if (grpc::Status s = service_.auth->Check(*context, Access::kWrite); !s.ok()) {
    return FinishUnary(context, s);
  }
  const std::string& name = request->ref().collection();
  if (absl::Status s = CheckCollectionName(name, "ref.collection"); !s.ok()) {
    return FinishUnary(context, ToGrpcStatus(s));
  }
  const auto state = service_.registry->state();
  const auto found = state->find(name);
  if (found == state->end()) {
    return FinishUnary(
        context,
        grpc::Status(grpc::StatusCode::NOT_FOUND,
                     absl::StrCat("ref.collection: no collection '", name, "'")));
  }
  const uint64_t version = request->ref().version();
  if (version != 0 && !found->second.contains(version)) {
    return FinishUnary(context, grpc::Status(grpc::StatusCode::NOT_FOUND,
                                             absl::StrCat("ref.version: no version ",
                                                          version, " of '", name, "'")));
  }
  if (version != 0 && version == found->second.rbegin()->first &&
      found->second.size() > 1) {
    return FinishUnary(
        context, grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                              "ref.version: the current version can only be deleted "
                              "with the whole collection (version 0)"));
  }
  // Memory first (no new request sees the versions), then the files; running streams
  // keep their versions until they end.
  for (const uint64_t removed : service_.registry->Remove(name, version)) {
    if (absl::Status s = service_.store->RemoveVersion(name, removed); !s.ok()) {
      return FinishUnary(context, ToGrpcStatus(s));
    }
    response->add_deleted_versions(removed);
  }
  (void)service_.store->RemoveCollectionIfEmpty(name);
  return FinishUnary(context, grpc::Status::OK);
}

}  // namespace cmaps::server
