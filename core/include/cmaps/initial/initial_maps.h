// The model graph M_init from meshes alone (Sec. 2.2 of the paper assumes it given):
// per-shape spectra once, then the pairwise matcher (pairwise_matcher.h) on selected
// ordered pairs, in parallel over pairs.
//
// Pair selection: every ordered pair for small collections (n <= all_pairs_max_shapes;
// 24 shapes are 552 maps, about 35 core-seconds at ~0.06 s per map at 5k vertices);
// beyond, a sparse graph: each shape's num_neighbors nearest shapes in a shape-level
// descriptor space (the first eigenvalues of the unit-area Laplacian, an isometry
// invariant; distance sum_i ((a_i - b_i) / (a_i + b_i))^2), plus the edges of its
// minimum spanning tree so that the graph is connected by construction, plus
// num_random_neighbors partners per shape drawn uniformly among the shapes it is not
// linked to yet (seeded: the same pairs in every run and every shard), each edge in
// both directions. The random partners make the graph an expander: without them a group
// of similar shapes can hang on a few maps to the rest, and a left-right flip that
// those maps agree on is consistent along every cycle, so no synchronisation sees it
// (docs/DECISIONS.md, "matcher model graph"; 4 partners took FAUST-100 from 0.053 to
// 0.042 and 100 generated figures from 0.108 to 0.038).
#ifndef CMAPS_INITIAL_INITIAL_MAPS_H_
#define CMAPS_INITIAL_INITIAL_MAPS_H_

#include <Eigen/Core>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/base/progress.h"
#include "cmaps/initial/extremity_matcher.h"
#include "cmaps/initial/pairwise_matcher.h"
#include "cmaps/initial/shape_spectrum.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/shape/shape.h"

namespace cmaps {

struct InitialMapOptions {
  SpectrumOptions spectrum;
  MatcherOptions matcher;
  int all_pairs_max_shapes = 24;   // n <= this: all n (n - 1) ordered pairs
  int num_neighbors = 8;           // otherwise: k nearest shapes (plus MST edges)
  int num_random_neighbors = 4;    // and r random partners per shape (seeded)
  int shape_descriptor_size = 30;  // eigenvalues 1..L of the shape-level descriptor
  int num_threads = 2;             // OpenMP threads over shapes and pairs
  // Three candidates per pair, unguided and guided by the matched extremities
  // (extremity_matcher.h), one chosen by the cycles through the pair
  // (candidate_selection.h): for collections of different bodies of one kind.
  bool match_extremities = false;
  ExtremityMatcherOptions extremity_matcher;
  absl::Status Validate() const;
};

struct InitialMapSummary {
  int num_shapes = 0;
  int num_maps = 0;               // maps in the model graph
  int num_failed_pairs = 0;       // pairs whose matcher failed (left out, noted)
  bool all_pairs = false;         // true: every ordered pair; false: kNN + MST graph
  double spectrum_seconds = 0.0;  // wall time of all per-shape spectra
  double matching_seconds = 0.0;  // wall time of all pairs
  double max_eigensolve_seconds = 0.0;  // slowest single eigensolve
  double mean_weight = 0.0;
  double mean_distortion = 0.0;
  // With match_extremities: pairs whose map is not their first candidate
  // (candidate_selection.h).
  int candidates_changed = 0;
  std::string BriefReport() const;
};

// Ordered pairs (source, target) to match, by the rule above. `shape_descriptors`:
// one vector per shape, all of the same size.
std::vector<std::pair<int, int>> SelectPairs(
    const std::vector<Eigen::VectorXd>& shape_descriptors,
    const InitialMapOptions& options);

// Shape-level descriptor of a spectrum: eigenvalues 1..L (fewer when the basis is).
Eigen::VectorXd ShapeDescriptor(const ShapeSpectrum& spectrum, int size);

// Spectra of all shapes, in parallel. Fails with the first shape's error (naming it)
// or Cancelled.
absl::StatusOr<std::vector<ShapeSpectrum>> ComputeSpectra(
    std::span<const Shape> shapes, const SpectrumOptions& options, int num_threads,
    ProgressSink* progress = nullptr);

// The whole stage. Needs at least 2 shapes; fails on bad options, a shape whose
// spectrum cannot be computed, cancellation, or when the resulting graph is not
// connected (too many pairs failed). `progress` and `summary` may be null; `spectra`,
// when not null, receives the shapes' spectra (for per-shape data the caller keeps).
absl::StatusOr<ModelGraph> ComputeInitialMaps(
    std::span<const Shape> shapes, const InitialMapOptions& options,
    ProgressSink* progress = nullptr, InitialMapSummary* summary = nullptr,
    std::vector<ShapeSpectrum>* spectra = nullptr);
// The same from precomputed spectra (spectra[i] of shapes[i]).
absl::StatusOr<ModelGraph> ComputeInitialMaps(std::span<const Shape> shapes,
                                              std::span<const ShapeSpectrum> spectra,
                                              const InitialMapOptions& options,
                                              ProgressSink* progress = nullptr,
                                              InitialMapSummary* summary = nullptr);

// The matcher on the pairs of `guide` instead of the rule above, each pair's initial
// functional maps taking the mapped rows of its guide map as landmarks (MatchShapes):
// the user's correspondences guide the matcher instead of replacing it. The maps and
// weights are the matcher's. Fails as above, or when `guide` has another shape count.
absl::StatusOr<ModelGraph> ComputeGuidedInitialMaps(
    std::span<const Shape> shapes, std::span<const ShapeSpectrum> spectra,
    const ModelGraph& guide, const InitialMapOptions& options,
    ProgressSink* progress = nullptr, InitialMapSummary* summary = nullptr);

}  // namespace cmaps

#endif  // CMAPS_INITIAL_INITIAL_MAPS_H_
