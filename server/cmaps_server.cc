#include "cmaps_server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <omp.h>

#include <condition_variable>
#include <cstdio>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "auth.h"
#include "build_jobs.h"
#include "cmaps/base/input_file.h"
#include "cmaps/base/status_macros.h"
#include "collection_registry.h"
#include "collection_store.h"
#include "collections_service.h"
#include "dense_map_cache.h"
#include "maps_service.h"
#include "service_context.h"
#include "transfer_service.h"
#include "worker_pool.h"

namespace cmaps::server {

struct CmapsServer::Impl {
  explicit Impl(ServerOptions server_options)
      : options(std::move(server_options)),
        store(options.data_dir),
        jobs(store, registry, options),
        dense_maps(options.limits.dense_cache_bytes),
        context{&options, &auth, &store, &registry, &jobs, &pool, &dense_maps},
        collections(context),
        maps(context),
        transfer(context),
        // The pool's threads are the parallelism of queries: core's OpenMP loops inside
        // one query run on one thread, or every query would start a team of its own
        // and the cores would be oversubscribed (4x slower dense maps, measured).
        pool(options.worker_threads, 4 * options.limits.max_concurrent_streams,
             [] { omp_set_num_threads(1); }) {}

  void SetHealth(bool serving) {
    grpc::HealthCheckServiceInterface* health = server->GetHealthCheckService();
    health->SetServingStatus("", serving);
    for (const char* name : kServiceNames) health->SetServingStatus(name, serving);
  }

  // Loads the newest keep_versions versions of every stored collection. A version that
  // cannot be read is reported and left out; the others are served.
  void LoadStored() {
    absl::StatusOr<std::map<std::string, std::vector<uint64_t>>> stored = store.List();
    if (!stored.ok()) {
      std::fprintf(stderr, "cmaps-server: %s\n", stored.status().ToString().c_str());
    } else {
      for (const auto& [name, versions] : *stored) {
        const size_t first = versions.size() > static_cast<size_t>(options.keep_versions)
                                 ? versions.size() - options.keep_versions
                                 : 0;
        for (size_t k = first; k < versions.size(); ++k) {
          absl::StatusOr<VersionPtr> loaded = LoadedVersion::Load(
              name, versions[k], store.VersionPath(name, versions[k]));
          if (!loaded.ok()) {
            std::fprintf(stderr, "cmaps-server: not serving %s version %llu: %s\n",
                         name.c_str(), static_cast<unsigned long long>(versions[k]),
                         loaded.status().ToString().c_str());
            continue;
          }
          registry.Publish(*std::move(loaded), options.keep_versions);
        }
      }
    }
    registry.SetReady();
    {
      std::lock_guard lock(mutex);
      loaded = true;
      if (!shut_down) SetHealth(true);
    }
    loaded_changed.notify_all();
    std::fprintf(stderr, "cmaps-server: serving %zu collection(s)\n",
                 registry.state()->size());
  }

  ServerOptions options;
  TokenAuth auth;
  CollectionStore store;
  CollectionRegistry registry;
  BuildJobs jobs;
  DenseMapCache dense_maps;
  ServiceContext context;
  CollectionsService collections;
  MapsService maps;
  TransferService transfer;
  // After everything its tasks use (the context, the dense-map cache), so that it is
  // joined (~WorkerPool) before they are destroyed: declared before them, the cache was
  // freed by ~Impl while the pool's threads that had read it still ran (TSan, the
  // server of load_test at its SIGTERM, docs/SANITIZERS.md).
  WorkerPool pool;
  std::unique_ptr<grpc::Server> server;
  std::thread loader;
  std::mutex mutex;
  std::condition_variable loaded_changed;
  bool loaded = false;
  bool shut_down = false;
};

CmapsServer::CmapsServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

CmapsServer::~CmapsServer() { Shutdown(std::chrono::milliseconds(0)); }

absl::StatusOr<std::unique_ptr<CmapsServer>> CmapsServer::Start(ServerOptions options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  absl::StatusOr<TokenAuth> auth =
      TokenAuth::FromFiles(options.write_token_file, options.read_token_file);
  if (!auth.ok()) return auth.status();
  std::shared_ptr<grpc::ServerCredentials> credentials =
      grpc::InsecureServerCredentials();
  if (!options.tls_cert_file.empty()) {
    grpc::SslServerCredentialsOptions ssl;
    constexpr uint64_t kMaxPemBytes = 1 << 20;
    CMAPS_ASSIGN_OR_RETURN(
        std::string cert_text,
        ReadInputFile(options.tls_cert_file,
                      absl::StrCat("--tls-cert ", options.tls_cert_file.string()),
                      kMaxPemBytes));
    CMAPS_ASSIGN_OR_RETURN(
        std::string key_text,
        ReadInputFile(options.tls_key_file,
                      absl::StrCat("--tls-key ", options.tls_key_file.string()),
                      kMaxPemBytes));
    ssl.pem_key_cert_pairs.push_back({std::move(key_text), std::move(cert_text)});
    credentials = grpc::SslServerCredentials(ssl);
  }

  auto impl = std::make_unique<Impl>(std::move(options));
  impl->auth = *std::move(auth);
  const ServerOptions& o = impl->options;
  CMAPS_RETURN_IF_ERROR(impl->store.Prepare());
  CMAPS_RETURN_IF_ERROR(impl->jobs.RecoverRecords());

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(o.listen, credentials, &port);
  builder.SetMaxReceiveMessageSize(o.limits.max_message_bytes);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS,
                             o.limits.max_concurrent_streams);
  if (o.max_connection_age_seconds > 0) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS,
                               o.max_connection_age_seconds * 1000);
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS,
                               static_cast<int>(o.grace_seconds * 1000));
  }
  builder.RegisterService(&impl->collections);
  builder.RegisterService(&impl->maps);
  builder.RegisterService(&impl->transfer);
  impl->server = builder.BuildAndStart();
  if (impl->server == nullptr || port == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", o.listen));
  }
  impl->SetHealth(false);
  if (impl->auth.open()) {
    std::fprintf(stderr, "cmaps-server: no token configured: every RPC is open\n");
  }
  std::fprintf(stderr, "cmaps-server: listening on port %d, data in %s\n", port,
               o.data_dir.string().c_str());
  Impl* raw = impl.get();
  impl->loader = std::thread([raw] { raw->LoadStored(); });
  std::unique_ptr<CmapsServer> server(new CmapsServer(std::move(impl)));
  server->port_ = port;
  return server;
}

void CmapsServer::WaitUntilLoaded() {
  std::unique_lock lock(impl_->mutex);
  impl_->loaded_changed.wait(lock, [this] { return impl_->loaded; });
}

void CmapsServer::Shutdown(std::chrono::milliseconds grace) {
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->shut_down) return;
    impl_->shut_down = true;
    impl_->SetHealth(false);
  }
  if (impl_->loader.joinable()) impl_->loader.join();
  impl_->jobs.CancelAll();
  // In-flight RPCs get `grace` to finish; then they are cancelled, and every reactor
  // finishes on cancellation, so this returns.
  impl_->server->Shutdown(std::chrono::system_clock::now() + grace);
  impl_->server->Wait();
}

}  // namespace cmaps::server
