// A scenario issues one kind of operation against the server (a unary lookup, a
// StreamLookup stream, a GetMap, a transfer, GetCycleStats) on the gRPC callback API,
// checks each answer (with --verify) and records it in its ScenarioStats. The driver
// decides when operations start (closed or open loop); a scenario only starts them.
#ifndef CMAPS_CLIENT_LOAD_SCENARIO_H_
#define CMAPS_CLIENT_LOAD_SCENARIO_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cmaps/v1/maps.grpc.pb.h"
#include "cmaps/v1/transfer.grpc.pb.h"
#include "load_options.h"
#include "map_digests.h"
#include "reference.h"
#include "scenario_stats.h"

namespace cmaps::load {

using Clock = std::chrono::steady_clock;

// One channel (its own TCP connection) with the stubs the scenarios use.
struct Client {
  Client(const std::string& address, int index,
         std::shared_ptr<grpc::ChannelCredentials> credentials);
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Maps::Stub> maps;
  std::unique_ptr<v1::Transfer::Stub> transfer;
};

// The collection as the scenarios see it (from GetCollection).
struct Target {
  std::string collection;
  uint64_t version = 0;  // current when the run started
  std::vector<std::string> shapes;
  std::vector<int> vertices;  // per shape
  // Vertex-level pairs: (k, k+1) and (k+1, k) for the first --dense-pairs k.
  std::vector<std::pair<int, int>> dense_pairs;
  int largest = 0;  // the shape with the most vertices
};

struct LoadContext {
  const LoadOptions* options = nullptr;
  std::vector<std::unique_ptr<Client>> clients;
  Target target;
  Reference* reference = nullptr;  // with --verify
  MapDigests* digests = nullptr;   // with --verify
  std::unique_ptr<grpc::ClientContext> NewContext() const;
};

// A small, fast random generator (SplitMix64), one per operation.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  int Below(int n) { return static_cast<int>(Next() % static_cast<uint64_t>(n)); }
  double Uniform() { return (Next() >> 11) * (1.0 / 9007199254740992.0); }

 private:
  uint64_t state_;
};

class Scenario {
 public:
  Scenario(std::string name, const LoadContext& context, const std::atomic<Phase>* phase)
      : context_(context), stats_(std::move(name), phase) {}
  virtual ~Scenario() = default;

  // Starts one operation on client `client`; `done` runs exactly once, when it has
  // ended. Latency counts from `intended` (the scheduled start, in the open loop).
  virtual void Start(int client, uint64_t seed, Clock::time_point intended,
                     std::function<void()> done) = 0;

  ScenarioStats& stats() { return stats_; }
  const LoadContext& context() const { return context_; }

 protected:
  static uint64_t Nanoseconds(Clock::time_point since) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - since)
        .count();
  }
  const LoadContext& context_;
  ScenarioStats stats_;
};

// The scenario called `name` (one of kScenarioNames).
std::unique_ptr<Scenario> MakeScenario(const std::string& name,
                                       const LoadContext& context,
                                       const std::atomic<Phase>* phase);

// Its operations in flight in the closed loop (from the options).
int ScenarioConcurrency(const std::string& name, const LoadOptions& options);

}  // namespace cmaps::load

#endif  // CMAPS_CLIENT_LOAD_SCENARIO_H_
