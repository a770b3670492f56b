// `cmaps --server A stats`: GetCycleStats, printed as `cmaps stats` prints (the table
// of QualityTable, or the --json document).
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/pipeline/summary_json.h"
#include "remote/remote_command.h"

namespace cmaps::cli::remote {
namespace {

constexpr char kHelp[] =
    R"(usage: cmaps --server HOST:PORT stats --collection NAME [--version N] [--json]

Neighbour preservation (eq 17) and cycle consistency (eq 16) of every map phi_ij the
collection's network encodes, per shape and overall, in units of sigma (the paper's
Table 1 columns), and the base shapes (Maps.GetCycleStats; the output of `cmaps stats`).
)";

bool IsBase(const v1::CollectionInfo& info, const std::string& shape) {
  for (const v1::ShapeInfo& s : info.shapes()) {
    if (s.name() == shape) return s.is_base();
  }
  return false;
}

int NumBases(const v1::CollectionInfo& info) {
  int bases = 0;
  for (const v1::ShapeInfo& s : info.shapes()) bases += s.is_base();
  return bases;
}

// The layout of QualityTable (client/stats_command.cc).
std::string Table(const v1::CollectionInfo& info, const v1::CycleStats& q) {
  std::string table = absl::StrFormat("%-16s %9s %9s %9s %9s\n", "shape", "nb mean",
                                      "nb max", "cyc mean", "cyc max");
  for (const v1::ShapeCycleStats& s : q.shapes()) {
    absl::StrAppendFormat(&table, "%-16s %9.3f %9.3f %9.3f %9.3f%s\n", s.shape(),
                          s.neighbor().mean(), s.neighbor().max(), s.cycle().mean(),
                          s.cycle().max(), IsBase(info, s.shape()) ? "  (base)" : "");
  }
  absl::StrAppendFormat(&table, "%-16s %9.3f %9.3f %9.3f %9.3f\n", "all",
                        q.neighbor().mean(), q.neighbor().max(), q.cycle().mean(),
                        q.cycle().max());
  absl::StrAppendFormat(&table, "n = %d, |B| = %d, units of sigma = %.4f%s\n",
                        info.shapes_size(), NumBases(info), q.sigma(),
                        q.cycles_sampled() ? ", cycles sampled" : "");
  return table;
}

// The document of `cmaps stats --json`; base shapes in the collection's order (the
// contract gives is_base per shape, not the order the build chose them in).
std::string Json(const v1::CollectionInfo& info, const v1::CycleStats& q) {
  std::string json =
      absl::StrFormat("{\n  \"shapes\": %d,\n  \"base_shapes\": [", info.shapes_size());
  bool first = true;
  for (const v1::ShapeInfo& s : info.shapes()) {
    if (!s.is_base()) continue;
    absl::StrAppend(&json, first ? "" : ", ", JsonString(s.name()));
    first = false;
  }
  absl::StrAppendFormat(
      &json,
      "],\n  \"overall\": {\"neighbor_mean\": %.6g, \"neighbor_max\": %.6g, "
      "\"cycle_mean\": %.6g, \"cycle_max\": %.6g, \"qual_nb\": %.6g, "
      "\"qual_cycle\": %.6g, \"cycles_sampled\": %s},\n  \"per_shape\": [",
      q.neighbor().mean(), q.neighbor().max(), q.cycle().mean(), q.cycle().max(),
      q.qual_nb(), q.qual_cycle(), q.cycles_sampled() ? "true" : "false");
  for (int i = 0; i < q.shapes_size(); ++i) {
    const v1::ShapeCycleStats& s = q.shapes(i);
    absl::StrAppendFormat(
        &json,
        "%s\n    {\"shape\": %s, \"neighbor_mean\": %.6g, \"neighbor_max\": "
        "%.6g, \"cycle_mean\": %.6g, \"cycle_max\": %.6g}",
        i ? "," : "", JsonString(s.shape()), s.neighbor().mean(), s.neighbor().max(),
        s.cycle().mean(), s.cycle().max());
  }
  absl::StrAppend(&json, "\n  ]\n}\n");
  return json;
}

int Run(const RemoteCommand& command, RemoteClient& client, const ParsedFlags& flags) {
  const auto run = [&]() -> absl::Status {
    absl::StatusOr<v1::CollectionRef> ref = CollectionRefFromFlags(flags);
    if (!ref.ok()) return ref.status();
    absl::StatusOr<v1::CollectionInfo> info = client.GetCollection(*ref);
    if (!info.ok()) return info.status();
    ref->set_version(info->version());  // statistics of the version just described
    absl::StatusOr<v1::CycleStats> stats = client.GetCycleStats(*ref);
    if (!stats.ok()) return stats.status();
    std::fputs(
        flags.Has("json") ? Json(*info, *stats).c_str() : Table(*info, *stats).c_str(),
        stdout);
    return absl::OkStatus();
  };
  const absl::Status status = run();
  return status.ok() ? 0 : RemoteFailure(command, status);
}

}  // namespace

const RemoteCommand& RemoteStatsCommand() {
  static const RemoteCommand kCommand = {
      "stats",
      "cycle-consistency and neighbour-preservation statistics of a collection",
      kHelp,
      {{"collection", true}, {"version", true}, {"json", false}},
      {"collection"},
      &Run};
  return kCommand;
}

}  // namespace cmaps::cli::remote
