#include "build_jobs.h"

#include <fstream>
#include <random>
#include <sstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "bounded_summary.h"
#include "cmaps/base/atomic_file.h"

namespace cmaps::server {
namespace {

std::string NewJobId() {
  static std::mutex mutex;
  static std::mt19937_64 random(std::random_device{}());
  std::lock_guard lock(mutex);
  return absl::StrFormat("%016x", random());
}

bool IsJobId(const std::string& id) {
  return id.size() == 16 && id.find_first_not_of("0123456789abcdef") == std::string::npos;
}

}  // namespace

BuildJobs::BuildJobs(const CollectionStore& store, CollectionRegistry& registry,
                     const ServerOptions& options)
    : store_(store),
      registry_(registry),
      options_(options),
      pool_(std::make_unique<WorkerPool>(options.limits.max_concurrent_builds,
                                         options.limits.max_queued_builds)) {}

BuildJobs::~BuildJobs() {
  CancelAll();
  pool_.reset();  // joins: running builds see the cancellation within seconds
}

void BuildJobs::CancelAll() {
  std::lock_guard lock(mutex_);
  for (auto& [id, job] : jobs_) job->RequestCancel();
}

absl::StatusOr<std::shared_ptr<BuildJob>> BuildJobs::Start(BuildRequest request) {
  auto job = std::make_shared<BuildJob>(NewJobId(), request.collection);
  {
    std::lock_guard lock(mutex_);
    if (building_.contains(request.collection)) {
      return absl::AlreadyExistsError(absl::StrCat("collection '", request.collection,
                                                   "' is being built; cancel or wait"));
    }
    if (unfinished_ >= options_.limits.max_queued_builds) {
      return absl::ResourceExhaustedError(absl::StrCat(
          unfinished_, " builds are queued or running (max_queued_builds); retry later"));
    }
    auto shared_request = std::make_shared<BuildRequest>(std::move(request));
    if (!pool_->TrySubmit([this, job, shared_request] { Run(job, *shared_request); })) {
      return absl::ResourceExhaustedError("the build queue is full; retry later");
    }
    building_.insert(job->collection());
    jobs_[job->id()] = job;
    ++unfinished_;
  }
  WriteRecord(*job);
  return job;
}

void BuildJobs::Run(const std::shared_ptr<BuildJob>& job, BuildRequest& request) {
  // The outcome is known before it is told, so that a client that sees the job end can
  // start the next build of the collection at once.
  const auto release = [&] {
    std::lock_guard lock(mutex_);
    building_.erase(job->collection());
    --unfinished_;
  };
  if (job->Cancelled()) {
    release();
    job->MarkFailed(v1::JOB_STATE_CANCELLED,
                    absl::CancelledError("cancelled while queued"));
    WriteRecord(*job);
    return;
  }
  job->MarkRunning();
  WriteRecord(*job);
  BuildSummary summary;
  absl::StatusOr<BuiltCollection> built =
      BuildCollectionFromBytes(request.input, request.options, *job, &summary);
  request.input = {};  // the uploaded bytes are no longer needed
  // The summary describes the collection, which Commit hands to the registry.
  // A quarter of the message bound is left to the event's other fields.
  const size_t summary_bytes =
      static_cast<size_t>(options_.limits.max_stream_message_bytes) * 3 / 4;
  const std::string summary_json =
      built.ok() ? BoundedSummaryJson(std::move(summary), *built, summary_bytes)
                 : std::string();
  const absl::StatusOr<uint64_t> version =
      built.ok() ? Commit(job->collection(), *std::move(built)) : built.status();
  release();
  if (version.ok()) {
    job->MarkSucceeded(*version, summary_json);
  } else if (job->Cancelled() || absl::IsCancelled(version.status())) {
    job->MarkFailed(v1::JOB_STATE_CANCELLED, absl::CancelledError("build cancelled"));
  } else {
    job->MarkFailed(v1::JOB_STATE_FAILED, version.status());
  }
  WriteRecord(*job);
}

absl::StatusOr<uint64_t> BuildJobs::Commit(const std::string& collection,
                                           BuiltCollection built) {
  uint64_t version = 1;
  if (absl::StatusOr<std::map<std::string, std::vector<uint64_t>>> on_disk =
          store_.List();
      on_disk.ok()) {
    if (const auto found = on_disk->find(collection);
        found != on_disk->end() && !found->second.empty()) {
      version = found->second.back() + 1;
    }
  } else {
    return on_disk.status();
  }
  const SnapshotFile snapshot = ToSnapshot(built);
  if (absl::Status status = store_.WriteVersion(collection, version, snapshot);
      !status.ok()) {
    return status;
  }
  std::error_code error;
  const uint64_t bytes =
      std::filesystem::file_size(store_.VersionPath(collection, version), error);
  absl::StatusOr<VersionPtr> loaded =
      LoadedVersion::FromBuilt(collection, version, std::move(built), error ? 0 : bytes);
  if (!loaded.ok()) return loaded.status();
  for (const uint64_t dropped :
       registry_.Publish(*std::move(loaded), options_.keep_versions)) {
    // Running streams keep the dropped version in memory until they end.
    (void)store_.RemoveVersion(collection, dropped);
  }
  return version;
}

// A record is a few "key value" lines; the error message is the rest of its line.
void BuildJobs::WriteRecord(const BuildJob& job) const {
  std::lock_guard lock(records_mutex_);
  const v1::BuildEvent event = job.Event(job.num_notes(), nullptr);
  std::string message = event.error().message();
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  const std::string text =
      absl::StrCat("state ", static_cast<int>(event.state()), "\ncollection ",
                   job.collection(), "\nversion ", event.version(), "\nerror_code ",
                   event.error().code(), "\nerror ", message, "\n");
  // A record that cannot be written loses only the report of a job, never data.
  (void)WriteFileAtomically(store_.jobs_dir() / (job.id() + ".job"), text);
}

absl::StatusOr<std::shared_ptr<BuildJob>> BuildJobs::ReadRecord(
    const std::string& id) const {
  std::ifstream in(store_.jobs_dir() / (id + ".job"));
  if (!in) return absl::NotFoundError(absl::StrCat("job_id: no job '", id, "'"));
  int state = 0, code = 0;
  uint64_t version = 0;
  std::string collection, error, line;
  while (std::getline(in, line)) {
    const std::pair<std::string, std::string> field =
        absl::StrSplit(line, absl::MaxSplits(' ', 1));
    if (field.first == "state") (void)absl::SimpleAtoi(field.second, &state);
    if (field.first == "collection") collection = field.second;
    if (field.first == "version") (void)absl::SimpleAtoi(field.second, &version);
    if (field.first == "error_code") (void)absl::SimpleAtoi(field.second, &code);
    if (field.first == "error") error = field.second;
  }
  auto job = std::make_shared<BuildJob>(id, collection);
  if (state == v1::JOB_STATE_SUCCEEDED) {
    job->MarkSucceeded(version, "");
  } else if (state == v1::JOB_STATE_FAILED || state == v1::JOB_STATE_CANCELLED) {
    job->MarkFailed(static_cast<v1::JobState>(state),
                    absl::Status(static_cast<absl::StatusCode>(code), error));
  } else {
    job->MarkFailed(
        v1::JOB_STATE_FAILED,
        absl::AbortedError("interrupted: the server stopped during the build"));
  }
  return job;
}

absl::Status BuildJobs::RecoverRecords() {
  std::error_code error;
  for (auto it = std::filesystem::directory_iterator(store_.jobs_dir(), error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    const std::string id = it->path().stem().string();
    if (it->path().extension() != ".job" || !IsJobId(id)) continue;
    absl::StatusOr<std::shared_ptr<BuildJob>> job = ReadRecord(id);
    // ReadRecord turns a queued or running record into a failed job; save that.
    if (job.ok()) WriteRecord(**job);
  }
  if (error) {
    return absl::UnavailableError(
        absl::StrCat("cannot list ", store_.jobs_dir().string(), ": ", error.message()));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<BuildJob>> BuildJobs::Find(const std::string& id) const {
  if (!IsJobId(id)) {
    return absl::InvalidArgumentError("job_id: not a job id (16 hexadecimal digits)");
  }
  {
    std::lock_guard lock(mutex_);
    if (const auto found = jobs_.find(id); found != jobs_.end()) return found->second;
  }
  return ReadRecord(id);
}

}  // namespace cmaps::server
