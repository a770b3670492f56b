// `cmaps --server A lookup`: LookupPoints, printed as `cmaps lookup` prints.
#include <cstdio>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "remote/remote_command.h"

namespace cmaps::cli::remote {
namespace {

constexpr char kHelp[] =
    R"(usage: cmaps --server HOST:PORT lookup --collection NAME [--version N]
                    --source SHAPE --target SHAPE (--vertex V... | --sample S...)

For each source point prints its image on the target (sample id and mesh vertex), the
network distance dist_G and the route: the shapes the correspondence passes through
(Maps.LookupPoints; the output of `cmaps lookup`), vertices first, then samples. A
vertex is looked up through its nearest sample.
)";

// The ids of --vertex or --sample (`what`), checked against `count` with the message
// of `cmaps lookup`.
absl::StatusOr<std::vector<int>> ParseIds(const std::vector<std::string>& texts,
                                          absl::string_view what, int count,
                                          const std::string& shape) {
  std::vector<int> ids;
  for (const std::string& text : texts) {
    int id = -1;
    if (!absl::SimpleAtoi(text, &id) || id < 0 || id >= count) {
      return absl::InvalidArgumentError(absl::StrCat("--", what, " ", text, " is not a ",
                                                     what, " of ", shape, " (0..",
                                                     count - 1, ")"));
    }
    ids.push_back(id);
  }
  return ids;
}

absl::Status Lookup(RemoteClient& client, const ParsedFlags& flags) {
  absl::StatusOr<v1::CollectionRef> ref = CollectionRefFromFlags(flags);
  if (!ref.ok()) return ref.status();
  absl::StatusOr<v1::CollectionInfo> info = client.GetCollection(*ref);
  if (!info.ok()) return info.status();
  absl::StatusOr<const v1::ShapeInfo*> source = FindShape(*info, *flags.Get("source"));
  if (!source.ok()) return source.status();
  absl::StatusOr<const v1::ShapeInfo*> target = FindShape(*info, *flags.Get("target"));
  if (!target.ok()) return target.status();
  absl::StatusOr<std::vector<int>> vertices = ParseIds(
      flags.GetAll("vertex"), "vertex", (*source)->num_vertices(), (*source)->name());
  if (!vertices.ok()) return vertices.status();
  absl::StatusOr<std::vector<int>> samples = ParseIds(
      flags.GetAll("sample"), "sample", (*source)->num_samples(), (*source)->name());
  if (!samples.ok()) return samples.status();

  v1::LookupPointsRequest request;
  *request.mutable_ref() = *ref;
  request.mutable_ref()->set_version(info->version());  // the version just described
  request.set_source((*source)->name());
  request.set_target((*target)->name());
  request.mutable_vertices()->Add(vertices->begin(), vertices->end());
  request.mutable_samples()->Add(samples->begin(), samples->end());
  request.set_with_route(true);
  absl::StatusOr<v1::LookupPointsResponse> response = client.LookupPoints(request);
  if (!response.ok()) return response.status();
  std::printf("source_vertex,source_sample,target_sample,target_vertex,distance,route\n");
  for (const v1::PointImage& image : response->images()) {
    std::printf("%d,%d,%d,%d,%.6g,%s\n", image.source_vertex(), image.source_sample(),
                image.target_sample(), image.target_vertex(), image.distance(),
                absl::StrJoin(image.route(), ">").c_str());
  }
  return absl::OkStatus();
}

int Run(const RemoteCommand& command, RemoteClient& client, const ParsedFlags& flags) {
  if (!flags.Has("vertex") && !flags.Has("sample")) {
    return RemoteUsageError(command, "give --vertex or --sample");
  }
  const absl::Status status = Lookup(client, flags);
  return status.ok() ? 0 : RemoteFailure(command, status);
}

}  // namespace

const RemoteCommand& RemoteLookupCommand() {
  static const RemoteCommand kCommand = {
      "lookup",
      "map points from one shape to another, with their routes",
      kHelp,
      {{"collection", true},
       {"version", true},
       {"source", true},
       {"target", true},
       {"vertex", true, true},
       {"sample", true, true}},
      {"collection", "source", "target"},
      &Run};
  return kCommand;
}

}  // namespace cmaps::cli::remote
