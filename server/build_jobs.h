// The build jobs of the server: started by BuildCollection, run one or a few at a time
// on threads of their own (never on gRPC's), committed as a new version of their
// collection (file first, then the in-memory swap), and recorded under jobs/.
#ifndef CMAPS_SERVER_BUILD_JOBS_H_
#define CMAPS_SERVER_BUILD_JOBS_H_

#include <memory>
#include <mutex>
#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/status/statusor.h"
#include "build_job.h"
#include "collection_registry.h"
#include "collection_store.h"
#include "server_options.h"
#include "worker_pool.h"

namespace cmaps::server {

class BuildJobs {
 public:
  BuildJobs(const CollectionStore& store, CollectionRegistry& registry,
            const ServerOptions& options);
  ~BuildJobs();  // cancels what runs and waits for it

  // Marks the jobs a previous process left queued or running as failed.
  absl::Status RecoverRecords();

  // Queues a build. ALREADY_EXISTS when the collection is being built,
  // RESOURCE_EXHAUSTED when max_queued_builds are waiting or running.
  absl::StatusOr<std::shared_ptr<BuildJob>> Start(BuildRequest request);

  // The job, from this process or (finished) from the records; NotFound otherwise.
  absl::StatusOr<std::shared_ptr<BuildJob>> Find(const std::string& id) const;

  // Asks every job to stop (server shutdown).
  void CancelAll();

 private:
  void Run(const std::shared_ptr<BuildJob>& job, BuildRequest& request);
  absl::StatusOr<uint64_t> Commit(const std::string& collection, BuiltCollection built);
  void WriteRecord(const BuildJob& job) const;
  absl::StatusOr<std::shared_ptr<BuildJob>> ReadRecord(const std::string& id) const;

  const CollectionStore& store_;
  CollectionRegistry& registry_;
  const ServerOptions& options_;
  mutable std::mutex mutex_;
  // Held across a record's read of the job and its write: Start (gRPC thread) and Run
  // (pool thread) write the same jobs/<id>.job, through the same temporary name, and
  // the last rename must carry the newest state.
  mutable std::mutex records_mutex_;
  absl::flat_hash_map<std::string, std::shared_ptr<BuildJob>> jobs_;
  absl::flat_hash_set<std::string> building_;  // collections with an unfinished job
  int unfinished_ = 0;
  std::unique_ptr<WorkerPool> pool_;  // last: joined first on destruction
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_BUILD_JOBS_H_
