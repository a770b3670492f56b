// lookup: unary LookupPoints of --lookup-points random vertices of a random pair.
#include "lookup_checks.h"
#include "scenario.h"
#include "scenarios.h"

namespace cmaps::load {
namespace {

class LookupScenario final : public Scenario {
 public:
  using Scenario::Scenario;

  void Start(int client, uint64_t seed, Clock::time_point intended,
             std::function<void()> done) override {
    Rng rng(seed);
    auto call = std::make_shared<Call>();
    call->context = context_.NewContext();
    call->request = RandomLookup(context_.target, context_.options->lookup_points, rng);
    context_.clients[client]->maps->async()->LookupPoints(
        call->context.get(), &call->request, &call->response,
        [this, call, intended, done = std::move(done)](grpc::Status status) {
          Finish(*call, status, intended);
          done();
        });
  }

 private:
  struct Call {
    std::unique_ptr<grpc::ClientContext> context;
    v1::LookupPointsRequest request;
    v1::LookupPointsResponse response;
  };

  void Finish(const Call& call, const grpc::Status& status, Clock::time_point intended) {
    Sample sample{Nanoseconds(intended), status.error_code(), 0, 0,
                  status.error_message()};
    if (status.ok()) {
      sample.items = call.response.images_size();
      sample.bytes = static_cast<int64_t>(call.response.ByteSizeLong());
      stats_.SawVersion(call.response.version());
      if (context_.reference != nullptr) {
        const std::string wrong = CheckLookup(
            *context_.reference, call.response.version(), call.request, call.response);
        if (!wrong.empty()) stats_.Error(wrong);
      }
    }
    stats_.Record(sample);
  }
};

}  // namespace

std::unique_ptr<Scenario> MakeLookupScenario(const LoadContext& context,
                                             const std::atomic<Phase>* phase) {
  return std::make_unique<LookupScenario>("lookup", context, phase);
}

}  // namespace cmaps::load
