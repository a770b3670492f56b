// stream_lookup: StreamLookup streams of --stream-requests requests of --batch points,
// --stream-window requests in flight per stream. One sample per request (its round
// trip); a stream must answer every request, in order, all from one version.
#include <deque>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "lookup_checks.h"
#include "scenario.h"
#include "scenarios.h"

namespace cmaps::load {
namespace {

using Bidi = grpc::ClientBidiReactor<v1::LookupPointsRequest, v1::StreamLookupResponse>;

class LookupStreamCall final : public Bidi {
 public:
  LookupStreamCall(Scenario& scenario, uint64_t seed, std::function<void()> done)
      : scenario_(scenario),
        options_(*scenario.context().options),
        rng_(seed),
        done_(std::move(done)),
        context_(scenario.context().NewContext()) {}

  void Begin(v1::Maps::Stub& stub) {
    stub.async()->StreamLookup(context_.get(), this);
    StartRead(&response_);
    {
      std::lock_guard lock(mutex_);
      MaybeWrite();
    }
    StartCall();
  }

 private:
  struct Sent {
    uint64_t id;
    Clock::time_point at;
    v1::LookupPointsRequest request;
  };

  // mutex_ held.
  void MaybeWrite() {
    if (writing_ || failed_) return;
    if (next_id_ < static_cast<uint64_t>(options_.stream_requests) &&
        sent_.size() < static_cast<size_t>(options_.stream_window)) {
      Sent& sent = sent_.emplace_back();
      sent.id = next_id_++;
      sent.request = RandomLookup(scenario_.context().target, options_.batch, rng_);
      sent.request.set_request_id(sent.id);
      sent.at = Clock::now();
      writing_ = true;
      writing_request_ = sent.request;  // sent_ may drop it before the write ends
      StartWrite(&writing_request_);
    } else if (next_id_ == static_cast<uint64_t>(options_.stream_requests) &&
               !writes_done_) {
      writes_done_ = true;
      StartWritesDone();
    }
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard lock(mutex_);
    writing_ = false;
    if (!ok) failed_ = true;
    MaybeWrite();
  }

  void OnReadDone(bool ok) override {
    if (!ok) return;
    std::unique_lock lock(mutex_);
    if (sent_.empty() || sent_.front().id != response_.request_id()) {
      scenario_.stats().Error(absl::StrCat("StreamLookup: response ",
                                           response_.request_id(), " out of order"));
      failed_ = true;
      context_->TryCancel();
      return;
    }
    Sent sent = std::move(sent_.front());
    sent_.pop_front();
    ++answered_;
    MaybeWrite();
    lock.unlock();
    Check(sent);
    StartRead(&response_);
  }

  void Check(const Sent& sent) {
    ScenarioStats& stats = scenario_.stats();
    Sample sample{Nanoseconds(sent.at), 0, 0,
                  static_cast<int64_t>(response_.ByteSizeLong()), ""};
    if (response_.has_status()) {
      sample.status_code = response_.status().code();
      sample.message = response_.status().message();
    } else {
      sample.items = response_.response().images_size();
      stats.SawVersion(response_.version());
      if (version_ == 0) version_ = response_.version();
      if (response_.version() != version_ || response_.response().version() != version_) {
        stats.Error(absl::StrCat("StreamLookup: one stream answered by versions ",
                                 version_, " and ", response_.version()));
      } else if (scenario_.context().reference != nullptr) {
        const std::string wrong = CheckLookup(*scenario_.context().reference, version_,
                                              sent.request, response_.response());
        if (!wrong.empty()) stats.Error(wrong);
      }
    }
    stats.Record(sample);
  }

  void OnDone(const grpc::Status& status) override {
    if (!status.ok()) {
      scenario_.stats().Record(
          {0, status.error_code(), 0, 0, "StreamLookup: " + status.error_message()});
    } else if (answered_ != static_cast<uint64_t>(options_.stream_requests)) {
      scenario_.stats().Error(absl::StrCat("StreamLookup: ", answered_, " answers for ",
                                           options_.stream_requests, " requests"));
    }
    std::function<void()> done = std::move(done_);
    delete this;
    done();
  }

  static uint64_t Nanoseconds(Clock::time_point since) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - since)
        .count();
  }

  Scenario& scenario_;
  const LoadOptions& options_;
  Rng rng_;
  std::function<void()> done_;
  std::unique_ptr<grpc::ClientContext> context_;
  v1::StreamLookupResponse response_;
  v1::LookupPointsRequest writing_request_;
  std::mutex mutex_;
  std::deque<Sent> sent_;  // written, not yet answered
  uint64_t next_id_ = 0;
  uint64_t answered_ = 0;
  uint64_t version_ = 0;
  bool writing_ = false;
  bool writes_done_ = false;
  bool failed_ = false;
};

class StreamLookupScenario final : public Scenario {
 public:
  using Scenario::Scenario;

  void Start(int client, uint64_t seed, Clock::time_point intended,
             std::function<void()> done) override {
    (new LookupStreamCall(*this, seed, std::move(done)))
        ->Begin(*context_.clients[client]->maps);
  }
};

}  // namespace

std::unique_ptr<Scenario> MakeStreamLookupScenario(const LoadContext& context,
                                                   const std::atomic<Phase>* phase) {
  return std::make_unique<StreamLookupScenario>("stream_lookup", context, phase);
}

}  // namespace cmaps::load
