// `cmaps --server A build`: uploads the meshes (and initial maps) in chunks of at most
// 1 MiB (Collections.BuildCollection), then follows the job (WatchBuild) with the
// progress display of `cmaps build`, and writes --summary from the job's summary.
#include <cstdio>
#include <filesystem>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/pipeline/shape_files.h"
#include "remote/cancel_on_interrupt.h"
#include "remote/remote_command.h"
#include "stderr_progress.h"

namespace cmaps::cli::remote {
namespace {

constexpr char kHelp[] =
    R"(usage: cmaps --server HOST:PORT build --shapes DIR|FILE... --collection NAME
                    [options]

Uploads the meshes to the server and builds them into a new version of collection NAME
(names: [a-z0-9][a-z0-9_-]{0,63}); the current version keeps serving until the new one
is complete. Progress on stderr, as `cmaps build` shows it.

  --shapes DIR|FILE...   meshes (.off .obj .ply .stl); a folder gives all its meshes
  --collection NAME      the collection to build
  --initial-maps FILE    the user's initial maps (the CSV of `cmaps build`)
  --samples N            samples per shape, M (default 512)
  --metric geodesic|euclidean
  --max-bases N          at most N base shapes (default 3)
  --skip-invalid         leave malformed shapes out and list them, instead of failing
  --summary FILE         write the job's JSON summary (the document `cmaps build
                         --summary` writes)
  --quiet                no progress display on stderr

Ctrl-C while the job runs cancels it on the server (Collections.CancelBuild) before
the command exits with 130; the current version keeps serving.

Exit status: 0 success, 1 bad input or failed job, 2 usage error, 130 interrupted.
)";

constexpr int kInterruptedExit = 130;  // 128 + SIGINT, what a shell reports for Ctrl-C
// After CancelBuild, the job's last event normally comes within seconds; past this,
// the command stops waiting for it.
constexpr int kCancelWaitSeconds = 15;

// The BuildOptions of the flags; an error is a usage error.
absl::StatusOr<v1::BuildOptions> ReadOptions(const ParsedFlags& flags) {
  v1::BuildOptions options;
  const absl::StatusOr<int> samples = flags.GetInt("samples", 512, 2, 8192);
  if (!samples.ok()) return samples.status();
  options.set_samples(*samples);
  if (flags.Has("max-bases")) {
    const absl::StatusOr<int> max_bases = flags.GetInt("max-bases", 3, 1, 1000);
    if (!max_bases.ok()) return max_bases.status();
    options.set_max_bases(*max_bases);
  }
  const std::string metric = flags.Get("metric").value_or("geodesic");
  if (metric == "geodesic") {
    options.set_metric(v1::METRIC_GEODESIC);
  } else if (metric == "euclidean") {
    options.set_metric(v1::METRIC_EUCLIDEAN);
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("--metric must be geodesic or euclidean, got '", metric, "'"));
  }
  options.set_skip_invalid(flags.Has("skip-invalid"));
  return options;
}

absl::Status Declare(const std::filesystem::path& path, v1::FileKind kind,
                     v1::BuildHeader* header) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return FileError("read", path.string(), error);
  v1::UploadFile* file = header->add_files();
  file->set_name(path.filename().string());
  file->set_kind(kind);
  file->set_size(size);
  return absl::OkStatus();
}

// Shows the job's events as StderrProgress shows a local build.
class EventDisplay {
 public:
  explicit EventDisplay(bool quiet) : progress_(quiet) {}

  void Show(const v1::BuildEvent& event) {
    if (!event.stage().empty() && event.stage() != stage_) {
      stage_ = event.stage();
      progress_.BeginStage(stage_, event.total());
    }
    if (!stage_.empty()) progress_.Advance(event.done());
    for (const std::string& note : event.notes()) {
      progress_.Note(note);
      if (absl::StartsWith(note, "skipped ")) skipped_.push_back(note);
    }
  }

  const std::vector<std::string>& skipped() const { return skipped_; }

 private:
  StderrProgress progress_;
  std::string stage_;
  std::vector<std::string> skipped_;
};

// Follows the job to its final event; Ctrl-C meanwhile cancels it on the server.
absl::StatusOr<v1::BuildEvent> WatchCancellingOnInterrupt(
    RemoteClient& client, const std::string& job_id, bool quiet,
    std::vector<std::string>* skipped, bool* interrupted) {
  absl::Status cancel_status;
  absl::StatusOr<v1::BuildEvent> final_event;
  {
    CancelOnInterrupt cancel(
        [&] {
          std::fprintf(stderr, "\ncmaps build: interrupted: cancelling job %s\n",
                       job_id.c_str());
          cancel_status = client.CancelBuild(job_id).status();
          if (!cancel_status.ok()) client.StopWatching();
        },
        [&] { client.StopWatching(); }, kCancelWaitSeconds);
    EventDisplay display(quiet);
    final_event = client.WatchBuild(
        job_id, [&](const v1::BuildEvent& event) { display.Show(event); });
    *skipped = display.skipped();
    *interrupted = cancel.interrupted();
  }  // the display's last line is finished before the results are printed
  if (!*interrupted) return final_event;
  if (!cancel_status.ok()) {
    return absl::Status(cancel_status.code(),
                        absl::StrCat("interrupted; cancelling job ", job_id,
                                     " failed: ", cancel_status.message()));
  }
  const bool stopped = final_event.ok() &&
                       final_event->state() != v1::JOB_STATE_RUNNING &&
                       final_event->state() != v1::JOB_STATE_QUEUED;
  return absl::CancelledError(absl::StrCat(
      "interrupted; cancelled job ", job_id, " on the server",
      stopped ? absl::StrCat(" (", v1::JobState_Name(final_event->state()), ")")
              : " (it had not stopped yet when the command stopped waiting)"));
}

// *interrupted: whether Ctrl-C cancelled the job.
absl::Status Build(RemoteClient& client, const ParsedFlags& flags,
                   const v1::BuildOptions& options, bool* interrupted) {
  absl::StatusOr<std::vector<std::filesystem::path>> files =
      ExpandShapePaths(flags.GetAll("shapes"));
  if (!files.ok()) return files.status();
  v1::BuildHeader header;
  header.set_collection(*flags.Get("collection"));
  *header.mutable_options() = options;
  for (const std::filesystem::path& file : *files) {
    CMAPS_RETURN_IF_ERROR(Declare(file, v1::FILE_KIND_MESH, &header));
  }
  if (const std::optional<std::string> csv = flags.Get("initial-maps")) {
    CMAPS_RETURN_IF_ERROR(Declare(*csv, v1::FILE_KIND_INITIAL_MAPS, &header));
    files->push_back(*csv);
  }
  absl::StatusOr<v1::BuildJob> job = client.UploadBuild(header, *files);
  if (!job.ok()) return job.status();

  std::vector<std::string> skipped;
  const absl::StatusOr<v1::BuildEvent> final_event = WatchCancellingOnInterrupt(
      client, job->job_id(), flags.Has("quiet"), &skipped, interrupted);
  if (!final_event.ok()) return final_event.status();
  if (final_event->state() != v1::JOB_STATE_SUCCEEDED) {
    const auto code = static_cast<absl::StatusCode>(final_event->error().code());
    return absl::Status(
        code == absl::StatusCode::kOk ? absl::StatusCode::kUnknown : code,
        absl::StrCat("job ", job->job_id(),
                     final_event->state() == v1::JOB_STATE_CANCELLED ? " was cancelled"
                                                                     : " failed",
                     ": ", absl::StatusCodeToString(code), ": ",
                     final_event->error().message()));
  }
  for (const std::string& line : skipped) std::printf("%s\n", line.c_str());
  if (const std::optional<std::string> path = flags.Get("summary")) {
    CMAPS_RETURN_IF_ERROR(WriteFileAtomically(*path, final_event->summary_json()));
  }
  v1::CollectionRef ref;
  ref.set_collection(header.collection());
  ref.set_version(final_event->version());
  absl::StatusOr<v1::CollectionInfo> info = client.GetCollection(ref);
  if (!info.ok()) return info.status();
  std::vector<std::string> bases;
  for (const v1::ShapeInfo& shape : info->shapes()) {
    if (shape.is_base()) bases.push_back(shape.name());
  }
  std::printf("built %s version %llu: %d shapes, base shapes %s, in %.1f s\n",
              header.collection().c_str(),
              static_cast<unsigned long long>(final_event->version()),
              info->shapes_size(), absl::StrJoin(bases, ", ").c_str(),
              final_event->elapsed_seconds());
  return absl::OkStatus();
}

int Run(const RemoteCommand& command, RemoteClient& client, const ParsedFlags& flags) {
  const absl::StatusOr<v1::BuildOptions> options = ReadOptions(flags);
  if (!options.ok()) return RemoteUsageError(command, options.status().message());
  bool interrupted = false;
  const absl::Status status = Build(client, flags, *options, &interrupted);
  if (status.ok()) return 0;
  const int failed = RemoteFailure(command, status);
  return interrupted ? kInterruptedExit : failed;
}

}  // namespace

const RemoteCommand& RemoteBuildCommand() {
  static const RemoteCommand kCommand = {
      "build",
      "upload meshes and build them into a collection, with progress",
      kHelp,
      {{"shapes", true, true},
       {"collection", true},
       {"initial-maps", true},
       {"samples", true},
       {"metric", true},
       {"max-bases", true},
       {"skip-invalid", false},
       {"summary", true},
       {"quiet", false}},
      {"shapes", "collection"},
      &Run};
  return kCommand;
}

}  // namespace cmaps::cli::remote
