// `cmaps --server A export`: GetMaps, written exactly as `cmaps export` writes the
// same maps (header, row format, pair order, atomic commit), so the files are equal
// byte for byte.
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include "absl/strings/str_cat.h"
#include "cmaps/base/atomic_file.h"
#include "cmaps/base/file_error.h"
#include "cmaps/base/output_paths.h"
#include "cmaps/base/status_macros.h"
#include "pair_list.h"
#include "remote/remote_command.h"
#include "stderr_progress.h"

namespace cmaps::cli::remote {
namespace {

constexpr char kHelp[] =
    R"(usage: cmaps --server HOST:PORT export --collection NAME [--version N]
                    --level samples|vertices [--initial] [--pairs FILE] --out CSV

Writes the maps of a collection on the server (Maps.GetMaps) with the header
source_shape,target_shape,source_vertex,target_vertex, for every ordered pair of shapes
or for the pairs listed in --pairs (one "source,target" pair of shape names per line):
the same file `cmaps export` writes from the collection's snapshot. --level vertices
maps are made dense by the server (computed once per pair, then cached). --initial
writes the initial maps the version was built from instead (always samples level; only
the pairs with an initial map, all of them without --pairs), as `cmaps export --initial`
does. --out is written to CSV.tmp-<pid>, fsynced and renamed.
)";

using Pair = std::pair<std::string, std::string>;

// The pairs of --pairs, as `cmaps export` reads them (client/pair_list.h: the same
// checks, messages and collapsed repeats).
absl::StatusOr<std::vector<Pair>> ReadPairs(const std::string& path,
                                            const v1::CollectionInfo& info) {
  const auto find_shape = [&](absl::string_view name) {
    for (int k = 0; k < info.shapes_size(); ++k) {
      if (info.shapes(k).name() == name) return k;
    }
    return -1;
  };
  CMAPS_ASSIGN_OR_RETURN(PairList list, ReadPairList(path, find_shape));
  if (list.repeated > 0) std::printf("%s\n", RepeatedPairsNote(list, path).c_str());
  std::vector<Pair> pairs;
  for (const auto& [i, j] : list.pairs) {
    pairs.emplace_back(info.shapes(i).name(), info.shapes(j).name());
  }
  return pairs;
}

// Every ordered pair i != j in the collection's order, as the server and `cmaps export`
// enumerate them.
std::vector<Pair> AllPairs(const v1::CollectionInfo& info) {
  std::vector<Pair> pairs;
  for (const v1::ShapeInfo& a : info.shapes()) {
    for (const v1::ShapeInfo& b : info.shapes()) {
      if (a.name() != b.name()) pairs.emplace_back(a.name(), b.name());
    }
  }
  return pairs;
}

// Writes the rows of the streamed pairs in the order listed. The server answers a
// pair listed twice once (GetMaps), `cmaps export` writes it twice: the rows of such
// pairs are kept and written again where the list repeats them. An open sink takes the
// pairs in the order the server sends them (the initial maps, when none are listed).
class CsvSink {
 public:
  CsvSink(std::FILE* out, std::vector<Pair> listed, bool open = false)
      : out_(out), listed_(std::move(listed)), open_(open) {
    std::map<Pair, int> count;
    for (const Pair& pair : listed_) ++count[pair];
    for (const auto& [pair, n] : count) {
      if (n > 1) kept_[pair];
    }
    SkipRepeats();
  }

  absl::Status Take(const v1::MapChunk& chunk) {
    if (open_ && next_ == listed_.size() && chunk.first_row() == 0 &&
        seen_.count({chunk.source(), chunk.target()}) == 0) {
      listed_.emplace_back(chunk.source(), chunk.target());
    }
    if (next_ >= listed_.size() || chunk.source() != listed_[next_].first ||
        chunk.target() != listed_[next_].second) {
      return absl::DataLossError(absl::StrCat("the server sent the map ", chunk.source(),
                                              " -> ", chunk.target(), " out of order"));
    }
    if (chunk.first_row() != rows_of_pair_) {
      return absl::DataLossError(absl::StrCat("the server skipped rows of ",
                                              chunk.source(), " -> ", chunk.target()));
    }
    const bool dense = chunk.level() == v1::MAP_LEVEL_VERTICES;
    const auto kept = kept_.find(listed_[next_]);
    std::string rows;
    for (int k = 0; k < chunk.target_vertices_size(); ++k) {
      const int64_t source =
          dense ? int64_t{chunk.first_row()} + k : int64_t{chunk.source_vertices(k)};
      absl::StrAppend(&rows, chunk.source(), ",", chunk.target(), ",", source, ",",
                      chunk.target_vertices(k), "\n");
    }
    std::fwrite(rows.data(), 1, rows.size(), out_);
    if (kept != kept_.end()) kept->second += rows;
    rows_ += chunk.target_vertices_size();
    rows_of_pair_ += chunk.target_vertices_size();
    if (chunk.last()) {
      seen_.insert(listed_[next_]);
      ++next_;
      rows_of_pair_ = 0;
      SkipRepeats();
    }
    return absl::OkStatus();
  }

  // OK when every listed pair was written.
  absl::Status Done() const {
    if (next_ == listed_.size()) return absl::OkStatus();
    return absl::DataLossError(absl::StrCat("the server's stream ended before the map ",
                                            listed_[next_].first, " -> ",
                                            listed_[next_].second));
  }

