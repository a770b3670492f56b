#include "cmaps/pipeline/guided_initial_maps.h"

#include <utility>

#include "cmaps/base/status_macros.h"

namespace cmaps {
namespace {

// keypoint[i][s]: whether one of the user's maps from shape i maps sample s.
std::vector<std::vector<bool>> Keypoints(const ModelGraph& user,
                                         std::span<const Shape> shapes) {
  std::vector<std::vector<bool>> out(shapes.size());
  for (size_t i = 0; i < shapes.size(); ++i)
    out[i].assign(shapes[i].num_samples(), false);
  for (const InitialMap& map : user.maps()) {
    for (size_t s = 0; s < map.map.size(); ++s) {
      if (map.map[s] != kUnmapped) out[map.source][s] = true;
    }
  }
  return out;
}

// `cleaned` with every row off its source's keypoints unmapped.
absl::StatusOr<ModelGraph> RestrictToKeypoints(
    const ModelGraph& cleaned, const std::vector<std::vector<bool>>& keypoint,
    std::span<const Shape> shapes) {
  ModelGraph out(cleaned.num_shapes());
  const std::vector<int> samples = SampleCounts(shapes);
  for (InitialMap map : cleaned.maps()) {
    for (size_t s = 0; s < map.map.size(); ++s) {
      if (!keypoint[map.source][s]) map.map[s] = kUnmapped;
    }
    CMAPS_RETURN_IF_ERROR(out.AddMap(std::move(map), samples));
  }
  return out;
}

}  // namespace

absl::Status GuidedInitialMapsOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(initial.Validate());
  return sparse.Validate();
}

absl::StatusOr<ModelGraph> GuidedInitialMaps(const ModelGraph& user,
                                             std::span<const Shape> shapes, double sigma,
                                             const GuidedInitialMapsOptions& options,
                                             ProgressSink* progress,
                                             InitialMapSummary* summary,
                                             std::vector<ShapeSpectrum>* spectra_out) {
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (user.num_shapes() != static_cast<int>(shapes.size())) {
    return absl::InvalidArgumentError(
        "model graph and shapes disagree on the shape count");
  }
  CMAPS_ASSIGN_OR_RETURN(const ModelGraph cleaned,
                         PrepareSparseInitialMaps(user, shapes, sigma, options.sparse));
  CMAPS_ASSIGN_OR_RETURN(const ModelGraph guide,
                         RestrictToKeypoints(cleaned, Keypoints(user, shapes), shapes));
  CMAPS_ASSIGN_OR_RETURN(std::vector<ShapeSpectrum> spectra,
                         ComputeSpectra(shapes, options.initial.spectrum,
                                        options.initial.num_threads, progress));
  CMAPS_ASSIGN_OR_RETURN(ModelGraph graph,
                         ComputeGuidedInitialMaps(shapes, spectra, guide, options.initial,
                                                  progress, summary));
  if (spectra_out != nullptr) *spectra_out = std::move(spectra);
  return graph;
}

}  // namespace cmaps
