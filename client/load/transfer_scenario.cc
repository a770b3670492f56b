// transfer: TransferAttributes of --transfer-channels channels (color, uv, scalar,
// label, ...) from a source shape to a target shape of a dense pair (or, with
// --transfer-self, the largest shape onto itself). Source values encode their vertex,
// so the answer tells which source vertex each target vertex took: that implied map
// must be the library's dense map phi_ji, the same for every channel and component.
#include <map>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "map_digests.h"
#include "scenario.h"
#include "scenarios.h"

namespace cmaps::load {
namespace {

using Bidi = grpc::ClientBidiReactor<v1::TransferRequest, v1::TransferResult>;
constexpr int kChunkValues = 100'000;

struct ChannelSpec {
  v1::AttributeKind kind;
  int components;
};

ChannelSpec SpecOf(int channel) {
  static const ChannelSpec kinds[] = {{v1::ATTRIBUTE_KIND_COLOR, 3},
                                      {v1::ATTRIBUTE_KIND_UV, 2},
                                      {v1::ATTRIBUTE_KIND_SCALAR, 1},
                                      {v1::ATTRIBUTE_KIND_LABEL, 1},
                                      {v1::ATTRIBUTE_KIND_VECTOR, 3}};
  return kinds[channel % 5];
}

// Component m of channel c at source vertex u: exact in a double, decodable.
int64_t Encode(int channel, int64_t vertex, int component) {
  return vertex * 64 + component * 8 + channel;
}

// The upload of one source shape (header and chunks), made once.
std::vector<v1::TransferRequest> MakeUpload(const Target& target, int source, int dest,
                                            int channels) {
  std::vector<v1::TransferRequest> messages(1);
  v1::TransferHeader* header = messages[0].mutable_header();
  header->mutable_ref()->set_collection(target.collection);
  header->set_source(target.shapes[source]);
  header->set_target(target.shapes[dest]);
  const int vertices = target.vertices[source];
  for (int c = 0; c < channels; ++c) {
    const ChannelSpec spec = SpecOf(c);
    v1::AttributeChannel* channel = header->add_channels();
    channel->set_name(absl::StrCat("channel", c));
    channel->set_kind(spec.kind);
    channel->set_components(spec.components);
    const int per_chunk = kChunkValues / spec.components;
    for (int first = 0; first < vertices; first += per_chunk) {
      v1::AttributeChunk* chunk = messages.emplace_back().mutable_chunk();
      chunk->set_channel(c);
      chunk->set_first_vertex(first);
      for (int u = first; u < std::min(vertices, first + per_chunk); ++u) {
        for (int m = 0; m < spec.components; ++m) {
          if (spec.kind == v1::ATTRIBUTE_KIND_LABEL) {
            chunk->add_labels(Encode(c, u, m));
          } else {
            chunk->add_values(static_cast<double>(Encode(c, u, m)));
          }
        }
      }
    }
  }
  return messages;
}

class TransferCall final : public Bidi {
 public:
  TransferCall(Scenario& scenario, const std::vector<v1::TransferRequest>& upload,
               int source, int target, Clock::time_point intended,
               std::function<void()> done)
      : scenario_(scenario),
        upload_(upload),
        source_(source),
        target_(target),
        intended_(intended),
        done_(std::move(done)),
        context_(scenario.context().NewContext()),
        values_(upload[0].header().channels_size()),
        labels_(upload[0].header().channels_size()) {}

  void Begin(v1::Transfer::Stub& stub) {
    stub.async()->TransferAttributes(context_.get(), this);
    StartRead(&result_);
    bytes_ += static_cast<int64_t>(upload_[0].ByteSizeLong());
    StartWrite(&upload_[0]);
    StartCall();
  }

 private:
  void OnWriteDone(bool ok) override {
    if (!ok) return;  // OnDone tells why
    if (++written_ < upload_.size()) {
      bytes_ += static_cast<int64_t>(upload_[written_].ByteSizeLong());
      StartWrite(&upload_[written_]);
    } else {
      StartWritesDone();
    }
  }

  void OnReadDone(bool ok) override {
    if (!ok) return;
    std::string wrong = Take(result_);
    if (!wrong.empty() && error_.empty()) error_ = std::move(wrong);
    StartRead(&result_);
  }

  std::string Take(const v1::TransferResult& result) {
    bytes_ += static_cast<int64_t>(result.ByteSizeLong());
    if (messages_++ == 0) {
      version_ = result.version();
      target_vertices_ = result.target_vertices();
    } else if (result.version() != version_) {
      return absl::StrCat("Transfer: one stream answered by versions ", version_, " and ",
                          result.version());
    }
    last_ = last_ || result.last();
    if (!result.has_chunk()) return "";
    const v1::AttributeChunk& chunk = result.chunk();
    if (chunk.channel() >= values_.size()) return "Transfer: a chunk of no channel";
    const int components = upload_[0].header().channels(chunk.channel()).components();
    std::vector<double>& values = values_[chunk.channel()];
    std::vector<int64_t>& labels = labels_[chunk.channel()];
    const size_t have = (values.size() + labels.size()) / components;
    if (chunk.first_vertex() != have) {
      return absl::StrCat("Transfer: channel ", chunk.channel(), " chunk at vertex ",
                          chunk.first_vertex(), ", expected ", have,
                          " (a missing chunk)");
    }
    values.insert(values.end(), chunk.values().begin(), chunk.values().end());
    labels.insert(labels.end(), chunk.labels().begin(), chunk.labels().end());
    return "";
  }

