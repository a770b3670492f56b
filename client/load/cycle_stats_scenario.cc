// cycle_stats: unary GetCycleStats, checked against EvaluateQuality on the snapshot
// of the version that answered.
#include "absl/strings/str_cat.h"
#include "scenario.h"
#include "scenarios.h"

namespace cmaps::load {
namespace {

bool Same(const v1::StatPair& got, const QualityStats& expected) {
  return got.mean() == expected.mean && got.max() == expected.max;
}

// "" when `stats` is the library's report.
std::string CheckStats(Reference& reference, const v1::CycleStats& stats) {
  absl::StatusOr<VersionReference*> version = reference.Get(stats.version());
  if (!version.ok()) return std::string(version.status().message());
  absl::StatusOr<QualityReport> expected = (*version)->Quality();
  if (!expected.ok()) return std::string(expected.status().message());
  bool same = Same(stats.neighbor(), expected->neighbor) &&
              Same(stats.cycle(), expected->cycle) &&
              stats.qual_nb() == expected->qual_nb &&
              stats.qual_cycle() == expected->qual_cycle &&
              stats.num_two_cycles() == expected->num_two_cycles &&
              stats.num_three_cycles() == expected->num_three_cycles &&
              stats.shapes_size() == static_cast<int>(expected->per_shape.size());
  for (int i = 0; same && i < stats.shapes_size(); ++i) {
    same = stats.shapes(i).shape() == (*version)->collection().shapes[i].name &&
           Same(stats.shapes(i).neighbor(), expected->per_shape[i].neighbor) &&
           Same(stats.shapes(i).cycle(), expected->per_shape[i].cycle);
  }
  return same ? ""
              : absl::StrCat("GetCycleStats of version ", stats.version(),
                             " differs from the library's quality report");
}

class CycleStatsScenario final : public Scenario {
 public:
  using Scenario::Scenario;

  void Start(int client, uint64_t seed, Clock::time_point intended,
             std::function<void()> done) override {
    auto call = std::make_shared<Call>();
    call->context = context_.NewContext();
    call->request.mutable_ref()->set_collection(context_.target.collection);
    context_.clients[client]->maps->async()->GetCycleStats(
        call->context.get(), &call->request, &call->response,
        [this, call, intended, done = std::move(done)](grpc::Status status) {
          Finish(*call, status, intended);
          done();
        });
  }

 private:
  struct Call {
    std::unique_ptr<grpc::ClientContext> context;
    v1::GetCycleStatsRequest request;
    v1::CycleStats response;
  };

  void Finish(const Call& call, const grpc::Status& status, Clock::time_point intended) {
    Sample sample{Nanoseconds(intended), status.error_code(), 0, 0,
                  "GetCycleStats: " + status.error_message()};
    if (status.ok()) {
      sample.items = call.response.shapes_size();
      sample.bytes = static_cast<int64_t>(call.response.ByteSizeLong());
      stats_.SawVersion(call.response.version());
      if (context_.reference != nullptr) {
        const std::string wrong = CheckStats(*context_.reference, call.response);
        if (!wrong.empty()) stats_.Error(wrong);
      }
    }
    stats_.Record(sample);
  }
};

}  // namespace

std::unique_ptr<Scenario> MakeCycleStatsScenario(const LoadContext& context,
                                                 const std::atomic<Phase>* phase) {
  return std::make_unique<CycleStatsScenario>("cycle_stats", context, phase);
}

}  // namespace cmaps::load
