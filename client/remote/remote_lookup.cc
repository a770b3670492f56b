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
                    --source SHAPE --target SHAPE --vertex V...

For each source vertex prints its image on the target (sample id and mesh vertex), the
network distance dist_G and the route: the shapes the correspondence passes through
(Maps.LookupPoints; the output of `cmaps lookup`). A vertex is looked up through its
nearest sample. --sample is not available remotely (the contract takes vertices).
)";

// The vertex ids, checked against the shape's vertex count as `cmaps lookup` does.
absl::StatusOr<std::vector<int>> ParseVertices(const std::vector<std::string>& texts,
                                               const v1::ShapeInfo& source) {
  std::vector<int> vertices;
  for (const std::string& text : texts) {
    int v = -1;
    if (!absl::SimpleAtoi(text, &v) || v < 0 || v >= source.num_vertices()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--vertex ", text, " is not a vertex of ", source.name(), " (0..",
                       source.num_vertices() - 1, ")"));
    }
    vertices.push_back(v);
  }
  return vertices;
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
  absl::StatusOr<std::vector<int>> vertices =
      ParseVertices(flags.GetAll("vertex"), **source);
  if (!vertices.ok()) return vertices.status();

  v1::LookupPointsRequest request;
  *request.mutable_ref() = *ref;
  request.mutable_ref()->set_version(info->version());  // the version just described
  request.set_source((*source)->name());
  request.set_target((*target)->name());
  request.mutable_vertices()->Add(vertices->begin(), vertices->end());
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
  if (flags.Has("sample")) {
    return RemoteUsageError(command,
                            "--sample is not available remotely; look up --vertex ids");
  }
  if (!flags.Has("vertex")) return RemoteUsageError(command, "--vertex is required");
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