  // The source vertex each target vertex took, or an error.
  std::string ImpliedMap(std::vector<int>* map) const {
    const int source_vertices = scenario_.context().target.vertices[source_];
    map->assign(target_vertices_, -1);
    for (size_t c = 0; c < values_.size(); ++c) {
      const int components = upload_[0].header().channels(c).components();
      const bool label =
          upload_[0].header().channels(c).kind() == v1::ATTRIBUTE_KIND_LABEL;
      const size_t count = label ? labels_[c].size() : values_[c].size();
      if (count != static_cast<size_t>(target_vertices_) * components) {
        return absl::StrCat("Transfer: channel ", c, " has ", count, " values for ",
                            target_vertices_, " target vertices");
      }
      for (uint32_t v = 0; v < target_vertices_; ++v) {
        for (int m = 0; m < components; ++m) {
          const size_t k = static_cast<size_t>(v) * components + m;
          const int64_t got = label ? labels_[c][k] : static_cast<int64_t>(values_[c][k]);
          if (c == 0 && m == 0) (*map)[v] = static_cast<int>(got / 64);
          const int64_t u = (*map)[v];
          if (u < 0 || u >= source_vertices || got != Encode(c, u, m) ||
              (!label && values_[c][k] != static_cast<double>(got))) {
            return absl::StrCat("Transfer: target vertex ", v, " channel ", c,
                                " component ", m, " holds ", got,
                                ", not a value of one source vertex");
          }
        }
      }
    }
    return "";
  }

  void OnDone(const grpc::Status& status) override {
    ScenarioStats& stats = scenario_.stats();
    if (status.ok()) Verify();
    stats.Record(
        {static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   Clock::now() - intended_)
                                   .count()),
         status.error_code(), int64_t{target_vertices_} * int64_t(values_.size()), bytes_,
         "Transfer: " + status.error_message()});
    std::function<void()> done = std::move(done_);
    delete this;
    done();
  }

  void Verify() {
    ScenarioStats& stats = scenario_.stats();
    std::vector<int> map;
    if (error_.empty() && !last_) error_ = "Transfer: no last message";
    if (error_.empty()) error_ = ImpliedMap(&map);
    if (!error_.empty()) {
      stats.Error(error_);
      return;
    }
    stats.SawVersion(version_);
    if (MapDigests* digests = scenario_.context().digests) {
      RowDigest none, targets;
      targets.Add(map);
      digests->Add(&stats, MapLevelKind::kVertices, version_, target_, source_,
                   MapDigest(none, targets));
    }
  }

  Scenario& scenario_;
  const std::vector<v1::TransferRequest>& upload_;
  const int source_, target_;
  const Clock::time_point intended_;
  std::function<void()> done_;
  std::unique_ptr<grpc::ClientContext> context_;
  size_t written_ = 0;
  v1::TransferResult result_;
  int messages_ = 0;
  uint64_t version_ = 0;
  uint32_t target_vertices_ = 0;
  bool last_ = false;
  int64_t bytes_ = 0;
  std::vector<std::vector<double>> values_;
  std::vector<std::vector<int64_t>> labels_;
  std::string error_;
};

class TransferScenario final : public Scenario {
 public:
  TransferScenario(const LoadContext& context, const std::atomic<Phase>* phase)
      : Scenario("transfer", context, phase) {
    const Target& target = context.target;
    if (context.options->transfer_self) {
      pairs_.emplace_back(target.largest, target.largest);
    } else {
      pairs_ = target.dense_pairs;
    }
    for (const auto& [source, dest] : pairs_) {
      uploads_[{source, dest}] =
          MakeUpload(target, source, dest, context.options->transfer_channels);
    }
  }

  void Start(int client, uint64_t seed, Clock::time_point intended,
             std::function<void()> done) override {
    Rng rng(seed);
    const auto [source, dest] = pairs_[rng.Below(static_cast<int>(pairs_.size()))];
    (new TransferCall(*this, uploads_.at({source, dest}), source, dest, intended,
                      std::move(done)))
        ->Begin(*context_.clients[client]->transfer);
  }

 private:
  std::vector<std::pair<int, int>> pairs_;
  std::map<std::pair<int, int>, std::vector<v1::TransferRequest>> uploads_;
};

}  // namespace

std::unique_ptr<Scenario> MakeTransferScenario(const LoadContext& context,
                                               const std::atomic<Phase>* phase) {
  return std::make_unique<TransferScenario>(context, phase);
}

}  // namespace cmaps::load
