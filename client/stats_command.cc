// `cmaps stats`: the quality of a built network, as the columns of the paper's Table 1.
#include <cstdio>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/network/quality.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/pipeline/summary_json.h"
#include "command_line.h"
#include "commands.h"

namespace cmaps::cli {

const char kStatsHelp[] =
    R"(usage: cmaps stats --network FILE [--json]

Neighbour preservation (eq 17) and cycle consistency (eq 16) of every map phi_ij the
network encodes, per shape and overall, in units of sigma (the paper's Table 1 columns:
mean and max of the per-point terms), and the base shapes.
)";

namespace {

std::string QualityJson(const BuiltCollection& collection, const QualityReport& q) {
  std::string json = absl::StrFormat("{\n  \"shapes\": %d,\n  \"base_shapes\": [",
                                     static_cast<int>(collection.shapes.size()));
  for (size_t b = 0; b < collection.maps->bases.size(); ++b) {
    absl::StrAppend(&json, b ? ", " : "",
                    JsonString(collection.shapes[collection.maps->bases[b]].name));
  }
  absl::StrAppendFormat(
      &json,
      "],\n  \"overall\": {\"neighbor_mean\": %s, \"neighbor_max\": %s, "
      "\"cycle_mean\": %s, \"cycle_max\": %s, \"qual_nb\": %s, "
      "\"qual_cycle\": %s, \"cycles_sampled\": %s},\n  \"per_shape\": [",
      JsonNumber(q.neighbor.mean), JsonNumber(q.neighbor.max), JsonNumber(q.cycle.mean),
      JsonNumber(q.cycle.max), JsonNumber(q.qual_nb), JsonNumber(q.qual_cycle),
      q.cycles_sampled ? "true" : "false");
  for (size_t i = 0; i < q.per_shape.size(); ++i) {
    const ShapeQuality& s = q.per_shape[i];
    absl::StrAppendFormat(
        &json,
        "%s\n    {\"shape\": %s, \"neighbor_mean\": %s, \"neighbor_max\": "
        "%s, \"cycle_mean\": %s, \"cycle_max\": %s}",
        i ? "," : "", JsonString(collection.shapes[i].name), JsonNumber(s.neighbor.mean),
        JsonNumber(s.neighbor.max), JsonNumber(s.cycle.mean), JsonNumber(s.cycle.max));
  }
  absl::StrAppend(&json, "\n  ]\n}\n");
  return json;
}

}  // namespace

std::string QualityTable(const BuiltCollection& collection, const QualityReport& q) {
  std::string table = absl::StrFormat("%-16s %9s %9s %9s %9s\n", "shape", "nb mean",
                                      "nb max", "cyc mean", "cyc max");
  for (size_t i = 0; i < q.per_shape.size(); ++i) {
    const ShapeQuality& s = q.per_shape[i];
    const bool is_base =
        std::find(collection.maps->bases.begin(), collection.maps->bases.end(),
                  static_cast<int>(i)) != collection.maps->bases.end();
    absl::StrAppendFormat(&table, "%-16s %9.3f %9.3f %9.3f %9.3f%s\n",
                          collection.shapes[i].name, s.neighbor.mean, s.neighbor.max,
                          s.cycle.mean, s.cycle.max, is_base ? "  (base)" : "");
  }
  absl::StrAppendFormat(&table, "%-16s %9.3f %9.3f %9.3f %9.3f\n", "all", q.neighbor.mean,
                        q.neighbor.max, q.cycle.mean, q.cycle.max);
  absl::StrAppendFormat(&table, "n = %d, |B| = %zu, units of sigma = %.4f%s\n",
                        static_cast<int>(collection.shapes.size()),
                        collection.maps->bases.size(), q.sigma,
                        q.cycles_sampled ? ", cycles sampled" : "");
  return table;
}

int RunStats(const Command& command, const ParsedFlags& flags) {
  const auto run = [&]() -> absl::Status {
    CMAPS_ASSIGN_OR_RETURN(const SnapshotFile file,
                           SnapshotFile::Read(*flags.Get("network")));
    CMAPS_ASSIGN_OR_RETURN(const BuiltCollection collection, FromSnapshot(file));
    if (!collection.maps) {
      return absl::FailedPreconditionError("the snapshot holds no network section");
    }
    CMAPS_ASSIGN_OR_RETURN(
        const QualityReport quality,
        EvaluateQuality(collection.maps->network, collection.shapes, collection.sigma));
    std::fputs(flags.Has("json") ? QualityJson(collection, quality).c_str()
                                 : QualityTable(collection, quality).c_str(),
               stdout);
    return absl::OkStatus();
  };
  const absl::Status status = run();
  return status.ok() ? kExitOk : Failure(command, status.message());
}

}  // namespace cmaps::cli
