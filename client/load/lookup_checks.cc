#include "lookup_checks.h"

#include "absl/strings/str_cat.h"

namespace cmaps::load {
namespace {

std::string CheckImage(const VersionReference& version, int i, int j,
                       const std::vector<SampleImage>& table, int vertex,
                       const v1::PointImage& image) {
  const Shape& source = version.collection().shapes[i];
  const Shape& target = version.collection().shapes[j];
  if (vertex < 0 || vertex >= source.mesh.num_vertices()) return "vertex out of range";
  const int sample = source.vertex_to_sample[vertex];
  const SampleImage& expected = table[sample];
  const int target_vertex = expected.image < 0 ? -1 : target.samples[expected.image];
  if (image.source_vertex() != vertex || image.source_sample() != sample ||
      image.target_sample() != expected.image || image.target_vertex() != target_vertex ||
      !(image.distance() == expected.distance)) {
    return absl::StrCat("vertex ", vertex, " of ", source.name, " -> ", target.name,
                        ": got sample ", image.target_sample(), " vertex ",
                        image.target_vertex(), ", expected ", expected.image, " vertex ",
                        target_vertex);
  }
  return "";
}

}  // namespace

v1::LookupPointsRequest RandomLookup(const Target& target, int points, Rng& rng) {
  const int n = static_cast<int>(target.shapes.size());
  const int i = rng.Below(n);
  const int j = (i + 1 + rng.Below(n - 1)) % n;
  v1::LookupPointsRequest request;
  request.mutable_ref()->set_collection(target.collection);
  request.set_source(target.shapes[i]);
  request.set_target(target.shapes[j]);
  request.mutable_vertices()->Reserve(points);
  for (int k = 0; k < points; ++k) request.add_vertices(rng.Below(target.vertices[i]));
  return request;
}

std::string CheckLookup(Reference& reference, uint64_t version,
                        const v1::LookupPointsRequest& request,
                        const v1::LookupPointsResponse& response) {
  absl::StatusOr<VersionReference*> found = reference.Get(version);
  if (!found.ok())
    return absl::StrCat("version ", version, ": ", found.status().message());
  const int i = (*found)->FindShape(request.source());
  const int j = (*found)->FindShape(request.target());
  if (i < 0 || j < 0) return "no such shape in the reference";
  absl::StatusOr<std::shared_ptr<const std::vector<SampleImage>>> table =
      (*found)->Lookups(i, j);
  if (!table.ok()) return std::string(table.status().message());
  if (response.images_size() != request.vertices_size()) {
    return absl::StrCat(response.images_size(), " images for ", request.vertices_size(),
                        " points");
  }
  for (int k = 0; k < request.vertices_size(); ++k) {
    std::string wrong =
        CheckImage(**found, i, j, **table, request.vertices(k), response.images(k));
    if (!wrong.empty()) return absl::StrCat("version ", version, ": ", wrong);
  }
  return "";
}

}  // namespace cmaps::load
