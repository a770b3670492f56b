#include "scenario.h"

#include "absl/strings/str_cat.h"
#include "scenarios.h"

namespace cmaps::load {

Client::Client(const std::string& address, int index,
               std::shared_ptr<grpc::ChannelCredentials> credentials) {
  grpc::ChannelArguments arguments;
  // A distinct argument per channel, so that channels never share a connection.
  arguments.SetInt("cmaps.load.client", index);
  arguments.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  arguments.SetMaxReceiveMessageSize(16 << 20);
  channel = grpc::CreateCustomChannel(address, std::move(credentials), arguments);
  maps = v1::Maps::NewStub(channel);
  transfer = v1::Transfer::NewStub(channel);
}

std::unique_ptr<grpc::ClientContext> LoadContext::NewContext() const {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(
      std::chrono::system_clock::now() +
      std::chrono::milliseconds(static_cast<int64_t>(options->deadline_seconds * 1000)));
  return context;
}

uint64_t Rng::Next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

int ScenarioConcurrency(const std::string& name, const LoadOptions& options) {
  if (name == "lookup") return options.outstanding;
  if (name == "stream_lookup") return options.streams;
  if (name == "getmap_samples" || name == "getmap_vertices") {
    return options.getmap_concurrency;
  }
  if (name == "transfer") return options.transfer_concurrency;
  return options.cycle_concurrency;
}

}  // namespace cmaps::load

namespace cmaps::load {

std::unique_ptr<Scenario> MakeScenario(const std::string& name,
                                       const LoadContext& context,
                                       const std::atomic<Phase>* phase) {
  if (name == "lookup") return MakeLookupScenario(context, phase);
  if (name == "stream_lookup") return MakeStreamLookupScenario(context, phase);
  if (name == "getmap_samples") {
    return MakeGetMapScenario(v1::MAP_LEVEL_SAMPLES, context, phase);
  }
  if (name == "getmap_vertices") {
    return MakeGetMapScenario(v1::MAP_LEVEL_VERTICES, context, phase);
  }
  if (name == "transfer") return MakeTransferScenario(context, phase);
  return MakeCycleStatsScenario(context, phase);
}

}  // namespace cmaps::load
