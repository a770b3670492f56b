// `cmaps export`: writes maps of a built network as CSV rows
// source_shape,target_shape,source_vertex,target_vertex.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/output_paths.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/dense_maps.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"
#include "command_line.h"
#include "commands.h"
#include "pair_list.h"
#include "stderr_progress.h"

namespace cmaps::cli {

const char kExportHelp[] =
    R"(usage: cmaps export --network FILE --level samples|vertices [--initial]
                    [--pairs FILE] --out CSV

Writes maps with the header source_shape,target_shape,source_vertex,target_vertex
(0-based vertex ids of the input meshes) for every ordered pair of shapes, or for the
pairs listed in --pairs (one "source,target" pair of shape names per line; a pair
listed again is exported once).

  --level samples    one row per sample of the source: the sample's vertex and the
                     vertex of its image sample phi_ij(s) (eq 15)
  --level vertices   one row per vertex of the source, every vertex: phi_ij made dense.
                     A functional map is fitted to the sample correspondences
                     s -> phi_ij(s), refined by ZoomOut, and each vertex takes its
                     nearest target vertex in the spectral embedding (images are any
                     vertices, not only samples). Vertices off the main component take
                     the image of their nearest sample. Cost: one ZoomOut and one
                     nearest-neighbour search per pair, about 0.1 s of CPU at 5k
                     vertices, from the per-shape data the build keeps in the
                     snapshot (a snapshot without them first computes them: one
                     eigensolve per shape involved). Progress on stderr.
  --initial          the initial maps of the model graph instead (always samples level,
                     whatever --level says; only the pairs with an initial map, only
                     their mapped samples)
  --out CSV          written to CSV.tmp-<pid>, fsynced and renamed, so readers (and a
                     crash) never see half a file; checked before any work (its folder
                     exists and takes a file; not a folder, device or FIFO; not the
                     --network or --pairs file); a symbolic link is followed and its
                     target replaced (docs/INPUT.md, "Output files")
)";

namespace {

// The output is checked before the snapshot is read: never replace the snapshot or the
// pairs file, never compute for an hour and then fail to write.
absl::Status CheckExportPaths(const ParsedFlags& flags) {
  const NamedPath outputs[] = {{"--out", *flags.Get("out")}};
  std::vector<NamedPath> inputs = {{"--network", *flags.Get("network")}};
  if (const std::optional<std::string> pairs = flags.Get("pairs")) {
    inputs.push_back({"--pairs", *pairs});
  }
  return CheckOutputPaths(outputs, inputs);
}

absl::StatusOr<std::vector<std::pair<int, int>>> ReadPairs(
    const std::string& path, const BuiltCollection& collection) {
  CMAPS_ASSIGN_OR_RETURN(
      PairList list, ReadPairList(path, [&](absl::string_view name) {
        return collection.FindShape(std::string_view(name.data(), name.size()));
      }));
  if (list.repeated > 0) std::printf("%s\n", RepeatedPairsNote(list, path).c_str());
  return std::move(list.pairs);
}

// The streamed CSV: a temporary file (removed on failure and on SIGINT / SIGTERM),
// committed once complete.
class CsvOutput {
 public:
  static absl::StatusOr<CsvOutput> Open(const std::string& path) {
    CsvOutput output(path);
    const int fd = ::open(output.temporary_.c_str(),
                          O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd >= 0) output.file_ = ::fdopen(fd, "w");
    if (output.file_ == nullptr) {
      const absl::Status error = FileError("write", path, errno);
      if (fd >= 0) ::close(fd);
      DiscardTemporaryFile(output.temporary_);
      return error;
    }
    return output;
  }
  CsvOutput(CsvOutput&& other)
      : path_(std::move(other.path_)),
        temporary_(std::move(other.temporary_)),
        file_(std::exchange(other.file_, nullptr)) {}
  ~CsvOutput() {
    if (file_ != nullptr) {
      std::fclose(file_);
      DiscardTemporaryFile(temporary_);
    }
  }
  std::FILE* file() { return file_; }
  absl::Status Commit() {
    const bool ok = std::ferror(file_) == 0;
    const bool closed = std::fclose(std::exchange(file_, nullptr)) == 0;
    if (!ok || !closed) {
      DiscardTemporaryFile(temporary_);
      return absl::DataLossError(absl::StrCat("failed writing ", path_));
    }
    return CommitTemporaryFile(temporary_, path_);
  }