  int64_t rows() const { return rows_; }
  size_t pairs_done() const { return next_; }

 private:
  // Writes the kept rows of listed pairs already streamed, until the next new one.
  void SkipRepeats() {
    while (next_ < listed_.size() && seen_.count(listed_[next_]) > 0) {
      const std::string& rows = kept_[listed_[next_]];
      std::fwrite(rows.data(), 1, rows.size(), out_);
      rows_ += std::count(rows.begin(), rows.end(), '\n');
      ++next_;
    }
  }

  std::FILE* const out_;
  std::vector<Pair> listed_;
  const bool open_;
  std::map<Pair, std::string> kept_;
  std::set<Pair> seen_;
  size_t next_ = 0;
  int64_t rows_ = 0;
  uint32_t rows_of_pair_ = 0;
};

absl::Status Export(RemoteClient& client, const ParsedFlags& flags) {
  const std::string level = flags.Get("level").value_or("samples");
  if (level != "samples" && level != "vertices") {
    return absl::InvalidArgumentError("--level must be samples or vertices");
  }
  // As `cmaps export`: --out is checked before anything is asked of the server.
  const NamedPath outputs[] = {{"--out", *flags.Get("out")}};
  std::vector<NamedPath> inputs;
  if (const std::optional<std::string> pairs = flags.Get("pairs")) {
    inputs.push_back({"--pairs", *pairs});
  }
  CMAPS_RETURN_IF_ERROR(::cmaps::CheckOutputPaths(outputs, inputs));
  absl::StatusOr<v1::CollectionRef> ref = CollectionRefFromFlags(flags);
  if (!ref.ok()) return ref.status();
  absl::StatusOr<v1::CollectionInfo> info = client.GetCollection(*ref);
  if (!info.ok()) return info.status();
  // --initial without --pairs: the server lists the pairs (those with an initial map).
  const bool initial = flags.Has("initial");
  const bool listed_by_server = initial && !flags.Has("pairs");
  std::vector<Pair> pairs;
  if (const std::optional<std::string> path = flags.Get("pairs")) {
    absl::StatusOr<std::vector<Pair>> read = ReadPairs(*path, *info);
    if (!read.ok()) return read.status();
    pairs = *std::move(read);
  } else if (!initial) {
    pairs = AllPairs(*info);
  }
  const bool dense = level == "vertices" && !initial;
  v1::GetMapsRequest request;
  *request.mutable_ref() = *ref;
  request.mutable_ref()->set_version(info->version());  // the shapes just read
  request.set_level(dense ? v1::MAP_LEVEL_VERTICES : v1::MAP_LEVEL_SAMPLES);
  request.set_initial(initial);
  std::set<Pair> requested;
  for (const Pair& pair : pairs) {
    if (!requested.insert(pair).second) continue;
    v1::ShapePair* asked = request.add_pairs();
    asked->set_source(pair.first);
    asked->set_target(pair.second);
  }

  const std::string out_path = *flags.Get("out");
  const std::string temp = TemporaryPathFor(out_path).string();
  std::FILE* out = std::fopen(temp.c_str(), "w");
  if (out == nullptr)
    return absl::UnavailableError(absl::StrCat("cannot write ", out_path));
  std::fputs("source_shape,target_shape,source_vertex,target_vertex\n", out);
  CsvSink sink(out, pairs, listed_by_server);
  absl::Status status = absl::OkStatus();
  if (!pairs.empty() || listed_by_server) {
    StderrProgress progress(/*quiet=*/!dense);
    progress.BeginStage("dense maps", static_cast<int>(pairs.size()));
    status = client.GetMaps(request, [&](const v1::MapChunk& chunk) {
      absl::Status taken = sink.Take(chunk);
      progress.Advance(static_cast<int>(sink.pairs_done()));
      return taken;
    });
  }
  if (status.ok()) status = sink.Done();
  const bool written = std::ferror(out) == 0;
  if (std::fclose(out) != 0 || !written) {
    if (status.ok())
      status = absl::DataLossError(absl::StrCat("failed writing ", out_path));
  }
  if (!status.ok()) {
    std::remove(temp.c_str());
    return status;
  }
  if (absl::Status committed = CommitTemporaryFile(temp, out_path); !committed.ok())
    return committed;
  std::printf("wrote %lld rows for %zu pairs to %s\n",
              static_cast<long long>(sink.rows()),
              listed_by_server ? sink.pairs_done() : pairs.size(), out_path.c_str());
  return absl::OkStatus();
}

int Run(const RemoteCommand& command, RemoteClient& client, const ParsedFlags& flags) {
  const absl::Status status = Export(client, flags);
  return status.ok() ? 0 : RemoteFailure(command, status);
}

}  // namespace

const RemoteCommand& RemoteExportCommand() {
  static const RemoteCommand kCommand = {
      "export",
      "write maps of a collection as CSV (the bytes `cmaps export` writes)",
      kHelp,
      {{"collection", true},
       {"version", true},
       {"level", true},
       {"pairs", true},
       {"out", true},
       {"initial", false}},
      {"collection", "out"},
      &Run};
  return kCommand;
}

}  // namespace cmaps::cli::remote
