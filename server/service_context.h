// What every RPC handler of the server shares: the loaded collections, the pools and
// caches for heavy work, the limits and the token check.
#ifndef CMAPS_SERVER_SERVICE_CONTEXT_H_
#define CMAPS_SERVER_SERVICE_CONTEXT_H_

#include "auth.h"
#include "build_jobs.h"
#include "collection_registry.h"
#include "collection_store.h"
#include "dense_map_cache.h"
#include "server_options.h"
#include "worker_pool.h"

namespace cmaps::server {

struct ServiceContext {
  const ServerOptions* options = nullptr;
  const TokenAuth* auth = nullptr;
  const CollectionStore* store = nullptr;
  CollectionRegistry* registry = nullptr;
  BuildJobs* jobs = nullptr;
  WorkerPool* pool = nullptr;  // dense maps, transfers, statistics
  DenseMapCache* dense_maps = nullptr;

  const ServerLimits& limits() const { return options->limits; }
};

}  // namespace cmaps::server

#endif  // CMAPS_SERVER_SERVICE_CONTEXT_H_
