// The whole `cmaps build` job as one library call, shared by the CLI and the server.
// Every input is loaded and validated first (seconds), then the heavy stages run:
//
//   load         read and validate meshes (mesh/mesh_io.h)
//   preprocess   samples, distances (shape/shape.h)
//   initial_maps the model graph M_init: imported from CSV (maps/initial_map_csv.h), or
//                computed from the meshes alone (initial/initial_maps.h)
//   soft_maps    diffusion-and-sharpening from each base shape (Sec. 3)
//   joint_maps   joint point-to-point optimisation (Sec. 4)
//   network      M_seed and the correspondence network G (Sec. 5)
//   index        the query index of the final network
//   spectra      the per-shape data of dense vertex maps (pipeline/dense_maps.h), kept
//                in the snapshot; from the matcher's own spectra when it ran, so this
//                stage then only copies them
//
// BuildSummary::stage_seconds uses these names, in this order.
#ifndef CMAPS_PIPELINE_BUILD_PIPELINE_H_
#define CMAPS_PIPELINE_BUILD_PIPELINE_H_

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "cmaps/base/progress.h"
#include "cmaps/initial/dense_shape_data.h"
#include "cmaps/initial/initial_maps.h"
#include "cmaps/maps/model_graph.h"
#include "cmaps/mesh/mesh_io.h"
#include "cmaps/pipeline/consistent_maps.h"
#include "cmaps/pipeline/guided_initial_maps.h"
#include "cmaps/pipeline/snapshot_conversion.h"  // ToSnapshot, FromSnapshot
#include "cmaps/shape/shape.h"

namespace cmaps {

struct BuildOptions {
  MeshLoadOptions load;
  PreprocessOptions preprocess;
  bool skip_invalid =
      false;           // leave malformed shapes out (and list them) instead of failing
  int min_shapes = 2;  // a collection needs at least two shapes
  // The user's initial maps (CSV, maps/initial_map_csv.h); without them the built-in
  // pairwise matcher computes M_init from the meshes.
  std::optional<std::filesystem::path> initial_maps_csv;
  // With initial maps: they guide the built-in matcher (landmarks of its functional
  // maps) instead of being M_init themselves (pipeline/guided_initial_maps.h).
  bool refine_with_matcher = false;
  InitialMapOptions initial;
  ConsistentMapsOptions maps;
  // Compute the dense-map data of every shape (stage "spectra", with the spectrum
  // options of `initial` and a basis of DenseMapOptions{}.zoomout.final_size
  // functions), so that dense maps of the snapshot need no eigensolve.
  bool dense_data = true;
  absl::Status Validate() const;
};

struct SkippedInput {
  std::string file;
  std::string reason;
};

struct BuildSummary {
  std::vector<std::pair<std::string, double>> stage_seconds;  // in pipeline order
  std::vector<SkippedInput> skipped;
  // Non-fatal findings, one per affected file or shape: what loading found, and each
  // shape that got fewer samples than asked (a shape has at most one sample per
  // vertex of its main component).
  std::vector<std::string> input_notes;
  int num_shapes = 0;
  int num_samples = 0;              // M actually used (the largest over shapes)
  double sigma = 0.0;               // CollectionSigma, normalised units
  int initial_maps = 0;             // maps in M_init
  std::string initial_maps_source;  // "csv", "matcher" or "csv, guiding the matcher"
  InitialMapSummary matcher;        // when the matcher computed M_init
  std::string completed_stage;
  ConsistentMapsSummary maps;  // when the maps were computed
  std::string BriefReport() const;
  // BriefReport, the skipped inputs and notes, where M_init came from (with the
  // matcher's report), then maps.FullReport(): everything a log of the build needs.
  std::string FullReport() const;
};

struct BuiltCollection {
  std::vector<Shape> shapes;
  double sigma = 0.0;
  std::optional<ModelGraph> initial;   // M_init, once built
  std::optional<ConsistentMaps> maps;  // the network, once built
  // Per-shape data of dense vertex maps (pipeline/dense_maps.h), every shape; absent
  // when built with dense_data off or read from a snapshot written without it.
  std::optional<CollectionDenseData> dense_data;

  int FindShape(std::string_view name) const;  // -1 when absent
};

// One mesh file given as bytes (an upload): `file_name` (no folders) gives the format
// by its extension, the shape name by its stem, and the prefix of error messages.
struct MeshBytes {
  std::string file_name;
  std::string bytes;
};

// A whole collection given as bytes, for callers that hold no files (the server).
struct CollectionBytes {
  std::vector<MeshBytes> meshes;
  // The initial-maps CSV (maps/initial_map_csv.h); without it the built-in matcher
  // computes M_init. `initial_maps_name` prefixes its error messages.
  std::optional<std::string> initial_maps_csv;
  std::string initial_maps_name = "initial maps";
};

// True when loading found something the user should hear about (docs/INPUT.md): the
// build lists report.BriefReport() as a note.
bool HasInputFindings(const MeshReport& report);

// Runs the stages above. A malformed input fails the whole call naming the file, unless
// skip_invalid (then it is listed in summary->skipped). A mesh whose name (its file's
// stem) breaks the rule of base/shape_name.h is a malformed input.
absl::StatusOr<BuiltCollection> BuildCollection(
    std::span<const std::filesystem::path> files, const BuildOptions& options,
    ProgressSink& progress, BuildSummary* summary);

// BuildCollection from bytes: the same validation, errors and stages, nothing read
// from disk. options.initial_maps_csv is ignored (the CSV comes in `input`).
absl::StatusOr<BuiltCollection> BuildCollectionFromBytes(const CollectionBytes& input,
                                                         const BuildOptions& options,
                                                         ProgressSink& progress,
                                                         BuildSummary* summary);

// The stages after preprocessing, on a collection whose shapes are ready.
absl::Status BuildMaps(BuiltCollection& collection, ModelGraph initial,
                       const ConsistentMapsOptions& options, ProgressSink& progress,
                       BuildSummary* summary);

}  // namespace cmaps

#endif  // CMAPS_PIPELINE_BUILD_PIPELINE_H_
