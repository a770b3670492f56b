// The user's maps as guides of the built-in matcher (`cmaps build --initial-maps F
// --refine-with-matcher`, issue 13), instead of M_init as they are:
//   1. the user's maps are cleaned as the sparse step cleans them
//      (sync/sparse_initial_maps.h: consistency weights, synchronisation; for up to 24
//      shapes every ordered pair is read back);
//   2. each cleaned map, restricted to its source's keypoints (the samples that the
//      user's maps from that source map), is the guide of its pair: its rows are
//      landmarks of the matcher (heat kernels in its initial functional maps, fixed
//      images in ZoomOut; pairwise_matcher.h);
//   3. the matcher's maps and weights are M_init.
// When to use it: meshes of one kind of body (near-isometric: the matcher's ground)
// and correspondences that are few, noisy or partly mirrored. The landmarks fix what
// intrinsic descriptors cannot (which side is left), the matcher fills in what the
// keypoints cannot (every sample, smoothly). Without it, the sparse step's spread
// maps are M_init, and their accuracy is bounded by the keypoints' spacing.
#ifndef CMAPS_PIPELINE_GUIDED_INITIAL_MAPS_H_
#define CMAPS_PIPELINE_GUIDED_INITIAL_MAPS_H_

#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/base/progress.h"
#include "cmaps/initial/initial_maps.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"
#include "cmaps/sync/sparse_initial_maps.h"

namespace cmaps {

struct GuidedInitialMapsOptions {
  InitialMapOptions initial;  // spectra and matcher
  SparseMapsOptions sparse;   // step 1 (mode kAuto: only sparse maps are cleaned)
  absl::Status Validate() const;
};

// `user`: the user's M_init. `spectra_out`, when not null, receives the shapes'
// spectra. Fails on bad options or inputs, or as the steps fail.
absl::StatusOr<ModelGraph> GuidedInitialMaps(
    const ModelGraph& user, std::span<const Shape> shapes, double sigma,
    const GuidedInitialMapsOptions& options, ProgressSink* progress = nullptr,
    InitialMapSummary* summary = nullptr,
    std::vector<ShapeSpectrum>* spectra_out = nullptr);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_GUIDED_INITIAL_MAPS_H_
