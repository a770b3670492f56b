// A real cmaps server for tests: in-process on 127.0.0.1 (ephemeral port) over a
// temporary data folder, with client stubs and helpers that drive its RPCs.
#ifndef CMAPS_TESTS_SERVER_SERVER_FIXTURE_H_
#define CMAPS_TESTS_SERVER_SERVER_FIXTURE_H_

#include <grpcpp/grpcpp.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cmaps/v1/collections.grpc.pb.h"
#include "cmaps/v1/maps.grpc.pb.h"
#include "cmaps/v1/transfer.grpc.pb.h"
#include "cmaps_server.h"
#include "test_collection.h"

namespace cmaps::testing_server {

// Stubs on a channel that receives messages of at most kMaxStreamMessageBytes.
struct Stubs {
  explicit Stubs(const std::string& address);
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Collections::Stub> collections;
  std::unique_ptr<v1::Maps::Stub> maps;
  std::unique_ptr<v1::Transfer::Stub> transfer;
};

// Adds "authorization: Bearer <token>" when the token is not empty.
std::unique_ptr<grpc::ClientContext> Context(const std::string& token = "");

struct BuildResult {
  grpc::Status upload;  // of BuildCollection
  std::string job_id;
  v1::BuildEvent final;  // the last event of WatchBuild
  std::vector<v1::BuildEvent> events;
};

// Uploads `files` as collection `name` and watches the job to its end.
BuildResult BuildOverRpc(Stubs& stubs, const std::string& name,
                         const std::vector<UploadFile>& files, int samples = 48,
                         const std::string& token = "");

struct MapResult {
  grpc::Status status;
  std::vector<uint64_t> versions;  // of every chunk
  std::vector<int> source_vertices, target_vertices;
  size_t largest_chunk_bytes = 0;
  int chunks = 0;
};

MapResult ReadMap(Stubs& stubs, const v1::GetMapRequest& request);

v1::CollectionRef Ref(const std::string& name, uint64_t version = 0);

// Starts a server over `data_dir` and waits until it has loaded what is stored there.
std::unique_ptr<server::CmapsServer> StartServer(const std::filesystem::path& data_dir,
                                                 server::ServerOptions options = {});

}  // namespace cmaps::testing_server

#endif  // CMAPS_TESTS_SERVER_SERVER_FIXTURE_H_
