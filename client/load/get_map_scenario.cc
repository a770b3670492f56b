// getmap_samples / getmap_vertices: whole maps phi_ij by GetMap, random pairs i != j
// at the sample level, the --dense-pairs pairs at the vertex level. Each stream must
// come from one version with its rows complete and in order; with --verify the map's
// digest is checked against the library's map after the run.
#include "absl/strings/str_cat.h"
#include "map_digests.h"
#include "scenario.h"
#include "scenarios.h"

namespace cmaps::load {
namespace {

class GetMapCall final : public grpc::ClientReadReactor<v1::MapChunk> {
 public:
  GetMapCall(Scenario& scenario, v1::MapLevel level, int i, int j,
             Clock::time_point intended, std::function<void()> done)
      : scenario_(scenario),
        level_(level),
        i_(i),
        j_(j),
        intended_(intended),
        done_(std::move(done)),
        context_(scenario.context().NewContext()) {
    const Target& target = scenario.context().target;
    request_.mutable_ref()->set_collection(target.collection);
    request_.set_source(target.shapes[i]);
    request_.set_target(target.shapes[j]);
    request_.set_level(level);
  }

  void Begin(v1::Maps::Stub& stub) {
    stub.async()->GetMap(context_.get(), &request_, this);
    StartRead(&chunk_);
    StartCall();
  }

 private:
  void OnReadDone(bool ok) override {
    if (!ok) return;
    const std::string wrong = Take(chunk_);
    if (!wrong.empty() && error_.empty()) error_ = wrong;
    StartRead(&chunk_);
  }

  // "" when the chunk continues the stream as it should.
  std::string Take(const v1::MapChunk& chunk) {
    bytes_ += static_cast<int64_t>(chunk.ByteSizeLong());
    if (chunks_++ == 0) {
      version_ = chunk.version();
      total_rows_ = chunk.total_rows();
    }
    if (chunk.version() != version_) {
      return absl::StrCat("GetMap: one stream answered by versions ", version_, " and ",
                          chunk.version());
    }
    if (last_) return "GetMap: a chunk after the last one";
    if (chunk.first_row() != rows_ || chunk.total_rows() != total_rows_ ||
        chunk.source() != request_.source() || chunk.target() != request_.target() ||
        chunk.level() != level_) {
      return absl::StrCat("GetMap: chunk at row ", chunk.first_row(), " of ",
                          chunk.total_rows(), ", expected row ", rows_, " of ",
                          total_rows_, " (a missing or misplaced chunk)");
    }
    const bool samples = level_ == v1::MAP_LEVEL_SAMPLES;
    if (samples ? chunk.source_vertices_size() != chunk.target_vertices_size()
                : chunk.source_vertices_size() != 0) {
      return "GetMap: source and target rows differ in count";
    }
    sources_.Add({chunk.source_vertices().data(),
                  static_cast<size_t>(chunk.source_vertices_size())});
    targets_.Add({chunk.target_vertices().data(),
                  static_cast<size_t>(chunk.target_vertices_size())});
    rows_ += chunk.target_vertices_size();
    last_ = chunk.last();
    return "";
  }

  void OnDone(const grpc::Status& status) override {
    ScenarioStats& stats = scenario_.stats();
    if (status.ok()) {
      if (error_.empty() && (!last_ || rows_ != total_rows_)) {
        error_ = absl::StrCat("GetMap: ", rows_, " rows of ", total_rows_,
                              last_ ? "" : ", no last chunk");
      }
      if (!error_.empty()) {
        stats.Error(error_);
      } else {
        stats.SawVersion(version_);
        if (scenario_.context().digests != nullptr) {
          scenario_.context().digests->Add(
              &stats,
              level_ == v1::MAP_LEVEL_SAMPLES ? MapLevelKind::kSamples
                                              : MapLevelKind::kVertices,
              version_, i_, j_, MapDigest(sources_, targets_));
        }
      }
    }
    stats.Record({Nanoseconds(), status.error_code(), rows_, bytes_,
                  "GetMap: " + status.error_message()});
    std::function<void()> done = std::move(done_);
    delete this;
    done();
  }

  uint64_t Nanoseconds() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - intended_)
        .count();
  }

  Scenario& scenario_;
  const v1::MapLevel level_;
  const int i_, j_;
  const Clock::time_point intended_;
  std::function<void()> done_;
  std::unique_ptr<grpc::ClientContext> context_;
  v1::GetMapRequest request_;
  v1::MapChunk chunk_;
  int chunks_ = 0;
  uint64_t version_ = 0;
  uint32_t total_rows_ = 0;
  int64_t rows_ = 0;
  int64_t bytes_ = 0;
  bool last_ = false;
  RowDigest sources_, targets_;
  std::string error_;
};

class GetMapScenario final : public Scenario {
 public:
  GetMapScenario(v1::MapLevel level, const LoadContext& context,
                 const std::atomic<Phase>* phase)
      : Scenario(level == v1::MAP_LEVEL_SAMPLES ? "getmap_samples" : "getmap_vertices",
                 context, phase),
        level_(level) {}

  void Start(int client, uint64_t seed, Clock::time_point intended,
             std::function<void()> done) override {
    Rng rng(seed);
    const Target& target = context_.target;
    int i = 0, j = 0;
    if (level_ == v1::MAP_LEVEL_VERTICES) {
      std::tie(i, j) = target.dense_pairs[rng.Below(target.dense_pairs.size())];
    } else {
      const int n = static_cast<int>(target.shapes.size());
      i = rng.Below(n);
      j = (i + 1 + rng.Below(n - 1)) % n;
    }
    (new GetMapCall(*this, level_, i, j, intended, std::move(done)))
        ->Begin(*context_.clients[client]->maps);
  }

 private:
  const v1::MapLevel level_;
};

}  // namespace

std::unique_ptr<Scenario> MakeGetMapScenario(v1::MapLevel level,
                                             const LoadContext& context,
                                             const std::atomic<Phase>* phase) {
  return std::make_unique<GetMapScenario>(level, context, phase);
}

}  // namespace cmaps::load
