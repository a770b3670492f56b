#include "cmaps/pipeline/build_pipeline.h"

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "cmaps/base/shape_name.h"
#include "cmaps/base/status_macros.h"
#include "cmaps/maps/initial_map_csv.h"
#include "cmaps/mesh/mesh_validation.h"
#include "cmaps/pipeline/dense_maps.h"

namespace cmaps {
namespace {

class StageTimer {
 public:
  StageTimer(std::string name, BuildSummary* summary)
      : name_(std::move(name)), summary_(summary), start_(Clock::now()) {}
  ~StageTimer() {
    summary_->stage_seconds.emplace_back(
        name_, std::chrono::duration<double>(Clock::now() - start_).count());
    summary_->completed_stage = name_;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string name_;
  BuildSummary* summary_;
  Clock::time_point start_;
};

// Reads input `i` into a mesh; `report` receives what loading found.
using MeshLoader =
    std::function<absl::StatusOr<TriangleMesh>(size_t i, MeshReport* report)>;
// M_init over the preprocessed shapes.
using InitialMapsLoader =
    std::function<absl::StatusOr<ModelGraph>(std::span<const Shape> shapes)>;

absl::StatusOr<std::vector<TriangleMesh>> LoadAll(
    size_t count, const MeshLoader& load, const std::function<std::string(size_t)>& name,
    const BuildOptions& options, ProgressSink& progress, BuildSummary* summary) {
  progress.BeginStage("load", static_cast<int>(count));
  std::vector<TriangleMesh> meshes;
  for (size_t i = 0; i < count; ++i) {
    if (progress.Cancelled()) return absl::CancelledError("build cancelled");
    MeshReport report;
    absl::StatusOr<TriangleMesh> mesh = load(i, &report);
    // The one rule for names (base/shape_name.h): a name CSV files cannot hold is a
    // malformed input like any other.
    if (mesh.ok()) {
      if (absl::Status name_ok = CheckShapeName(mesh->name); !name_ok.ok()) {
        mesh = absl::InvalidArgumentError(absl::StrCat(
            std::filesystem::path(name(i)).filename().string(), ": ", name_ok.message()));
      }
    }
    if (!mesh.ok()) {
      if (!options.skip_invalid) return mesh.status();
      summary->skipped.push_back({name(i), std::string(mesh.status().message())});
      progress.Note(absl::StrCat("skipped ", mesh.status().message()));
    } else {
      if (HasInputFindings(report)) {
        summary->input_notes.push_back(report.BriefReport());
      }
      meshes.push_back(*std::move(mesh));
    }
    progress.Advance(static_cast<int>(i + 1));
  }
  if (static_cast<int>(meshes.size()) < options.min_shapes) {
    return absl::InvalidArgumentError(absl::StrCat("a collection needs at least ",
                                                   options.min_shapes,
                                                   " valid shapes; got ", meshes.size()));
  }
  return meshes;
}

absl::StatusOr<std::vector<Shape>> PreprocessAll(std::vector<TriangleMesh> meshes,
                                                 const BuildOptions& options,
                                                 ProgressSink& progress) {
  const int n = static_cast<int>(meshes.size());
  progress.BeginStage("preprocess", n);
  std::vector<std::optional<absl::StatusOr<Shape>>> results(n);
  std::atomic<int> done = 0;
  // One shape per thread: the shapes are independent and each is sequential enough.
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    if (progress.Cancelled()) continue;
    results[i] = PreprocessShape(std::move(meshes[i]), options.preprocess);
    progress.Advance(++done);
  }
  if (progress.Cancelled()) return absl::CancelledError("build cancelled");
  std::vector<Shape> shapes;
  for (auto& result : results) {
    if (!result->ok()) return result->status();
    shapes.push_back(**std::move(result));
  }
  return shapes;
}

// A shape gets min(num_samples, vertices of its main component) samples; each shape
// that got fewer than asked is named in a note. summary->num_samples is the largest M.
void NoteLoweredSamples(std::span<const Shape> shapes, int asked, BuildSummary* summary) {
  for (const Shape& shape : shapes) {
    summary->num_samples = std::max(summary->num_samples, shape.num_samples());
    if (shape.num_samples() >= asked) continue;
    std::string note = absl::StrCat(
        shape.name, ": M = ", shape.num_samples(), " samples, fewer than the ", asked,
        " asked for (at most one per vertex of its main component)");
    summary->input_notes.push_back(std::move(note));
  }
}

// What dense maps need of the matcher's spectra, taken before they are freed.
CollectionDenseData DenseDataFromSpectra(std::span<const ShapeSpectrum> spectra) {
  CollectionDenseData data;
  const int size = DenseMapOptions{}.zoomout.final_size;
  for (const ShapeSpectrum& spectrum : spectra) {
    data.shapes.push_back(DenseShapeDataFromSpectrum(spectrum, size));
  }
  return data;
}

// The "spectra" stage: the matcher's data when it ran (the same values a fresh
// computation gives), else computed.
absl::StatusOr<CollectionDenseData> BuildDenseData(
    const BuiltCollection& collection, std::optional<CollectionDenseData> matcher_data,
    const BuildOptions& options, ProgressSink& progress) {
  const int n = static_cast<int>(collection.shapes.size());
  if (matcher_data && static_cast<int>(matcher_data->shapes.size()) == n) {
    progress.BeginStage("spectra", n);
    progress.Advance(n);
    return *std::move(matcher_data);
  }
  DenseMapsOptions dense;
  dense.spectrum = options.initial.spectrum;
  dense.num_threads = options.initial.num_threads;
  std::vector<int> all(n);
  for (int s = 0; s < n; ++s) all[s] = s;
  return ComputeCollectionDenseData(collection, all, dense, progress);
}

// The whole job, whatever the inputs are read from.
absl::StatusOr<BuiltCollection> Build(size_t count, const MeshLoader& load_mesh,
                                      const std::function<std::string(size_t)>& name,
                                      const InitialMapsLoader* load_initial_maps,
                                      const BuildOptions& options, ProgressSink& progress,
                                      BuildSummary* summary) {
  BuildSummary local_summary;
  if (summary == nullptr) summary = &local_summary;
  CMAPS_RETURN_IF_ERROR(options.Validate());
  if (options.refine_with_matcher && load_initial_maps == nullptr) {
    return absl::InvalidArgumentError("refine_with_matcher needs initial maps");
  }

  std::vector<TriangleMesh> meshes;
  {
    StageTimer timer("load", summary);
    CMAPS_ASSIGN_OR_RETURN(meshes,
                           LoadAll(count, load_mesh, name, options, progress, summary));
  }
  BuiltCollection collection;
  {
    StageTimer timer("preprocess", summary);
    CMAPS_ASSIGN_OR_RETURN(collection.shapes,
                           PreprocessAll(std::move(meshes), options, progress));
  }
  collection.sigma = CollectionSigma(collection.shapes);
  summary->num_shapes = static_cast<int>(collection.shapes.size());
  NoteLoweredSamples(collection.shapes, options.preprocess.num_samples, summary);
  summary->sigma = collection.sigma;

  ModelGraph initial;
  std::optional<CollectionDenseData> matcher_data;  // from the matcher's spectra
  {
    StageTimer timer("initial_maps", summary);
    if (load_initial_maps != nullptr) {
      progress.BeginStage("initial_maps", 0);
      summary->initial_maps_source = "csv";
      CMAPS_ASSIGN_OR_RETURN(initial, (*load_initial_maps)(collection.shapes));
      if (options.refine_with_matcher) {
        summary->initial_maps_source = "csv, guiding the matcher";
        std::vector<ShapeSpectrum> spectra;
        CMAPS_ASSIGN_OR_RETURN(
            initial, GuidedInitialMaps(initial, collection.shapes, collection.sigma,
                                       {options.initial, options.maps.sparse}, &progress,
                                       &summary->matcher,
                                       options.dense_data ? &spectra : nullptr));
        if (!spectra.empty()) matcher_data = DenseDataFromSpectra(spectra);
      }
    } else {
      summary->initial_maps_source = "matcher";
      std::vector<ShapeSpectrum> spectra;
      CMAPS_ASSIGN_OR_RETURN(
          initial,
          ComputeInitialMaps(collection.shapes, options.initial, &progress,
                             &summary->matcher, options.dense_data ? &spectra : nullptr));
      if (!spectra.empty()) matcher_data = DenseDataFromSpectra(spectra);
    }
  }
  CMAPS_RETURN_IF_ERROR(
      BuildMaps(collection, std::move(initial), options.maps, progress, summary));
  if (options.dense_data) {
    StageTimer timer("spectra", summary);
    CMAPS_ASSIGN_OR_RETURN(
        collection.dense_data,
        BuildDenseData(collection, std::move(matcher_data), options, progress));
  }
  return collection;
}

}  // namespace

bool HasInputFindings(const MeshReport& report) {
  return report.degenerate_faces_removed > 0 || report.duplicate_faces_removed > 0 ||
         report.unreferenced_vertices > 0 || !report.is_manifold() ||
         report.num_components > 1;
}

absl::Status BuildOptions::Validate() const {
  CMAPS_RETURN_IF_ERROR(preprocess.Validate());
  CMAPS_RETURN_IF_ERROR(load.Validate());
  CMAPS_RETURN_IF_ERROR(maps.Validate());
  CMAPS_RETURN_IF_ERROR(initial.Validate());
  if (min_shapes < 1) return absl::InvalidArgumentError("min_shapes must be >= 1");
  return absl::OkStatus();
}

std::string BuildSummary::BriefReport() const {
  std::string report = absl::StrFormat("%d shapes, M = %d samples, sigma = %.4f;",
                                       num_shapes, num_samples, sigma);
  for (const auto& [stage, seconds] : stage_seconds) {
    absl::StrAppendFormat(&report, " %s %.2fs", stage, seconds);
  }
  if (!skipped.empty())
    absl::StrAppend(&report, "; skipped ", skipped.size(), " input(s)");
  return report;
}

std::string BuildSummary::FullReport() const {
  std::string report = BriefReport();
  for (const SkippedInput& input : skipped) {
    absl::StrAppend(&report, "\nskipped ", input.file, ": ", input.reason);
  }
  for (const std::string& note : input_notes) absl::StrAppend(&report, "\nnote: ", note);
  if (!initial_maps_source.empty()) {
    absl::StrAppend(&report, "\n", initial_maps, " initial maps from ",
                    initial_maps_source);
    if (initial_maps_source != "csv")
      absl::StrAppend(&report, "; ", matcher.BriefReport());
  }
  if (!maps.iterations.empty()) absl::StrAppend(&report, "\n", maps.FullReport());
  return report;
}

int BuiltCollection::FindShape(std::string_view name) const {
  for (size_t i = 0; i < shapes.size(); ++i) {
    if (shapes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

absl::StatusOr<BuiltCollection> BuildCollection(
    std::span<const std::filesystem::path> files, const BuildOptions& options,
    ProgressSink& progress, BuildSummary* summary) {
  const MeshLoader load = [&](size_t i, MeshReport* report) {
    return LoadMesh(files[i], options.load, report);
  };
  const auto name = [&](size_t i) { return files[i].string(); };
  const InitialMapsLoader load_csv = [&](std::span<const Shape> shapes) {
    return ReadModelGraphCsv(*options.initial_maps_csv, shapes);
  };
  return Build(files.size(), load, name, options.initial_maps_csv ? &load_csv : nullptr,
               options, progress, summary);
}

absl::StatusOr<BuiltCollection> BuildCollectionFromBytes(const CollectionBytes& input,
                                                         const BuildOptions& options,
                                                         ProgressSink& progress,
                                                         BuildSummary* summary) {
  const MeshLoader load = [&](size_t i, MeshReport* report) {
    const MeshBytes& mesh = input.meshes[i];
    return ParseMesh(mesh.bytes, mesh.file_name, options.load, report);
  };
  const auto name = [&](size_t i) { return input.meshes[i].file_name; };
  const InitialMapsLoader parse_csv = [&](std::span<const Shape> shapes) {
    std::istringstream in(*input.initial_maps_csv);
    return ParseModelGraphCsv(in, input.initial_maps_name, shapes);
  };
  return Build(input.meshes.size(), load, name,
               input.initial_maps_csv ? &parse_csv : nullptr, options, progress, summary);
}

absl::Status BuildMaps(BuiltCollection& collection, ModelGraph initial,
                       const ConsistentMapsOptions& options, ProgressSink& progress,
                       BuildSummary* summary) {
  summary->initial_maps = static_cast<int>(initial.maps().size());
  CMAPS_ASSIGN_OR_RETURN(
      ConsistentMaps maps,
      ComputeConsistentMaps(initial, collection.shapes, collection.sigma, options,
                            progress, &summary->maps));
  const ConsistentMapsSummary& m = summary->maps;
  if (m.sparse.applied)
    summary->stage_seconds.emplace_back("sparse_maps", m.sparse_seconds);
  summary->stage_seconds.emplace_back("soft_maps", m.soft_maps_seconds);
  summary->stage_seconds.emplace_back("joint_maps", m.joint_maps_seconds);
  summary->stage_seconds.emplace_back("network", m.network_seconds);
  summary->stage_seconds.emplace_back("index", m.index_seconds);
  summary->completed_stage = "index";
  collection.initial = std::move(initial);
  collection.maps = std::move(maps);
  return absl::OkStatus();
}

}  // namespace cmaps
