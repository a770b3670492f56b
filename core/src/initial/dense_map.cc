// Sample maps made dense through a refined functional map (see dense_map.h).
#include "cmaps/initial/dense_map.h"

#include <algorithm>
#include <vector>

#include "absl/strings/str_cat.h"
#include "cmaps/base/status_macros.h"

namespace cmaps {

absl::Status DenseMapOptions::Validate() const {
  if (initial_size < 2 || initial_size > 500) {
    return absl::InvalidArgumentError("initial_size must be in [2, 500]");
  }
  return zoomout.Validate();
}

absl::StatusOr<VertexMap> DenseMapFromSampleMap(const Shape& source,
                                                const ShapeSpectrum& source_spectrum,
                                                const Shape& target,
                                                const ShapeSpectrum& target_spectrum,
                                                const InitialMap& sample_map,
                                                const DenseMapOptions& options) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (static_cast<int>(sample_map.map.size()) != source.num_samples() ||
      source_spectrum.sample_local.size() != source.samples.size() ||
      target_spectrum.sample_local.size() != target.samples.size()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "sample map or spectra do not fit shapes ", source.name, ", ", target.name));
  }
  std::vector<int> from, to;
  for (int s = 0; s < source.num_samples(); ++s) {
    const int t = sample_map.map[s];
    if (t < 0) continue;
    if (t >= target.num_samples()) {
      return absl::InvalidArgumentError(
          absl::StrCat("sample image ", t, " out of range"));
    }
    const int a = source_spectrum.sample_local[s], b = target_spectrum.sample_local[t];
    if (a >= 0 && b >= 0) {
      from.push_back(a);
      to.push_back(b);
    }
  }
  if (from.size() < 4) {
    return absl::InvalidArgumentError(
        "fewer than 4 mapped samples on the main components");
  }
  const int k = std::min({options.initial_size, static_cast<int>(from.size()) / 2,
                          source_spectrum.basis.size(), target_spectrum.basis.size()});
  const Eigen::MatrixXd initial =
      FitFromCorrespondences(source_spectrum, target_spectrum, std::max(k, 2), from, to);
  CMAPS_ASSIGN_OR_RETURN(
      const Eigen::MatrixXd p,
      ZoomOut(source_spectrum, target_spectrum, initial, options.zoomout));
  const int ns = source_spectrum.laplacian.num_vertices();
  const int nt = target_spectrum.laplacian.num_vertices();
  std::vector<int> all_source(ns), all_target(nt);
  for (int c = 0; c < ns; ++c) all_source[c] = c;
  for (int c = 0; c < nt; ++c) all_target[c] = c;
  const std::vector<int> images = PointMapFromFunctionalMap(
      source_spectrum, target_spectrum, p, all_source, all_target);
  VertexMap out;
  out.source = sample_map.source;
  out.target = sample_map.target;
  out.weight = sample_map.weight;
  out.source_vertices = source_spectrum.laplacian.component_vertices;
  out.target_vertices.resize(ns);
  for (int c = 0; c < ns; ++c) {
    out.target_vertices[c] = target_spectrum.laplacian.component_vertices[images[c]];
  }
  return out;
}

}  // namespace cmaps
