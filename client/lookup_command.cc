// `cmaps lookup`: point lookups phi_ij(s) with their distance and route (eq 15).
#include <cstdio>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "cmaps/base/message_quote.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "command_line.h"
#include "commands.h"

namespace cmaps::cli {

const char kLookupHelp[] =
    R"(usage: cmaps lookup --network FILE --source SHAPE --target SHAPE
                    (--vertex V... | --sample S...)

For each source point prints its image on the target (sample id and mesh vertex), the
network distance dist_G and the route: the shapes the correspondence passes through.
A vertex is looked up through its nearest sample. Every id is checked before any row
is printed: one bad id prints no rows.
)";

namespace {

absl::Status Lookup(const ParsedFlags& flags) {
  CMAPS_ASSIGN_OR_RETURN(const SnapshotFile file,
                         SnapshotFile::Read(*flags.Get("network")));
  CMAPS_ASSIGN_OR_RETURN(const BuiltCollection collection, FromSnapshot(file));
  if (!collection.maps) {
    return absl::FailedPreconditionError("the snapshot holds no network section");
  }
  const int i = collection.FindShape(flags.Get("source").value_or(""));
  const int j = collection.FindShape(flags.Get("target").value_or(""));
  if (i < 0 || j < 0) {
    return absl::NotFoundError(absl::StrCat(
        "unknown shape '", flags.Get(i < 0 ? "source" : "target").value_or(""), "'"));
  }
  const Shape& source = collection.shapes[i];
  const Shape& target = collection.shapes[j];
  // Every id is checked before the first row is printed: a bad id prints no rows.
  std::vector<std::pair<int, int>> points;  // (vertex, sample)
  for (const std::string& text : flags.GetAll("vertex")) {
    int v = -1;
    if (!absl::SimpleAtoi(text, &v) || v < 0 || v >= source.mesh.num_vertices()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--vertex ", QuoteInMessage(text), " is not a vertex of ",
                       source.name, " (0..", source.mesh.num_vertices() - 1, ")"));
    }
    points.emplace_back(v, source.vertex_to_sample[v]);
  }
  for (const std::string& text : flags.GetAll("sample")) {
    int s = -1;
    if (!absl::SimpleAtoi(text, &s) || s < 0 || s >= source.num_samples()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--sample ", QuoteInMessage(text), " is not a sample of ",
                       source.name, " (0..", source.num_samples() - 1, ")"));
    }
    points.emplace_back(source.samples[s], s);
  }
  std::vector<PointLookup> found;
  for (const auto& [vertex, sample] : points) {
    CMAPS_ASSIGN_OR_RETURN(PointLookup lookup, collection.maps->network.Lookup(
                                                   i, sample, j, /*with_route=*/true));
    found.push_back(std::move(lookup));
  }
  std::printf("source_vertex,source_sample,target_sample,target_vertex,distance,route\n");
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<std::string> route;
    for (const int shape : found[p].route) route.push_back(collection.shapes[shape].name);
    std::printf("%d,%d,%d,%d,%.6g,%s\n", points[p].first, points[p].second,
                found[p].image,
                found[p].image == kUnmapped ? -1 : target.samples[found[p].image],
                found[p].distance, absl::StrJoin(route, ">").c_str());
  }
  return absl::OkStatus();
}

}  // namespace

int RunLookup(const Command& command, const ParsedFlags& flags) {
  const absl::Status status = Lookup(flags);
  return status.ok() ? kExitOk : Failure(command, status.message());
}

}  // namespace cmaps::cli