 private:
  explicit CsvOutput(const std::string& path)
      : path_(path), temporary_(TemporaryPathFor(path)) {}
  std::string path_;
  std::filesystem::path temporary_;
  std::FILE* file_ = nullptr;
};

// The pairs to export: --pairs, else every pair with an initial map (--initial), else
// every ordered pair of distinct shapes.
absl::StatusOr<std::vector<std::pair<int, int>>> SelectPairs(
    const ParsedFlags& flags, const BuiltCollection& collection, bool initial) {
  if (const std::optional<std::string> path = flags.Get("pairs")) {
    return ReadPairs(*path, collection);
  }
  std::vector<std::pair<int, int>> pairs;
  if (initial) {
    for (const InitialMap& map : collection.initial->maps())
      pairs.emplace_back(map.source, map.target);
    return pairs;
  }
  const int n = static_cast<int>(collection.shapes.size());
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

// One row per source vertex: phi_ij made dense (pipeline/dense_maps.h). Returns the
// rows written.
absl::StatusOr<int64_t> WriteDenseRows(const BuiltCollection& collection,
                                       const CollectionDenseData& dense_data,
                                       std::span<const std::pair<int, int>> pairs,
                                       const DenseMapsOptions& options,
                                       ProgressSink& progress, std::FILE* out) {
  int64_t rows = 0;
  CMAPS_RETURN_IF_ERROR(
      ForEachDenseNetworkMap(collection, dense_data, pairs, options, progress,
                             [&](int p, const std::vector<int>& map) {
                               const Shape& source = collection.shapes[pairs[p].first];
                               const Shape& target = collection.shapes[pairs[p].second];
                               for (size_t v = 0; v < map.size(); ++v) {
                                 std::fprintf(out, "%s,%s,%zu,%d\n", source.name.c_str(),
                                              target.name.c_str(), v, map[v]);
                               }
                               rows += static_cast<int64_t>(map.size());
                               return absl::OkStatus();
                             }));
  return rows;
}

// The sample map of pair (i, j): the initial map (nullopt when the pair has none), the
// identity for i == j, else phi_ij of the network.
absl::StatusOr<std::optional<PointMap>> SampleMapOf(const BuiltCollection& collection,
                                                    int i, int j, bool initial) {
  if (initial) {
    const InitialMap* found = collection.initial->Find(i, j);
    if (found == nullptr) return std::nullopt;
    return found->map;
  }
  if (i == j) {
    PointMap identity(collection.shapes[i].num_samples());
    for (size_t s = 0; s < identity.size(); ++s) identity[s] = static_cast<int>(s);
    return identity;
  }
  CMAPS_ASSIGN_OR_RETURN(PointMap map, collection.maps->network.MapSamples(i, j));
  return map;
}

// One row per mapped sample of the source. Returns the rows written.
absl::StatusOr<int64_t> WriteSampleRows(const BuiltCollection& collection,
                                        std::span<const std::pair<int, int>> pairs,
                                        bool initial, std::FILE* out) {
  int64_t rows = 0;
  for (const auto& [i, j] : pairs) {
    CMAPS_ASSIGN_OR_RETURN(const std::optional<PointMap> map,
                           SampleMapOf(collection, i, j, initial));
    if (!map) continue;  // a listed pair without an initial map
    const Shape& source = collection.shapes[i];
    const Shape& target = collection.shapes[j];
    for (int s = 0; s < source.num_samples(); ++s) {
      if ((*map)[s] == kUnmapped) continue;
      std::fprintf(out, "%s,%s,%d,%d\n", source.name.c_str(), target.name.c_str(),
                   source.samples[s], target.samples[(*map)[s]]);
      ++rows;
    }
  }
  return rows;
}

absl::Status Export(const ParsedFlags& flags) {
  const std::string level = flags.Get("level").value_or("samples");
  if (level != "samples" && level != "vertices") {
    return absl::InvalidArgumentError("--level must be samples or vertices");
  }
  CMAPS_RETURN_IF_ERROR(CheckExportPaths(flags));
  CMAPS_ASSIGN_OR_RETURN(const SnapshotFile file,
                         SnapshotFile::Read(*flags.Get("network")));
  CMAPS_ASSIGN_OR_RETURN(const BuiltCollection collection, FromSnapshot(file));
  const bool initial = flags.Has("initial");
  if (initial && !collection.initial) {
    return absl::FailedPreconditionError("the snapshot holds no initial maps");
  }
  if (!initial && !collection.maps) {
    return absl::FailedPreconditionError("the snapshot holds no network section");
  }
  using Pairs = std::vector<std::pair<int, int>>;
  CMAPS_ASSIGN_OR_RETURN(const Pairs pairs, SelectPairs(flags, collection, initial));

  // Dense maps: the snapshot's per-shape data; for a snapshot written without them,
  // computed first (the slow part: one eigensolve per shape), before any file is opened.
  const bool dense = level == "vertices" && !initial;
  StderrProgress progress;
  DenseMapsOptions dense_options;
  std::optional<CollectionDenseData> computed;
  if (dense && !collection.dense_data) {
    std::vector<std::pair<int, int>> off_diagonal;
    for (const auto& pair : pairs) {
      if (pair.first != pair.second) off_diagonal.push_back(pair);
    }
    CMAPS_ASSIGN_OR_RETURN(
        computed, ComputeCollectionDenseData(collection, ShapesOfPairs(off_diagonal),
                                             dense_options, progress));
  }

  const std::string out_path = *flags.Get("out");
  CMAPS_ASSIGN_OR_RETURN(CsvOutput output, CsvOutput::Open(out_path));
  std::fputs("source_shape,target_shape,source_vertex,target_vertex\n", output.file());
  const absl::StatusOr<int64_t> rows =
      dense ? WriteDenseRows(collection, computed ? *computed : *collection.dense_data,
                             pairs, dense_options, progress, output.file())
            : WriteSampleRows(collection, pairs, initial, output.file());
  if (!rows.ok()) return rows.status();
  CMAPS_RETURN_IF_ERROR(output.Commit());
  std::printf("wrote %lld rows for %zu pairs to %s\n", static_cast<long long>(*rows),
              pairs.size(), out_path.c_str());
  return absl::OkStatus();
}

}  // namespace

int RunExport(const Command& command, const ParsedFlags& flags) {
  const absl::Status status = Export(flags);
  return status.ok() ? kExitOk : Failure(command, status.message());
}

}  // namespace cmaps::cli
