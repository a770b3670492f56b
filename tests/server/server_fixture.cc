#include "server_fixture.h"

#include <gtest/gtest.h>

#include "testing/sanitizers.h"

namespace cmaps::testing_server {
namespace {

// The client refuses any message over the contract's 1 MiB bound with
// RESOURCE_EXHAUSTED: every test that reads a stream checks the bound on each message.
std::shared_ptr<grpc::Channel> BoundedChannel(const std::string& address) {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(static_cast<int>(server::kMaxStreamMessageBytes));
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(),
                                   arguments);
}

}  // namespace

Stubs::Stubs(const std::string& address)
    : channel(BoundedChannel(address)),
      collections(v1::Collections::NewStub(channel)),
      maps(v1::Maps::NewStub(channel)),
      transfer(v1::Transfer::NewStub(channel)) {}

std::unique_ptr<grpc::ClientContext> Context(const std::string& token) {
  auto context = std::make_unique<grpc::ClientContext>();
  // 120 s covers a build of the test collection in Release; a sanitizer's slowdown
  // stretches it (under TSan builds took 134-250 s, testing/sanitizers.h).
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::seconds(120) * test::kSanitizerSlowdown);
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
  return context;
}

BuildResult BuildOverRpc(Stubs& stubs, const std::string& name,
                         const std::vector<UploadFile>& files, int samples,
                         const std::string& token) {
  BuildResult result;
  v1::BuildJob job;
  {
    auto context = Context(token);
    auto writer = stubs.collections->BuildCollection(context.get(), &job);
    for (const v1::BuildUpload& message : UploadMessages(name, files, samples)) {
      if (!writer->Write(message)) break;
    }
    writer->WritesDone();
    result.upload = writer->Finish();
  }
  if (!result.upload.ok()) return result;
  result.job_id = job.job_id();
  auto context = Context(token);
  v1::WatchBuildRequest watch;
  watch.set_job_id(job.job_id());
  auto reader = stubs.collections->WatchBuild(context.get(), watch);
  v1::BuildEvent event;
  while (reader->Read(&event)) result.events.push_back(event);
  EXPECT_TRUE(reader->Finish().ok());
  if (!result.events.empty()) result.final = result.events.back();
  return result;
}

MapResult ReadMap(Stubs& stubs, const v1::GetMapRequest& request) {
  MapResult result;
  auto context = Context();
  auto reader = stubs.maps->GetMap(context.get(), request);
  v1::MapChunk chunk;
  while (reader->Read(&chunk)) {
    ++result.chunks;
    result.largest_chunk_bytes =
        std::max(result.largest_chunk_bytes, chunk.ByteSizeLong());
    result.versions.push_back(chunk.version());
    EXPECT_EQ(chunk.first_row(), result.target_vertices.size());
    result.source_vertices.insert(result.source_vertices.end(),
                                  chunk.source_vertices().begin(),
                                  chunk.source_vertices().end());
    result.target_vertices.insert(result.target_vertices.end(),
                                  chunk.target_vertices().begin(),
                                  chunk.target_vertices().end());
  }
  result.status = reader->Finish();
  return result;
}

v1::CollectionRef Ref(const std::string& name, uint64_t version) {
  v1::CollectionRef ref;
  ref.set_collection(name);
  ref.set_version(version);
  return ref;
}

std::unique_ptr<server::CmapsServer> StartServer(const std::filesystem::path& data_dir,
                                                 server::ServerOptions options) {
  options.listen = "127.0.0.1:0";
  options.data_dir = data_dir;
  absl::StatusOr<std::unique_ptr<server::CmapsServer>> server =
      server::CmapsServer::Start(options);
  EXPECT_TRUE(server.ok()) << server.status();
  if (!server.ok()) return nullptr;
  (*server)->WaitUntilLoaded();
  return *std::move(server);
}

}  // namespace cmaps::testing_server
